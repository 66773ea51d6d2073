/* FMI 3.0 model exchange for a test FMU, included by fmi3_shell.c when the model defines
 * FMI3_ME, NX continuous states (Float64 0 .. NX-1, derivatives NX .. 2NX-1) and NZ event
 * indicators, with the hooks model_indicators and model_event. */
static void model_indicators(const Instance *m, double *z);
static void model_event(Instance *m);

EXPORT void *fmi3InstantiateModelExchange(const char *name, const char *token, const char *resources, bool visible,
                                          bool loggingOn, void *env, fmi3LogMessageCallback log) {
    (void)resources;
    return new_instance(name, token, env, log, true, false, visible, loggingOn);
}

EXPORT fmi3Status fmi3EnterEventMode(void *c) {
    BEGIN(c, ST_CONTINUOUS, 'M')
    m->state = ST_EVENT;
    return fmi3OK;
}

EXPORT fmi3Status fmi3UpdateDiscreteStates(void *c, bool *needUpdate, bool *terminate, bool *nominalsChanged,
                                           bool *valuesChanged, bool *nextDefined, double *next) {
    BEGIN(c, ST_EVENT, 'M')
    model_event(m);
    model_update(m);
    *needUpdate = false, *terminate = m->terminate, *nominalsChanged = false, *valuesChanged = true;
    *nextDefined = false, *next = 0.0;
    return fmi3OK;
}

EXPORT fmi3Status fmi3EnterContinuousTimeMode(void *c) {
    BEGIN(c, ST_EVENT, 'M')
    m->state = ST_CONTINUOUS;
    return fmi3OK;
}

EXPORT fmi3Status fmi3CompletedIntegratorStep(void *c, bool noSetPrior, bool *enterEventMode, bool *terminate) {
    BEGIN(c, ST_CONTINUOUS, 'M')
    (void)m, (void)noSetPrior;
    *enterEventMode = false, *terminate = false;
    return fmi3OK;
}

EXPORT fmi3Status fmi3SetTime(void *c, double t) {
    BEGIN(c, ST_CONTINUOUS, 'M')
    m->time = t;
    return fmi3OK;
}

EXPORT fmi3Status fmi3SetContinuousStates(void *c, const double x[], size_t nx) {
    BEGIN(c, ST_CONTINUOUS, 'M')
    for (size_t k = 0; k < nx && k < NX; k++)
        m->f64[k] = x[k];
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetContinuousStates(void *c, double x[], size_t nx) {
    BEGIN(c, IN_STATES, 'M')
    for (size_t k = 0; k < nx && k < NX; k++)
        x[k] = m->f64[k];
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetContinuousStateDerivatives(void *c, double dx[], size_t nx) {
    BEGIN(c, IN_STATES, 'M')
    model_update(m);
    for (size_t k = 0; k < nx && k < NX; k++)
        dx[k] = m->f64[NX + k];
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetEventIndicators(void *c, double z[], size_t nz) {
    BEGIN(c, IN_STATES, 'M')
    if (nz != NZ)
        return fmi3Error;
    model_update(m);
    model_indicators(m, z);
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetNominalsOfContinuousStates(void *c, double x[], size_t nx) {
    BEGIN(c, IN_STATES, 'M')
    (void)m;
    for (size_t k = 0; k < nx; k++)
        x[k] = 1.0;
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetNumberOfEventIndicators(void *c, size_t *n) { (void)c; *n = NZ; return fmi3OK; }
EXPORT fmi3Status fmi3GetNumberOfContinuousStates(void *c, size_t *n) { (void)c; *n = NX; return fmi3OK; }
