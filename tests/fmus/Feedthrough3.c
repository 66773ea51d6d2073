/* Every FMI 3.0 type in and straight out (direct feedthrough); it asks to terminate the
 * simulation (terminateSimulation) once the time reaches its parameter stop_at.
 * Value references: <type base> + 0 the input, + 1 the output (fmi3_shell.c); Int64 also
 * holds the enumeration (8002 in, 8003 out); Float64 2 is stop_at, 3 return_early_at: a
 * step that passes it ends there, earlyReturn set, whatever the master allowed (a buggy
 * FMU's; FMI 3.0 section 4.2.1 allows it only with earlyReturnAllowed); negative: never. */
#define N_F64 4
#define N_F32 2
#define N_I8 2
#define N_U8 2
#define N_I16 2
#define N_U16 2
#define N_I32 2
#define N_U32 2
#define N_I64 4
#define N_U64 2
#define N_BOOL 2
#define N_STR 2
#define N_BIN 2
#define IS_INPUT(vr) ((vr) % 1000 == 0 || (vr) == 8002) /* each type's *_in, and enum_in */
#include "fmi3_shell.c"

static void model_start(Instance *m) {
    memset(m->f64, 0, sizeof m->f64);
    m->f64[2] = 1e300, m->f64[3] = -1.0;
    m->i64[2] = 1;
    snprintf(m->s[0], STRLEN, "%s", "");
    m->bin_size[0] = 0;
}
static size_t model_size(const Instance *m, unsigned vr) { (void)m, (void)vr; return 1; }
static fmi3Status model_initialize(Instance *m) { (void)m; return fmi3OK; }
static void model_update(Instance *m) {
    m->f64[1] = m->f64[0], m->f32[1] = m->f32[0];
    m->i8[1] = m->i8[0], m->u8[1] = m->u8[0], m->i16[1] = m->i16[0], m->u16[1] = m->u16[0];
    m->i32[1] = m->i32[0], m->u32[1] = m->u32[0], m->i64[1] = m->i64[0], m->u64[1] = m->u64[0];
    m->i64[3] = m->i64[2];
    m->b[1] = m->b[0];
    snprintf(m->s[1], STRLEN, "%s", m->s[0]);
    memcpy(m->bin[1], m->bin[0], m->bin_size[0]);
    m->bin_size[1] = m->bin_size[0];
}
static fmi3Status model_step(Instance *m, double t, double h) {
    if (t + h >= m->f64[2] - 1e-9)
        m->terminate = true;
    if (m->f64[3] >= 0.0 && t < m->f64[3] && t + h > m->f64[3] + 1e-9)
        m->returned_early = true, m->early_time = m->f64[3];
    return fmi3OK;
}
