/* The FMI 3.0 co-simulation functions of a native FMU, over the hooks of model.h, with the
 * behaviour of the FMI 2.0 shell: its variables are scalars with the same names and value
 * references (Float64 for Real, Int32 for Integer); a failing hook is logged as
 * "<model> '<instance>', <where>: <reason>"; a bad parameter fails
 * fmi3ExitInitializationMode with fmi3Fatal and a failing step returns fmi3Discard.
 * Model exchange for a component that gives its hooks (MODEL_ME), as in the FMI 2.0 shell:
 * time events, no event indicators. FMU state: get, set and serialize (shell.h).
 * Scheduled execution, clocks and derivatives are absent from the model description; their functions exist, as the
 * standard wants, and return fmi3Error.
 *
 * Each function begins with its allowed-state check, from the state descriptions of FMI 3.0
 * section 2.3 ("Allowed Function Calls" of Instantiated, Initialization Mode, Initialized,
 * Terminated, Event Mode), section 3.2 (Continuous-Time Mode) and section 4.2 (Step Mode);
 * an instance is of one interface, so the masks are the union. A call out of sequence is fmi3Error (section
 * 2.2.3), and an error leaves the instance Terminated ("If any function called in super
 * state FMU State Settable returns fmi3Error, the FMU enters state Terminated"). A
 * discarded step leaves it in Step Mode ("the FMU is in the same state as before the call").
 * A co-simulation instance never reaches Event Mode (it has no event mode), nor any
 * instance Configuration Mode. */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3.h"
#include "shell.h"

/* the states this FMU reaches: Instantiated, Initialization Mode, Step Mode
 * (ST_STEP_COMPLETE), for model exchange Event and Continuous-Time Mode, and Terminated:
 * the super state FMU State Settable */
#define ME_MODES (ST_EVENT | ST_CONTINUOUS)
#define SETTABLE (ST_INSTANTIATED | ST_INITIALIZATION | ST_STEP_COMPLETE | ME_MODES | ST_TERMINATED)
#define MASK_SetDebugLogging SETTABLE
#define MASK_Reset SETTABLE
#define MASK_FMUState SETTABLE
#define MASK_Dependencies SETTABLE
#define MASK_EnterInitializationMode ST_INSTANTIATED
#define MASK_ExitInitializationMode ST_INITIALIZATION
#define MASK_Terminate (ST_STEP_COMPLETE | ME_MODES)  /* the super state Initialized */
#define MASK_Get (ST_INITIALIZATION | ST_STEP_COMPLETE | ME_MODES | ST_TERMINATED)
#define MASK_Set (ST_INSTANTIATED | ST_INITIALIZATION | ST_STEP_COMPLETE | ME_MODES)
#define MASK_DoStep ST_STEP_COMPLETE
#define MASK_EnterEventMode (ST_STEP_COMPLETE | ST_CONTINUOUS)
#define MASK_EnterConfigurationMode (ST_INSTANTIATED | ST_STEP_COMPLETE)
#define MASK_Derivatives (ST_INITIALIZATION | ST_STEP_COMPLETE | ME_MODES | ST_TERMINATED)
#define MASK_UpdateDiscreteStates ST_EVENT
#define MASK_EnterContinuousTimeMode ST_EVENT
#define MASK_CompletedIntegratorStep ST_CONTINUOUS
#define MASK_SetTime ST_CONTINUOUS
#define MASK_SetContinuousStates ST_CONTINUOUS
#define MASK_GetStates (ST_INITIALIZATION | ME_MODES | ST_TERMINATED)  /* and derivatives, event indicators */
#define MASK_GetNominals (ST_INITIALIZATION | ME_MODES | ST_TERMINATED)
#define MASK_GetNumbers (ST_INSTANTIATED | ST_EVENT)
#define MASK_GetOutputDerivatives (ST_STEP_COMPLETE | ST_TERMINATED)
#define MASK_IntervalsAndShifts ST_INITIALIZATION
#define MASK_Never ST_NONE  /* Configuration Mode, clocks, scheduled execution */

/* the first statement of every function that takes an instance */
#define BEGIN(mask)                                                                                          \
    Instance *in = c;                                                                                        \
    if (!allowed_state(in, MASK_##mask, __func__))                                                           \
        return fmi3Error;
/* ... of a model-exchange function: a co-simulation instance is never in a state that
 * allows it ("Model Exchange only") */
#define BEGIN_ME(mask)                                                                                       \
    Instance *in = c;                                                                                        \
    if (!allowed_state(in, in && in->model_exchange ? MASK_##mask : ST_NONE, __func__))                      \
        return fmi3Error;

void log_status(const Instance *in, int status, const char *fmt, ...)
{
    char text[1400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    fmi3LogMessageCallback logger = (fmi3LogMessageCallback)in->logger;
    if (logger)
        logger(in->env, (fmi3Status)status, log_category(status), text);
}

FMI3_EXPORT const char *fmi3GetVersion(void) { return "3.0"; }

FMI3_EXPORT fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean on, size_t n, const fmi3String cat[])
{
    BEGIN(SetDebugLogging)
    (void)in, (void)on, (void)n, (void)cat;
    return fmi3OK;
}

FMI3_EXPORT fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String resources,
                                                     fmi3Boolean visible, fmi3Boolean loggingOn,
                                                     fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                                     const fmi3ValueReference required[], size_t nRequired,
                                                     fmi3InstanceEnvironment env, fmi3LogMessageCallback logger,
                                                     fmi3IntermediateUpdateCallback update)
{
    (void)resources, (void)visible, (void)loggingOn, (void)earlyReturnAllowed, (void)required, (void)nRequired;
    (void)update;
    Instance tmp;
    memset(&tmp, 0, sizeof tmp);
    tmp.env = env;
    tmp.logger = (void (*)(void))logger;
    tmp.error_mode = ST_TERMINATED;
    snprintf(tmp.name, sizeof tmp.name, "%s", name ? name : "");
    if (eventModeUsed) {
        log_status(&tmp, fmi3Error, "%s has no event mode", MODEL_INFO.name);
        return NULL;
    }
    return new_instance(&tmp, token, "instantiation token");
}

FMI3_EXPORT fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token, fmi3String resources,
                                                      fmi3Boolean visible, fmi3Boolean loggingOn,
                                                      fmi3InstanceEnvironment env, fmi3LogMessageCallback logger)
{
    (void)resources, (void)visible, (void)loggingOn;
    Instance tmp;
    memset(&tmp, 0, sizeof tmp);
    tmp.env = env;
    tmp.logger = (void (*)(void))logger;
    tmp.error_mode = ST_TERMINATED;
    snprintf(tmp.name, sizeof tmp.name, "%s", name ? name : "");
    if (!MODEL_INFO.me) {
        log_status(&tmp, fmi3Error, "%s is a co-simulation FMU; it has no model-exchange interface", MODEL_INFO.name);
        return NULL;
    }
    tmp.model_exchange = 1;
    return new_instance(&tmp, token, "instantiation token");
}

/* the interface type the model description does not declare: no instance */

FMI3_EXPORT fmi3Instance fmi3InstantiateScheduledExecution(fmi3String name, fmi3String token, fmi3String resources,
                                                           fmi3Boolean visible, fmi3Boolean loggingOn,
                                                           fmi3InstanceEnvironment env, fmi3LogMessageCallback logger,
                                                           fmi3ClockUpdateCallback clock,
                                                           fmi3LockPreemptionCallback lock,
                                                           fmi3UnlockPreemptionCallback unlock)
{
    (void)name, (void)token, (void)resources, (void)visible, (void)loggingOn, (void)env, (void)logger;
    (void)clock, (void)lock, (void)unlock;
    return NULL;
}

/* allowed in every state (a NULL instance is ignored, section 2.3.1); after fmi3Fatal the
 * standard wants no call at all, and freeing is the one safe answer */
FMI3_EXPORT void fmi3FreeInstance(fmi3Instance c) { free_instance(c); }

FMI3_EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean tolDefined, fmi3Float64 tol,
                                                   fmi3Float64 start, fmi3Boolean stopDefined, fmi3Float64 stop)
{
    BEGIN(EnterInitializationMode)
    (void)tolDefined, (void)tol, (void)stopDefined, (void)stop;
    in->start_time = in->time = start;
    in->mode = ST_INITIALIZATION;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance c)
{
    BEGIN(ExitInitializationMode)
    return (fmi3Status)exit_initialization(in);
}

FMI3_EXPORT fmi3Status fmi3Terminate(fmi3Instance c)
{
    BEGIN(Terminate)
    in->mode = ST_TERMINATED;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3Reset(fmi3Instance c)
{
    BEGIN(Reset)
    reset_instance(in);
    return fmi3OK;
}

#define FLOAT64 'R', "a Float64"
#define INT32 'I', "an Int32"

/* an illegal argument (section 2.2.3): as many values as scalar variables */
static int bad_count(const Instance *in, size_t nvr, size_t nValues)
{
    if (nvr == nValues)
        return 0;
    log_status(in, fmi3Error, "%s '%s': %zu values for %zu scalar variables", MODEL_INFO.name, in->name, nValues,
               nvr);
    return 1;
}

FMI3_EXPORT fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 v[],
                                      size_t nValues)
{
    BEGIN(Get)
    if (bad_count(in, nvr, nValues))
        return (fmi3Status)returned(in, fmi3Error);
    refresh_in_initialization(in);
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] == (fmi3ValueReference)MODEL_INFO.nv) {  /* the independent variable, time */
            v[k] = in->time;
            continue;
        }
        if (bad_vr(in, vr[k], FLOAT64))
            return (fmi3Status)returned(in, fmi3Error);
        v[k] = in->r[vr[k]];
    }
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                      const fmi3Float64 v[], size_t nValues)
{
    BEGIN(Set)
    if (bad_count(in, nvr, nValues))
        return (fmi3Status)returned(in, fmi3Error);
    for (size_t k = 0; k < nvr; k++) {
        if (bad_vr(in, vr[k], FLOAT64))
            return (fmi3Status)returned(in, fmi3Error);
        in->r[vr[k]] = v[k];
    }
    if (in->model_exchange && in->initialized && MODEL_INFO.me->inputs_set)  /* the outputs follow at once */
        return MODEL_INFO.me->inputs_set(in) ? (fmi3Status)hook_failed(in, "setFloat64") : fmi3OK;
    reals_set(in, "setFloat64");
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3GetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Int32 v[],
                                    size_t nValues)
{
    BEGIN(Get)
    if (bad_count(in, nvr, nValues))
        return (fmi3Status)returned(in, fmi3Error);
    for (size_t k = 0; k < nvr; k++) {
        if (bad_vr(in, vr[k], INT32))
            return (fmi3Status)returned(in, fmi3Error);
        v[k] = in->i[vr[k]];
    }
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3SetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 v[],
                                    size_t nValues)
{
    BEGIN(Set)
    if (bad_count(in, nvr, nValues))
        return (fmi3Status)returned(in, fmi3Error);
    for (size_t k = 0; k < nvr; k++) {
        if (bad_vr(in, vr[k], INT32))
            return (fmi3Status)returned(in, fmi3Error);
        in->i[vr[k]] = v[k];
    }
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 t, fmi3Float64 H, fmi3Boolean noSetFMUStatePrior,
                                  fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                                  fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    BEGIN(DoStep)
    (void)noSetFMUStatePrior;
    *eventHandlingNeeded = false;
    *terminateSimulation = false;
    *earlyReturn = false;
    *lastSuccessfulTime = t;
    int status = step_instance(in, t, H);
    if (status == S_OK)
        *lastSuccessfulTime = in->time = t + H;
    return (fmi3Status)status;
}

/* the other typed accessors: no variable of these types, so any value reference is wrong */
/* a type of which the FMU has no variable: nothing asked (nvr = 0, the arrays may be NULL) is
 * no error; anything else is */
#define NO_VARIABLES(T, ctype)                                                                                 \
    FMI3_EXPORT fmi3Status fmi3Get##T(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, ctype v[],     \
                                      size_t n)                                                                \
    {                                                                                                          \
        BEGIN(Get)                                                                                 \
        (void)vr, (void)v, (void)n;                                                                            \
        return nvr ? (fmi3Status)unsupported(in, "fmi3Get" #T " (no " #T " variables)") : fmi3OK;             \
    }                                                                                                          \
    FMI3_EXPORT fmi3Status fmi3Set##T(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const ctype v[], \
                                      size_t n)                                                                \
    {                                                                                                          \
        BEGIN(Set)                                                                                 \
        (void)vr, (void)v, (void)n;                                                                            \
        return nvr ? (fmi3Status)unsupported(in, "fmi3Set" #T " (no " #T " variables)") : fmi3OK;             \
    }
NO_VARIABLES(Float32, fmi3Float32)
NO_VARIABLES(Int8, fmi3Int8)
NO_VARIABLES(UInt8, fmi3UInt8)
NO_VARIABLES(Int16, fmi3Int16)
NO_VARIABLES(UInt16, fmi3UInt16)
NO_VARIABLES(UInt32, fmi3UInt32)
NO_VARIABLES(Int64, fmi3Int64)
NO_VARIABLES(UInt64, fmi3UInt64)
NO_VARIABLES(Boolean, fmi3Boolean)
NO_VARIABLES(String, fmi3String)

FMI3_EXPORT fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, size_t sizes[],
                                     fmi3Binary v[], size_t n)
{
    BEGIN(Get)
    (void)vr, (void)sizes, (void)v, (void)n;
    return nvr ? (fmi3Status)unsupported(in, "fmi3GetBinary (no Binary variables)") : fmi3OK;
}
FMI3_EXPORT fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                     const size_t sizes[], const fmi3Binary v[], size_t n)
{
    BEGIN(Set)
    (void)vr, (void)sizes, (void)v, (void)n;
    return nvr ? (fmi3Status)unsupported(in, "fmi3SetBinary (no Binary variables)") : fmi3OK;
}
FMI3_EXPORT fmi3Status fmi3GetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Clock v[])
{
    BEGIN(Never)
    (void)vr, (void)nvr, (void)v;
    return (fmi3Status)unsupported(in, __func__);
}
FMI3_EXPORT fmi3Status fmi3SetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock v[])
{
    BEGIN(Never)
    (void)vr, (void)nvr, (void)v;
    return (fmi3Status)unsupported(in, __func__);
}
/* a call of no arguments but the instance, for what this FMU does not have */
#define UNSUPPORTED_CALL(f, mask)                                                                            \
    FMI3_EXPORT fmi3Status f(fmi3Instance c)                                                                 \
    {                                                                                                        \
        BEGIN(mask)                                                                                          \
        return (fmi3Status)unsupported(in, __func__);                                                        \
    }
UNSUPPORTED_CALL(fmi3EnterConfigurationMode, EnterConfigurationMode)
UNSUPPORTED_CALL(fmi3ExitConfigurationMode, Never)
UNSUPPORTED_CALL(fmi3EnterStepMode, Never)
UNSUPPORTED_CALL(fmi3EvaluateDiscreteStates, Never)
FMI3_EXPORT fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance c, fmi3ValueReference vr, size_t *n)
{
    BEGIN(Dependencies)
    (void)vr, (void)n;
    return (fmi3Status)unsupported(in, __func__);
}
FMI3_EXPORT fmi3Status fmi3GetVariableDependencies(fmi3Instance c, fmi3ValueReference dependent, size_t e[],
                                                   fmi3ValueReference i[], size_t k[], fmi3DependencyKind d[],
                                                   size_t n)
{
    BEGIN(Dependencies)
    (void)dependent, (void)e, (void)i, (void)k, (void)d, (void)n;
    return (fmi3Status)unsupported(in, __func__);
}
/* FMU state (section 2.2.6): the shells' FmuState (shell.h) */
FMI3_EXPORT fmi3Status fmi3GetFMUState(fmi3Instance c, fmi3FMUState *s)
{
    BEGIN(FMUState)
    return (fmi3Status)state_get(in, (FmuState **)s);
}
FMI3_EXPORT fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState s)
{
    BEGIN(FMUState)
    return (fmi3Status)state_set(in, (const FmuState *)s);
}
FMI3_EXPORT fmi3Status fmi3FreeFMUState(fmi3Instance c, fmi3FMUState *s)
{
    BEGIN(FMUState)
    state_free((FmuState **)s);
    return fmi3OK;
}
FMI3_EXPORT fmi3Status fmi3SerializedFMUStateSize(fmi3Instance c, fmi3FMUState s, size_t *n)
{
    BEGIN(FMUState)
    if (!s) {
        log_status(in, fmi3Error, "%s '%s': %s of no FMU state (NULL)", MODEL_INFO.name, in->name, __func__);
        return (fmi3Status)returned(in, fmi3Error);
    }
    *n = ((const FmuState *)s)->size;
    return fmi3OK;
}
FMI3_EXPORT fmi3Status fmi3SerializeFMUState(fmi3Instance c, fmi3FMUState s, fmi3Byte b[], size_t n)
{
    BEGIN(FMUState)
    return (fmi3Status)state_serialize(in, (const FmuState *)s, (unsigned char *)b, n);
}
FMI3_EXPORT fmi3Status fmi3DeserializeFMUState(fmi3Instance c, const fmi3Byte b[], size_t n, fmi3FMUState *s)
{
    BEGIN(FMUState)
    return (fmi3Status)state_deserialize(in, (const unsigned char *)b, n, (FmuState **)s);
}
FMI3_EXPORT fmi3Status fmi3GetDirectionalDerivative(fmi3Instance c, const fmi3ValueReference u[], size_t nu,
                                                    const fmi3ValueReference k[], size_t nk, const fmi3Float64 s[],
                                                    size_t ns, fmi3Float64 r[], size_t nr)
{
    BEGIN(Derivatives)
    (void)u, (void)nu, (void)k, (void)nk, (void)s, (void)ns, (void)r, (void)nr;
    return (fmi3Status)unsupported(in, __func__);
}
FMI3_EXPORT fmi3Status fmi3GetAdjointDerivative(fmi3Instance c, const fmi3ValueReference u[], size_t nu,
                                                const fmi3ValueReference k[], size_t nk, const fmi3Float64 s[],
                                                size_t ns, fmi3Float64 r[], size_t nr)
{
    BEGIN(Derivatives)
    (void)u, (void)nu, (void)k, (void)nk, (void)s, (void)ns, (void)r, (void)nr;
    return (fmi3Status)unsupported(in, __func__);
}
FMI3_EXPORT fmi3Status fmi3GetIntervalDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                                              fmi3Float64 v[], fmi3IntervalQualifier q[])
{
    BEGIN(IntervalsAndShifts)
    (void)vr, (void)n, (void)v, (void)q;
    return (fmi3Status)unsupported(in, __func__);
}
FMI3_EXPORT fmi3Status fmi3GetIntervalFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                                               fmi3UInt64 a[], fmi3UInt64 b[], fmi3IntervalQualifier q[])
{
    BEGIN(IntervalsAndShifts)
    (void)vr, (void)n, (void)a, (void)b, (void)q;
    return (fmi3Status)unsupported(in, __func__);
}
FMI3_EXPORT fmi3Status fmi3GetShiftDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Float64 v[])
{
    BEGIN(IntervalsAndShifts)
    (void)vr, (void)n, (void)v;
    return (fmi3Status)unsupported(in, __func__);
}
FMI3_EXPORT fmi3Status fmi3GetShiftFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3UInt64 a[],
                                            fmi3UInt64 b[])
{
    BEGIN(IntervalsAndShifts)
    (void)vr, (void)n, (void)a, (void)b;
    return (fmi3Status)unsupported(in, __func__);
}
FMI3_EXPORT fmi3Status fmi3SetIntervalDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                                              const fmi3Float64 v[])
{
    BEGIN(IntervalsAndShifts)
    (void)vr, (void)n, (void)v;
    return (fmi3Status)unsupported(in, __func__);
}
FMI3_EXPORT fmi3Status fmi3SetIntervalFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                                               const fmi3UInt64 a[], const fmi3UInt64 b[])
{
    BEGIN(IntervalsAndShifts)
    (void)vr, (void)n, (void)a, (void)b;
    return (fmi3Status)unsupported(in, __func__);
}
FMI3_EXPORT fmi3Status fmi3SetShiftDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                                           const fmi3Float64 v[])
{
    BEGIN(IntervalsAndShifts)
    (void)vr, (void)n, (void)v;
    return (fmi3Status)unsupported(in, __func__);
}
FMI3_EXPORT fmi3Status fmi3SetShiftFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                                            const fmi3UInt64 a[], const fmi3UInt64 b[])
{
    BEGIN(IntervalsAndShifts)
    (void)vr, (void)n, (void)a, (void)b;
    return (fmi3Status)unsupported(in, __func__);
}
FMI3_EXPORT fmi3Status fmi3GetOutputDerivatives(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                                                const fmi3Int32 order[], fmi3Float64 v[], size_t nv)
{
    BEGIN(GetOutputDerivatives)
    (void)vr, (void)n, (void)order, (void)v, (void)nv;
    return (fmi3Status)unsupported(in, __func__);
}
FMI3_EXPORT fmi3Status fmi3ActivateModelPartition(fmi3Instance c, fmi3ValueReference clock, fmi3Float64 t)
{
    BEGIN(Never)
    (void)clock, (void)t;
    return (fmi3Status)unsupported(in, __func__);
}

/* -- model exchange (FMI 3.0 chapter 3), for a component with MODEL_ME ------------------- */

/* 1 if `n` is the component's number of states; else logged, and the instance terminated */
static int states_of(Instance *in, size_t n, const char *fn)
{
    if (n == (size_t)MODEL_INFO.me->nx)
        return 1;
    log_status(in, fmi3Error, "%s '%s': %s with %zu values; it has %d continuous states", MODEL_INFO.name, in->name,
               fn, n, MODEL_INFO.me->nx);
    returned(in, fmi3Error);
    return 0;
}

FMI3_EXPORT fmi3Status fmi3EnterEventMode(fmi3Instance c)
{
    BEGIN(EnterEventMode)
    if (!in->model_exchange)  /* Step Mode: a co-simulation instance has no event mode */
        return (fmi3Status)unsupported(in, __func__);
    in->mode = ST_EVENT;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *discreteStatesNeedUpdate,
                                                fmi3Boolean *terminateSimulation,
                                                fmi3Boolean *nominalsOfContinuousStatesChanged,
                                                fmi3Boolean *valuesOfContinuousStatesChanged,
                                                fmi3Boolean *nextEventTimeDefined, fmi3Float64 *nextEventTime)
{
    BEGIN_ME(UpdateDiscreteStates)
    double next = MODEL_INFO.me->event ? MODEL_INFO.me->event(in) : INFINITY;
    *discreteStatesNeedUpdate = *terminateSimulation = false;  /* one pass: nothing to iterate on */
    *nominalsOfContinuousStatesChanged = *valuesOfContinuousStatesChanged = false;
    *nextEventTimeDefined = isfinite(next);
    *nextEventTime = isfinite(next) ? next : 0.0;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c)
{
    BEGIN_ME(EnterContinuousTimeMode)
    in->mode = ST_CONTINUOUS;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                                   fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation)
{
    BEGIN_ME(CompletedIntegratorStep)
    (void)noSetFMUStatePriorToCurrentPoint;
    *enterEventMode = *terminateSimulation = false;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 t)
{
    BEGIN_ME(SetTime)
    in->time = t;
    if (MODEL_INFO.me->time_set)
        MODEL_INFO.me->time_set(in);
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 x[], size_t n)
{
    BEGIN_ME(SetContinuousStates)
    if (!states_of(in, n, __func__))
        return fmi3Error;
    if (n == 0)
        return fmi3OK;
    return MODEL_INFO.me->set_states(in, x) ? (fmi3Status)hook_failed(in, "setContinuousStates") : fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 d[], size_t n)
{
    BEGIN_ME(GetStates)
    if (!states_of(in, n, __func__))
        return fmi3Error;
    refresh_in_initialization(in);
    if (n)
        MODEL_INFO.me->derivatives(in, d);
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 z[], size_t n)
{
    BEGIN_ME(GetStates)
    (void)z;
    if (n == 0)
        return fmi3OK;
    log_status(in, fmi3Error, "%s '%s': fmi3GetEventIndicators with %zu values; it has none", MODEL_INFO.name,
               in->name, n);
    return (fmi3Status)returned(in, fmi3Error);
}

FMI3_EXPORT fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t n)
{
    BEGIN_ME(GetStates)
    if (!states_of(in, n, __func__))
        return fmi3Error;
    refresh_in_initialization(in);
    if (n)
        MODEL_INFO.me->get_states(in, x);
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t n)
{
    BEGIN_ME(GetNominals)
    if (!states_of(in, n, __func__))
        return fmi3Error;
    for (size_t k = 0; k < n; k++)
        x[k] = 1.0;  /* metres, radians, m/s, rad/s: all of order one */
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t *n)
{
    BEGIN_ME(GetNumbers)
    *n = 0;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t *n)
{
    BEGIN_ME(GetNumbers)
    *n = (size_t)MODEL_INFO.me->nx;
    return fmi3OK;
}
