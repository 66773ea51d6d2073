/* The FMI 3.0 co-simulation functions of a native FMU (compiled with -DFMI3), over the same
 * hooks and instance as the FMI 2.0 shell, with the same behaviour: its variables are
 * scalars with the same names and value references (Float64 for Real, Int32 for Integer);
 * a failing hook is logged as "<model> '<instance>', <where>: <reason>"; a bad parameter
 * fails fmi3ExitInitializationMode with fmi3Fatal and a failing step returns fmi3Discard.
 * Model exchange, scheduled execution, clocks, FMU states and derivatives are absent from
 * the model description; their functions exist, as the standard wants, and return fmi3Error. */
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3.h"

static void log_status(const Instance *in, int status, const char *fmt, ...)
{
    char text[1400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    fmi3LogMessageCallback logger = (fmi3LogMessageCallback)in->logger;
    if (logger)
        logger(in->env, (fmi3Status)status, status >= fmi3Error ? "logStatusError" : "logAll", text);
}

#include "shell_common.h"

FMI3_EXPORT const char *fmi3GetVersion(void) { return "3.0"; }

FMI3_EXPORT fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean on, size_t n, const fmi3String cat[])
{
    (void)c, (void)on, (void)n, (void)cat;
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
    snprintf(tmp.name, sizeof tmp.name, "%s", name ? name : "");
    if (eventModeUsed) {
        log_status(&tmp, fmi3Error, "%s has no event mode", MODEL_NAME);
        return NULL;
    }
    return new_instance(&tmp, token, "instantiation token");
}

FMI3_EXPORT fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token, fmi3String resources,
                                                      fmi3Boolean visible, fmi3Boolean loggingOn,
                                                      fmi3InstanceEnvironment env, fmi3LogMessageCallback logger)
{
    (void)name, (void)token, (void)resources, (void)visible, (void)loggingOn, (void)env, (void)logger;
    return NULL;
}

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

FMI3_EXPORT void fmi3FreeInstance(fmi3Instance c) { free_instance(c); }

FMI3_EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean tolDefined, fmi3Float64 tol,
                                                   fmi3Float64 start, fmi3Boolean stopDefined, fmi3Float64 stop)
{
    (void)tolDefined, (void)tol, (void)stopDefined, (void)stop;
    Instance *in = c;
    in->start_time = in->time = start;
    in->mode = ST_INITIALIZATION;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance c) { return (fmi3Status)exit_initialization(c); }

FMI3_EXPORT fmi3Status fmi3Terminate(fmi3Instance c)
{
    ((Instance *)c)->mode = ST_TERMINATED;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3Reset(fmi3Instance c)
{
    reset_instance(c);
    return fmi3OK;
}

#define FLOAT64 'R', "a Float64"
#define INT32 'I', "an Int32"

static int bad_count(const Instance *in, size_t nvr, size_t nValues)
{
    if (nvr == nValues)
        return 0;
    log_status(in, fmi3Error, "%s '%s': %zu values for %zu scalar variables", MODEL_NAME, in->name, nValues, nvr);
    return 1;
}

FMI3_EXPORT fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 v[],
                                      size_t nValues)
{
    Instance *in = c;
    if (bad_count(in, nvr, nValues))
        return fmi3Error;
    refresh_in_initialization(in);
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] == NV) {  /* the independent variable, time */
            v[k] = in->time;
            continue;
        }
        if (bad_vr(in, vr[k], FLOAT64))
            return fmi3Error;
        v[k] = in->r[vr[k]];
    }
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                      const fmi3Float64 v[], size_t nValues)
{
    Instance *in = c;
    if (bad_count(in, nvr, nValues))
        return fmi3Error;
    for (size_t k = 0; k < nvr; k++) {
        if (bad_vr(in, vr[k], FLOAT64))
            return fmi3Error;
        in->r[vr[k]] = v[k];
    }
    reals_set(in, "setFloat64");
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3GetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Int32 v[],
                                    size_t nValues)
{
    Instance *in = c;
    if (bad_count(in, nvr, nValues))
        return fmi3Error;
    for (size_t k = 0; k < nvr; k++) {
        if (bad_vr(in, vr[k], INT32))
            return fmi3Error;
        v[k] = in->i[vr[k]];
    }
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3SetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 v[],
                                    size_t nValues)
{
    Instance *in = c;
    if (bad_count(in, nvr, nValues))
        return fmi3Error;
    for (size_t k = 0; k < nvr; k++) {
        if (bad_vr(in, vr[k], INT32))
            return fmi3Error;
        in->i[vr[k]] = v[k];
    }
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 t, fmi3Float64 H, fmi3Boolean noSetFMUStatePrior,
                                  fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                                  fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    (void)noSetFMUStatePrior;
    Instance *in = c;
    *eventHandlingNeeded = false;
    *terminateSimulation = false;
    *earlyReturn = false;
    *lastSuccessfulTime = t;
    int status = step_instance(in, t, H);
    if (status == S_OK)
        *lastSuccessfulTime = in->time = t + H;
    return (fmi3Status)status;
}

static fmi3Status unsupported(fmi3Instance c, const char *what)
{
    Instance *in = c;
    log_status(in, fmi3Error, "%s '%s': %s is not supported", MODEL_NAME, in->name, what);
    return fmi3Error;
}

/* the other typed accessors: no variable of these types */
#define NO_VARIABLES(T, ctype)                                                                                 \
    FMI3_EXPORT fmi3Status fmi3Get##T(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, ctype v[],     \
                                      size_t n)                                                                \
    {                                                                                                          \
        (void)vr, (void)nvr, (void)v, (void)n;                                                                 \
        return unsupported(c, "fmi3Get" #T " (no " #T " variables)");                                          \
    }                                                                                                          \
    FMI3_EXPORT fmi3Status fmi3Set##T(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const ctype v[], \
                                      size_t n)                                                                \
    {                                                                                                          \
        (void)vr, (void)nvr, (void)v, (void)n;                                                                 \
        return unsupported(c, "fmi3Set" #T " (no " #T " variables)");                                          \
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
    (void)vr, (void)nvr, (void)sizes, (void)v, (void)n;
    return unsupported(c, "fmi3GetBinary (no Binary variables)");
}
FMI3_EXPORT fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                     const size_t sizes[], const fmi3Binary v[], size_t n)
{
    (void)vr, (void)nvr, (void)sizes, (void)v, (void)n;
    return unsupported(c, "fmi3SetBinary (no Binary variables)");
}
FMI3_EXPORT fmi3Status fmi3GetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Clock v[])
{
    (void)vr, (void)nvr, (void)v;
    return unsupported(c, "fmi3GetClock");
}
FMI3_EXPORT fmi3Status fmi3SetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock v[])
{
    (void)vr, (void)nvr, (void)v;
    return unsupported(c, "fmi3SetClock");
}
FMI3_EXPORT fmi3Status fmi3EnterConfigurationMode(fmi3Instance c) { return unsupported(c, "fmi3EnterConfigurationMode"); }
FMI3_EXPORT fmi3Status fmi3ExitConfigurationMode(fmi3Instance c) { return unsupported(c, "fmi3ExitConfigurationMode"); }
FMI3_EXPORT fmi3Status fmi3EnterEventMode(fmi3Instance c) { return unsupported(c, "fmi3EnterEventMode"); }
FMI3_EXPORT fmi3Status fmi3EnterStepMode(fmi3Instance c) { return unsupported(c, "fmi3EnterStepMode"); }
FMI3_EXPORT fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c)
{
    return unsupported(c, "fmi3EnterContinuousTimeMode");
}
FMI3_EXPORT fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance c) { return unsupported(c, "fmi3EvaluateDiscreteStates"); }
FMI3_EXPORT fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *a, fmi3Boolean *b, fmi3Boolean *d,
                                                fmi3Boolean *e, fmi3Boolean *f, fmi3Float64 *g)
{
    (void)a, (void)b, (void)d, (void)e, (void)f, (void)g;
    return unsupported(c, "fmi3UpdateDiscreteStates");
}
FMI3_EXPORT fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance c, fmi3ValueReference vr, size_t *n)
{
    (void)vr, (void)n;
    return unsupported(c, "fmi3GetNumberOfVariableDependencies");
}
FMI3_EXPORT fmi3Status fmi3GetVariableDependencies(fmi3Instance c, fmi3ValueReference dependent, size_t e[],
                                                   fmi3ValueReference i[], size_t k[], fmi3DependencyKind d[],
                                                   size_t n)
{
    (void)dependent, (void)e, (void)i, (void)k, (void)d, (void)n;
    return unsupported(c, "fmi3GetVariableDependencies");
}
FMI3_EXPORT fmi3Status fmi3GetFMUState(fmi3Instance c, fmi3FMUState *s)
{
    (void)s;
    return unsupported(c, "fmi3GetFMUState");
}
FMI3_EXPORT fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState s)
{
    (void)s;
    return unsupported(c, "fmi3SetFMUState");
}
FMI3_EXPORT fmi3Status fmi3FreeFMUState(fmi3Instance c, fmi3FMUState *s)
{
    (void)s;
    return unsupported(c, "fmi3FreeFMUState");
}
FMI3_EXPORT fmi3Status fmi3SerializedFMUStateSize(fmi3Instance c, fmi3FMUState s, size_t *n)
{
    (void)s, (void)n;
    return unsupported(c, "fmi3SerializedFMUStateSize");
}
FMI3_EXPORT fmi3Status fmi3SerializeFMUState(fmi3Instance c, fmi3FMUState s, fmi3Byte b[], size_t n)
{
    (void)s, (void)b, (void)n;
    return unsupported(c, "fmi3SerializeFMUState");
}
FMI3_EXPORT fmi3Status fmi3DeserializeFMUState(fmi3Instance c, const fmi3Byte b[], size_t n, fmi3FMUState *s)
{
    (void)b, (void)n, (void)s;
    return unsupported(c, "fmi3DeserializeFMUState");
}
FMI3_EXPORT fmi3Status fmi3GetDirectionalDerivative(fmi3Instance c, const fmi3ValueReference u[], size_t nu,
                                                    const fmi3ValueReference k[], size_t nk, const fmi3Float64 s[],
                                                    size_t ns, fmi3Float64 r[], size_t nr)
{
    (void)u, (void)nu, (void)k, (void)nk, (void)s, (void)ns, (void)r, (void)nr;
    return unsupported(c, "fmi3GetDirectionalDerivative");
}
FMI3_EXPORT fmi3Status fmi3GetAdjointDerivative(fmi3Instance c, const fmi3ValueReference u[], size_t nu,
                                                const fmi3ValueReference k[], size_t nk, const fmi3Float64 s[],
                                                size_t ns, fmi3Float64 r[], size_t nr)
{
    (void)u, (void)nu, (void)k, (void)nk, (void)s, (void)ns, (void)r, (void)nr;
    return unsupported(c, "fmi3GetAdjointDerivative");
}
FMI3_EXPORT fmi3Status fmi3GetIntervalDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                                              fmi3Float64 v[], fmi3IntervalQualifier q[])
{
    (void)vr, (void)n, (void)v, (void)q;
    return unsupported(c, "fmi3GetIntervalDecimal");
}
FMI3_EXPORT fmi3Status fmi3GetIntervalFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                                               fmi3UInt64 a[], fmi3UInt64 b[], fmi3IntervalQualifier q[])
{
    (void)vr, (void)n, (void)a, (void)b, (void)q;
    return unsupported(c, "fmi3GetIntervalFraction");
}
FMI3_EXPORT fmi3Status fmi3GetShiftDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Float64 v[])
{
    (void)vr, (void)n, (void)v;
    return unsupported(c, "fmi3GetShiftDecimal");
}
FMI3_EXPORT fmi3Status fmi3GetShiftFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3UInt64 a[],
                                            fmi3UInt64 b[])
{
    (void)vr, (void)n, (void)a, (void)b;
    return unsupported(c, "fmi3GetShiftFraction");
}
FMI3_EXPORT fmi3Status fmi3SetIntervalDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                                              const fmi3Float64 v[])
{
    (void)vr, (void)n, (void)v;
    return unsupported(c, "fmi3SetIntervalDecimal");
}
FMI3_EXPORT fmi3Status fmi3SetIntervalFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                                               const fmi3UInt64 a[], const fmi3UInt64 b[])
{
    (void)vr, (void)n, (void)a, (void)b;
    return unsupported(c, "fmi3SetIntervalFraction");
}
FMI3_EXPORT fmi3Status fmi3SetShiftDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                                           const fmi3Float64 v[])
{
    (void)vr, (void)n, (void)v;
    return unsupported(c, "fmi3SetShiftDecimal");
}
FMI3_EXPORT fmi3Status fmi3SetShiftFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                                            const fmi3UInt64 a[], const fmi3UInt64 b[])
{
    (void)vr, (void)n, (void)a, (void)b;
    return unsupported(c, "fmi3SetShiftFraction");
}
FMI3_EXPORT fmi3Status fmi3GetOutputDerivatives(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                                                const fmi3Int32 order[], fmi3Float64 v[], size_t nv)
{
    (void)vr, (void)n, (void)order, (void)v, (void)nv;
    return unsupported(c, "fmi3GetOutputDerivatives");
}
FMI3_EXPORT fmi3Status fmi3ActivateModelPartition(fmi3Instance c, fmi3ValueReference clock, fmi3Float64 t)
{
    (void)clock, (void)t;
    return unsupported(c, "fmi3ActivateModelPartition");
}
FMI3_EXPORT fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c, fmi3Boolean a, fmi3Boolean *b, fmi3Boolean *d)
{
    (void)a, (void)b, (void)d;
    return unsupported(c, "fmi3CompletedIntegratorStep");
}
FMI3_EXPORT fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 t)
{
    (void)t;
    return unsupported(c, "fmi3SetTime");
}
FMI3_EXPORT fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 x[], size_t n)
{
    (void)x, (void)n;
    return unsupported(c, "fmi3SetContinuousStates");
}
FMI3_EXPORT fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 d[], size_t n)
{
    (void)d, (void)n;
    return unsupported(c, "fmi3GetContinuousStateDerivatives");
}
FMI3_EXPORT fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 z[], size_t n)
{
    (void)z, (void)n;
    return unsupported(c, "fmi3GetEventIndicators");
}
FMI3_EXPORT fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t n)
{
    (void)x, (void)n;
    return unsupported(c, "fmi3GetContinuousStates");
}
FMI3_EXPORT fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t n)
{
    (void)x, (void)n;
    return unsupported(c, "fmi3GetNominalsOfContinuousStates");
}
FMI3_EXPORT fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t *n)
{
    (void)n;
    return unsupported(c, "fmi3GetNumberOfEventIndicators");
}
FMI3_EXPORT fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t *n)
{
    (void)n;
    return unsupported(c, "fmi3GetNumberOfContinuousStates");
}
