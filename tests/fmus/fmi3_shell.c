/* A small FMI 3.0 shell (co-simulation; model exchange with FMI3_ME and fmi3_me.c) for the project's test FMUs, written from the FMI 3.0
 * specification for these tests (not the Modelica Association's headers).
 *
 * Value references: one range per type, vr = BASE_<type> + index into that type's array;
 * an array variable of n elements takes n consecutive indices (model_size(vr) says n).
 * A model file defines N_F64 .. N_BIN, the hooks below, then includes this file. Functions
 * a test FMU does not support exist (fmpy loads them all) and return fmi3Error. No global
 * state: everything lives in the instance.
 *
 * Strict, as the Reference FMUs are: each function begins with its allowed-state check
 * (FMI 3.0 sections 4.2 and 3.2, the same masks as fmus/native/fmi3_shell.c). A call the
 * standard forbids in the instance's state returns fmi3Error, logs why and leaves the
 * instance Terminated (section 2.2.3: "If any function called in super state FMU State
 * Settable returns fmi3Error, the FMU enters state Terminated"). After initialization only
 * inputs and tunable parameters may be set (IS_INPUT(vr) of the model file). */
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shells.h"

#define EXPORT __attribute__((visibility("default")))
#define AT_LEAST_1(n) ((n) > 0 ? (n) : 1)
#define STRLEN 256
#define BINLEN 64

typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef void (*fmi3LogMessageCallback)(void *env, fmi3Status status, const char *category, const char *message);

enum { BASE_F64 = 0, BASE_F32 = 1000, BASE_I8 = 2000, BASE_U8 = 3000, BASE_I16 = 4000, BASE_U16 = 5000,
       BASE_I32 = 6000, BASE_U32 = 7000, BASE_I64 = 8000, BASE_U64 = 9000, BASE_BOOL = 10000, BASE_STR = 11000,
       BASE_BIN = 12000 };

#ifndef IS_INPUT
#define IS_INPUT(vr) 0
#endif
#ifndef IS_DISCRETE_INPUT /* may be set in Event Mode, not in Continuous-Time Mode (FMI 3.0 section 3.2.1) */
#define IS_DISCRETE_INPUT(vr) 0
#endif

/* the states of the state machines, as bits of a mask */
typedef enum {
    ST_INSTANTIATED = 1u << 0, ST_CONFIGURATION = 1u << 1, ST_INITIALIZATION = 1u << 2, ST_STEP = 1u << 3,
    ST_EVENT = 1u << 4, ST_CONTINUOUS = 1u << 5, ST_TERMINATED = 1u << 6
} State;
#define ME_MODES (ST_EVENT | ST_CONTINUOUS)
#define ANY (ST_INSTANTIATED | ST_CONFIGURATION | ST_INITIALIZATION | ST_STEP | ME_MODES | ST_TERMINATED)
#define IN_GET (ST_INITIALIZATION | ST_STEP | ME_MODES | ST_TERMINATED)
#define IN_SET (ST_INSTANTIATED | ST_CONFIGURATION | ST_INITIALIZATION | ST_STEP | ME_MODES)
#define IN_STATES (ST_INITIALIZATION | ME_MODES | ST_TERMINATED)

typedef struct {
    double f64[AT_LEAST_1(N_F64)];
    float f32[AT_LEAST_1(N_F32)];
    int8_t i8[AT_LEAST_1(N_I8)];
    uint8_t u8[AT_LEAST_1(N_U8)];
    int16_t i16[AT_LEAST_1(N_I16)];
    uint16_t u16[AT_LEAST_1(N_U16)];
    int32_t i32[AT_LEAST_1(N_I32)];
    uint32_t u32[AT_LEAST_1(N_U32)];
    int64_t i64[AT_LEAST_1(N_I64)];
    uint64_t u64[AT_LEAST_1(N_U64)];
    bool b[AT_LEAST_1(N_BOOL)];
    char s[AT_LEAST_1(N_STR)][STRLEN];
    uint8_t bin[AT_LEAST_1(N_BIN)][BINLEN];
    size_t bin_size[AT_LEAST_1(N_BIN)];
    double time;
    State state;
    bool terminate;
    bool returned_early;  /* the model's last step ended early, at early_time */
    double early_time;
    bool me;  /* a model exchange instance */
    void *env;
    fmi3LogMessageCallback log;
    char name[128];
} Instance;

static void logmsg(const Instance *m, fmi3Status status, const char *fmt, ...) {
    char text[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    if (m->log)
        m->log(m->env, status, "logStatusError", text);
}

static const char *state_name(State s) {
    switch (s) {
    case ST_INSTANTIATED: return "Instantiated";
    case ST_CONFIGURATION: return "Configuration Mode";
    case ST_INITIALIZATION: return "Initialization Mode";
    case ST_STEP: return "Step Mode";
    case ST_EVENT: return "Event Mode";
    case ST_CONTINUOUS: return "Continuous-Time Mode";
    default: return "Terminated";
    }
}

/* an error: logged, and the instance Terminated */
static fmi3Status fail(Instance *m, const char *text) {
    logmsg(m, fmi3Error, "%s", text);
    m->state = ST_TERMINATED;
    return fmi3Error;
}

/* the allowed-state check each function begins with; ``interface``: 'C' co-simulation
 * only, 'M' model exchange only, 0 both */
static int refused(Instance *m, unsigned allowed, char interface, const char *call) {
    char text[160];
    if ((interface == 'C' && m->me) || (interface == 'M' && !m->me))
        snprintf(text, sizeof text, "%s is not a function of %s", call, m->me ? "model exchange" : "co-simulation");
    else if (!(m->state & allowed))
        snprintf(text, sizeof text, "%s is not allowed in %s", call, state_name(m->state));
    else
        return 0;
    fail(m, text);
    return 1;
}
#define BEGIN(c, mask, interface)                  \
    Instance *m = (Instance *)(c);                 \
    if (refused(m, (mask), (interface), __func__)) \
        return fmi3Error;

#ifndef IS_STRUCTURAL
#define IS_STRUCTURAL(vr) 0
#endif

/* a set the state does not allow: a structural parameter outside Configuration Mode (FMI 3.0
 * section 2.3.2, fmi3EnterConfigurationMode: "If the importer needs to change structural
 * parameters, it must move the FMU into Configuration Mode"); after initialization, anything
 * but inputs and tunable parameters, and discrete inputs in Continuous-Time Mode */
static int not_settable(Instance *m, const unsigned vr[], size_t nvr) {
    char text[160];
    for (size_t k = 0; k < nvr; k++)
        if (IS_STRUCTURAL(vr[k]) && m->state != ST_CONFIGURATION) {
            snprintf(text, sizeof text, "value reference %u is a structural parameter, set in Configuration Mode "
                     "only, not in %s", vr[k], state_name(m->state));
            fail(m, text);
            return 1;
        }
    if (m->state & (ST_INSTANTIATED | ST_CONFIGURATION | ST_INITIALIZATION))
        return 0;
    for (size_t k = 0; k < nvr; k++) {
        if (!IS_INPUT(vr[k]) || (m->state == ST_CONTINUOUS && IS_DISCRETE_INPUT(vr[k]))) {
            snprintf(text, sizeof text, "value reference %u may not be set in %s", vr[k], state_name(m->state));
            fail(m, text);
            return 1;
        }
    }
    return 0;
}

/* the model's hooks */
static void model_start(Instance *m);
static size_t model_size(const Instance *m, unsigned vr);
static fmi3Status model_initialize(Instance *m);
static void model_update(Instance *m);
static fmi3Status model_step(Instance *m, double t, double h);

/* an instance, or NULL with the reason logged: another instantiation token (FMI 3.0
 * section 2.3.1: it checks that the model description is this binary's) or, for
 * co-simulation, eventModeUsed, which only an FMU with hasEventMode may be given (section
 * 4.2.1); ours have none */
static Instance *new_instance(const char *name, const char *token, void *env, fmi3LogMessageCallback log, bool me,
                              bool event_mode, bool visible, bool logging_on) {
    Instance tmp;
    memset(&tmp, 0, sizeof tmp);
    snprintf(tmp.name, sizeof tmp.name, "%s", name ? name : "");
    tmp.env = env, tmp.log = log;
#ifdef MODEL_GUID
    if (!token || strcmp(token, MODEL_GUID) != 0) {
        logmsg(&tmp, fmi3Error, "%s: instantiation token %s is not this binary's %s",
               me ? "fmi3InstantiateModelExchange" : "fmi3InstantiateCoSimulation", token ? token : "(null)",
               MODEL_GUID);
        return NULL;
    }
#else
    (void)token;
#endif
    if (event_mode) {
        logmsg(&tmp, fmi3Error, "fmi3InstantiateCoSimulation: eventModeUsed, but this FMU has no event mode");
        return NULL;
    }
    Instance *m = malloc(sizeof(Instance));
    if (!m)
        return NULL;
    *m = tmp;
    m->state = ST_INSTANTIATED, m->me = me;
    model_start(m);
    /* visible = false is batch mode, loggingOn enables the FMU's logging (FMI 3.0 section
     * 2.3.1): the trace says when a master asks otherwise */
    char how[64];
    snprintf(how, sizeof how, "instantiate%s%s", visible ? " visible" : "", logging_on ? "" : " without logging");
    trace(m->name, how);
    return m;
}

EXPORT const char *fmi3GetVersion(void) { return "3.0"; }
EXPORT fmi3Status fmi3SetDebugLogging(void *c, bool on, size_t n, const char *const cat[]) {
    BEGIN(c, ANY, 0)
    (void)m, (void)on, (void)n, (void)cat;
    return fmi3OK;
}

EXPORT void *fmi3InstantiateCoSimulation(const char *name, const char *token, const char *resources, bool visible,
                                         bool loggingOn, bool eventModeUsed, bool earlyReturnAllowed,
                                         const unsigned requiredIntermediateVariables[], size_t n, void *env,
                                         fmi3LogMessageCallback log, void *intermediateUpdate) {
    (void)resources, (void)earlyReturnAllowed;
    (void)requiredIntermediateVariables, (void)n, (void)intermediateUpdate;
    return new_instance(name, token, env, log, false, eventModeUsed, visible, loggingOn);
}

EXPORT void fmi3FreeInstance(void *c) {
    if (!c) /* FMI 3.0 section 2.3.1: a NULL instance is ignored */
        return;
    trace(((Instance *)c)->name, "free");
    free(c);
}

EXPORT fmi3Status fmi3EnterInitializationMode(void *c, bool tolDefined, double tol, double start, bool stopDefined,
                                              double stop) {
    BEGIN(c, ST_INSTANTIATED, 0)
    trace_start(m->name, start, stopDefined, stop);
    (void)tolDefined, (void)tol;
    m->time = start, m->state = ST_INITIALIZATION;
    return fmi3OK;
}

EXPORT fmi3Status fmi3ExitInitializationMode(void *c) {
    BEGIN(c, ST_INITIALIZATION, 0)
    fmi3Status s = model_initialize(m);
    if (s > fmi3Warning) {
        m->state = ST_TERMINATED;
        return s;
    }
    model_update(m);
    m->state = m->me ? ST_EVENT : ST_STEP;
    return s;
}

EXPORT fmi3Status fmi3EnterConfigurationMode(void *c) {
    BEGIN(c, ST_INSTANTIATED, 0)  /* and Step Mode, for a reconfiguration these FMUs do not offer */
    m->state = ST_CONFIGURATION;
    return fmi3OK;
}

EXPORT fmi3Status fmi3ExitConfigurationMode(void *c) {
    BEGIN(c, ST_CONFIGURATION, 0)
    m->state = ST_INSTANTIATED;
    return fmi3OK;
}

EXPORT fmi3Status fmi3Terminate(void *c) {
    BEGIN(c, ST_STEP | ME_MODES, 0)
    trace(m->name, "terminate");
    m->state = ST_TERMINATED;
    return fmi3OK;
}

EXPORT fmi3Status fmi3Reset(void *c) {
    BEGIN(c, ANY, 0)
    trace(m->name, "reset");
    model_start(m);
    m->state = ST_INSTANTIATED, m->terminate = false;
    return fmi3OK;
}

/* get and set: nValues must be the number of elements of all the value references */
static int span(const Instance *m, const unsigned vr[], size_t nvr, size_t nValues, unsigned base, size_t n) {
    size_t total = 0;
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] < base || vr[k] - base >= n) {
            logmsg(m, fmi3Error, "value reference %u is not a variable of this type", vr[k]);
            return 0;
        }
        total += model_size(m, vr[k]);
    }
    if (total != nValues) {
        logmsg(m, fmi3Error, "nValues = %zu, but the value references have %zu elements", nValues, total);
        return 0;
    }
    return 1;
}

#define ACCESSORS(Name, ctype, field, base, count)                                                        \
    EXPORT fmi3Status fmi3Get##Name(void *c, const unsigned vr[], size_t nvr, ctype v[], size_t nValues) { \
        BEGIN(c, IN_GET, 0)                                                                                \
        if (!span(m, vr, nvr, nValues, base, AT_LEAST_1(count)) || (count) == 0)                           \
            return fmi3Error;                                                                              \
        model_update(m);                                                                                   \
        for (size_t k = 0, j = 0; k < nvr; k++)                                                            \
            for (size_t e = 0; e < model_size(m, vr[k]); e++)                                              \
                v[j++] = m->field[vr[k] - (base) + e];                                                     \
        return fmi3OK;                                                                                     \
    }                                                                                                      \
    EXPORT fmi3Status fmi3Set##Name(void *c, const unsigned vr[], size_t nvr, const ctype v[], size_t nValues) { \
        BEGIN(c, IN_SET, 0)                                                                                \
        if (!span(m, vr, nvr, nValues, base, AT_LEAST_1(count)) || (count) == 0 || not_settable(m, vr, nvr))   \
            return fmi3Error;                                                                              \
        for (size_t k = 0, j = 0; k < nvr; k++)                                                            \
            for (size_t e = 0; e < model_size(m, vr[k]); e++)                                              \
                m->field[vr[k] - (base) + e] = v[j++];                                                     \
        return fmi3OK;                                                                                     \
    }

ACCESSORS(Float64, double, f64, BASE_F64, N_F64)
ACCESSORS(Float32, float, f32, BASE_F32, N_F32)
ACCESSORS(Int8, int8_t, i8, BASE_I8, N_I8)
ACCESSORS(UInt8, uint8_t, u8, BASE_U8, N_U8)
ACCESSORS(Int16, int16_t, i16, BASE_I16, N_I16)
ACCESSORS(UInt16, uint16_t, u16, BASE_U16, N_U16)
ACCESSORS(Int32, int32_t, i32, BASE_I32, N_I32)
ACCESSORS(UInt32, uint32_t, u32, BASE_U32, N_U32)
ACCESSORS(Int64, int64_t, i64, BASE_I64, N_I64)
ACCESSORS(UInt64, uint64_t, u64, BASE_U64, N_U64)
ACCESSORS(Boolean, bool, b, BASE_BOOL, N_BOOL)

EXPORT fmi3Status fmi3GetString(void *c, const unsigned vr[], size_t nvr, const char *v[], size_t nValues) {
    BEGIN(c, IN_GET, 0)
    if (!span(m, vr, nvr, nValues, BASE_STR, AT_LEAST_1(N_STR)))
        return fmi3Error;
    model_update(m);
    for (size_t k = 0; k < nvr; k++)
        v[k] = m->s[vr[k] - BASE_STR];
    return fmi3OK;
}

EXPORT fmi3Status fmi3SetString(void *c, const unsigned vr[], size_t nvr, const char *const v[], size_t nValues) {
    BEGIN(c, IN_SET, 0)
    if (!span(m, vr, nvr, nValues, BASE_STR, AT_LEAST_1(N_STR)) || not_settable(m, vr, nvr))
        return fmi3Error;
    for (size_t k = 0; k < nvr; k++)
        snprintf(m->s[vr[k] - BASE_STR], STRLEN, "%s", v[k] ? v[k] : "");
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetBinary(void *c, const unsigned vr[], size_t nvr, size_t sizes[], const uint8_t *v[],
                                size_t nValues) {
    BEGIN(c, IN_GET, 0)
    if (!span(m, vr, nvr, nValues, BASE_BIN, AT_LEAST_1(N_BIN)))
        return fmi3Error;
    model_update(m);
    for (size_t k = 0; k < nvr; k++)
        v[k] = m->bin[vr[k] - BASE_BIN], sizes[k] = m->bin_size[vr[k] - BASE_BIN];
    return fmi3OK;
}

EXPORT fmi3Status fmi3SetBinary(void *c, const unsigned vr[], size_t nvr, const size_t sizes[],
                                const uint8_t *const v[], size_t nValues) {
    BEGIN(c, IN_SET, 0)
    if (!span(m, vr, nvr, nValues, BASE_BIN, AT_LEAST_1(N_BIN)) || not_settable(m, vr, nvr))
        return fmi3Error;
    for (size_t k = 0; k < nvr; k++) {
        if (sizes[k] > BINLEN) {
            logmsg(m, fmi3Error, "a binary value of %zu bytes; at most %d", sizes[k], BINLEN);
            return fmi3Error;
        }
        memcpy(m->bin[vr[k] - BASE_BIN], v[k], sizes[k]);
        m->bin_size[vr[k] - BASE_BIN] = sizes[k];
    }
    return fmi3OK;
}

EXPORT fmi3Status fmi3DoStep(void *c, double t, double h, bool noSetFMUStatePriorToCurrentPoint,
                             bool *eventHandlingNeeded, bool *terminateSimulation, bool *earlyReturn,
                             double *lastSuccessfulTime) {
    BEGIN(c, ST_STEP, 'C')
    (void)noSetFMUStatePriorToCurrentPoint;
    char text[160];
    if (!at_time(t, m->time, text, sizeof text))
        return fail(m, text);
    fmi3Status s = model_step(m, t, h);
    if (s > fmi3Warning) {
        m->state = ST_TERMINATED;
        return s;
    }
    m->time = m->returned_early ? m->early_time : t + h;
    *eventHandlingNeeded = false, *earlyReturn = m->returned_early;
    *terminateSimulation = m->terminate;
    *lastSuccessfulTime = m->time;
    m->returned_early = false;
    return s;
}

/* What these test FMUs do not support: present, refusing. Their parameters are never read. */
#define UNSUPPORTED(name)                                                    \
    EXPORT fmi3Status name(void *c, ...) {                                  \
        logmsg(c, fmi3Error, "%s is not supported by this test FMU", #name); \
        return fmi3Error;                                                    \
    }

EXPORT void *fmi3InstantiateScheduledExecution(const char *n, ...) { (void)n; return NULL; }
UNSUPPORTED(fmi3GetClock)
UNSUPPORTED(fmi3SetClock)
UNSUPPORTED(fmi3GetNumberOfVariableDependencies)
UNSUPPORTED(fmi3GetVariableDependencies)
UNSUPPORTED(fmi3GetFMUState)
UNSUPPORTED(fmi3SetFMUState)
UNSUPPORTED(fmi3FreeFMUState)
UNSUPPORTED(fmi3SerializedFMUStateSize)
UNSUPPORTED(fmi3SerializeFMUState)
UNSUPPORTED(fmi3DeserializeFMUState)
UNSUPPORTED(fmi3GetDirectionalDerivative)
UNSUPPORTED(fmi3GetAdjointDerivative)
UNSUPPORTED(fmi3GetIntervalDecimal)
UNSUPPORTED(fmi3GetIntervalFraction)
UNSUPPORTED(fmi3GetShiftDecimal)
UNSUPPORTED(fmi3GetShiftFraction)
UNSUPPORTED(fmi3SetIntervalDecimal)
UNSUPPORTED(fmi3SetIntervalFraction)
UNSUPPORTED(fmi3SetShiftDecimal)
UNSUPPORTED(fmi3SetShiftFraction)
UNSUPPORTED(fmi3EvaluateDiscreteStates)
UNSUPPORTED(fmi3EnterStepMode)
UNSUPPORTED(fmi3GetOutputDerivatives)
UNSUPPORTED(fmi3ActivateModelPartition)

#ifdef FMI3_ME
#include "fmi3_me.c"
#else
EXPORT void *fmi3InstantiateModelExchange(const char *n, const char *t, const char *r, bool v, bool l, void *e,
                                          fmi3LogMessageCallback cb) {
    (void)n, (void)t, (void)r, (void)v, (void)l, (void)e, (void)cb;
    return NULL;
}
UNSUPPORTED(fmi3EnterEventMode)
UNSUPPORTED(fmi3UpdateDiscreteStates)
UNSUPPORTED(fmi3EnterContinuousTimeMode)
UNSUPPORTED(fmi3CompletedIntegratorStep)
UNSUPPORTED(fmi3SetTime)
UNSUPPORTED(fmi3SetContinuousStates)
UNSUPPORTED(fmi3GetContinuousStateDerivatives)
UNSUPPORTED(fmi3GetEventIndicators)
UNSUPPORTED(fmi3GetContinuousStates)
UNSUPPORTED(fmi3GetNominalsOfContinuousStates)
UNSUPPORTED(fmi3GetNumberOfEventIndicators)
UNSUPPORTED(fmi3GetNumberOfContinuousStates)
#endif
