/* InputEvent.c as an FMI 3.0 model-exchange FMU: x' = n, n an Int32 input (discrete), so
 * that once initialized the importer may set it in Event Mode only (FMI 3.0 section 3.2.1);
 * the strict shell refuses it in Continuous-Time Mode, and refuses fmi3EnterEventMode
 * anywhere but there (section 3.2). Float64: 0 x (state, x(0) = 0), 1 der(x); Int32: 6000 n. */
#define FMI3_ME
#define NX 1
#define NZ 0
#define N_F64 2
#define N_F32 0
#define N_I8 0
#define N_U8 0
#define N_I16 0
#define N_U16 0
#define N_I32 1
#define N_U32 0
#define N_I64 0
#define N_U64 0
#define N_BOOL 0
#define N_STR 0
#define N_BIN 0
#define IS_INPUT(vr) ((vr) == 6000)
#define IS_DISCRETE_INPUT(vr) ((vr) == 6000)
#include "fmi3_shell.c"

static void model_start(Instance *m) { m->f64[0] = 0.0, m->i32[0] = 0; }
static size_t model_size(const Instance *m, unsigned vr) { (void)m, (void)vr; return 1; }
static fmi3Status model_initialize(Instance *m) { (void)m; return fmi3OK; }
static void model_update(Instance *m) { m->f64[1] = (double)m->i32[0]; }
static void model_indicators(const Instance *m, double *z) { (void)m, (void)z; }
static void model_event(Instance *m) { (void)m; }
static fmi3Status model_step(Instance *m, double t, double h) { (void)m, (void)t, (void)h; return fmi3Error; }
