/* A source-code FMU (FMI 3.0, co-simulation): y = GAIN * u + scale_offset() + SCALE_BIAS.
 * It compiles only as its buildDescription.xml says: GAIN is a PreprocessorDefinition,
 * scale.h (SCALE_BIAS) lies in the IncludeDirectory include/, and offset.c is a second
 * SourceFileSet with a definition of its own. Float64: 0 u, 1 y. */
#ifndef GAIN
#error "GAIN is defined by sources/buildDescription.xml"
#endif
#include "scale.h"
#define N_F64 2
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
#define IS_INPUT(vr) ((vr) == 0) /* u */
#include "fmi3_shell.c"

static void model_start(Instance *m) { m->f64[0] = m->f64[1] = 0.0; }
static size_t model_size(const Instance *m, unsigned vr) { (void)m, (void)vr; return 1; }
static fmi3Status model_initialize(Instance *m) { (void)m; return fmi3OK; }
static void model_update(Instance *m) { m->f64[1] = GAIN * m->f64[0] + scale_offset() + SCALE_BIAS; }
static fmi3Status model_step(Instance *m, double t, double h) { (void)m, (void)t, (void)h; return fmi3OK; }
