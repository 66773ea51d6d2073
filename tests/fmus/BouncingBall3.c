/* The bouncing ball of BouncingBall.c as an FMI 3.0 model-exchange FMU. Float64: 0 h,
 * 1 v (states), 2 der(h), 3 der(v), 4 g, 5 e, 6 hv: an array output of two elements,
 * [h, v] (in f64[6], f64[7]). */
#define FMI3_ME
#define NX 2
#define NZ 1
#define N_F64 8
#define N_F32 0
#define N_I8 0
#define N_U8 0
#define N_I16 0
#define N_U16 0
#define N_I32 0
#define N_U32 0
#define N_I64 0
#define N_U64 0
#define N_BOOL 0
#define N_STR 0
#define N_BIN 0
#define IS_INPUT(vr) ((vr) == 5) /* e, tunable */
#include "fmi3_shell.c"

static void model_start(Instance *m) { m->f64[0] = 1.0, m->f64[1] = 0.0, m->f64[4] = 9.81, m->f64[5] = 0.7; }
static size_t model_size(const Instance *m, unsigned vr) { (void)m; return vr == 6 ? 2 : 1; }
static fmi3Status model_initialize(Instance *m) { (void)m; return fmi3OK; }
static void model_update(Instance *m) {
    m->f64[2] = m->f64[1], m->f64[3] = -m->f64[4];
    m->f64[6] = m->f64[0], m->f64[7] = m->f64[1];
}
static void model_indicators(const Instance *m, double *z) { z[0] = m->f64[0]; }
static void model_event(Instance *m) {
    if (m->f64[0] <= 0.0 && m->f64[1] < 0.0)
        m->f64[0] = 0.0, m->f64[1] = -m->f64[5] * m->f64[1];
}
static fmi3Status model_step(Instance *m, double t, double h) { (void)m, (void)t, (void)h; return fmi3Error; }
