/* The master's step loop in C for the usual execution (orchestration/core): numeric variables
 * of any FMI 2.0 or 3.0 type exchanged, tabled and recorded (converted as numpy converts
 * them on the Python path), no algebraic loop. The same calls in the same order as GaussSeidel._plain_step (step multiples, a
 * sampled component stepped in the first pass, a feedthrough one's outputs read again
 * there; Jacobi.step: all due take their inputs, none steps in the first pass, then all
 * due step) and TimeSeries.step_complete, so the same bits. Python builds the plan (function pointers, instances, buffers), calls
 * core_run(plan, k0, k1) for a block of macro steps and does everything else.
 *
 * A call that does not return OK or warning ends the block at once: the plan says which
 * (component, call, status) and Python, which knows FMI's rules for each status, takes
 * over from there. No global state: a plan is all it reads. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* the get and set functions of every type: the same arguments, the values' pointer typed
 * by the FMI type (FMI 3.0 adds the number of values) */
typedef int (*get2_t)(void *, const unsigned *, size_t, void *);
typedef int (*set2_t)(void *, const unsigned *, size_t, const void *);
typedef int (*get3_t)(void *, const unsigned *, size_t, void *, size_t);
typedef int (*set3_t)(void *, const unsigned *, size_t, const void *, size_t);
typedef int (*step2_t)(void *, double, double, int);
typedef int (*step3_t)(void *, double, double, int, int *, int *, int *, double *);

/* how a buffer's values are stored (its numpy dtype on the Python side); FMI 2.0 Integer and
 * Boolean are int32, FMI 3.0 Boolean a one-byte bool */
enum { T_F64, T_F32, T_I8, T_U8, T_I16, T_U16, T_I32, T_U32, T_I64, T_U64, T_BOOL };

static double as_double(const void *a, int type, size_t i) {
    switch (type) {
    case T_F32: return ((const float *)a)[i];
    case T_I8: return ((const int8_t *)a)[i];
    case T_U8: return ((const uint8_t *)a)[i];
    case T_I16: return ((const int16_t *)a)[i];
    case T_U16: return ((const uint16_t *)a)[i];
    case T_I32: return ((const int32_t *)a)[i];
    case T_U32: return ((const uint32_t *)a)[i];
    case T_I64: return (double)((const int64_t *)a)[i];
    case T_U64: return (double)((const uint64_t *)a)[i];
    case T_BOOL: return ((const uint8_t *)a)[i] ? 1.0 : 0.0;
    default: return ((const double *)a)[i];
    }
}

/* numpy's cast of a float64 into the type (unsafe casting: truncation toward zero; a bool is
 * its value's truth) */
static void from_double(void *a, int type, size_t i, double v) {
    switch (type) {
    case T_F32: ((float *)a)[i] = (float)v; break;
    case T_I8: ((int8_t *)a)[i] = (int8_t)v; break;
    case T_U8: ((uint8_t *)a)[i] = (uint8_t)v; break;
    case T_I16: ((int16_t *)a)[i] = (int16_t)v; break;
    case T_U16: ((uint16_t *)a)[i] = (uint16_t)v; break;
    case T_I32: ((int32_t *)a)[i] = (int32_t)v; break;
    case T_U32: ((uint32_t *)a)[i] = (uint32_t)v; break;
    case T_I64: ((int64_t *)a)[i] = (int64_t)v; break;
    case T_U64: ((uint64_t *)a)[i] = (uint64_t)v; break;
    case T_BOOL: ((uint8_t *)a)[i] = v != 0.0; break;
    default: ((double *)a)[i] = v;
    }
}

static const size_t SIZE[] = {8, 4, 1, 1, 2, 2, 4, 4, 8, 8, 1};

/* dst[j] = src[i] between the types a connection allows (scenario types.connectable): the
 * same storage copied, else through a float64 (an integer or Float32 into a Float64, a
 * Boolean between FMI versions) */
static void copy_value(void *dst, int dt, size_t j, const void *src, int st, size_t i) {
    if (dt == st)
        memcpy((char *)dst + j * SIZE[dt], (const char *)src + i * SIZE[st], SIZE[dt]);
    else
        from_double(dst, dt, j, as_double(src, st, i));
}

typedef struct {  /* one FMI call's worth of variables of one type, into or out of values[0..n) */
    void *get, *set;
    const unsigned *vr;
    size_t nvr;
    void *values;
    int type;
    size_t n;
    size_t at;  /* where they go in the component's row */
} Port;

typedef struct {  /* dst[di[j]] = src[si[j]], or src[si[j]] * f[j] + o[j] (a Real destination) */
    const void *src;
    void *dst;
    int st, dt;
    const long *si, *di;
    const double *f, *o;  /* NULL: a plain copy */
    size_t n;
} Link;

typedef struct {  /* dst[di[j]] = table[k][col[j]]: an input file's (or changes') values of tick k */
    void *dst;
    int dt;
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

typedef struct {  /* TimeSeries: data[k][col[j]] = src[idx[j]] (a row, or an input port's values) */
    const void *src;
    int type;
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
                from_double(l->dst, l->dt, (size_t)l->di[j], as_double(l->src, l->st, (size_t)l->si[j]) * l->f[j] +
                            l->o[j]);
        else if (l->st == T_F64 && l->dt == T_F64)  /* the usual link: no conversion to choose per value */
            for (size_t j = 0; j < l->n; j++)
                ((double *)l->dst)[l->di[j]] = ((const double *)l->src)[l->si[j]];
        else
            for (size_t j = 0; j < l->n; j++)
                copy_value(l->dst, l->dt, (size_t)l->di[j], l->src, l->st, (size_t)l->si[j]);
    }
    if (c->table) {
        const double *row = c->table + (size_t)k * c->table_columns;
        for (size_t i = 0; i < c->n_table_links; i++) {
            const TableLink *l = &c->table_links[i];
            for (size_t j = 0; j < l->n; j++)
                from_double(l->dst, l->dt, (size_t)l->di[j], row[l->col[j]]);
        }
    }
}

static void to_row(const Component *c) {
    if (c->row_is_buffer)
        return;
    for (size_t i = 0; i < c->n_outputs; i++) {
        const Port *p = &c->outputs[i];
        if (p->type == T_F64)
            memcpy(c->row + p->at, p->values, p->n * sizeof(double));
        else
            for (size_t j = 0; j < p->n; j++)
                c->row[p->at + j] = as_double(p->values, p->type, j);
    }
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
            if (rec->type == T_F64)
                for (size_t j = 0; j < rec->n; j++)
                    row[rec->col[j]] = ((const double *)rec->src)[rec->idx[j]];
            else
                for (size_t j = 0; j < rec->n; j++)
                    row[rec->col[j]] = as_double(rec->src, rec->type, (size_t)rec->idx[j]);
        }
        plan->time[k] = t;
    }
    return k1;
}
