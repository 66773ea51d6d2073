/* Model exchange's events on demand, at times the test chooses, and what the importer did,
 * counted (FMI 2.0.4 section 3.2.3): x' = 1, x(0) = 0 (the time as the integrator sees it).
 * Parameters (negative: never):
 *   terminate_at      a time event there (nextEventTime), whose event iteration asks to
 *                     terminate (terminateSimulation); 0: the initial event iteration asks;
 *   step_event_at     fmi2CompletedIntegratorStep asks for an event (enterEventMode) at the
 *                     first completed step at or after it, once;
 *   step_terminate_at fmi2CompletedIntegratorStep asks to terminate at the first completed
 *                     step at or after it;
 *   fail_set_time_at  fmi2SetTime fails when given exactly this time (an error, logged).
 * Outputs: steps (fmi2CompletedIntegratorStep calls), iterations (fmi2NewDiscreteStates
 * calls, the initial event iteration's included), t_event (the time of the last, as the
 * importer set it), evaluations (of the model's equations: each fmi2GetDerivatives and
 * each event iteration; at least one per step the integrator takes). Real: 0 x, 1 der(x),
 * 2 terminate_at, 3 step_event_at, 4 step_terminate_at, 5 steps, 6 iterations, 7 t_event,
 * 8 evaluations, 9 fail_set_time_at. */
#define NR 10
#define NI 1  /* i[0]: the step event was asked for */
#define NB 0
#define NS 0
#define NX 1
#define NZ 0
#define MODEL_COMPLETED_STEP
#define MODEL_SET_TIME
#include "fmi2_shell.c"

static void model_start(Instance *m) {
    m->r[0] = 0.0, m->r[2] = -1.0, m->r[3] = -1.0, m->r[4] = -1.0, m->r[5] = 0.0, m->r[6] = 0.0, m->r[7] = -1.0, m->r[8] = 0.0, m->r[9] = -1.0;
    m->i[0] = 0;
}
static fmi2Status model_initialize(Instance *m) {
    m->next_event_defined = m->r[2] > 0.0;
    m->next_event = m->r[2];
    return fmi2OK;
}
static void model_update(Instance *m) { m->r[1] = 1.0, m->r[8] += 1.0; }
static void model_indicators(const Instance *m, double *z) { (void)m, (void)z; }
static void model_event(Instance *m) {
    m->r[6] += 1.0;
    m->r[7] = m->time;
    if (m->r[2] >= 0.0 && m->time >= m->r[2] - 1e-12) {
        m->terminate = 1;
        m->next_event_defined = 0;
    }
}
static void model_completed_step(Instance *m, fmi2Boolean *enter, fmi2Boolean *terminate) {
    m->r[5] += 1.0;
    if (m->r[3] >= 0.0 && m->time >= m->r[3] && !m->i[0]) {
        m->i[0] = 1;
        *enter = 1;
    }
    *terminate = m->r[4] >= 0.0 && m->time >= m->r[4];
}
static fmi2Status model_set_time(Instance *m, double t) {
    if (t != m->r[9])
        return fmi2OK;
    logmsg(m, fmi2Error, "fmi2SetTime(%.17g) refused, as asked", t);
    return fmi2Error;
}
static fmi2Status model_step(Instance *m, double t, double h) {
    (void)m, (void)t, (void)h;
    return fmi2Error; /* model exchange only */
}
