/* What the FMI 2.0 and 3.0 shells share (shell.h): an instance's life (made, reset, freed),
 * the hooks' calls at the end of initialization and in a step, the checks of state and of
 * value references. */
#include <stdlib.h>
#include <string.h>

#include "shell.h"

static const char *state_name(unsigned mode)
{
    switch (mode) {
    case ST_INSTANTIATED: return "instantiated";
    case ST_INITIALIZATION: return "initialization mode";
    case ST_STEP_COMPLETE: return "step mode (step complete)";
    case ST_STEP_FAILED: return "step failed";
    case ST_TERMINATED: return "terminated";
    case ST_ERROR: return "error";
    case ST_FATAL: return "fatal";
    case ST_EVENT: return "event mode";
    case ST_CONTINUOUS: return "continuous-time mode";
    default: return "unknown";
    }
}

int allowed_state(Instance *in, unsigned allowed, const char *fn)
{
    if (!in)
        return 0;
    if (in->mode & allowed)
        return 1;
    log_status(in, S_ERROR, "%s '%s': %s is not allowed in state %s", MODEL_INFO.name, in->name, fn,
               state_name(in->mode));
    if (in->mode != ST_FATAL)
        in->mode = in->error_mode;
    return 0;
}

int returned(Instance *in, int status)
{
    if (status == S_FATAL)
        in->mode = ST_FATAL;
    else if (status == S_ERROR && in->mode != ST_FATAL)
        in->mode = in->error_mode;
    return status;
}

static void log_failure(const Instance *in, const char *where)
{
    log_status(in, S_ERROR, "%s '%s', %s: %s", MODEL_INFO.name, in->name, where, in->msg);
}

static void start_values(Instance *in)
{
    memcpy(in->r, MODEL_INFO.start_r, (size_t)MODEL_INFO.nv * sizeof *in->r);
    memcpy(in->i, MODEL_INFO.start_i, (size_t)MODEL_INFO.nv * sizeof *in->i);
}

Instance *new_instance(const Instance *tmp, const char *token, const char *what)
{
    if (!token || strcmp(token, MODEL_INFO.guid) != 0) {
        log_status(tmp, S_ERROR, "%s %s does not match this binary's %s", what, token ? token : "(null)",
                   MODEL_INFO.guid);
        return NULL;
    }
    Instance *in = malloc(sizeof *in);
    double *r = calloc((size_t)MODEL_INFO.nv, sizeof *r);
    int *i = calloc((size_t)MODEL_INFO.nv, sizeof *i);
    void *state = calloc(1, MODEL_INFO.state_size);
    if (!in || !r || !i || !state) {
        log_status(tmp, S_ERROR, "%s '%s': no memory for an instance", MODEL_INFO.name, tmp->name);
        free(in), free(r), free(i), free(state);
        return NULL;
    }
    *in = *tmp;
    in->r = r;
    in->i = i;
    in->state = state;
    start_values(in);
    in->mode = ST_INSTANTIATED;
    return in;
}

void free_instance(Instance *in)
{
    if (!in)
        return;
    model_release(in);
    free(in->r);
    free(in->i);
    free(in->state);
    free(in);
}

void reset_instance(Instance *in)
{
    model_release(in);
    memset(in->state, 0, MODEL_INFO.state_size);
    start_values(in);
    in->initialized = in->stepped = 0;
    in->mode = ST_INSTANTIATED;
}

/* setup() at the end of initialization: S_OK, or S_FATAL (as pythonfmu ends an instance
 * whose setup raised) with the reason logged */
int exit_initialization(Instance *in)
{
    if (model_setup(in)) {
        log_failure(in, "exitInitializationMode");
        return returned(in, S_FATAL);
    }
    in->initialized = 1;
    in->mode = in->model_exchange ? ST_EVENT : ST_STEP_COMPLETE;  /* FMI 2.0: model exchange enters Event Mode */
    return S_OK;
}

/* one step: S_OK, or S_DISCARD with the reason logged; the state is the shell's to change */
int step_instance(Instance *in, double t, double H)
{
    in->stepped = 1;
    if (model_step(in, t, H)) {
        char where[64];
        snprintf(where, sizeof where, "doStep at t = %.6g s", t);
        log_failure(in, where);
        return S_DISCARD;
    }
    return S_OK;
}

int bad_vr(const Instance *in, unsigned vr, char type, const char *type_name)
{
    if (vr < (unsigned)MODEL_INFO.nv && MODEL_INFO.vtype[vr] == type)
        return 0;
    log_status(in, S_ERROR, "%s '%s': value reference %u is not %s variable of %s", MODEL_INFO.name, in->name, vr,
               type_name, MODEL_INFO.name);
    return 1;
}

/* a bad value is reported by exitInitializationMode, with its message */
void refresh_in_initialization(Instance *in)
{
    if (in->mode == ST_INITIALIZATION)
        (void)model_setup(in);
}

void reals_set(Instance *in, const char *call)
{
    if (in->initialized && !in->stepped && model_before_first_step(in)) {
        char where[64];
        snprintf(where, sizeof where, "%s before the first step", call);
        log_failure(in, where);
    }
}

int hook_failed(Instance *in, const char *where)
{
    log_failure(in, where);
    return returned(in, S_ERROR);
}

int unsupported(Instance *in, const char *what)
{
    log_status(in, S_ERROR, "%s '%s': %s is not supported", MODEL_INFO.name, in->name, what);
    return returned(in, S_ERROR);
}
