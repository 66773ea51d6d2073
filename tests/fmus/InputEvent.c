/* A discrete input in model exchange: x' = n, with n an Integer input (discrete, as every
 * Integer is: FMI 2.0.4 section 2.2.7), so that the importer may set it only in
 * Initialization or Event Mode, never in Continuous-Time Mode (section 3.2.3); the strict
 * shell refuses it there. Real: 0 x (state, x(0) = 0), 1 der(x). Integer: 0 n (input). With n held over each macro
 * step and set at t_k in Event Mode, x(t_k) = sum over j < k of n_j H, exactly. */
#define NR 2
#define NI 1
#define NB 0
#define NS 0
#define NX 1
#define NZ 0
#define IS_INPUT(kind, vr) ((kind) == 'I' && (vr) == 0)
#include "fmi2_shell.c"

static void model_start(Instance *m) { m->r[0] = 0.0, m->i[0] = 0; }
static fmi2Status model_initialize(Instance *m) { (void)m; return fmi2OK; }
static void model_update(Instance *m) { m->r[1] = (double)m->i[0]; }
static void model_indicators(const Instance *m, double *z) { (void)m, (void)z; }
static void model_event(Instance *m) { (void)m; }
static fmi2Status model_step(Instance *m, double t, double h) {
    (void)m, (void)t, (void)h;
    return fmi2Error;  /* model exchange only */
}
