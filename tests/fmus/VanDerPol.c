/* Van der Pol's oscillator x0'' - mu (1 - x0^2) x0' + x0 = 0, model exchange only.
 * Real: 0 x0, 1 x1 (states), 2 der(x0), 3 der(x1), 4 mu. */
#define NR 5
#define NI 0
#define NB 0
#define NS 0
#define NX 2
#define NZ 0
#include "fmi2_shell.c"

static void model_start(Instance *m) { m->r[0] = 2.0, m->r[1] = 0.0, m->r[4] = 1.0; }
static fmi2Status model_initialize(Instance *m) { (void)m; return fmi2OK; }
static void model_update(Instance *m) {
    m->r[2] = m->r[1];
    m->r[3] = m->r[4] * (1.0 - m->r[0] * m->r[0]) * m->r[1] - m->r[0];
}
static void model_indicators(const Instance *m, double *z) { (void)m, (void)z; }
static void model_event(Instance *m) { (void)m; }
static fmi2Status model_step(Instance *m, double t, double h) {
    (void)m, (void)t, (void)h;
    return fmi2Error;  /* model exchange only */
}
