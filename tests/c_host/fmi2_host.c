/* A minimal FMI 2.0 co-simulation host in C, the way Modelica and Simulink tools load
 * FMUs: dlopen the binary, call the fmi2 functions. It reads a plan from a text file:
 *
 *   load NAME UNZIPDIR MODEL_IDENTIFIER GUID
 *   real NAME VR VALUE          (parameter or start value, set before exitInitializationMode)
 *   integer NAME VR VALUE
 *   connect SRC VR DST VR
 *   order NAME ...              (Gauss-Seidel execution order)
 *   step H N
 *   print NAME VR ...           (after the run: the values, %.17g, one line)
 *
 * and steps the system as the project's master does: exit initialization for all, read
 * every output, one propagation pass in order, then in every step, in order: set the
 * component's inputs from the latest outputs, doStep, read its outputs.
 * Build: gcc -O1 -o fmi2_host fmi2_host.c -ldl
 * Run:   LD_PRELOAD=/path/to/libpython3.X.so.1.0 ./fmi2_host plan.txt   (pythonfmu FMUs)
 *        ./fmi2_host plan.txt                                           (native FMUs)
 * Windows: x86_64-w64-mingw32-gcc -O1 -o fmi2_host.exe fmi2_host.c; it loads
 * binaries/win64/<id>.dll, and a path of the plan that starts with / is taken on drive Z:
 * (wine's view of the Unix file system).
 */
#include <stdio.h>
#ifdef _WIN32
#include <windows.h>
static void *lib_open(const char *path) {
    char win[2056];
    snprintf(win, sizeof win, "%s%s", path[0] == '/' ? "Z:" : "", path);
    return (void *)LoadLibraryA(win);
}
static void *lib_sym(void *lib, const char *s) { return (void *)GetProcAddress((HMODULE)lib, s); }
static void lib_close(void *lib) { FreeLibrary((HMODULE)lib); }
static const char *lib_error(void) { return "LoadLibrary or GetProcAddress failed"; }
#define BINARY "%s/binaries/win64/%s.dll"
#else
#include <dlfcn.h>
static void *lib_open(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *lib_sym(void *lib, const char *s) { return dlsym(lib, s); }
static void lib_close(void *lib) { dlclose(lib); }
static const char *lib_error(void) { return dlerror(); }
#define BINARY "%s/binaries/linux64/%s.so"
#endif
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, int);
    void *componentEnvironment;
} fmi2CallbackFunctions;

typedef fmi2Component (*Instantiate)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, int, int);
typedef int (*Setup)(fmi2Component, int, double, double, int, double);
typedef int (*Mode)(fmi2Component);
typedef int (*SetReal)(fmi2Component, const fmi2ValueReference *, size_t, const double *);
typedef int (*GetReal)(fmi2Component, const fmi2ValueReference *, size_t, double *);
typedef int (*SetInteger)(fmi2Component, const fmi2ValueReference *, size_t, const int *);
typedef int (*DoStep)(fmi2Component, double, double, int);
typedef void (*Free)(fmi2Component);

#define MAX 16
#define MAXC 256
typedef struct {
    char name[64];
    void *lib;
    fmi2Component c;
    Instantiate instantiate; Setup setup; Mode enter, exit, terminate; Free free_instance;
    SetReal set_real; GetReal get_real; SetInteger set_integer; DoStep do_step;
} Fmu;
typedef struct { int src, dst; fmi2ValueReference svr, dvr; double value; } Connection;

static Fmu fmus[MAX];
static int n_fmus = 0;
static Connection conns[MAXC];
static int n_conns = 0;

static void logger(void *env, const char *inst, int status, const char *cat, const char *msg, ...) {
    va_list ap;
    va_start(ap, msg);
    fprintf(stderr, "[%s] status %d: ", inst, status);
    vfprintf(stderr, msg, ap);
    fprintf(stderr, "\n");
    va_end(ap);
}

static void die(const char *what, const char *name) {
    fprintf(stderr, "fmi2_host: %s (%s)\n", what, name);
    exit(2);
}

static int find(const char *name) {
    for (int i = 0; i < n_fmus; i++)
        if (!strcmp(fmus[i].name, name)) return i;
    die("unknown component", name);
    return -1;
}

static void *sym(Fmu *f, const char *s) {
    void *p = lib_sym(f->lib, s);
    if (!p) die(lib_error(), s);
    return p;
}

static void check(int status, const char *call, const char *name) {
    if (status > 1) { fprintf(stderr, "fmi2_host: %s returned %d for %s\n", call, status, name); exit(1); }
}

static void read_outputs(int i) { /* every connection leaving component i */
    for (int k = 0; k < n_conns; k++)
        if (conns[k].src == i) check(fmus[i].get_real(fmus[i].c, &conns[k].svr, 1, &conns[k].value), "fmi2GetReal", fmus[i].name);
}

static void write_inputs(int i) { /* every connection arriving at component i */
    for (int k = 0; k < n_conns; k++)
        if (conns[k].dst == i) check(fmus[i].set_real(fmus[i].c, &conns[k].dvr, 1, &conns[k].value), "fmi2SetReal", fmus[i].name);
}

int main(int argc, char **argv) {
    if (argc != 2) { fprintf(stderr, "usage: fmi2_host plan.txt\n"); return 2; }
    FILE *plan = fopen(argv[1], "r");
    if (!plan) die("cannot open the plan", argv[1]);
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    int order[MAX], n_order = 0;
    double H = 0.0; long n_steps = 0;
    char line[4096], printline[4096] = "";
    while (fgets(line, sizeof line, plan)) {
        char cmd[32], a[1024], b[1024], c[512], d[512];
        if (sscanf(line, "%31s", cmd) != 1) continue;
        if (!strcmp(cmd, "load") && sscanf(line, "%*s %63s %1023s %511s %511s", a, b, c, d) == 4) {
            Fmu *f = &fmus[n_fmus++];
            strcpy(f->name, a);
            char path[2048], resources[2048];
            snprintf(path, sizeof path, BINARY, b, c);
            snprintf(resources, sizeof resources, "file://%s/resources", b);
            f->lib = lib_open(path);
            if (!f->lib) die(lib_error(), path);
            f->instantiate = (Instantiate)sym(f, "fmi2Instantiate");
            f->setup = (Setup)sym(f, "fmi2SetupExperiment");
            f->enter = (Mode)sym(f, "fmi2EnterInitializationMode");
            f->exit = (Mode)sym(f, "fmi2ExitInitializationMode");
            f->terminate = (Mode)sym(f, "fmi2Terminate");
            f->free_instance = (Free)sym(f, "fmi2FreeInstance");
            f->set_real = (SetReal)sym(f, "fmi2SetReal");
            f->get_real = (GetReal)sym(f, "fmi2GetReal");
            f->set_integer = (SetInteger)sym(f, "fmi2SetInteger");
            f->do_step = (DoStep)sym(f, "fmi2DoStep");
            f->c = f->instantiate(a, 1 /* fmi2CoSimulation */, d, resources, &cb, 0, 1);
            if (!f->c) die("fmi2Instantiate failed", a);
            check(f->setup(f->c, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment", a);
            check(f->enter(f->c), "fmi2EnterInitializationMode", a);
        } else if (!strcmp(cmd, "real")) {
            unsigned vr; double v;
            sscanf(line, "%*s %63s %u %lf", a, &vr, &v);
            Fmu *f = &fmus[find(a)];
            check(f->set_real(f->c, &vr, 1, &v), "fmi2SetReal", a);
        } else if (!strcmp(cmd, "integer")) {
            unsigned vr; int v;
            sscanf(line, "%*s %63s %u %d", a, &vr, &v);
            Fmu *f = &fmus[find(a)];
            check(f->set_integer(f->c, &vr, 1, &v), "fmi2SetInteger", a);
        } else if (!strcmp(cmd, "connect")) {
            Connection *k = &conns[n_conns++];
            sscanf(line, "%*s %63s %u %511s %u", a, &k->svr, c, &k->dvr);
            k->src = find(a); k->dst = find(c);
        } else if (!strcmp(cmd, "order")) {
            char *tok = strtok(line + strlen("order"), " \t\n");
            for (; tok; tok = strtok(NULL, " \t\n")) order[n_order++] = find(tok);
        } else if (!strcmp(cmd, "step")) {
            sscanf(line, "%*s %lf %ld", &H, &n_steps);
        } else if (!strcmp(cmd, "print")) {
            strcpy(printline, line);
        }
    }
    fclose(plan);
    for (int i = 0; i < n_fmus; i++) check(fmus[i].exit(fmus[i].c), "fmi2ExitInitializationMode", fmus[i].name);
    for (int i = 0; i < n_fmus; i++) read_outputs(i);
    for (int j = 0; j < n_order; j++) { write_inputs(order[j]); read_outputs(order[j]); }
    for (long k = 0; k < n_steps; k++) {
        double t = k * H;  /* integer ticks, as the project's master */
        for (int j = 0; j < n_order; j++) {
            int i = order[j];
            write_inputs(i);
            check(fmus[i].do_step(fmus[i].c, t, H, 1), "fmi2DoStep", fmus[i].name);
            read_outputs(i);
        }
    }
    if (printline[0]) {  /* print NAME VR ... */
        char *tok = strtok(printline + strlen("print"), " \t\n");
        Fmu *f = &fmus[find(tok)];
        for (tok = strtok(NULL, " \t\n"); tok; tok = strtok(NULL, " \t\n")) {
            fmi2ValueReference vr = (fmi2ValueReference)strtoul(tok, NULL, 10);
            double v;
            check(f->get_real(f->c, &vr, 1, &v), "fmi2GetReal", f->name);
            printf("%.17g ", v);
        }
        printf("\n");
    }
    for (int i = 0; i < n_fmus; i++) {
        check(fmus[i].terminate(fmus[i].c), "fmi2Terminate", fmus[i].name);
        fmus[i].free_instance(fmus[i].c);
    }
    for (int i = n_fmus - 1; i >= 0; i--) lib_close(fmus[i].lib);
    return 0;
}
