/* The hooks a model file of these tests defines, for fmi1_shell.c and fmi2_shell.c alike:
 * included by the shell after its Instance. The hooks speak FMI 2.0's status names. */
static void model_start(Instance *m);                   /* the start values, at instantiation and reset */
static fmi2Status model_initialize(Instance *m);        /* leaving initialization */
static void model_update(Instance *m);                  /* the outputs and derivatives of r, i, b, s */
static void model_indicators(const Instance *m, double *z);  /* model exchange: the event indicators */
static void model_event(Instance *m);                   /* model exchange: the event iteration */
static fmi2Status model_step(Instance *m, double t, double h);  /* co-simulation: one step from t */
#ifdef MODEL_COMPLETED_STEP /* FMI 2.0 model exchange: after each completed integrator step */
static void model_completed_step(Instance *m, fmi2Boolean *enter_event_mode, fmi2Boolean *terminate);
#endif
#ifdef MODEL_SET_TIME /* FMI 2.0 model exchange: fmi2SetTime, before the time is set */
static fmi2Status model_set_time(Instance *m, double t);
#endif

/* A failure on demand: a model that defines FAIL_CALL (the value reference of a Real
 * parameter) makes the call numbered r[FAIL_CALL] fail with an error, or the call numbered
 * -r[FAIL_CALL] return fmi2Discard, logged, so that a test sees how the master reports each
 * call's failure. The numbers are the shell's, from 1. */
#ifdef FAIL_CALL
#define INJECTED(m, n, call)                                                              \
    if ((int)(m)->r[FAIL_CALL] == (n) || (int)(m)->r[FAIL_CALL] == -(n)) {                \
        fmi2Status injected_ = (m)->r[FAIL_CALL] > 0 ? fmi2Error : fmi2Discard;           \
        logmsg(m, injected_, "injected %s in %s", injected_ == fmi2Error ? "failure" : "discard", call); \
        return injected_;                                                                 \
    }
#else
#define INJECTED(m, n, call)
#endif
