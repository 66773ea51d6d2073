/* Dahlquist's test equation x' = -k x: co-simulation by forward Euler (x(0.1) = 0.9 for
 * k = 1, h = 0.1), and model exchange. Real: 0 x (output, state), 1 der(x), 2 k. */
#define NR 3
#define NI 0
#define NB 0
#define NS 0
#define NX 1
#define NZ 0
#include "fmi2_shell.c"

static void model_start(Instance *m) { m->r[0] = 1.0, m->r[2] = 1.0; }
static fmi2Status model_initialize(Instance *m) { (void)m; return fmi2OK; }
static void model_update(Instance *m) { m->r[1] = -m->r[2] * m->r[0]; }
static void model_indicators(const Instance *m, double *z) { (void)m, (void)z; }
static void model_event(Instance *m) { (void)m; }
static fmi2Status model_step(Instance *m, double t, double h) {
    (void)t;
    m->r[0] += h * (-m->r[2] * m->r[0]);
    return fmi2OK;
}
