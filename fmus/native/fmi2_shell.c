/* The FMI 2.0 co-simulation functions of a native FMU, over the hooks of the component
 * file that includes this one last (instance.h says how). They behave as the pythonfmu
 * twins' (fmus/common/slavebase.py): a failing hook is logged as
 * "<model> '<instance>', <where>: <reason>" with status error; exitInitializationMode then
 * returns fmi2Fatal (as pythonfmu does for the exception) and doStep fmi2Discard. Reading
 * a value in initialization mode runs setup() first, so that initial outputs follow the
 * values set so far; setting a Real between initialization and the first step runs
 * before_first_step(). */
#include <stdarg.h>

#include "fmi2.h"

static void log_status(const Instance *in, int status, const char *fmt, ...)
{
    char text[1400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    char message[2 * sizeof text];  /* FMI: the message is a format string; a '%' in it is "%%" */
    size_t k = 0;
    for (const char *p = text; *p && k + 2 < sizeof message; p++) {
        if (*p == '%')
            message[k++] = '%';
        message[k++] = *p;
    }
    message[k] = '\0';
    fmi2CallbackLogger logger = (fmi2CallbackLogger)in->logger;
    if (logger)
        logger(in->env, in->name, (fmi2Status)status, status >= fmi2Error ? "logStatusError" : "logAll", message);
}

#include "shell_common.h"

FMI2_EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
FMI2_EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

FMI2_EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                                          const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                                          fmi2Boolean loggingOn)
{
    (void)resources, (void)visible, (void)loggingOn;
    Instance tmp;
    memset(&tmp, 0, sizeof tmp);
    if (functions) {
        tmp.env = functions->componentEnvironment;
        tmp.logger = (void (*)(void))functions->logger;
    }
    snprintf(tmp.name, sizeof tmp.name, "%s", name ? name : "");
    if (type != fmi2CoSimulation) {
        log_status(&tmp, fmi2Error, "%s is a co-simulation FMU; it has no model-exchange interface", MODEL_NAME);
        return NULL;
    }
    return new_instance(&tmp, guid, "GUID");
}

FMI2_EXPORT void fmi2FreeInstance(fmi2Component c) { free_instance(c); }

FMI2_EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[])
{
    (void)c, (void)on, (void)n, (void)cat;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined, fmi2Real tol, fmi2Real start,
                                           fmi2Boolean stopDefined, fmi2Real stop)
{
    (void)tolDefined, (void)tol, (void)stopDefined, (void)stop;
    ((Instance *)c)->start_time = start;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    ((Instance *)c)->mode = ST_INITIALIZATION;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return (fmi2Status)exit_initialization(c); }

FMI2_EXPORT fmi2Status fmi2Terminate(fmi2Component c)
{
    ((Instance *)c)->mode = ST_TERMINATED;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2Reset(fmi2Component c)
{
    reset_instance(c);
    return fmi2OK;
}

#define REAL 'R', "a Real"
#define INTEGER 'I', "an Integer"

FMI2_EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[])
{
    Instance *in = c;
    refresh_in_initialization(in);
    for (size_t k = 0; k < n; k++) {
        if (bad_vr(in, vr[k], REAL))
            return fmi2Error;
        v[k] = in->r[vr[k]];
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[])
{
    Instance *in = c;
    for (size_t k = 0; k < n; k++) {
        if (bad_vr(in, vr[k], REAL))
            return fmi2Error;
        in->r[vr[k]] = v[k];
    }
    reals_set(in, "setReal");
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[])
{
    Instance *in = c;
    refresh_in_initialization(in);
    for (size_t k = 0; k < n; k++) {
        if (bad_vr(in, vr[k], INTEGER))
            return fmi2Error;
        v[k] = in->i[vr[k]];
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                      const fmi2Integer v[])
{
    Instance *in = c;
    for (size_t k = 0; k < n; k++) {
        if (bad_vr(in, vr[k], INTEGER))
            return fmi2Error;
        in->i[vr[k]] = v[k];
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[])
{
    (void)v;
    return n && bad_vr(c, vr[0], 'B', "a Boolean") ? fmi2Error : fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                      const fmi2Boolean v[])
{
    (void)v;
    return n && bad_vr(c, vr[0], 'B', "a Boolean") ? fmi2Error : fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[])
{
    (void)v;
    return n && bad_vr(c, vr[0], 'S', "a String") ? fmi2Error : fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[])
{
    (void)v;
    return n && bad_vr(c, vr[0], 'S', "a String") ? fmi2Error : fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real H, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    return (fmi2Status)step_instance(c, t, H);
}

static fmi2Status unsupported(fmi2Component c, const char *what)
{
    Instance *in = c;
    log_status(in, fmi2Error, "%s '%s': %s is not supported", MODEL_NAME, in->name, what);
    return fmi2Error;
}

FMI2_EXPORT fmi2Status fmi2CancelStep(fmi2Component c) { return unsupported(c, "fmi2CancelStep"); }
FMI2_EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                                   const fmi2Integer order[], const fmi2Real v[])
{
    (void)vr, (void)n, (void)order, (void)v;
    return unsupported(c, "fmi2SetRealInputDerivatives");
}
FMI2_EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                                    const fmi2Integer order[], fmi2Real v[])
{
    (void)vr, (void)n, (void)order, (void)v;
    return unsupported(c, "fmi2GetRealOutputDerivatives");
}
FMI2_EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v)
{
    (void)s, (void)v;
    return unsupported(c, "fmi2GetStatus");
}
FMI2_EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v)
{
    (void)s, (void)v;
    return unsupported(c, "fmi2GetRealStatus");
}
FMI2_EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v)
{
    (void)s, (void)v;
    return unsupported(c, "fmi2GetIntegerStatus");
}
FMI2_EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v)
{
    (void)s, (void)v;
    return unsupported(c, "fmi2GetBooleanStatus");
}
FMI2_EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v)
{
    (void)s, (void)v;
    return unsupported(c, "fmi2GetStringStatus");
}
FMI2_EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s)
{
    (void)s;
    return unsupported(c, "fmi2GetFMUstate");
}
FMI2_EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s)
{
    (void)s;
    return unsupported(c, "fmi2SetFMUstate");
}
FMI2_EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s)
{
    (void)s;
    return unsupported(c, "fmi2FreeFMUstate");
}
FMI2_EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n)
{
    (void)s, (void)n;
    return unsupported(c, "fmi2SerializedFMUstateSize");
}
FMI2_EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n)
{
    (void)s, (void)b, (void)n;
    return unsupported(c, "fmi2SerializeFMUstate");
}
FMI2_EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s)
{
    (void)s, (void)b, (void)n;
    return unsupported(c, "fmi2DeSerializeFMUstate");
}
FMI2_EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                                    const fmi2ValueReference z[], size_t nz, const fmi2Real dv[],
                                                    fmi2Real dz[])
{
    (void)u, (void)nu, (void)z, (void)nz, (void)dv, (void)dz;
    return unsupported(c, "fmi2GetDirectionalDerivative");
}
