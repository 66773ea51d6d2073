/* A C host of FMU state (FMI 2.0.4 section 2.1.8) for one co-simulation FMU: it steps the
 * FMU N times on inputs sin(k + vr), takes its state with fmi2GetFMUstate, serializes it,
 * steps M more times, then frees the instance and continues from the serialized state in a
 * fresh instance (fmi2DeSerializeFMUstate, fmi2SetFMUstate) over the same M steps. It
 * prints the outputs of the last of the M steps from both, %.17g, one line each, and exits
 * 1 unless every step's outputs agree bit for bit. Built with -fsanitize=address,undefined
 * it shows the state functions' memory use.
 *
 *   fmi2_state_host UNZIPDIR MODEL_IDENTIFIER GUID H N M IN_VRS OUT_VRS [VR=VALUE ...]
 *
 * IN_VRS and OUT_VRS: value references of Real inputs and outputs, comma-separated ("-": none);
 * VR=VALUE: Integer parameters set in initialization.
 * Build: gcc -std=c99 -O1 -o fmi2_state_host fmi2_state_host.c -ldl
 */
#define HOST_NAME "fmi2_state_host"
#include <math.h>
#include "fmi2_host_util.h"

typedef void *fmi2FMUstate;

typedef struct {
    void *lib;
    fmi2Component (*instantiate)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, int, int);
    void (*free_instance)(fmi2Component);
    int (*setup)(fmi2Component, int, double, double, int, double);
    int (*enter_init)(fmi2Component), (*exit_init)(fmi2Component);
    int (*set_real)(fmi2Component, const fmi2ValueReference *, size_t, const double *);
    int (*get_real)(fmi2Component, const fmi2ValueReference *, size_t, double *);
    int (*set_integer)(fmi2Component, const fmi2ValueReference *, size_t, const int *);
    int (*do_step)(fmi2Component, double, double, int);
    int (*get_state)(fmi2Component, fmi2FMUstate *);
    int (*set_state)(fmi2Component, fmi2FMUstate);
    int (*free_state)(fmi2Component, fmi2FMUstate *);
    int (*state_size)(fmi2Component, fmi2FMUstate, size_t *);
    int (*serialize)(fmi2Component, fmi2FMUstate, char *, size_t);
    int (*deserialize)(fmi2Component, const char *, size_t, fmi2FMUstate *);
} Fmu;

typedef struct {
    fmi2ValueReference *vr;
    size_t n;
} Refs;

static int load(Fmu *f, const char *dir, const char *id)
{
    int missing = 0;
    f->lib = open_binary(dir, id);
    if (!f->lib)
        return 1;
    /* function pointers from dlsym: POSIX allows this conversion */
    *(void **)&f->instantiate = sym(f->lib, "fmi2Instantiate", &missing);
    *(void **)&f->free_instance = sym(f->lib, "fmi2FreeInstance", &missing);
    *(void **)&f->setup = sym(f->lib, "fmi2SetupExperiment", &missing);
    *(void **)&f->enter_init = sym(f->lib, "fmi2EnterInitializationMode", &missing);
    *(void **)&f->exit_init = sym(f->lib, "fmi2ExitInitializationMode", &missing);
    *(void **)&f->set_real = sym(f->lib, "fmi2SetReal", &missing);
    *(void **)&f->get_real = sym(f->lib, "fmi2GetReal", &missing);
    *(void **)&f->set_integer = sym(f->lib, "fmi2SetInteger", &missing);
    *(void **)&f->do_step = sym(f->lib, "fmi2DoStep", &missing);
    *(void **)&f->get_state = sym(f->lib, "fmi2GetFMUstate", &missing);
    *(void **)&f->set_state = sym(f->lib, "fmi2SetFMUstate", &missing);
    *(void **)&f->free_state = sym(f->lib, "fmi2FreeFMUstate", &missing);
    *(void **)&f->state_size = sym(f->lib, "fmi2SerializedFMUstateSize", &missing);
    *(void **)&f->serialize = sym(f->lib, "fmi2SerializeFMUstate", &missing);
    *(void **)&f->deserialize = sym(f->lib, "fmi2DeSerializeFMUstate", &missing);
    return missing;
}

static Refs refs(const char *list)
{
    Refs r = {NULL, 0};
    if (strcmp(list, "-") == 0)
        return r;
    r.vr = calloc(strlen(list) + 1, sizeof *r.vr);
    for (const char *p = list; r.vr && *p;) {
        char *end;
        unsigned long v = strtoul(p, &end, 10);
        if (end == p)
            break;  /* not a number: the list ends here */
        r.vr[r.n++] = (fmi2ValueReference)v;
        p = *end == ',' ? end + 1 : end;
    }
    return r;
}

/* steps k0 .. k0 + n - 1 on inputs sin(k + vr); the outputs of each into out[n][outs.n] */
static int steps(Fmu *f, fmi2Component c, long k0, long n, double H, Refs ins, Refs outs, double *out)
{
    double u[256];
    if (ins.n > 256)
        return fail("more than 256 inputs");
    for (long k = k0; k < k0 + n; k++) {
        for (size_t j = 0; j < ins.n; j++)
            u[j] = sin((double)k + (double)ins.vr[j]);
        if ((ins.n && f->set_real(c, ins.vr, ins.n, u)) || f->do_step(c, (double)k * H, H, 1))
            return fail("a step failed");
        if (f->get_real(c, outs.vr, outs.n, out + (size_t)(k - k0) * outs.n))
            return fail("fmi2GetReal failed");
    }
    return 0;
}

int main(int argc, char **argv)
{
    Fmu f;
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    char location[4200];
    if (argc < 9)
        return fail("usage: fmi2_state_host UNZIPDIR MODEL_IDENTIFIER GUID H N M IN_VRS OUT_VRS [VR=VALUE ...]");
    memset(&f, 0, sizeof f);
    if (load(&f, argv[1], argv[2]))
        return 1;
    double H = atof(argv[4]);
    long N = atol(argv[5]), M = atol(argv[6]);
    Refs ins = refs(argv[7]), outs = refs(argv[8]);
    if (!outs.n || M < 1)
        return fail("no outputs, or M < 1");
    double *first = calloc((size_t)M * outs.n, sizeof *first), *again = calloc((size_t)M * outs.n, sizeof *again);
    if (!first || !again)
        return fail("out of memory");
    snprintf(location, sizeof location, "file://%s/resources", argv[1]);
    fmi2Component c = f.instantiate("first", 1 /* fmi2CoSimulation */, argv[3], location, &cb, 0, 0);
    if (!c || f.setup(c, 0, 0.0, 0.0, 0, 0.0) || f.enter_init(c))
        return fail("instantiation failed");
    for (int k = 9; k < argc; k++) {
        fmi2ValueReference vr = (fmi2ValueReference)strtoul(argv[k], NULL, 10);
        const char *eq = strchr(argv[k], '=');
        int v = eq ? atoi(eq + 1) : 0;
        if (!eq || f.set_integer(c, &vr, 1, &v))
            return fail("a VR=VALUE argument was refused");
    }
    if (f.exit_init(c))
        return fail("initialization failed");
    double *scratch = calloc((size_t)(N > 0 ? N : 1) * outs.n, sizeof *scratch);
    fmi2FMUstate s = NULL, t = NULL;
    size_t size = 0;
    if (!scratch || steps(&f, c, 0, N, H, ins, outs, scratch) || f.get_state(c, &s) || f.state_size(c, s, &size))
        return fail("taking the state failed");
    char *bytes = malloc(size);
    if (!bytes || f.serialize(c, s, bytes, size) || f.free_state(c, &s) || s)
        return fail("serializing the state failed");
    if (steps(&f, c, N, M, H, ins, outs, first))
        return 1;
    f.free_instance(c);
    c = f.instantiate("fresh", 1, argv[3], location, &cb, 0, 0);
    if (!c || f.deserialize(c, bytes, size, &t) || f.set_state(c, t) || f.free_state(c, &t))
        return fail("restoring the serialized state in a fresh instance failed");
    if (steps(&f, c, N, M, H, ins, outs, again))
        return 1;
    int same = memcmp(first, again, (size_t)M * outs.n * sizeof *first) == 0;
    for (int run = 0; run < 2; run++)
        for (size_t j = 0; j < outs.n; j++)
            printf("%.17g%s", (run ? again : first)[(size_t)(M - 1) * outs.n + j], j + 1 < outs.n ? " " : "\n");
    f.free_instance(c);
    dlclose(f.lib);
    free(first), free(again), free(scratch), free(bytes), free(ins.vr), free(outs.vr);
    return same ? 0 : 1;
}
