/* Dahlquist's test equation x' = -k x: co-simulation by forward Euler (x(0.1) = 0.9 for
 * k = 1, h = 0.1), and model exchange. Real: 0 x (output, state), 1 der(x), 2 k,
 * 3 stop_at (a step that reaches it asks to end the simulation), 4 fail_at (a step that
 * passes it fails with fmi2Error); negative: never; 5 fail_call (hooks.h). */
#define NR 6
#define FAIL_CALL 5
#define NI 0
#define NB 0
#define NS 0
#define NX 1
#define NZ 0
#ifndef SHELL /* an FMI 1.0 twin (<Model>1.c) includes this file with its own shell */
#define SHELL "fmi2_shell.c"
#endif
#include SHELL

static void model_start(Instance *m) { m->r[0] = 1.0, m->r[2] = 1.0, m->r[3] = -1.0, m->r[4] = -1.0; }
static fmi2Status model_initialize(Instance *m) { (void)m; return fmi2OK; }
static void model_update(Instance *m) { m->r[1] = -m->r[2] * m->r[0]; }
static void model_indicators(const Instance *m, double *z) { (void)m, (void)z; }
static void model_event(Instance *m) { (void)m; }
static fmi2Status model_step(Instance *m, double t, double h) {
    if (m->r[4] >= 0.0 && t + h > m->r[4] + 1e-9) {
        logmsg(m, fmi2Error, "fail_at = %g s reached", m->r[4]);
        return fmi2Error;
    }
    m->r[0] += h * (-m->r[2] * m->r[0]);
    if (m->r[3] >= 0.0 && t + h >= m->r[3] - 1e-9)
        m->terminate = 1;
    return fmi2OK;
}
