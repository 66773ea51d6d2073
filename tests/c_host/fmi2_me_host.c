/* A minimal FMI 2.0 model-exchange host in C: dlopen the binary, set the inputs, go
 * through initialization and Event Mode into Continuous-Time Mode (FMI 2.0.4 section
 * 3.2.3), and integrate the FMU's states with the classical RK4 at a fixed step, the
 * textbook way a tool's own fixed-step solver does: fmi2SetTime, fmi2SetContinuousStates,
 * fmi2GetDerivatives per stage, fmi2CompletedIntegratorStep per step. For an FMU without
 * events (it fails otherwise). Prints the states after the run, %.17g, one line.
 *
 *   fmi2_me_host UNZIPDIR MODEL_IDENTIFIER GUID NX H N [VR!VALUE ...] [VR=VALUE ...]
 *
 * VR=VALUE is set before initialization; VR!VALUE is a set the FMU must refuse (it logs
 * why), after which the host resets the instance: give those first.
 *
 * Build: gcc -std=c99 -O1 -o fmi2_me_host fmi2_me_host.c -ldl
 */
#define HOST_NAME "fmi2_me_host"
#include "fmi2_host_util.h"

typedef struct {
    int newDiscreteStatesNeeded, terminateSimulation, nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged, nextEventTimeDefined;
    double nextEventTime;
} fmi2EventInfo;

typedef struct {
    void *lib;
    fmi2Component c;
    fmi2Component (*instantiate)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, int, int);
    void (*free_instance)(fmi2Component);
    int (*setup)(fmi2Component, int, double, double, int, double);
    int (*enter_init)(fmi2Component), (*exit_init)(fmi2Component), (*terminate)(fmi2Component);
    int (*reset)(fmi2Component);
    int (*enter_ct)(fmi2Component);
    int (*set_real)(fmi2Component, const fmi2ValueReference *, size_t, const double *);
    int (*new_discrete_states)(fmi2Component, fmi2EventInfo *);
    int (*set_time)(fmi2Component, double);
    int (*set_x)(fmi2Component, const double *, size_t);
    int (*get_x)(fmi2Component, double *, size_t);
    int (*get_dx)(fmi2Component, double *, size_t);
    int (*completed)(fmi2Component, int, int *, int *);
} Fmu;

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
    *(void **)&f->terminate = sym(f->lib, "fmi2Terminate", &missing);
    *(void **)&f->reset = sym(f->lib, "fmi2Reset", &missing);
    *(void **)&f->enter_ct = sym(f->lib, "fmi2EnterContinuousTimeMode", &missing);
    *(void **)&f->set_real = sym(f->lib, "fmi2SetReal", &missing);
    *(void **)&f->new_discrete_states = sym(f->lib, "fmi2NewDiscreteStates", &missing);
    *(void **)&f->set_time = sym(f->lib, "fmi2SetTime", &missing);
    *(void **)&f->set_x = sym(f->lib, "fmi2SetContinuousStates", &missing);
    *(void **)&f->get_x = sym(f->lib, "fmi2GetContinuousStates", &missing);
    *(void **)&f->get_dx = sym(f->lib, "fmi2GetDerivatives", &missing);
    *(void **)&f->completed = sym(f->lib, "fmi2CompletedIntegratorStep", &missing);
    return missing;
}

/* x' = f(t, x) of the FMU at (t, x) into dx */
static int derivatives(Fmu *f, double t, const double *x, double *dx, size_t nx)
{
    return f->set_time(f->c, t) || f->set_x(f->c, x, nx) || f->get_dx(f->c, dx, nx);
}

/* one classical RK4 step; w holds 5 * nx doubles (each stage its own buffer of exactly nx,
 * so that an FMU writing past nx is caught by AddressSanitizer) */
static int rk4_step(Fmu *f, double t, double *x, double h, size_t nx, double *const w[5])
{
    double *k1 = w[0], *k2 = w[1], *k3 = w[2], *k4 = w[3], *y = w[4];
    size_t i;
    if (derivatives(f, t, x, k1, nx))
        return 1;
    for (i = 0; i < nx; i++) y[i] = x[i] + 0.5 * h * k1[i];
    if (derivatives(f, t + 0.5 * h, y, k2, nx))
        return 1;
    for (i = 0; i < nx; i++) y[i] = x[i] + 0.5 * h * k2[i];
    if (derivatives(f, t + 0.5 * h, y, k3, nx))
        return 1;
    for (i = 0; i < nx; i++) y[i] = x[i] + h * k3[i];
    if (derivatives(f, t + h, y, k4, nx))
        return 1;
    for (i = 0; i < nx; i++) x[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    return f->set_time(f->c, t + h) || f->set_x(f->c, x, nx);
}

int main(int argc, char **argv)
{
    Fmu f;
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2EventInfo info;
    double *x, *w[5], h, t = 0.0;
    size_t nx;
    long n, k;
    int enter_event = 0, stop = 0;
    char location[4200];
    if (argc < 7)
        return fail("usage: fmi2_me_host UNZIPDIR MODEL_IDENTIFIER GUID NX H N [VR!VALUE ...] [VR=VALUE ...]");
    memset(&f, 0, sizeof f);
    if (load(&f, argv[1], argv[2]))
        return 1;
    nx = (size_t)atol(argv[4]);
    h = atof(argv[5]);
    n = atol(argv[6]);
    if (nx < 1)
        return fail("NX must be at least 1");
    x = calloc(nx, sizeof *x);
    for (k = 0; k < 5; k++)
        w[k] = calloc(nx, sizeof *x);
    if (!x || !w[0] || !w[1] || !w[2] || !w[3] || !w[4])
        return fail("out of memory");
    snprintf(location, sizeof location, "file://%s/resources", argv[1]);
    f.c = f.instantiate("me", 0 /* fmi2ModelExchange */, argv[3], location, &cb, 0, 0);
    if (!f.c)
        return fail("fmi2Instantiate returned NULL");
    for (k = 7; k < argc; k++) {
        fmi2ValueReference vr = (fmi2ValueReference)strtoul(argv[k], NULL, 10);
        const char *eq = strchr(argv[k], '='), *no = strchr(argv[k], '!');
        double v = eq ? atof(eq + 1) : no ? atof(no + 1) : 0.0;
        if (no) {
            if (f.set_real(f.c, &vr, 1, &v) != 3 /* fmi2Error */)
                return fail("a VR!VALUE argument was not refused");
            if (f.reset(f.c))  /* out of the error state (FMI 2.0.4 section 2.1.6) */
                return fail("fmi2Reset failed");
        } else if (!eq || f.set_real(f.c, &vr, 1, &v))
            return fail("a VR=VALUE argument was refused");
    }
    if (f.setup(f.c, 0, 0.0, 0.0, 0, 0.0) || f.enter_init(f.c) || f.exit_init(f.c))
        return fail("initialization failed");
    memset(&info, 0, sizeof info);
    info.newDiscreteStatesNeeded = 1;
    while (info.newDiscreteStatesNeeded)  /* the event iteration of section 3.2.3 */
        if (f.new_discrete_states(f.c, &info) || info.terminateSimulation)
            return fail("fmi2NewDiscreteStates failed or asked to terminate");
    if (f.enter_ct(f.c) || f.get_x(f.c, x, nx))
        return fail("entering Continuous-Time Mode failed");
    for (k = 0; k < n; k++) {
        if (rk4_step(&f, t, x, h, nx, w))
            return fail("a derivative evaluation failed");
        t = (double)(k + 1) * h;
        if (f.completed(f.c, 1, &enter_event, &stop) || enter_event || stop)
            return fail("fmi2CompletedIntegratorStep failed or asked for an event");
    }
    for (size_t i = 0; i < nx; i++)
        printf("%.17g%s", x[i], i + 1 < nx ? " " : "\n");
    f.terminate(f.c);
    f.free_instance(f.c);
    dlclose(f.lib);
    for (k = 0; k < 5; k++)
        free(w[k]);
    free(x);
    return 0;
}
