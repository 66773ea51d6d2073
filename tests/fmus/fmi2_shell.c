/* The FMI 2.0 functions of a test FMU, over the hooks of the model file that includes
 * this one (fmi2_shell.h says which). Every function exists, as fmpy loads them all;
 * those a test FMU does not support return fmi2Error with a logged reason. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2_shell.h"

#define STRLEN 256
#define AT_LEAST_1(n) ((n) > 0 ? (n) : 1)

typedef enum { ST_INSTANTIATED, ST_INITIALIZATION, ST_RUNNING, ST_EVENT, ST_TERMINATED, ST_FAILED } State;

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

static fmi2Status fail(Instance *m, const char *what) {
    logmsg(m, fmi2Error, "%s", what);
    return fmi2Error;
}

FMI2_EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
FMI2_EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

FMI2_EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                                          const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                                          fmi2Boolean loggingOn) {
    (void)guid, (void)resources, (void)visible, (void)loggingOn;
    Instance *m = calloc(1, sizeof(Instance));
    if (!m)
        return NULL;
    m->cb = *functions;
    snprintf(m->name, sizeof m->name, "%s", name ? name : "");
    m->me = type == fmi2ModelExchange;
    m->state = ST_INSTANTIATED;
    model_start(m);
    return m;
}

FMI2_EXPORT void fmi2FreeInstance(fmi2Component c) { free(c); }

FMI2_EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) {
    (void)c, (void)on, (void)n, (void)cat;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined, fmi2Real tol, fmi2Real start,
                                           fmi2Boolean stopDefined, fmi2Real stop) {
    (void)tolDefined, (void)tol, (void)stopDefined, (void)stop;
    ((Instance *)c)->time = start;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    ((Instance *)c)->state = ST_INITIALIZATION;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Instance *m = c;
    fmi2Status s = model_initialize(m);
    if (s > fmi2Warning) {
        m->state = ST_FAILED;
        return s;
    }
    model_update(m);
    m->state = m->me ? ST_EVENT : ST_RUNNING;
    return s;
}

FMI2_EXPORT fmi2Status fmi2Terminate(fmi2Component c) {
    Instance *m = c;
    if (m->state == ST_INITIALIZATION || m->state == ST_INSTANTIATED)
        return fail(m, "fmi2Terminate is not allowed before initialization is complete");
    m->state = ST_TERMINATED;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2Reset(fmi2Component c) {
    Instance *m = c;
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

#define ACCESSORS(Name, ctype, field, count, convert)                                                        \
    FMI2_EXPORT fmi2Status fmi2Get##Name(fmi2Component c, const fmi2ValueReference vr[], size_t n, ctype v[]) { \
        Instance *m = c;                                                                                      \
        model_update(m);                                                                                      \
        for (size_t k = 0; k < n; k++) {                                                                      \
            CHECK_VR(m, vr[k], count, #Name)                                                                  \
            v[k] = m->field[vr[k]];                                                                           \
        }                                                                                                     \
        return fmi2OK;                                                                                        \
    }                                                                                                         \
    FMI2_EXPORT fmi2Status fmi2Set##Name(fmi2Component c, const fmi2ValueReference vr[], size_t n,             \
                                         const ctype v[]) {                                                   \
        Instance *m = c;                                                                                      \
        for (size_t k = 0; k < n; k++) {                                                                      \
            CHECK_VR(m, vr[k], count, #Name)                                                                  \
            m->field[vr[k]] = convert(v[k]);                                                                  \
        }                                                                                                     \
        return fmi2OK;                                                                                        \
    }

#define AS_IS(x) (x)
#define AS_BOOLEAN(x) ((x) != 0)
ACCESSORS(Real, fmi2Real, r, NR, AS_IS)
ACCESSORS(Integer, fmi2Integer, i, NI, AS_IS)
ACCESSORS(Boolean, fmi2Boolean, b, NB, AS_BOOLEAN)

FMI2_EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    Instance *m = c;
    model_update(m);
    for (size_t k = 0; k < n; k++) {
        CHECK_VR(m, vr[k], NS, "String")
        v[k] = m->s[vr[k]];
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    Instance *m = c;
    for (size_t k = 0; k < n; k++) {
        CHECK_VR(m, vr[k], NS, "String")
        snprintf(m->s[vr[k]], STRLEN, "%s", v[k] ? v[k] : "");
    }
    return fmi2OK;
}

/* FMU state (FMI 2.0.4 section 2.1.8): a copy of the instance but for what belongs to the
 * instance that takes it back (its callbacks, its name). Serialized: the magic, then the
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
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) {
    (void)c;
    free(*s);
    *s = NULL;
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
    (void)u, (void)nu, (void)z, (void)nz, (void)dv, (void)dz;
    return fail(c, "no directional derivatives");
}

/* -- model exchange ------------------------------------------------------------------ */
FMI2_EXPORT fmi2Status fmi2EnterEventMode(fmi2Component c) {
    ((Instance *)c)->state = ST_EVENT;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    Instance *m = c;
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
    ((Instance *)c)->state = ST_RUNNING;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                                   fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    (void)c, (void)noSetFMUStatePriorToCurrentPoint;
    *enterEventMode = 0;
    *terminateSimulation = 0;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) {
    ((Instance *)c)->time = t;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    Instance *m = c;
    if (nx != (size_t)NX)
        return fail(m, "wrong number of continuous states");
    for (size_t k = 0; k < nx; k++)
        m->r[k] = x[k];
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    Instance *m = c;
    if (nx != (size_t)NX)
        return fail(m, "wrong number of continuous states");
    for (size_t k = 0; k < nx; k++)
        x[k] = m->r[k];
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx) {
    Instance *m = c;
    if (nx != (size_t)NX)
        return fail(m, "wrong number of continuous states");
    model_update(m);
    for (size_t k = 0; k < nx; k++)
        dx[k] = m->r[NX + k];
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz) {
    Instance *m = c;
    if (nz != (size_t)NZ)
        return fail(m, "wrong number of event indicators");
    model_update(m);
    model_indicators(m, z);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    (void)c;
    for (size_t k = 0; k < nx; k++)
        x[k] = 1.0;
    return fmi2OK;
}

/* -- co-simulation ------------------------------------------------------------------- */
FMI2_EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                                   const fmi2Integer order[], const fmi2Real v[]) {
    (void)vr, (void)n, (void)order, (void)v;
    return fail(c, "cannot interpolate inputs");
}

FMI2_EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                                    const fmi2Integer order[], fmi2Real v[]) {
    (void)vr, (void)n, (void)order, (void)v;
    return fail(c, "no output derivatives");
}

FMI2_EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    Instance *m = c;
    (void)noSetPrior;
    if (m->state != ST_RUNNING)
        return fail(m, "fmi2DoStep outside step mode");
    fmi2Status s = model_step(m, t, h);
    if (s <= fmi2Warning) {
        m->time = t + h;
        m->last_successful_time = m->time;
    }
    if (m->terminate) {  /* a requested stop: discard, and fmi2Terminated says why */
        logmsg(m, fmi2OK, "the model asks to terminate at t = %g s", m->last_successful_time);
        return fmi2Discard;
    }
    return s;
}

FMI2_EXPORT fmi2Status fmi2CancelStep(fmi2Component c) { return fail(c, "cannot cancel a step"); }

FMI2_EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) {
    (void)s, (void)v;
    return fail(c, "no such status");
}

FMI2_EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) {
    Instance *m = c;
    if (s != fmi2LastSuccessfulTime)
        return fail(m, "no such status");
    *v = m->last_successful_time;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) {
    (void)s, (void)v;
    return fail(c, "no such status");
}

FMI2_EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) {
    Instance *m = c;
    if (s != fmi2Terminated)
        return fail(m, "no such status");
    *v = m->terminate;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) {
    (void)s, (void)v;
    return fail(c, "no such status");
}
