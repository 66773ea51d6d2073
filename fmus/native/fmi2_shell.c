/* The FMI 2.0 functions of a native FMU, over the hooks of model.h: co-simulation, and
 * model exchange for a component with continuous states (MODEL_ME). They
 * behave as the pythonfmu twins' (fmus/common/slavebase.py): a failing hook is logged as
 * "<model> '<instance>', <where>: <reason>" with status error; exitInitializationMode then
 * returns fmi2Fatal (as pythonfmu does for the exception) and doStep fmi2Discard. Reading
 * a value in initialization mode runs setup() first, so that initial outputs follow the
 * values set so far; setting a Real between initialization and the first step runs
 * before_first_step().
 *
 * Each function begins with its allowed-state check, the tables of FMI 2.0.4 section 4.2.4
 * ("State Machine of Calling Sequence from Master to Slave") and, for model exchange,
 * section 3.2.3 ("State Machine of Calling Sequence"): a call the table does not allow is
 * fmi2Error and leaves the instance in state error. An instance is of one interface, so the
 * masks are the union of the two tables: a co-simulation instance never reaches Event or
 * Continuous-Time Mode, a model-exchange one never Step Complete. The tables' conditions on
 * single variables (which variables may be set in which state) are not checked: the
 * pythonfmu twins do not check them either. Model exchange has time events (a component's
 * event hook) and no state events (no event indicators); inputs, states and time change
 * the outputs at once. */
#include <math.h>
#include <stdarg.h>
#include <string.h>

#include "fmi2.h"
#include "shell.h"

/* the columns of the table that this FMU reaches (stepInProgress and stepCanceled need
 * asynchronous steps) */
#define AFTER_INIT (ST_STEP_COMPLETE | ST_STEP_FAILED | ST_TERMINATED | ST_ERROR)
#define ME_MODES (ST_EVENT | ST_CONTINUOUS)
#define ANY_BUT_FATAL (ST_INSTANTIATED | ST_INITIALIZATION | AFTER_INIT | ME_MODES)
#define MASK_SetDebugLogging ANY_BUT_FATAL
#define MASK_SetupExperiment ST_INSTANTIATED
#define MASK_EnterInitializationMode ST_INSTANTIATED
#define MASK_ExitInitializationMode ST_INITIALIZATION
#define MASK_Terminate (ST_STEP_COMPLETE | ST_STEP_FAILED | ME_MODES)
#define MASK_Reset ANY_BUT_FATAL
#define MASK_Get (ST_INITIALIZATION | AFTER_INIT | ME_MODES)
#define MASK_SetReal (ST_INSTANTIATED | ST_INITIALIZATION | ST_STEP_COMPLETE | ME_MODES)
#define MASK_Set (ST_INSTANTIATED | ST_INITIALIZATION | ST_STEP_COMPLETE | ST_EVENT)
#define MASK_FMUstate ANY_BUT_FATAL
#define MASK_GetDirectionalDerivative (ST_INITIALIZATION | AFTER_INIT | ME_MODES)
#define MASK_SetRealInputDerivatives (ST_INSTANTIATED | ST_INITIALIZATION | ST_STEP_COMPLETE)
#define MASK_GetRealOutputDerivatives AFTER_INIT
#define MASK_DoStep ST_STEP_COMPLETE
#define MASK_CancelStep ST_NONE
#define MASK_GetStatus (ST_STEP_COMPLETE | ST_STEP_FAILED | ST_TERMINATED)
#define MASK_EnterEventMode ME_MODES
#define MASK_NewDiscreteStates ST_EVENT
#define MASK_EnterContinuousTimeMode ST_EVENT
#define MASK_CompletedIntegratorStep ST_CONTINUOUS
#define MASK_SetTime ST_CONTINUOUS  /* and Event Mode for a pure discrete-time FMU only: not this one */
#define MASK_SetContinuousStates ST_CONTINUOUS
#define MASK_GetStates (ST_INITIALIZATION | ST_TERMINATED | ST_ERROR | ME_MODES)
#define MASK_GetNominals (ST_INSTANTIATED | ST_INITIALIZATION | ST_TERMINATED | ST_ERROR | ME_MODES)

/* the first statement of every function that takes an instance */
#define BEGIN(mask)                                                                                          \
    Instance *in = c;                                                                                        \
    if (!allowed_state(in, MASK_##mask, __func__))                                                           \
        return fmi2Error;
/* ... of a model-exchange function: a co-simulation instance is never in a state that
 * allows it ("Model Exchange only") */
#define BEGIN_ME(mask)                                                                                       \
    Instance *in = c;                                                                                        \
    if (!allowed_state(in, in && in->model_exchange ? MASK_##mask : ST_NONE, __func__))                      \
        return fmi2Error;

void log_status(const Instance *in, int status, const char *fmt, ...)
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
        logger(in->env, in->name, (fmi2Status)status, log_category(status), message);
}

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
    tmp.error_mode = ST_ERROR;
    snprintf(tmp.name, sizeof tmp.name, "%s", name ? name : "");
    if (type == fmi2ModelExchange && !MODEL_INFO.me) {
        log_status(&tmp, fmi2Error, "%s is a co-simulation FMU; it has no model-exchange interface", MODEL_INFO.name);
        return NULL;
    }
    if (type != fmi2CoSimulation && type != fmi2ModelExchange) {
        log_status(&tmp, fmi2Error, "%s: fmi2Instantiate with an unknown fmi2Type %d", MODEL_INFO.name, (int)type);
        return NULL;
    }
    tmp.model_exchange = type == fmi2ModelExchange;
    return new_instance(&tmp, guid, "GUID");
}

/* the table leaves freeing after fmi2Fatal undefined; freeing is the one safe answer */
FMI2_EXPORT void fmi2FreeInstance(fmi2Component c) { free_instance(c); }

FMI2_EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[])
{
    BEGIN(SetDebugLogging)
    (void)in, (void)on, (void)n, (void)cat;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined, fmi2Real tol, fmi2Real start,
                                           fmi2Boolean stopDefined, fmi2Real stop)
{
    BEGIN(SetupExperiment)
    (void)tolDefined, (void)tol, (void)stopDefined, (void)stop;
    in->start_time = in->time = start;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    BEGIN(EnterInitializationMode)
    in->mode = ST_INITIALIZATION;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    BEGIN(ExitInitializationMode)
    return (fmi2Status)exit_initialization(in);
}

FMI2_EXPORT fmi2Status fmi2Terminate(fmi2Component c)
{
    BEGIN(Terminate)
    in->mode = ST_TERMINATED;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2Reset(fmi2Component c)
{
    BEGIN(Reset)
    reset_instance(in);
    return fmi2OK;
}

#define REAL 'R', "a Real"
#define INTEGER 'I', "an Integer"

FMI2_EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[])
{
    BEGIN(Get)
    refresh_in_initialization(in);
    for (size_t k = 0; k < n; k++) {
        if (bad_vr(in, vr[k], REAL))
            return (fmi2Status)returned(in, fmi2Error);
        v[k] = in->r[vr[k]];
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[])
{
    BEGIN(SetReal)
    for (size_t k = 0; k < n; k++) {
        if (bad_vr(in, vr[k], REAL))
            return (fmi2Status)returned(in, fmi2Error);
        in->r[vr[k]] = v[k];
    }
    if (in->model_exchange && in->initialized && MODEL_INFO.me->inputs_set)  /* the outputs follow at once */
        return MODEL_INFO.me->inputs_set(in) ? (fmi2Status)hook_failed(in, "setReal") : fmi2OK;
    reals_set(in, "setReal");
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[])
{
    BEGIN(Get)
    refresh_in_initialization(in);
    for (size_t k = 0; k < n; k++) {
        if (bad_vr(in, vr[k], INTEGER))
            return (fmi2Status)returned(in, fmi2Error);
        v[k] = in->i[vr[k]];
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                      const fmi2Integer v[])
{
    BEGIN(Set)
    for (size_t k = 0; k < n; k++) {
        if (bad_vr(in, vr[k], INTEGER))
            return (fmi2Status)returned(in, fmi2Error);
        in->i[vr[k]] = v[k];
    }
    return fmi2OK;
}

/* no Boolean or String variables: any value reference of theirs is wrong (section 2.1.2) */
FMI2_EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[])
{
    BEGIN(Get)
    (void)v;
    return n && bad_vr(in, vr[0], 'B', "a Boolean") ? (fmi2Status)returned(in, fmi2Error) : fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                      const fmi2Boolean v[])
{
    BEGIN(Set)
    (void)v;
    return n && bad_vr(in, vr[0], 'B', "a Boolean") ? (fmi2Status)returned(in, fmi2Error) : fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[])
{
    BEGIN(Get)
    (void)v;
    return n && bad_vr(in, vr[0], 'S', "a String") ? (fmi2Status)returned(in, fmi2Error) : fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[])
{
    BEGIN(Set)
    (void)v;
    return n && bad_vr(in, vr[0], 'S', "a String") ? (fmi2Status)returned(in, fmi2Error) : fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real H, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    BEGIN(DoStep)
    (void)noSetFMUStatePriorToCurrentPoint;
    int status = step_instance(in, t, H);
    if (status == S_DISCARD)
        in->mode = ST_STEP_FAILED;
    return (fmi2Status)status;
}

/* what the model description does not declare (providesDirectionalDerivative, canInterpolateInputs, maxOutputDerivativeOrder, asynchronous steps are all false): after
 * the state check, fmi2Error */
FMI2_EXPORT fmi2Status fmi2CancelStep(fmi2Component c)
{
    BEGIN(CancelStep)
    return (fmi2Status)unsupported(in, __func__);
}
FMI2_EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                                   const fmi2Integer order[], const fmi2Real v[])
{
    BEGIN(SetRealInputDerivatives)
    (void)vr, (void)n, (void)order, (void)v;
    return (fmi2Status)unsupported(in, __func__);
}
FMI2_EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                                    const fmi2Integer order[], fmi2Real v[])
{
    BEGIN(GetRealOutputDerivatives)
    (void)vr, (void)n, (void)order, (void)v;
    return (fmi2Status)unsupported(in, __func__);
}
FMI2_EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v)
{
    BEGIN(GetStatus)
    (void)s, (void)v;
    return (fmi2Status)unsupported(in, __func__);
}
FMI2_EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v)
{
    BEGIN(GetStatus)
    (void)s, (void)v;
    return (fmi2Status)unsupported(in, __func__);
}
FMI2_EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v)
{
    BEGIN(GetStatus)
    (void)s, (void)v;
    return (fmi2Status)unsupported(in, __func__);
}
FMI2_EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v)
{
    BEGIN(GetStatus)
    (void)s, (void)v;
    return (fmi2Status)unsupported(in, __func__);
}
FMI2_EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v)
{
    BEGIN(GetStatus)
    (void)s, (void)v;
    return (fmi2Status)unsupported(in, __func__);
}

/* FMU state (section 2.1.8): the shells' FmuState (shell.h) */
FMI2_EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s)
{
    BEGIN(FMUstate)
    return (fmi2Status)state_get(in, (FmuState **)s);
}
FMI2_EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s)
{
    BEGIN(FMUstate)
    return (fmi2Status)state_set(in, (const FmuState *)s);
}
FMI2_EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s)
{
    BEGIN(FMUstate)
    state_free((FmuState **)s);
    return fmi2OK;
}
FMI2_EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n)
{
    BEGIN(FMUstate)
    if (!s) {
        log_status(in, fmi2Error, "%s '%s': %s of no FMU state (NULL)", MODEL_INFO.name, in->name, __func__);
        return (fmi2Status)returned(in, fmi2Error);
    }
    *n = ((const FmuState *)s)->size;
    return fmi2OK;
}
FMI2_EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n)
{
    BEGIN(FMUstate)
    return (fmi2Status)state_serialize(in, (const FmuState *)s, (unsigned char *)b, n);
}
FMI2_EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s)
{
    BEGIN(FMUstate)
    return (fmi2Status)state_deserialize(in, (const unsigned char *)b, n, (FmuState **)s);
}
FMI2_EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                                    const fmi2ValueReference z[], size_t nz, const fmi2Real dv[],
                                                    fmi2Real dz[])
{
    BEGIN(GetDirectionalDerivative)
    (void)u, (void)nu, (void)z, (void)nz, (void)dv, (void)dz;
    return (fmi2Status)unsupported(in, __func__);
}

/* -- model exchange (FMI 2.0.4 chapter 3), for a component with MODEL_ME ---------------- */

/* 1 if `nx` is the component's number of states; else logged, and the instance in error */
static int states_of(Instance *in, size_t nx, const char *fn)
{
    if (nx == (size_t)MODEL_INFO.me->nx)
        return 1;
    log_status(in, fmi2Error, "%s '%s': %s with nx = %zu; it has %d continuous states", MODEL_INFO.name, in->name,
               fn, nx, MODEL_INFO.me->nx);
    returned(in, fmi2Error);
    return 0;
}

FMI2_EXPORT fmi2Status fmi2EnterEventMode(fmi2Component c)
{
    BEGIN_ME(EnterEventMode)
    in->mode = ST_EVENT;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info)
{
    BEGIN_ME(NewDiscreteStates)
    memset(info, 0, sizeof *info);  /* one pass: no discrete states to iterate on, no states changed */
    double next = MODEL_INFO.me->event ? MODEL_INFO.me->event(in) : INFINITY;
    if (isfinite(next)) {
        info->nextEventTimeDefined = fmi2True;
        info->nextEventTime = next;
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c)
{
    BEGIN_ME(EnterContinuousTimeMode)
    in->mode = ST_CONTINUOUS;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                                   fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation)
{
    BEGIN_ME(CompletedIntegratorStep)
    (void)noSetFMUStatePriorToCurrentPoint;
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
    BEGIN_ME(SetTime)
    in->time = time;
    if (MODEL_INFO.me->time_set)
        MODEL_INFO.me->time_set(in);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    BEGIN_ME(SetContinuousStates)
    if (!states_of(in, nx, __func__))
        return fmi2Error;
    if (nx == 0)
        return fmi2OK;
    return MODEL_INFO.me->set_states(in, x) ? (fmi2Status)hook_failed(in, "setContinuousStates") : fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz)
{
    BEGIN_ME(GetStates)
    (void)z;
    if (nz == 0)
        return fmi2OK;
    log_status(in, fmi2Error, "%s '%s': fmi2GetEventIndicators with nz = %zu; it has none", MODEL_INFO.name,
               in->name, nz);
    return (fmi2Status)returned(in, fmi2Error);
}

FMI2_EXPORT fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    BEGIN_ME(GetStates)
    if (!states_of(in, nx, __func__))
        return fmi2Error;
    refresh_in_initialization(in);
    if (nx)
        MODEL_INFO.me->get_states(in, x);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx)
{
    BEGIN_ME(GetStates)
    if (!states_of(in, nx, __func__))
        return fmi2Error;
    refresh_in_initialization(in);
    if (nx)
        MODEL_INFO.me->derivatives(in, dx);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx)
{
    BEGIN_ME(GetNominals)
    if (!states_of(in, nx, __func__))
        return fmi2Error;
    for (size_t k = 0; k < nx; k++)
        x_nominal[k] = 1.0;  /* metres, radians, m/s, rad/s: all of order one */
    return fmi2OK;
}
