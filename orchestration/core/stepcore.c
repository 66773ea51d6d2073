/* The master's step loop in C for the usual execution (orchestration/core): every exchanged,
 * tabled and recorded variable a Float64 (FMI 2.0 Real, FMI 3.0 Float64), no algebraic
 * loop. The same calls in the same order as GaussSeidel._plain_step (step multiples, a
 * sampled component stepped in the first pass, a feedthrough one's outputs read again
 * there; Jacobi.step: all due take their inputs, none steps in the first pass, then all
 * due step) and TimeSeries.step_complete, so the same bits. Python builds the plan (function pointers, instances, buffers), calls
 * core_run(plan, k0, k1) for a block of macro steps and does everything else.
 *
 * A call that does not return OK or warning ends the block at once: the plan says which
 * (component, call, status) and Python, which knows FMI's rules for each status, takes
 * over from there. No global state: a plan is all it reads. */
#include <stddef.h>
#include <string.h>

typedef int (*get2_t)(void *, const unsigned *, size_t, double *);
typedef int (*set2_t)(void *, const unsigned *, size_t, const double *);
typedef int (*get3_t)(void *, const unsigned *, size_t, double *, size_t);
typedef int (*set3_t)(void *, const unsigned *, size_t, const double *, size_t);
typedef int (*step2_t)(void *, double, double, int);
typedef int (*step3_t)(void *, double, double, int, int *, int *, int *, double *);

typedef struct {  /* one FMI call's worth of Float64 variables, into or out of values[0..n) */
    void *get, *set;
    const unsigned *vr;
    size_t nvr;
    double *values;
    size_t n;
    size_t at;  /* where they go in the component's row */
} Port;

typedef struct {  /* dst[di[j]] = src[si[j]], or src[si[j]] * f[j] + o[j] */
    const double *src;
    double *dst;
    const long *si, *di;
    const double *f, *o;  /* NULL: a plain copy */
    size_t n;
} Link;

typedef struct {  /* dst[di[j]] = table[k][col[j]]: an input file's (or changes') values of tick k */
    double *dst;
    const long *di, *col;
    size_t n;
} TableLink;

typedef struct {
    void *instance;
    void *do_step;
    long multiple;       /* steps at the ticks k with k % multiple == 0, by multiple macro steps */
    int fmi3, sampled;
    int feedthrough;     /* its outputs read again once its inputs are set (Gauss-Seidel) */
    int row_is_buffer;  /* its row is its one output port's buffer */
    Port *outputs, *inputs;
    size_t n_outputs, n_inputs;
    Link *links;
    size_t n_links;
    const double *table;  /* the input table, a row per tick (NULL: none) */
    size_t table_columns;
    TableLink *table_links;
    size_t n_table_links;
    double *row;
} Component;

typedef struct {  /* TimeSeries: data[k][col[j]] = src[idx[j]] */
    const double *src;
    const long *idx, *col;
    size_t n;
} Record;

typedef struct {
    double start, step;
    Component *first;   /* every component in the order: inputs, and a sampled one steps */
    size_t n_first;
    Component **then;   /* the others, from t_k once all have their inputs */
    size_t n_then;
    Record *record;
    size_t n_record;
    double *time, *data;
    size_t n_columns;
    /* set by core_run when a call failed: */
    long failed_component;  /* index into first */
    int failed_call;        /* 1 get, 2 set, 3 doStep */
    int failed_status;
    int terminate;          /* FMI 3.0: 1 terminateSimulation, 2 earlyReturn, 3 both */
    double last_time;       /* FMI 3.0: lastSuccessfulTime */
} Plan;

enum { CALL_GET = 1, CALL_SET = 2, CALL_STEP = 3 };

static int get_outputs(const Component *c) {
    for (size_t i = 0; i < c->n_outputs; i++) {
        const Port *p = &c->outputs[i];
        int s = c->fmi3 ? ((get3_t)p->get)(c->instance, p->vr, p->nvr, p->values, p->n)
                        : ((get2_t)p->get)(c->instance, p->vr, p->nvr, p->values);
        if (s > 1)
            return s;
    }
    return 0;
}

static int set_inputs(const Component *c) {
    for (size_t i = 0; i < c->n_inputs; i++) {
        const Port *p = &c->inputs[i];
        int s = c->fmi3 ? ((set3_t)p->set)(c->instance, p->vr, p->nvr, p->values, p->n)
                        : ((set2_t)p->set)(c->instance, p->vr, p->nvr, p->values);
        if (s > 1)
            return s;
    }
    return 0;
}

/* Component.pull: the inputs of tick k from the sources' outputs, then from the table */
static void gather(const Component *c, long k) {
    for (size_t i = 0; i < c->n_links; i++) {
        const Link *l = &c->links[i];
        if (l->f)
            for (size_t j = 0; j < l->n; j++)
                l->dst[l->di[j]] = l->src[l->si[j]] * l->f[j] + l->o[j];
        else
            for (size_t j = 0; j < l->n; j++)
                l->dst[l->di[j]] = l->src[l->si[j]];
    }
    if (c->table) {
        const double *row = c->table + (size_t)k * c->table_columns;
        for (size_t i = 0; i < c->n_table_links; i++) {
            const TableLink *l = &c->table_links[i];
            for (size_t j = 0; j < l->n; j++)
                l->dst[l->di[j]] = row[l->col[j]];
        }
    }
}

static void to_row(const Component *c) {
    if (c->row_is_buffer)
        return;
    for (size_t i = 0; i < c->n_outputs; i++)
        memcpy(c->row + c->outputs[i].at, c->outputs[i].values, c->outputs[i].n * sizeof(double));
}

/* doStep(t, H): 0, or the status that ends the block (FMI 3.0's terminateSimulation and
 * earlyReturn are handed on as a status of 2 with plan->terminate: 1 terminate, 2 early
 * return, 3 both) */
static int do_step(Plan *plan, const Component *c, double t, double h) {
    if (!c->fmi3) {
        int s = ((step2_t)c->do_step)(c->instance, t, h, 1);
        return s > 1 ? s : 0;
    }
    int event = 0, terminate = 0, early = 0;
    double last = t + h;
    int s = ((step3_t)c->do_step)(c->instance, t, h, 1, &event, &terminate, &early, &last);
    if (s > 1)
        return s;
    if (terminate || early) {
        plan->terminate = (terminate ? 1 : 0) + (early ? 2 : 0);
        plan->last_time = last;
        return 2;
    }
    return 0;
}

static long fail(Plan *plan, long component, int call, int status, long k) {
    plan->failed_component = component;
    plan->failed_call = call;
    plan->failed_status = status;
    return -(k + 1);
}

/* Macro steps k0 .. k1-1, each recorded: returns k1, or -(k + 1) when a call of macro step
 * k failed (plan->failed_* say which; that step is not recorded) */
long core_run(Plan *plan, long k0, long k1) {
    const double h = plan->step;
    plan->failed_component = -1;
    plan->terminate = 0;
    for (long k = k0; k < k1; k++) {
        const double t = plan->start + (double)k * h;
        for (size_t i = 0; i < plan->n_first; i++) {  /* inputs in order; a sampled one steps at once */
            const Component *c = &plan->first[i];
            if (c->multiple != 1 && k % c->multiple)
                continue;
            gather(c, k);
            int s = set_inputs(c);
            if (s)
                return fail(plan, (long)i, CALL_SET, s, k);
            if (c->sampled) {
                if ((s = do_step(plan, c, t, (double)c->multiple * h)) != 0)
                    return fail(plan, (long)i, CALL_STEP, s, k);
                if ((s = get_outputs(c)) != 0)
                    return fail(plan, (long)i, CALL_GET, s, k);
                to_row(c);
            } else if (c->feedthrough && (s = get_outputs(c)) != 0) {
                return fail(plan, (long)i, CALL_GET, s, k);
            }
        }
        for (size_t i = 0; i < plan->n_then; i++) {  /* the others, from t_k */
            const Component *c = plan->then[i];
            if (c->multiple != 1 && k % c->multiple)
                continue;
            to_row(c);
            int s = do_step(plan, c, t, (double)c->multiple * h);
            if (s)
                return fail(plan, (long)(c - plan->first), CALL_STEP, s, k);
            if ((s = get_outputs(c)) != 0)
                return fail(plan, (long)(c - plan->first), CALL_GET, s, k);
        }
        for (size_t i = 0; i < plan->n_first; i++) {  /* between its steps a component holds its outputs */
            const Component *c = &plan->first[i];
            if (c->multiple != 1 && k % c->multiple)
                to_row(c);
        }
        double *row = plan->data + (size_t)k * plan->n_columns;
        for (size_t r = 0; r < plan->n_record; r++) {
            const Record *rec = &plan->record[r];
            for (size_t j = 0; j < rec->n; j++)
                row[rec->col[j]] = rec->src[rec->idx[j]];
        }
        plan->time[k] = t;
    }
    return k1;
}
