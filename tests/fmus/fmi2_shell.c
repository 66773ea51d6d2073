/* The FMI 2.0 functions of a test FMU, over the hooks of the model file that includes
 * this one (fmi2_shell.h says which). Every function exists, as fmpy loads them all;
 * those a test FMU does not support return fmi2Error with a logged reason.
 *
 * Strict, as the Reference FMUs are: each function begins with its allowed-state check
 * (FMI 2.0.4 section 4.2.4 for co-simulation, 3.2.3 for model exchange; the same masks as
 * fmus/native/fmi2_shell.c). A call the standard forbids in the instance's state returns
 * fmi2Error, logs why and leaves the instance in its error state, where only getting,
 * fmi2Reset and fmi2FreeInstance are allowed (section 2.1.3). After initialization only
 * inputs and tunable parameters may be set (IS_INPUT(kind, vr) of the model file, kind
 * 'R' 'I' 'B' 'S'), and in Continuous-Time Mode only Real ones (section 3.2.3). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2_shell.h"

#define STRLEN 256
#define AT_LEAST_1(n) ((n) > 0 ? (n) : 1)

#ifndef IS_INPUT
#define IS_INPUT(kind, vr) 0
#endif

/* the states of the state machines, as bits of a mask */
typedef enum {
    ST_INSTANTIATED = 1u << 0, ST_INITIALIZATION = 1u << 1, ST_STEP_COMPLETE = 1u << 2, ST_STEP_FAILED = 1u << 3,
    ST_EVENT = 1u << 4, ST_CONTINUOUS = 1u << 5, ST_TERMINATED = 1u << 6, ST_ERROR = 1u << 7
} State;
#define AFTER_INIT (ST_STEP_COMPLETE | ST_STEP_FAILED | ST_TERMINATED | ST_ERROR)
#define ME_MODES (ST_EVENT | ST_CONTINUOUS)
#define ANY (ST_INSTANTIATED | ST_INITIALIZATION | AFTER_INIT | ME_MODES)
#define IN_GET (ST_INITIALIZATION | AFTER_INIT | ME_MODES)
#define IN_SET (ST_INSTANTIATED | ST_INITIALIZATION | ST_STEP_COMPLETE | ST_EVENT)
#define IN_SET_REAL (IN_SET | ST_CONTINUOUS)
#define IN_STATES (ST_INITIALIZATION | ST_TERMINATED | ST_ERROR | ME_MODES)
#define IN_NOMINALS (ST_INSTANTIATED | IN_STATES)
#define IN_STATUS (ST_STEP_COMPLETE | ST_STEP_FAILED | ST_TERMINATED)

typedef struct {
    double r[AT_LEAST_1(NR)];
    int i[AT_LEAST_1(NI)];
    int b[AT_LEAST_1(NB)];
    char s[AT_LEAST_1(NS)][STRLEN];
    double time;
    State state;
    int me;                    /* a model exchange instance */
    int terminate;             /* the model asks to stop the simulation */
    int next_event_defined;
    double next_event;
    double last_successful_time;
    fmi2CallbackFunctions cb;
    char name[128];
} Instance;

static void logmsg(const Instance *m, fmi2Status status, const char *fmt, ...) {
    char text[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    if (m->cb.logger)
        m->cb.logger(m->cb.componentEnvironment, m->name, status, "logStatusError", text);
}

#include "hooks.h"
#include "shells.h"

/* an error: logged, and the instance in its error state */
static fmi2Status fail(Instance *m, const char *what) {
    logmsg(m, fmi2Error, "%s", what);
    m->state = ST_ERROR;
    return fmi2Error;
}

/* an fmi2Boolean argument is fmi2True (1) or fmi2False (0), nothing else (fmi2TypesPlatform.h);
 * else an error, as the call's */
static int is_boolean(Instance *m, fmi2Boolean b, const char *call) {
    char text[160];
    if (b == fmi2True || b == fmi2False)
        return 1;
    snprintf(text, sizeof text, "%s: an fmi2Boolean of %d, neither fmi2True nor fmi2False", call, (int)b);
    fail(m, text);
    return 0;
}

static const char *state_name(State s) {
    switch (s) {
    case ST_INSTANTIATED: return "instantiated";
    case ST_INITIALIZATION: return "Initialization Mode";
    case ST_STEP_COMPLETE: return "stepComplete";
    case ST_STEP_FAILED: return "stepFailed";
    case ST_EVENT: return "Event Mode";
    case ST_CONTINUOUS: return "Continuous-Time Mode";
    case ST_TERMINATED: return "terminated";
    default: return "the error state";
    }
}

/* the allowed-state check each function begins with; ``interface``: 'C' co-simulation
 * only, 'M' model exchange only, 0 both */
static int refused(Instance *m, unsigned allowed, char interface, const char *call) {
    char text[160];
    if ((interface == 'C' && m->me) || (interface == 'M' && !m->me)) {
        snprintf(text, sizeof text, "%s is not a function of %s", call, m->me ? "model exchange" : "co-simulation");
    } else if (!(m->state & allowed)) {
        snprintf(text, sizeof text, "%s is not allowed in %s", call, state_name(m->state));
    } else {
        return 0;
    }
    fail(m, text);
    return 1;
}
#define BEGIN(c, mask, interface)                     \
    Instance *m = (Instance *)(c);                    \
    if (refused(m, (mask), (interface), __func__))    \
        return fmi2Error;

/* a set after initialization: inputs and tunable parameters only, Real ones in Continuous-Time Mode */
static int not_settable(Instance *m, char kind, fmi2ValueReference vr) {
    char text[160];
    if (m->state & (ST_INSTANTIATED | ST_INITIALIZATION))
        return 0;
    if (IS_INPUT(kind, vr) && (kind == 'R' || m->state != ST_CONTINUOUS))
        return 0;
    snprintf(text, sizeof text, "value reference %u (%c) may not be set in %s", (unsigned)vr, kind,
             state_name(m->state));
    fail(m, text);
    return 1;
}

FMI2_EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
FMI2_EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

FMI2_EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                                          const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                                          fmi2Boolean loggingOn) {
    (void)resources;
    Instance tmp;
    memset(&tmp, 0, sizeof tmp);
    if (functions)
        tmp.cb = *functions;
    snprintf(tmp.name, sizeof tmp.name, "%s", name ? name : "");
#ifdef MODEL_GUID /* FMI 2.0.4 section 2.1.5: the GUID checks that the model description is this binary's */
    if (!guid || strcmp(guid, MODEL_GUID) != 0) {
        logmsg(&tmp, fmi2Error, "fmi2Instantiate: GUID %s is not this binary's %s", guid ? guid : "(null)", MODEL_GUID);
        return NULL;
    }
#else
    (void)guid;
#endif
    Instance *m = malloc(sizeof(Instance));
    if (!m)
        return NULL;
    *m = tmp;
    m->me = type == fmi2ModelExchange;
    m->state = ST_INSTANTIATED;
    model_start(m);
    /* FMI 2.0.4 section 2.1.5: visible = fmi2False is batch mode, without user interaction;
     * loggingOn enables the FMU's logging. The trace says when a master asks otherwise. */
    char how[64];
    snprintf(how, sizeof how, "instantiate%s%s", visible ? " visible" : "", loggingOn ? "" : " without logging");
    trace(m->name, how);
    return m;
}

FMI2_EXPORT void fmi2FreeInstance(fmi2Component c) {
    if (!c) /* FMI 2.0.4 section 2.1.5: a NULL instance is ignored */
        return;
    trace(((Instance *)c)->name, "free");
    free(c);
}

FMI2_EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) {
    BEGIN(c, ANY, 0)
    (void)m, (void)on, (void)n, (void)cat;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined, fmi2Real tol, fmi2Real start,
                                           fmi2Boolean stopDefined, fmi2Real stop) {
    BEGIN(c, ST_INSTANTIATED, 0)
    trace_start(m->name, start, stopDefined, stop);
    (void)tolDefined, (void)tol;
    m->time = start;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    BEGIN(c, ST_INSTANTIATED, 0)
    m->state = ST_INITIALIZATION;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    BEGIN(c, ST_INITIALIZATION, 0)
    fmi2Status s = model_initialize(m);
    if (s > fmi2Warning) {
        m->state = ST_ERROR;
        return s;
    }
    model_update(m);
    m->state = m->me ? ST_EVENT : ST_STEP_COMPLETE;
    return s;
}

FMI2_EXPORT fmi2Status fmi2Terminate(fmi2Component c) {
    BEGIN(c, ST_STEP_COMPLETE | ST_STEP_FAILED | ME_MODES, 0)
    INJECTED(m, 7, "fmi2Terminate")
    trace(m->name, "terminate");
    m->state = ST_TERMINATED;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2Reset(fmi2Component c) {
    BEGIN(c, ANY, 0)
    INJECTED(m, 9, "fmi2Reset")
    trace(m->name, "reset");
    model_start(m);
    m->state = ST_INSTANTIATED;
    m->terminate = 0;
    return fmi2OK;
}

static int bad_vr(const Instance *m, fmi2ValueReference vr, size_t n, const char *kind) {
    if (vr < n)
        return 0;
    logmsg(m, fmi2Error, "value reference %u is not a %s variable", (unsigned)vr, kind);
    return 1;
}

#define CHECK_VR(m, vr, n, kind) \
    if (bad_vr(m, vr, n, kind))  \
        return fmi2Error;

#define ACCESSORS(Name, ctype, field, count, convert, kind, set_mask)                                        \
    FMI2_EXPORT fmi2Status fmi2Get##Name(fmi2Component c, const fmi2ValueReference vr[], size_t n, ctype v[]) { \
        BEGIN(c, IN_GET, 0)                                                                                   \
        if (kind == 'R') {                                                                                    \
            INJECTED(m, 11, "fmi2GetReal")                                                                    \
        }                                                                                                     \
        model_update(m);                                                                                      \
        for (size_t k = 0; k < n; k++) {                                                                      \
            CHECK_VR(m, vr[k], count, #Name)                                                                  \
            v[k] = m->field[vr[k]];                                                                           \
        }                                                                                                     \
        return fmi2OK;                                                                                        \
    }                                                                                                         \
    FMI2_EXPORT fmi2Status fmi2Set##Name(fmi2Component c, const fmi2ValueReference vr[], size_t n,             \
                                         const ctype v[]) {                                                   \
        BEGIN(c, set_mask, 0)                                                                                 \
        for (size_t k = 0; k < n; k++) {                                                                      \
            CHECK_VR(m, vr[k], count, #Name)                                                                  \
            if (not_settable(m, kind, vr[k]))                                                                 \
                return fmi2Error;                                                                             \
            m->field[vr[k]] = convert(v[k]);                                                                  \
        }                                                                                                     \
        return fmi2OK;                                                                                        \
    }

#define AS_IS(x) (x)
#define AS_BOOLEAN(x) ((x) != 0)
ACCESSORS(Real, fmi2Real, r, NR, AS_IS, 'R', IN_SET_REAL)
ACCESSORS(Integer, fmi2Integer, i, NI, AS_IS, 'I', IN_SET)
ACCESSORS(Boolean, fmi2Boolean, b, NB, AS_BOOLEAN, 'B', IN_SET)

FMI2_EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    BEGIN(c, IN_GET, 0)
    model_update(m);
    for (size_t k = 0; k < n; k++) {
        CHECK_VR(m, vr[k], NS, "String")
        v[k] = m->s[vr[k]];
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    BEGIN(c, IN_SET, 0)
    for (size_t k = 0; k < n; k++) {
        CHECK_VR(m, vr[k], NS, "String")
        if (not_settable(m, 'S', vr[k]))
            return fmi2Error;
        snprintf(m->s[vr[k]], STRLEN, "%s", v[k] ? v[k] : "");
    }
    return fmi2OK;
}

/* FMU state (FMI 2.0.4 section 2.1.8): a copy of the instance but for what belongs to the
 * instance that takes it back (its callbacks, its name, its failure on demand). Serialized: the magic, then the
 * copy's bytes; anything else is refused. Every test FMU has it; those that declare
 * canGetAndSetFMUstate false in their XML stand for the FMUs that have none. */
static const char STATE_MAGIC[] = "tests shell state 1";

FMI2_EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) {
    Instance *m = c, *copy = *s ? *s : malloc(sizeof(Instance));
    if (!copy)
        return fail(m, "out of memory");
    memcpy(copy, m, sizeof(Instance));
    *s = copy;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {
    Instance *m = c, keep = *m;
    if (!s)
        return fail(m, "fmi2SetFMUstate: no state");
    memcpy(m, s, sizeof(Instance));
    m->cb = keep.cb;
    memcpy(m->name, keep.name, sizeof m->name);
#ifdef FAIL_CALL /* the failure on demand is the instance's too, not its state's */
    m->r[FAIL_CALL] = keep.r[FAIL_CALL];
#endif
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) {
    Instance *m = c;
    free(*s);
    *s = NULL;
    INJECTED(m, 10, "fmi2FreeFMUstate")
    (void)m;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) {
    (void)c, (void)s;
    *n = sizeof STATE_MAGIC + sizeof(Instance);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    if (n != sizeof STATE_MAGIC + sizeof(Instance))
        return fail(c, "fmi2SerializeFMUstate: a buffer of the wrong size");
    memcpy(b, STATE_MAGIC, sizeof STATE_MAGIC);
    memcpy(b + sizeof STATE_MAGIC, s, sizeof(Instance));
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) {
    if (n != sizeof STATE_MAGIC + sizeof(Instance) || memcmp(b, STATE_MAGIC, sizeof STATE_MAGIC) != 0)
        return fail(c, "fmi2DeSerializeFMUstate: not a state of this FMU");
    Instance *copy = *s ? *s : malloc(sizeof(Instance));
    if (!copy)
        return fail(c, "out of memory");
    memcpy(copy, b + sizeof STATE_MAGIC, sizeof(Instance));
    *s = copy;
    return fmi2OK;
}
FMI2_EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                                    const fmi2ValueReference z[], size_t nz, const fmi2Real dv[],
                                                    fmi2Real dz[]) {
    BEGIN(c, IN_GET, 0)
    (void)u, (void)nu, (void)z, (void)nz, (void)dv, (void)dz;
    return fail(m, "no directional derivatives");
}

/* -- model exchange ------------------------------------------------------------------ */
FMI2_EXPORT fmi2Status fmi2EnterEventMode(fmi2Component c) {
    BEGIN(c, ME_MODES, 'M')
    INJECTED(m, 1, "fmi2EnterEventMode")
    m->state = ST_EVENT;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    BEGIN(c, ST_EVENT, 'M')
    INJECTED(m, 2, "fmi2NewDiscreteStates")
    model_event(m);
    model_update(m);
    info->newDiscreteStatesNeeded = 0;
    info->terminateSimulation = m->terminate;
    info->nominalsOfContinuousStatesChanged = 0;
    info->valuesOfContinuousStatesChanged = 1;
    info->nextEventTimeDefined = m->next_event_defined;
    info->nextEventTime = m->next_event;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    BEGIN(c, ST_EVENT, 'M')
    INJECTED(m, 3, "fmi2EnterContinuousTimeMode")
    m->state = ST_CONTINUOUS;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                                   fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    BEGIN(c, ST_CONTINUOUS, 'M')
    INJECTED(m, 4, "fmi2CompletedIntegratorStep")
    if (!is_boolean(m, noSetFMUStatePriorToCurrentPoint, "fmi2CompletedIntegratorStep"))
        return fmi2Error;
    *enterEventMode = 0;
    *terminateSimulation = 0;
#ifdef MODEL_COMPLETED_STEP /* a model that asks for step events, or to terminate, here */
    model_completed_step(m, enterEventMode, terminateSimulation);
#endif
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) {
    BEGIN(c, ST_CONTINUOUS, 'M')
    INJECTED(m, 5, "fmi2SetTime")
#ifdef MODEL_SET_TIME /* a model that refuses a time */
    if (model_set_time(m, t) > fmi2Warning)
        return fmi2Error;
#endif
    m->time = t;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    BEGIN(c, ST_CONTINUOUS, 'M')
    if (nx != (size_t)NX)
        return fail(m, "wrong number of continuous states");
    for (size_t k = 0; k < nx; k++)
        m->r[k] = x[k];
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    BEGIN(c, IN_STATES, 'M')
    if (nx != (size_t)NX)
        return fail(m, "wrong number of continuous states");
    for (size_t k = 0; k < nx; k++)
        x[k] = m->r[k];
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx) {
    BEGIN(c, IN_STATES, 'M')
    INJECTED(m, 6, "fmi2GetDerivatives")
    if (nx != (size_t)NX)
        return fail(m, "wrong number of continuous states");
    model_update(m);
    for (size_t k = 0; k < nx; k++)
        dx[k] = m->r[NX + k];
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz) {
    BEGIN(c, IN_STATES, 'M')
    if (nz != (size_t)NZ)
        return fail(m, "wrong number of event indicators");
    model_update(m);
    model_indicators(m, z);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    BEGIN(c, IN_NOMINALS, 'M')
    (void)m;
    for (size_t k = 0; k < nx; k++)
        x[k] = 1.0;
    return fmi2OK;
}

/* -- co-simulation ------------------------------------------------------------------- */
FMI2_EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                                   const fmi2Integer order[], const fmi2Real v[]) {
    BEGIN(c, ST_INSTANTIATED | ST_INITIALIZATION | ST_STEP_COMPLETE, 'C')
    (void)vr, (void)n, (void)order, (void)v;
    return fail(m, "cannot interpolate inputs");
}

FMI2_EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                                    const fmi2Integer order[], fmi2Real v[]) {
    BEGIN(c, AFTER_INIT, 'C')
    (void)vr, (void)n, (void)order, (void)v;
    return fail(m, "no output derivatives");
}

FMI2_EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    BEGIN(c, ST_STEP_COMPLETE, 'C')
    if (!is_boolean(m, noSetPrior, "fmi2DoStep"))
        return fmi2Error;
    char text[160];
    if (!at_time(t, m->time, text, sizeof text))
        return fail(m, text);
    fmi2Status s = model_step(m, t, h);
    if (s > fmi2Warning) {
        m->state = ST_ERROR;
        return s;
    }
    m->time = t + h;
    m->last_successful_time = m->time;
    if (m->terminate) {  /* a requested stop: discard, and fmi2Terminated says why */
        logmsg(m, fmi2OK, "the model asks to terminate at t = %g s", m->last_successful_time);
        m->state = ST_STEP_FAILED;
        return fmi2Discard;
    }
    return s;
}

FMI2_EXPORT fmi2Status fmi2CancelStep(fmi2Component c) {
    BEGIN(c, 0, 'C')  /* no asynchronous steps: never allowed */
    return fmi2Error;
}

FMI2_EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) {
    BEGIN(c, IN_STATUS, 'C')
    (void)s, (void)v;
    return fail(m, "no such status");
}

FMI2_EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) {
    BEGIN(c, IN_STATUS, 'C')
    if (s != fmi2LastSuccessfulTime)
        return fail(m, "no such status");
    INJECTED(m, 12, "fmi2GetRealStatus")
    *v = m->last_successful_time;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) {
    BEGIN(c, IN_STATUS, 'C')
    (void)s, (void)v;
    return fail(m, "no such status");
}

FMI2_EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) {
    BEGIN(c, IN_STATUS, 'C')
    if (s != fmi2Terminated)
        return fail(m, "no such status");
    *v = m->terminate;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) {
    BEGIN(c, IN_STATUS, 'C')
    (void)s, (void)v;
    return fail(m, "no such status");
}
