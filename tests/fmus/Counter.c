/* A counter that counts the whole seconds and asks to stop when it reaches stop_at:
 * fmi2DoStep returns fmi2Discard with fmi2Terminated true. Integer: 0 counter (output),
 * 1 stop_at (parameter). */
#define NR 0
#define NI 2
#define NB 0
#define NS 0
#define NX 0
#define NZ 0
#include <math.h>
#include "fmi2_shell.c"

static void model_start(Instance *m) { m->i[0] = 0, m->i[1] = 9; }
static fmi2Status model_initialize(Instance *m) { m->i[0] = (int)floor(m->time + 1e-9); return fmi2OK; }
static void model_update(Instance *m) { (void)m; }
static void model_indicators(const Instance *m, double *z) { (void)m, (void)z; }
static void model_event(Instance *m) { (void)m; }
static fmi2Status model_step(Instance *m, double t, double h) {
    m->i[0] = (int)floor(t + h + 1e-9);
    if (m->i[0] >= m->i[1])
        m->terminate = 1;
    return fmi2OK;
}
