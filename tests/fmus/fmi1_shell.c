/* The FMI 1.0 functions of a test FMU, over the same model hooks as fmi2_shell.c, so that
 * one model file gives an FMI 2.0 FMU and an FMI 1.0 one. FMI 1.0 has two standards: the
 * model defines FMI1_CS for "FMI for Co-Simulation 1.0" (fmiFunctions.h), else it is
 * "FMI for Model Exchange 1.0" (fmiModelFunctions.h). Written from those standards for
 * these tests; not the MODELISAR headers. Every function's name carries the model
 * identifier (MODEL_IDENTIFIER_fmiDoStep), as FMI 1.0 requires.
 *
 * Strict, as the FMI 1.0 state machines are: each function checks on entry that the instance
 * is in a state that allows it and otherwise returns fmiError saying why. Before
 * initialization only start values may be set and nothing got; after it only inputs may be
 * set (the model defines IS_INPUT(kind, vr), kind one of 'R' 'I' 'B' 'S'). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmiComponent;
typedef unsigned int fmiValueReference;
typedef double fmiReal;
typedef int fmiInteger;
typedef char fmiBoolean;
#define fmiTrue 1
#define fmiFalse 0
typedef const char *fmiString;
/* the hooks speak FMI 2.0's status names: FMI 1.0's fmiStatus has the same values */
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef fmi2Status fmiStatus;
#define fmiOK fmi2OK
#define fmiDiscard fmi2Discard
#define fmiError fmi2Error

#ifdef _WIN32
#define FMI1_EXPORT __declspec(dllexport)
#else
#define FMI1_EXPORT __attribute__((visibility("default")))
#endif
#define FMI1_CAT2(a, b) a##_##b
#define FMI1_CAT(a, b) FMI1_CAT2(a, b)
#define FMI1(f) FMI1_CAT(MODEL_IDENTIFIER, f)

#ifndef IS_INPUT
#define IS_INPUT(kind, vr) 0
#endif

typedef void (*fmiLogger)(fmiComponent, fmiString, fmiStatus, fmiString, fmiString, ...);
#ifdef FMI1_CS
typedef struct {
    fmiLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmiComponent, fmiStatus);
} fmiCallbackFunctions;
typedef enum { fmiDoStepStatus, fmiPendingStatus, fmiLastSuccessfulTime } fmiStatusKind;
#else
typedef struct {
    fmiLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
} fmiCallbackFunctions;
typedef struct {
    fmiBoolean iterationConverged, stateValueReferencesChanged, stateValuesChanged, terminateSimulation,
        upcomingTimeEvent;
    fmiReal nextEventTime;
} fmiEventInfo;
#endif

#define STRLEN 256
#define AT_LEAST_1(n) ((n) > 0 ? (n) : 1)

typedef enum { ST_INSTANTIATED, ST_RUNNING, ST_TERMINATED, ST_FAILED } State;

typedef struct {
    double r[AT_LEAST_1(NR)];
    int i[AT_LEAST_1(NI)];
    int b[AT_LEAST_1(NB)];
    char s[AT_LEAST_1(NS)][STRLEN];
    double time;
    State state;
    int terminate; /* the model asks to stop the simulation */
    int next_event_defined;
    double next_event;
    double last_successful_time;
    fmiCallbackFunctions cb;
    char name[128];
} Instance;

static void logmsg(const Instance *m, fmiStatus status, const char *fmt, ...) {
    char text[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    if (m->cb.logger)
        m->cb.logger((fmiComponent)m, m->name, status, "log", text); /* no '%' in what this shell logs */
}

#include "hooks.h"
#include "shells.h"

static fmiStatus fail(Instance *m, const char *what) {
    logmsg(m, fmiError, "%s", what);
    return fmiError;
}

static const char *STATE_NAMES[] = {"instantiated", "initialized", "terminated", "failed"};

/* the allowed-state check on entry: ``allowed`` is a bit mask of states */
#define ALLOWED(m, mask, call)                                                                  \
    if (!(((unsigned)1 << (m)->state) & (mask))) {                                              \
        logmsg(m, fmiError, "%s is not allowed in state %s", call, STATE_NAMES[(m)->state]);    \
        return fmiError;                                                                        \
    }
#define IN_INSTANTIATED (1u << ST_INSTANTIATED)
#define IN_RUNNING (1u << ST_RUNNING)
#define IN_ANY_BUT_FAILED (IN_INSTANTIATED | IN_RUNNING | (1u << ST_TERMINATED))

/* a new instance, or NULL (logged) for another FMU's GUID (tests/fmus/build.py defines MODEL_GUID from
 * the model description) */
static Instance *make(fmiString name, fmiString guid, const fmiCallbackFunctions *functions) {
    if (!guid || strcmp(guid, MODEL_GUID) != 0) {
        if (functions->logger)
            functions->logger(NULL, name, fmiError, "log", "the GUID is not this FMU's");
        return NULL;
    }
    Instance *m = calloc(1, sizeof(Instance));
    if (!m)
        return NULL;
    m->cb = *functions;
    snprintf(m->name, sizeof m->name, "%s", name ? name : "");
    m->state = ST_INSTANTIATED;
    model_start(m);
    trace(m->name, "instantiate");
    return m;
}

/* fmiInitialize / fmiInitializeSlave: the model's initialization, then running */
static fmiStatus initialize(Instance *m, double start) {
    m->time = start;
    fmiStatus s = model_initialize(m);
    if (s > fmi2Warning) {
        m->state = ST_FAILED;
        return s;
    }
    model_update(m);
    m->state = ST_RUNNING;
    return s;
}

FMI1_EXPORT const char *FMI1(fmiGetVersion)(void) { return "1.0"; }

FMI1_EXPORT fmiStatus FMI1(fmiSetDebugLogging)(fmiComponent c, fmiBoolean on) {
    (void)c, (void)on;
    return fmiOK;
}

static int bad_vr(const Instance *m, fmiValueReference vr, size_t n, const char *kind) {
    if (vr < n)
        return 0;
    logmsg(m, fmiError, "value reference %u is not a %s variable", (unsigned)vr, kind);
    return 1;
}

/* a set after initialization: inputs only */
static int not_settable(const Instance *m, char kind, fmiValueReference vr) {
    if (m->state == ST_INSTANTIATED || (m->state == ST_RUNNING && IS_INPUT(kind, vr)))
        return 0;
    logmsg(m, fmiError, "value reference %u (%c) is not an input: it may be set only before initialization",
           (unsigned)vr, kind);
    return 1;
}

#define CHECK_VR(m, vr, n, kind) \
    if (bad_vr(m, vr, n, kind))  \
        return fmiError;

#define ACCESSORS(Name, ctype, field, count, kind, get_as, set_as)                                                \
    FMI1_EXPORT fmiStatus FMI1(fmiGet##Name)(fmiComponent c, const fmiValueReference vr[], size_t n, ctype v[]) { \
        Instance *m = c;                                                                                          \
        ALLOWED(m, IN_RUNNING | (1u << ST_TERMINATED), "fmiGet" #Name)                                            \
        model_update(m);                                                                                          \
        for (size_t k = 0; k < n; k++) {                                                                          \
            CHECK_VR(m, vr[k], count, #Name)                                                                      \
            v[k] = get_as(m->field[vr[k]]);                                                                       \
        }                                                                                                         \
        return fmiOK;                                                                                             \
    }                                                                                                             \
    FMI1_EXPORT fmiStatus FMI1(fmiSet##Name)(fmiComponent c, const fmiValueReference vr[], size_t n,             \
                                             const ctype v[]) {                                                   \
        Instance *m = c;                                                                                          \
        ALLOWED(m, IN_INSTANTIATED | IN_RUNNING, "fmiSet" #Name)                                                  \
        for (size_t k = 0; k < n; k++) {                                                                          \
            CHECK_VR(m, vr[k], count, #Name)                                                                      \
            if (not_settable(m, kind, vr[k]))                                                                     \
                return fmiError;                                                                                  \
            if ((kind) == 'B' && v[k] != fmiTrue && v[k] != fmiFalse)                                             \
                return fail(m, "fmiSetBoolean: a value neither fmiTrue (1) nor fmiFalse (0)");                    \
            m->field[vr[k]] = set_as(v[k]);                                                                       \
        }                                                                                                         \
        return fmiOK;                                                                                             \
    }

#define AS_IS(x) (x)
#define AS_INT(x) ((x) != 0)                 /* fmiBoolean in: 0 or 1, checked above */
#define AS_CHAR(x) ((fmiBoolean)((x) != 0))  /* out: fmiTrue is 1 */
ACCESSORS(Real, fmiReal, r, NR, 'R', AS_IS, AS_IS)
ACCESSORS(Integer, fmiInteger, i, NI, 'I', AS_IS, AS_IS)
ACCESSORS(Boolean, fmiBoolean, b, NB, 'B', AS_CHAR, AS_INT)

FMI1_EXPORT fmiStatus FMI1(fmiGetString)(fmiComponent c, const fmiValueReference vr[], size_t n, fmiString v[]) {
    Instance *m = c;
    ALLOWED(m, IN_RUNNING | (1u << ST_TERMINATED), "fmiGetString")
    model_update(m);
    for (size_t k = 0; k < n; k++) {
        CHECK_VR(m, vr[k], NS, "String")
        v[k] = m->s[vr[k]];
    }
    return fmiOK;
}

FMI1_EXPORT fmiStatus FMI1(fmiSetString)(fmiComponent c, const fmiValueReference vr[], size_t n,
                                         const fmiString v[]) {
    Instance *m = c;
    ALLOWED(m, IN_INSTANTIATED | IN_RUNNING, "fmiSetString")
    for (size_t k = 0; k < n; k++) {
        CHECK_VR(m, vr[k], NS, "String")
        if (not_settable(m, 'S', vr[k]))
            return fmiError;
        snprintf(m->s[vr[k]], STRLEN, "%s", v[k] ? v[k] : "");
    }
    return fmiOK;
}

/* fmiFreeSlaveInstance and fmiFreeModelInstance: a NULL instance ignored, as free(NULL) is */
static void release(fmiComponent c) {
    if (!c)
        return;
    trace(((Instance *)c)->name, "free");
    free(c);
}

#ifdef FMI1_CS
/* -- FMI for Co-Simulation 1.0 -------------------------------------------------------- */
FMI1_EXPORT const char *FMI1(fmiGetTypesPlatform)(void) { return "standard32"; }

FMI1_EXPORT fmiComponent FMI1(fmiInstantiateSlave)(fmiString name, fmiString guid, fmiString location,
                                                   fmiString mime, fmiReal timeout, fmiBoolean visible,
                                                   fmiBoolean interactive, fmiCallbackFunctions functions,
                                                   fmiBoolean loggingOn) {
    (void)timeout, (void)visible, (void)interactive, (void)loggingOn;
    (void)model_event, (void)model_indicators; /* model exchange's hooks, unused in co-simulation */
    /* FMI for Co-Simulation 1.0, section 3.3: a stand-alone slave is instantiated with this
     * MIME type, its location a URL (here a file: URL of the unzipped FMU) */
    if (!mime || strcmp(mime, "application/x-fmu-sharedlibrary") != 0 || !location ||
        strncmp(location, "file:", 5) != 0) {
        if (functions.logger)
            functions.logger(NULL, name, fmiError, "log", "a stand-alone slave's MIME type and file: location expected");
        return NULL;
    }
    return make(name, guid, &functions);
}

FMI1_EXPORT fmiStatus FMI1(fmiInitializeSlave)(fmiComponent c, fmiReal start, fmiBoolean stopDefined,
                                               fmiReal stop) {
    Instance *m = c;
    ALLOWED(m, IN_INSTANTIATED, "fmiInitializeSlave")
    trace_start(m->name, start, stopDefined, stop);
    INJECTED(m, 1, "fmiInitializeSlave")
    m->last_successful_time = start;
    return initialize(m, start);
}

FMI1_EXPORT fmiStatus FMI1(fmiTerminateSlave)(fmiComponent c) {
    Instance *m = c;
    ALLOWED(m, IN_RUNNING, "fmiTerminateSlave")
    trace(m->name, "terminate");
    m->state = ST_TERMINATED;
    return fmiOK;
}

FMI1_EXPORT fmiStatus FMI1(fmiResetSlave)(fmiComponent c) {
    Instance *m = c;
    ALLOWED(m, IN_ANY_BUT_FAILED, "fmiResetSlave")
    trace(m->name, "reset");
    model_start(m);
    m->state = ST_INSTANTIATED;
    m->terminate = 0;
    return fmiOK;
}

FMI1_EXPORT void FMI1(fmiFreeSlaveInstance)(fmiComponent c) { release(c); }

FMI1_EXPORT fmiStatus FMI1(fmiSetRealInputDerivatives)(fmiComponent c, const fmiValueReference vr[], size_t n,
                                                       const fmiInteger order[], const fmiReal v[]) {
    (void)vr, (void)n, (void)order, (void)v;
    return fail(c, "cannot interpolate inputs");
}

FMI1_EXPORT fmiStatus FMI1(fmiGetRealOutputDerivatives)(fmiComponent c, const fmiValueReference vr[], size_t n,
                                                        const fmiInteger order[], fmiReal v[]) {
    (void)vr, (void)n, (void)order, (void)v;
    return fail(c, "no output derivatives");
}

FMI1_EXPORT fmiStatus FMI1(fmiCancelStep)(fmiComponent c) { return fail(c, "cannot cancel a step"); }

/* FMI 1.0 has no way to ask to end the simulation (FMI 2.0's fmi2Terminated): a model that
 * asks stops with fmiDiscard, its last successful time the end of the step it completed. */
FMI1_EXPORT fmiStatus FMI1(fmiDoStep)(fmiComponent c, fmiReal t, fmiReal h, fmiBoolean newStep) {
    Instance *m = c;
    (void)newStep;
    ALLOWED(m, IN_RUNNING, "fmiDoStep")
    if (m->terminate)
        return fail(m, "fmiDoStep after the model asked to stop");
    char text[160];
    if (!at_time(t, m->time, text, sizeof text))
        return fail(m, text);
    fmiStatus s = model_step(m, t, h);
    if (s > fmi2Warning) {
        m->state = ST_FAILED;
        return s;
    }
    m->time = t + h;
    m->last_successful_time = m->time;
    if (m->terminate) {
        logmsg(m, fmiOK, "the model asks to terminate at t = %g s", m->time);
        return fmiDiscard;
    }
    return s;
}

FMI1_EXPORT fmiStatus FMI1(fmiGetStatus)(fmiComponent c, const fmiStatusKind s, fmiStatus *v) {
    (void)s, (void)v;
    return fail(c, "no such status");
}

FMI1_EXPORT fmiStatus FMI1(fmiGetRealStatus)(fmiComponent c, const fmiStatusKind s, fmiReal *v) {
    Instance *m = c;
    if (s != fmiLastSuccessfulTime)
        return fail(m, "no such status");
    *v = m->last_successful_time;
    return fmiOK;
}

FMI1_EXPORT fmiStatus FMI1(fmiGetIntegerStatus)(fmiComponent c, const fmiStatusKind s, fmiInteger *v) {
    (void)s, (void)v;
    return fail(c, "no such status");
}

FMI1_EXPORT fmiStatus FMI1(fmiGetBooleanStatus)(fmiComponent c, const fmiStatusKind s, fmiBoolean *v) {
    (void)s, (void)v;
    return fail(c, "no such status");
}

FMI1_EXPORT fmiStatus FMI1(fmiGetStringStatus)(fmiComponent c, const fmiStatusKind s, fmiString *v) {
    (void)s, (void)v;
    return fail(c, "no such status");
}

#else
/* -- FMI for Model Exchange 1.0 ------------------------------------------------------- */
FMI1_EXPORT const char *FMI1(fmiGetModelTypesPlatform)(void) { return "standard32"; }

FMI1_EXPORT fmiComponent FMI1(fmiInstantiateModel)(fmiString name, fmiString guid, fmiCallbackFunctions functions,
                                                   fmiBoolean loggingOn) {
    (void)loggingOn;
    (void)model_step; /* co-simulation's hook, unused in model exchange */
    return make(name, guid, &functions);
}

FMI1_EXPORT void FMI1(fmiFreeModelInstance)(fmiComponent c) { release(c); }

FMI1_EXPORT fmiStatus FMI1(fmiSetTime)(fmiComponent c, fmiReal t) {
    Instance *m = c;
    ALLOWED(m, IN_INSTANTIATED | IN_RUNNING, "fmiSetTime")
    INJECTED(m, 4, "fmiSetTime")
    if (t < 0.0) /* a model of these tests starts at 0 or later: a time the test can make it refuse */
        return fail(m, "fmiSetTime: a time before 0");
    m->time = t;
    return fmiOK;
}

static void event_info(const Instance *m, fmiEventInfo *info) {
    info->iterationConverged = 1;
    info->stateValueReferencesChanged = 0;
    info->stateValuesChanged = 1;
    info->terminateSimulation = (fmiBoolean)m->terminate;
    info->upcomingTimeEvent = (fmiBoolean)m->next_event_defined;
    info->nextEventTime = m->next_event;
}

FMI1_EXPORT fmiStatus FMI1(fmiInitialize)(fmiComponent c, fmiBoolean toleranceControlled, fmiReal tolerance,
                                          fmiEventInfo *info) {
    Instance *m = c;
    char text[96];
    ALLOWED(m, IN_INSTANTIATED, "fmiInitialize")
    if (toleranceControlled)
        snprintf(text, sizeof text, "initialize from %.17g, tolerance %.17g", m->time, tolerance);
    else
        snprintf(text, sizeof text, "initialize from %.17g", m->time);
    trace(m->name, text);
    INJECTED(m, 1, "fmiInitialize")
    fmiStatus s = initialize(m, m->time);
    if (s <= fmi2Warning)
        event_info(m, info);
    return s;
}

/* the whole event iteration at once (intermediateResults false, the only way asked here) */
FMI1_EXPORT fmiStatus FMI1(fmiEventUpdate)(fmiComponent c, fmiBoolean intermediateResults, fmiEventInfo *info) {
    Instance *m = c;
    ALLOWED(m, IN_RUNNING, "fmiEventUpdate")
    INJECTED(m, 2, "fmiEventUpdate")
    if (intermediateResults)
        return fail(m, "fmiEventUpdate: intermediate results are not offered");
    model_event(m);
    model_update(m);
    event_info(m, info);
    return fmiOK;
}

FMI1_EXPORT fmiStatus FMI1(fmiCompletedIntegratorStep)(fmiComponent c, fmiBoolean *callEventUpdate) {
    Instance *m = c;
    ALLOWED(m, IN_RUNNING, "fmiCompletedIntegratorStep")
    INJECTED(m, 3, "fmiCompletedIntegratorStep")
    *callEventUpdate = 0;
    return fmiOK;
}

static fmiStatus states_call(Instance *m, size_t nx, const char *call) {
    ALLOWED(m, IN_RUNNING, call)
    if (nx != (size_t)NX)
        return fail(m, "wrong number of continuous states");
    return fmiOK;
}

FMI1_EXPORT fmiStatus FMI1(fmiSetContinuousStates)(fmiComponent c, const fmiReal x[], size_t nx) {
    Instance *m = c;
    fmiStatus s = states_call(m, nx, "fmiSetContinuousStates");
    for (size_t k = 0; s == fmiOK && k < nx; k++)
        m->r[k] = x[k];
    return s;
}

FMI1_EXPORT fmiStatus FMI1(fmiGetContinuousStates)(fmiComponent c, fmiReal x[], size_t nx) {
    Instance *m = c;
    fmiStatus s = states_call(m, nx, "fmiGetContinuousStates");
    for (size_t k = 0; s == fmiOK && k < nx; k++)
        x[k] = m->r[k];
    return s;
}

FMI1_EXPORT fmiStatus FMI1(fmiGetDerivatives)(fmiComponent c, fmiReal dx[], size_t nx) {
    Instance *m = c;
    fmiStatus s = states_call(m, nx, "fmiGetDerivatives");
    INJECTED(m, 5, "fmiGetDerivatives")
    if (s == fmiOK)
        model_update(m);
    for (size_t k = 0; s == fmiOK && k < nx; k++)
        dx[k] = m->r[NX + k];
    return s;
}

FMI1_EXPORT fmiStatus FMI1(fmiGetNominalContinuousStates)(fmiComponent c, fmiReal x[], size_t nx) {
    Instance *m = c;
    fmiStatus s = states_call(m, nx, "fmiGetNominalContinuousStates");
    for (size_t k = 0; s == fmiOK && k < nx; k++)
        x[k] = 1.0;
    return s;
}

FMI1_EXPORT fmiStatus FMI1(fmiGetStateValueReferences)(fmiComponent c, fmiValueReference vrx[], size_t nx) {
    Instance *m = c;
    fmiStatus s = states_call(m, nx, "fmiGetStateValueReferences");
    for (size_t k = 0; s == fmiOK && k < nx; k++)
        vrx[k] = (fmiValueReference)k; /* the states are r[0 .. NX-1] */
    return s;
}

FMI1_EXPORT fmiStatus FMI1(fmiGetEventIndicators)(fmiComponent c, fmiReal z[], size_t nz) {
    Instance *m = c;
    ALLOWED(m, IN_RUNNING, "fmiGetEventIndicators")
    if (nz != (size_t)NZ)
        return fail(m, "wrong number of event indicators");
    model_update(m);
    model_indicators(m, z);
    return fmiOK;
}

FMI1_EXPORT fmiStatus FMI1(fmiTerminate)(fmiComponent c) {
    Instance *m = c;
    ALLOWED(m, IN_RUNNING, "fmiTerminate")
    trace(m->name, "terminate");
    m->state = ST_TERMINATED;
    return fmiOK;
}
#endif
