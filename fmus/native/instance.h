/* One instance of a native FMU: the values of its variables by value reference (the same
 * references as the pythonfmu twin's model description), the component's own state, and
 * what the FMI shell needs. A component file includes, in this order: its generated
 * <Id>_vars.h (NV, VTYPE, the start values, V_<name> the first value reference of each
 * variable), maths.h, its `typedef struct {...} State;`, this file, its hooks, and last
 * shell.h, which takes the FMI 2.0 shell (fmi2_shell.c) or, compiled with -DFMI3, the FMI
 * 3.0 one (fmi3_shell.c). No global state: everything lives here. */
#ifndef TDC_INSTANCE_H
#define TDC_INSTANCE_H

#include <stdio.h>

typedef enum { ST_INSTANTIATED, ST_INITIALIZATION, ST_RUNNING, ST_TERMINATED, ST_FAILED } Mode;

typedef struct {
    double r[NV];         /* Real variables, by value reference */
    int i[NV];            /* Integer variables, by value reference */
    State s;              /* the component's own state */
    Mode mode;
    int initialized, stepped;
    double start_time, time;
    void *env;                  /* the host's environment and logger, as its FMI version has them */
    void (*logger)(void);
    char name[256];
    char msg[1024];       /* the reason of a failing hook, as the twin words it */
} Instance;

/* the value of variable `name` (a vector's first element): R(in, eta)[0] is eta[1] */
#define R(in, name) ((in)->r + V_##name)
#define I(in, name) ((in)->i[V_##name])

/* a hook's failure: the reason into in->msg, then -1 */
#define FAIL(in, ...) (snprintf((in)->msg, sizeof (in)->msg, __VA_ARGS__), -1)

/* the component's hooks: 0, or -1 with the reason in in->msg */
static int setup(Instance *in);                        /* parameters are set: build the model */
static int before_first_step(Instance *in);            /* inputs set after initialization */
static int step(Instance *in, double t, double H);     /* one communication step */
static void release(Instance *in);                     /* free what setup allocated */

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
