/* What the FMI 2.0 and 3.0 shells share (shell_common.c): an instance's life, the hooks'
 * calls at the end of initialization and in a step, the value-reference check and the
 * allowed-state check each FMI function begins with. Statuses are FMI's numbers, the same
 * in both versions: 0 ok, 2 discard, 3 error, 4 fatal. Each shell defines log_status(). */
#ifndef TDC_SHELL_H
#define TDC_SHELL_H

#include "model.h"

enum { S_OK = 0, S_DISCARD = 2, S_ERROR = 3, S_FATAL = 4 };

/* the states of the FMI 2.0 (section 4.2.4) and FMI 3.0 (sections 2.3, 4.2) co-simulation
 * state machines that a synchronous FMU without events reaches, as bits of a mask: FMI 3.0's
 * Step Mode is ST_STEP_COMPLETE; stepInProgress and stepCanceled need asynchronous steps.
 * ST_EVENT and ST_CONTINUOUS are FMI 2.0 model exchange's Event Mode and Continuous-Time
 * Mode (section 3.2.3); the other states are the same in both interfaces. */
enum {
    ST_INSTANTIATED = 1u << 0,
    ST_INITIALIZATION = 1u << 1,
    ST_STEP_COMPLETE = 1u << 2,
    ST_STEP_FAILED = 1u << 3,
    ST_TERMINATED = 1u << 4,
    ST_ERROR = 1u << 5,
    ST_FATAL = 1u << 6,
    ST_EVENT = 1u << 7,
    ST_CONTINUOUS = 1u << 8,
    ST_NONE = 0u
};

INTERNAL void log_status(const Instance *in, int status, const char *fmt, ...);
/* the log category of a message of `status`, one the model descriptions declare */
INTERNAL const char *log_category(int status);

/* 1 if `fn` may be called in the instance's state (the bits of `allowed`); else 0, logged,
 * and the instance in its error state: a call out of sequence is an error (FMI 2.0.4
 * section 2.1.3, FMI 3.0 section 2.2.4) */
INTERNAL int allowed_state(Instance *in, unsigned allowed, const char *fn);
/* the status, after its effect on the state: an error leaves the instance in its error
 * state, a fatal in ST_FATAL */
INTERNAL int returned(Instance *in, int status);

/* a new instance of `tmp`'s name, logger and error state with the start values, or NULL
 * (logged) when the host's token is not this binary's */
INTERNAL Instance *new_instance(const Instance *tmp, const char *token, const char *what);
INTERNAL void free_instance(Instance *in);
INTERNAL void reset_instance(Instance *in);
INTERNAL int exit_initialization(Instance *in);          /* setup(): S_OK, or S_FATAL logged */
INTERNAL int step_instance(Instance *in, double t, double H);  /* S_OK or S_DISCARD logged */
INTERNAL int bad_vr(const Instance *in, unsigned vr, char type, const char *type_name);
INTERNAL void refresh_in_initialization(Instance *in);   /* a read in initialization mode: setup() first */
INTERNAL void reals_set(Instance *in, const char *call);  /* Reals set before the first step */
INTERNAL int unsupported(Instance *in, const char *what); /* S_ERROR, logged */
INTERNAL int hook_failed(Instance *in, const char *where); /* S_ERROR, the hook's reason logged */

/* FMU state: a copy of everything an instance is (its state-machine state, its variables,
 * its State and what that points to), kept as its serialized bytes: a header (a magic
 * with the format's version, this binary's GUID, the sizes), then the contents in this
 * binary's layout; read back only by the same binary, checked before it is used. */
typedef struct {
    size_t size;
    unsigned char bytes[];
} FmuState;

/* the instance's state into *s (a new one, or the one given, reused): S_OK or S_ERROR */
INTERNAL int state_get(Instance *in, FmuState **s);
/* the instance put back to s, after checking s: S_OK, or S_ERROR with the reason logged */
INTERNAL int state_set(Instance *in, const FmuState *s);
INTERNAL void state_free(FmuState **s);
/* bytes of a serialized state into a new *s, checked as state_set checks */
INTERNAL int state_deserialize(Instance *in, const unsigned char *bytes, size_t n, FmuState **s);
/* s serialized into bytes[n]: S_OK, or S_ERROR (logged) if n is not s->size */
INTERNAL int state_serialize(Instance *in, const FmuState *s, unsigned char *bytes, size_t n);

#endif
