/* The hook header: what a component file gives the FMI shells (fmi2_shell.c, fmi3_shell.c)
 * and what it may use of an instance, as the Reference FMUs' model.h. A component file is
 * one compilation unit: it includes its generated <Id>_vars.h (MODEL_NAME, GUID, NV, VTYPE,
 * START_R, START_I and V_<name>, the first value reference of each variable), maths.h, its
 * `typedef struct {...} State;`, then this header; it defines the four hooks and ends with
 * MODEL(State). The shell and shell_common.c are units of their own, linked beside it:
 * one shell per binary, chosen by the build (fmus/native/build.py), no macro switches.
 * No global state: everything an instance has lives in its Instance; MODEL_INFO is
 * constant data. */
#ifndef TDC_MODEL_H
#define TDC_MODEL_H

#include <stddef.h>
#include <stdio.h>

#include "maths.h"

/* the hooks and the shells' shared functions stay inside the binary: a host that loads
 * several of our FMUs into one process must not bind one FMU's hook to another's */
#if defined(__GNUC__) && !defined(_WIN32)
#define INTERNAL __attribute__((visibility("hidden")))
#else
#define INTERNAL
#endif

typedef struct {
    double *r;            /* Real variables, by value reference (NV of them) */
    int *i;               /* Integer variables, by value reference */
    void *state;          /* the component's own State */
    unsigned mode;        /* the FMI state the shell is in (shell.h) */
    unsigned error_mode;  /* where an error status leaves it: FMI 2.0 error, FMI 3.0 Terminated */
    int initialized, stepped;
    int model_exchange;   /* instantiated for model exchange (FMI 2.0 chapter 3) */
    double start_time, time;
    void *env;            /* the host's environment and logger, as its FMI version has them */
    void (*logger)(void);
    char name[256];
    char msg[1024];       /* the reason of a failing hook, as the twin words it */
} Instance;

/* model exchange (FMI 2.0.4 chapter 3): a component's hooks, given by MODEL_ME; a
 * co-simulation-only component gives none (MODEL). A hook a component does not need is
 * NULL: the states' four without states (nx = 0), inputs_set without inputs, time_set if
 * no output follows time between events, event without time events. */
typedef struct {
    int nx;                                            /* continuous states */
    void (*get_states)(Instance *in, double *x);
    int (*set_states)(Instance *in, const double *x);  /* and the outputs that follow: 0, or -1 */
    int (*inputs_set)(Instance *in);                   /* the outputs that follow new inputs: 0, or -1 */
    void (*derivatives)(Instance *in, double *dx);     /* of the states as set, with the inputs as set */
    void (*time_set)(Instance *in);                    /* the outputs at in->time */
    double (*event)(Instance *in);                     /* Event Mode at in->time: the outputs that jump
                                                          there; the next time event, or INFINITY */
} Continuous;

/* FMU state (FMI 2.0.4 section 2.1.8, FMI 3.0 section 2.2.7.4) of a component whose State
 * points to memory of its own (MODEL_WITH(State, .heap = &hooks)): the shells copy the
 * State itself, and these the memory it points to. load() is given the State as saved,
 * its pointers stale, after model_release(): 0, or -1 with the reason in in->msg. */
typedef struct {
    size_t (*size)(const Instance *in);
    void (*save)(const Instance *in, unsigned char *out);
    int (*load)(Instance *in, const unsigned char *bytes, size_t n);
} HeapState;

/* what the shells know of the component: its model description in brief */
typedef struct {
    const char *name, *guid;  /* modelName, the GUID (FMI 2.0) or instantiation token (FMI 3.0) */
    int nv;                   /* value references 0 .. nv - 1 */
    const char *vtype;        /* 'R' Real, 'I' Integer, '-' none, by value reference */
    const double *start_r;
    const int *start_i;
    size_t state_size;
    const Continuous *me;     /* NULL: co-simulation only */
    const HeapState *heap;    /* NULL: the State is all there is */
} ModelInfo;

extern INTERNAL const ModelInfo MODEL_INFO;

/* the component's hooks: 0, or -1 with the reason in in->msg */
INTERNAL int model_setup(Instance *in);                     /* parameters are set: build the model */
INTERNAL int model_before_first_step(Instance *in);         /* inputs set after initialization */
INTERNAL int model_step(Instance *in, double t, double H);  /* one communication step */
INTERNAL void model_release(Instance *in);                  /* free what setup allocated */

/* the end of a component file: its ModelInfo, with the optional hooks by name
 * (MODEL_WITH(State, .me = &CONTINUOUS)) */
#define MODEL_WITH(StateType, ...) \
    INTERNAL const ModelInfo MODEL_INFO = {MODEL_NAME, GUID, NV, VTYPE, START_R, START_I, sizeof(StateType), __VA_ARGS__}
#define MODEL(StateType) MODEL_WITH(StateType, .me = NULL)
/* ... of a component that also offers model exchange, with its Continuous hooks */
#define MODEL_ME(StateType, hooks) MODEL_WITH(StateType, .me = &(hooks))

/* the component's State of an instance */
#define STATE(in) ((State *)(in)->state)

/* the value of variable `name` (a vector's first element): R(in, eta)[0] is eta[1] */
#define R(in, name) ((in)->r + V_##name)
#define I(in, name) ((in)->i[V_##name])

/* a hook's failure: the reason into in->msg, then -1 */
#define FAIL(in, ...) (snprintf((in)->msg, sizeof (in)->msg, __VA_ARGS__), -1)

/* "input eta[2] = nan is not finite" (slavebase.check_finite) */
static inline int check_input(Instance *in, const char *name, const double *v, int n)
{
    int k = first_not_finite(v, (size_t)n);
    if (k < 0)
        return 0;
    char x[32];
    py_float(x, sizeof x, v[k]);
    return FAIL(in, "input %s[%d] = %s is not finite", name, k + 1, x);
}

#endif
