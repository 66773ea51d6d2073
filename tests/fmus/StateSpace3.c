/* x' = A x + B u, y = x, n states set by the structural parameter n (at most 8), stepped
 * by forward Euler; FMI 3.0 arrays: A, B are n x n (row-major), u, y, x0 have n elements.
 * Float64 value references: 0 A, 64 B, 128 u, 136 y, 144 x0 (then the state at 152), 160
 * stop_at (a step that reaches it asks to terminate the simulation; negative: never);
 * UInt64 9000: n. */
#define N_F64 161
#define N_F32 0
#define N_I8 0
#define N_U8 0
#define N_I16 0
#define N_U16 0
#define N_I32 0
#define N_U32 0
#define N_I64 0
#define N_U64 1
#define N_BOOL 0
#define N_STR 0
#define N_BIN 0
#define IS_INPUT(vr) ((vr) == 128) /* u */
#define IS_STRUCTURAL(vr) ((vr) == 9000) /* n */
#include "fmi3_shell.c"

enum { A = 0, B = 64, U = 128, Y = 136, X0 = 144, X = 152, STOP_AT = 160, NMAX = 8 };

static size_t dim(const Instance *m) { return m->u64[0] > NMAX ? NMAX : (size_t)m->u64[0]; }

static void model_start(Instance *m) {
    memset(m->f64, 0, sizeof m->f64);
    m->u64[0] = 3;
    for (size_t i = 0; i < 3; i++)
        m->f64[A + i * 3 + i] = -1.0, m->f64[B + i * 3 + i] = 1.0, m->f64[X0 + i] = 1.0;
    m->f64[STOP_AT] = -1.0;
}
static size_t model_size(const Instance *m, unsigned vr) {
    size_t n = dim(m);
    return vr == A || vr == B ? n * n : (vr == U || vr == Y || vr == X0) ? n : 1;
}
static fmi3Status model_initialize(Instance *m) {
    if (m->u64[0] < 1 || m->u64[0] > NMAX) {
        logmsg(m, fmi3Error, "n = %llu must be between 1 and %d", (unsigned long long)m->u64[0], NMAX);
        return fmi3Error;
    }
    for (size_t i = 0; i < dim(m); i++)
        m->f64[X + i] = m->f64[X0 + i];
    return fmi3OK;
}
static void model_update(Instance *m) {
    for (size_t i = 0; i < dim(m); i++)
        m->f64[Y + i] = m->f64[X + i];
}
static fmi3Status model_step(Instance *m, double t, double h) {
    (void)t;
    size_t n = dim(m);
    double dx[NMAX];
    for (size_t i = 0; i < n; i++) {
        dx[i] = 0.0;
        for (size_t j = 0; j < n; j++)
            dx[i] += m->f64[A + i * n + j] * m->f64[X + j] + m->f64[B + i * n + j] * m->f64[U + j];
    }
    for (size_t i = 0; i < n; i++)
        m->f64[X + i] += h * dx[i];
    model_update(m);
    if (m->f64[STOP_AT] >= 0.0 && t + h >= m->f64[STOP_AT] - 1e-9)
        m->terminate = true;
    return fmi3OK;
}
