/* A component that takes a set wall time for each step, as a slow FMU would: fmi2DoStep
 * waits `busy` seconds of the wall clock (a busy wait: no sleep for the scheduler to end
 * early or late). Real: 0 y = t (output), 1 busy (parameter, seconds). */
#define _POSIX_C_SOURCE 199309L
#define NR 2
#define NI 0
#define NB 0
#define NS 0
#define NX 0
#define NZ 0
#include <time.h>
#include "fmi2_shell.c"

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void model_start(Instance *m) { m->r[0] = 0.0, m->r[1] = 0.0; }
static fmi2Status model_initialize(Instance *m) { m->r[0] = m->time; return fmi2OK; }
static void model_update(Instance *m) { (void)m; }
static void model_indicators(const Instance *m, double *z) { (void)m, (void)z; }
static void model_event(Instance *m) { (void)m; }
static fmi2Status model_step(Instance *m, double t, double h) {
    double until = wall() + m->r[1];
    while (wall() < until)
        ;
    m->r[0] = t + h;
    return fmi2OK;
}
