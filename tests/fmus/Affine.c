/* An algebraic block with direct feedthrough, for loops of known solution:
 * y = k u + c3 u^3 + b + slope t + d, its output computed when it is got (as the Reference
 * FMUs' Feedthrough does). Real: 0 u (input), 1 y (output), 2 k, 3 c3, 4 b, 5 slope,
 * 6 d (input: a disturbance a scenario's changes can set). */
#define NR 7
#define NI 0
#define NB 0
#define NS 0
#define NX 0
#define NZ 0
#define IS_INPUT(kind, vr) ((kind) == 'R' && ((vr) == 0 || (vr) == 6)) /* u, d */
#include "fmi2_shell.c"

static void model_start(Instance *m) { m->r[0] = 0.0, m->r[2] = 1.0, m->r[3] = 0.0, m->r[4] = 0.0, m->r[5] = 0.0, m->r[6] = 0.0; }
static fmi2Status model_initialize(Instance *m) { (void)m; return fmi2OK; }
static void model_update(Instance *m) {
    double u = m->r[0];
    m->r[1] = m->r[2] * u + m->r[3] * u * u * u + m->r[4] + m->r[5] * m->time + m->r[6];
}
static void model_indicators(const Instance *m, double *z) { (void)m, (void)z; }
static void model_event(Instance *m) { (void)m; }
static fmi2Status model_step(Instance *m, double t, double h) { (void)m, (void)t, (void)h; return fmi2OK; }
