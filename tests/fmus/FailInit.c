/* Fails in exitInitializationMode when its parameter p0 is not positive, logging why.
 * Real: 0 p0 (parameter), 1 y (output) = p0. */
#define NR 2
#define NI 0
#define NB 0
#define NS 0
#define NX 0
#define NZ 0
#include "fmi2_shell.c"

static void model_start(Instance *m) { m->r[0] = -1.0; }
static fmi2Status model_initialize(Instance *m) {
    if (m->r[0] <= 0.0) {
        logmsg(m, fmi2Error, "p0 = %g bar must be positive", m->r[0]);
        return fmi2Error;
    }
    return fmi2OK;
}
static void model_update(Instance *m) { m->r[1] = m->r[0]; }
static void model_indicators(const Instance *m, double *z) { (void)m, (void)z; }
static void model_event(Instance *m) { (void)m; }
static fmi2Status model_step(Instance *m, double t, double h) { (void)m, (void)t, (void)h; return fmi2OK; }
