/* Time events: model exchange only, an event every `period` seconds from t = period on,
 * announced by nextEventTime (FMI 2.0.4 section 3.2.3, fmi2EventInfo). Real: 0 x (state,
 * x' = 1, x(0) = 0: the time as the integrator sees it), 1 der(x), 2 period, 3 count (the
 * events so far), 4 t_last (the time of the last, as the master set it). */
#define NR 5
#define NI 0
#define NB 0
#define NS 0
#define NX 1
#define NZ 0
#include "fmi2_shell.c"

static void model_start(Instance *m) { m->r[0] = 0.0, m->r[2] = 0.25, m->r[3] = 0.0, m->r[4] = -1.0; }
static fmi2Status model_initialize(Instance *m) {
    if (!(m->r[2] > 0.0)) {
        logmsg(m, fmi2Error, "period = %g s must be positive", m->r[2]);
        return fmi2Error;
    }
    m->next_event_defined = 1;
    m->next_event = m->r[2];
    return fmi2OK;
}
static void model_update(Instance *m) { m->r[1] = 1.0; }
static void model_indicators(const Instance *m, double *z) { (void)m, (void)z; }
static void model_event(Instance *m) {
    if (m->next_event_defined && m->time >= m->next_event - 1e-12) {  /* the announced time has come */
        m->r[3] += 1.0;
        m->r[4] = m->time;
        m->next_event += m->r[2];
    }
}
static fmi2Status model_step(Instance *m, double t, double h) {
    (void)m, (void)t, (void)h;
    return fmi2Error;  /* model exchange only */
}
