/* What the FMI 2.0 and 3.0 shells share: an instance's life (made, reset, freed), the
 * hooks' calls at the end of initialization and in a step, the value-reference check. A
 * shell defines log_status(in, status, fmt, ...) and then includes this. Statuses are FMI's
 * numbers, the same in both versions: 0 ok, 2 discard, 3 error, 4 fatal. */
#include <stdlib.h>
#include <string.h>

enum { S_OK = 0, S_DISCARD = 2, S_ERROR = 3, S_FATAL = 4 };

static void log_failure(const Instance *in, const char *where)
{
    log_status(in, S_ERROR, "%s '%s', %s: %s", MODEL_NAME, in->name, where, in->msg);
}

static void start_values(Instance *in)
{
    for (int k = 0; k < NV; k++) {
        in->r[k] = START_R[k];
        in->i[k] = START_I[k];
    }
}

/* a new instance of ``tmp``'s name and logger with the start values, or NULL (logged) when
 * the host's token is not this binary's */
static Instance *new_instance(const Instance *tmp, const char *token, const char *what)
{
    if (!token || strcmp(token, GUID) != 0) {
        log_status(tmp, S_ERROR, "%s %s does not match this binary's %s", what, token ? token : "(null)", GUID);
        return NULL;
    }
    Instance *in = calloc(1, sizeof(Instance));
    if (!in)
        return NULL;
    *in = *tmp;
    start_values(in);
    in->mode = ST_INSTANTIATED;
    return in;
}

static void free_instance(Instance *in)
{
    if (!in)
        return;
    release(in);
    free(in);
}

static void reset_instance(Instance *in)
{
    release(in);
    memset(&in->s, 0, sizeof in->s);
    start_values(in);
    in->initialized = in->stepped = 0;
    in->mode = ST_INSTANTIATED;
}

/* setup() at the end of initialization: S_OK, or S_FATAL (as pythonfmu ends an instance
 * whose setup raised) with the reason logged */
static int exit_initialization(Instance *in)
{
    if (setup(in)) {
        log_failure(in, "exitInitializationMode");
        in->mode = ST_FAILED;
        return S_FATAL;
    }
    in->initialized = 1;
    in->mode = ST_RUNNING;
    return S_OK;
}

/* one step: S_OK, S_ERROR (not initialized), or S_DISCARD with the reason logged */
static int step_instance(Instance *in, double t, double H)
{
    if (!in->initialized || in->mode != ST_RUNNING) {
        log_status(in, S_ERROR, "%s '%s': doStep before exitInitializationMode", MODEL_NAME, in->name);
        return S_ERROR;
    }
    in->stepped = 1;
    if (step(in, t, H)) {
        char where[64];
        snprintf(where, sizeof where, "doStep at t = %.6g s", t);
        log_failure(in, where);
        return S_DISCARD;
    }
    return S_OK;
}

static int bad_vr(const Instance *in, unsigned vr, char type, const char *type_name)
{
    if (vr < (unsigned)NV && VTYPE[vr] == type)
        return 0;
    log_status(in, S_ERROR, "%s '%s': value reference %u is not %s variable of %s", MODEL_NAME, in->name, vr,
               type_name, MODEL_NAME);
    return 1;
}

/* reading in initialization mode: setup() first, so that initial outputs follow the values
 * set so far; a bad value is reported by exitInitializationMode, with its message */
static void refresh_in_initialization(Instance *in)
{
    if (in->mode == ST_INITIALIZATION)
        (void)setup(in);
}

/* Reals set between initialization and the first step: before_first_step() */
static void reals_set(Instance *in, const char *call)
{
    if (in->initialized && !in->stepped && before_first_step(in)) {
        char where[64];
        snprintf(where, sizeof where, "%s before the first step", call);
        log_failure(in, where);
    }
}
