/* A ball dropped from h0 bouncing with restitution e: model exchange only, with a state
 * event at h = 0. Real: 0 h, 1 v (states), 2 der(h), 3 der(v), 4 g, 5 e, 6 fail_call (hooks.h). */
#define NR 7
#define FAIL_CALL 6
#define NI 0
#define NB 0
#define NS 0
#define NX 2
#define NZ 1
#define IS_INPUT(kind, vr) ((kind) == 'R' && (vr) == 5) /* e, tunable */
#ifndef SHELL /* an FMI 1.0 twin (<Model>1.c) includes this file with its own shell */
#define SHELL "fmi2_shell.c"
#endif
#include SHELL

static void model_start(Instance *m) { m->r[0] = 1.0, m->r[1] = 0.0, m->r[4] = 9.81, m->r[5] = 0.7; }
static fmi2Status model_initialize(Instance *m) { (void)m; return fmi2OK; }
static void model_update(Instance *m) { m->r[2] = m->r[1], m->r[3] = -m->r[4]; }
static void model_indicators(const Instance *m, double *z) { z[0] = m->r[0]; }
static void model_event(Instance *m) {
    if (m->r[0] <= 0.0 && m->r[1] < 0.0) {  /* the impact: the velocity reverses, scaled by e */
        m->r[0] = 0.0;
        m->r[1] = -m->r[5] * m->r[1];
    }
}
static fmi2Status model_step(Instance *m, double t, double h) {
    (void)m, (void)t, (void)h;
    return fmi2Error;  /* model exchange only */
}
