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

/* logged with the status the call returns (FMI 3.0 section 2.3.1: "it must provide the
 * reason by calling logMessage at least once with this status") */
static void log_failure(const Instance *in, int status, const char *where)
{
    log_status(in, status, "%s '%s', %s: %s", MODEL_INFO.name, in->name, where, in->msg);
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
    in->start_time = in->time = 0.0;  /* as instantiated: an FMU state taken now is a fresh instance's */
    in->mode = ST_INSTANTIATED;
}

/* setup() at the end of initialization: S_OK, or S_FATAL (as pythonfmu ends an instance
 * whose setup raised) with the reason logged */
int exit_initialization(Instance *in)
{
    if (model_setup(in)) {
        log_failure(in, S_FATAL, "exitInitializationMode");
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
        log_failure(in, S_ERROR, where);  /* as the twin logs it: an error, so a master tells a failed
                                           * step from a requested stop (pythonfmu sets fmi2Terminated
                                           * on every discard) */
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
        log_failure(in, S_ERROR, where);
    }
}

const char *log_category(int status)
{
    /* the standard's names (FMI 2.0.4 section 2.2.4, FMI 3.0 section 2.4.5) */
    return status == S_DISCARD ? "logStatusDiscard" : status == S_ERROR ? "logStatusError"
         : status == S_FATAL ? "logStatusFatal" : "logAll";
}

int hook_failed(Instance *in, const char *where)
{
    log_failure(in, S_ERROR, where);
    return returned(in, S_ERROR);
}

int unsupported(Instance *in, const char *what)
{
    log_status(in, S_ERROR, "%s '%s': %s is not supported", MODEL_INFO.name, in->name, what);
    return returned(in, S_ERROR);
}

/* -- FMU state ---------------------------------------------------------------------------- */

#define STATE_MAGIC "tdc-cosim native FMU state, format 1"  /* the format's version is in it */
#define GUID_BYTES 64

typedef struct {
    char magic[sizeof STATE_MAGIC];
    char guid[GUID_BYTES];
    size_t nv, state_size, heap_size;
    unsigned mode;
    int initialized, stepped, model_exchange;
    double start_time, time;
} StateHeader;

static size_t state_bytes(size_t heap_size)
{
    return sizeof(StateHeader) + (size_t)MODEL_INFO.nv * (sizeof(double) + sizeof(int)) + MODEL_INFO.state_size +
           heap_size;
}

int state_get(Instance *in, FmuState **s)
{
    size_t heap = MODEL_INFO.heap ? MODEL_INFO.heap->size(in) : 0, size = state_bytes(heap);
    FmuState *out = *s;
    if (!out || out->size != size) {  /* a state given to reuse, of another size: made anew */
        out = malloc(sizeof *out + size);
        if (!out) {
            log_status(in, S_ERROR, "%s '%s': no memory for an FMU state of %zu bytes", MODEL_INFO.name, in->name,
                       size);
            return returned(in, S_ERROR);
        }
        state_free(s);
    }
    StateHeader h;
    memset(&h, 0, sizeof h);
    memcpy(h.magic, STATE_MAGIC, sizeof STATE_MAGIC);
    snprintf(h.guid, sizeof h.guid, "%s", MODEL_INFO.guid);
    h.nv = (size_t)MODEL_INFO.nv, h.state_size = MODEL_INFO.state_size, h.heap_size = heap;
    h.mode = in->mode, h.initialized = in->initialized, h.stepped = in->stepped;
    h.model_exchange = in->model_exchange, h.start_time = in->start_time, h.time = in->time;
    unsigned char *p = out->bytes;
    memcpy(p, &h, sizeof h), p += sizeof h;
    memcpy(p, in->r, h.nv * sizeof(double)), p += h.nv * sizeof(double);
    memcpy(p, in->i, h.nv * sizeof(int)), p += h.nv * sizeof(int);
    memcpy(p, in->state, h.state_size), p += h.state_size;
    if (heap)
        MODEL_INFO.heap->save(in, p);
    out->size = size;
    *s = out;
    return S_OK;
}

/* the header of `bytes`, if they are a state of this binary for this kind of instance;
 * else 0, and the reason logged (the instance left as it is) */
static int state_check(Instance *in, const unsigned char *bytes, size_t n, StateHeader *h)
{
    const char *why = NULL;
    char guid[GUID_BYTES + 1] = "";
    if (n < sizeof *h || memcmp(bytes, STATE_MAGIC, sizeof STATE_MAGIC) != 0)
        why = "is not a state of a tdc-cosim native FMU of this format (" STATE_MAGIC ")";
    else {
        memcpy(h, bytes, sizeof *h);
        memcpy(guid, h->guid, GUID_BYTES);
        if (strcmp(guid, MODEL_INFO.guid) != 0)
            why = "is a state of another FMU or version";
        else if (h->nv != (size_t)MODEL_INFO.nv || h->state_size != MODEL_INFO.state_size ||
                 n != state_bytes(h->heap_size))
            why = "has the wrong size: it is cut short or not of this binary";
        else if (h->model_exchange != in->model_exchange)
            why = in->model_exchange ? "is of a co-simulation instance" : "is of a model-exchange instance";
    }
    if (!why)
        return 1;
    log_status(in, S_ERROR, "%s '%s': the FMU state (%zu bytes%s%s) %s; this FMU's GUID is %s", MODEL_INFO.name,
               in->name, n, guid[0] ? ", GUID " : "", guid, why, MODEL_INFO.guid);
    return 0;
}

int state_set(Instance *in, const FmuState *s)
{
    StateHeader h;
    if (!s) {
        log_status(in, S_ERROR, "%s '%s': no FMU state given (NULL)", MODEL_INFO.name, in->name);
        return returned(in, S_ERROR);
    }
    if (!state_check(in, s->bytes, s->size, &h))
        return returned(in, S_ERROR);
    const unsigned char *p = s->bytes + sizeof h;
    model_release(in);  /* what the State points to now: the saved State brings its own */
    memcpy(in->r, p, h.nv * sizeof(double)), p += h.nv * sizeof(double);
    memcpy(in->i, p, h.nv * sizeof(int)), p += h.nv * sizeof(int);
    memcpy(in->state, p, h.state_size), p += h.state_size;
    in->mode = h.mode, in->initialized = h.initialized, in->stepped = h.stepped;
    in->start_time = h.start_time, in->time = h.time;
    if (MODEL_INFO.heap && MODEL_INFO.heap->load(in, p, h.heap_size)) {
        log_failure(in, S_ERROR, "setFMUstate");
        return returned(in, S_ERROR);  /* in its error state: a reset is the way on */
    }
    return S_OK;
}

void state_free(FmuState **s)
{
    if (s) {
        free(*s);
        *s = NULL;
    }
}

int state_deserialize(Instance *in, const unsigned char *bytes, size_t n, FmuState **s)
{
    StateHeader h;
    if (!bytes || !state_check(in, bytes, n, &h))
        return returned(in, S_ERROR);
    FmuState *out = malloc(sizeof *out + n);
    if (!out) {
        log_status(in, S_ERROR, "%s '%s': no memory for an FMU state of %zu bytes", MODEL_INFO.name, in->name, n);
        return returned(in, S_ERROR);
    }
    out->size = n;
    memcpy(out->bytes, bytes, n);
    *s = out;
    return S_OK;
}

int state_serialize(Instance *in, const FmuState *s, unsigned char *bytes, size_t n)
{
    if (!s || n != s->size) {
        log_status(in, S_ERROR, "%s '%s': a buffer of %zu bytes for a serialized FMU state of %zu", MODEL_INFO.name,
                   in->name, n, s ? s->size : (size_t)0);
        return returned(in, S_ERROR);
    }
    memcpy(bytes, s->bytes, n);
    return S_OK;
}
