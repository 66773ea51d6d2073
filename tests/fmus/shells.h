/* What the three shells of the test FMUs share (fmi1_shell.c, fmi2_shell.c, fmi3_shell.c).
 *
 * What a master did with an instance's life, for the tests of its shutdown (a Simulink FMU
 * writes its To File data at terminate; an instance never freed is leaked): with the
 * environment variable TEST_FMU_TRACE naming a file, each shell appends a line
 * "<instance name> <call>" there at instantiation, initialization (with its times),
 * termination, reset and freeing. Read from the environment at each call: no global state. */
#ifndef TESTS_FMUS_SHELLS_H
#define TESTS_FMUS_SHELLS_H
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static void trace(const char *name, const char *call) {
    const char *path = getenv("TEST_FMU_TRACE");
    FILE *f = path ? fopen(path, "a") : NULL;
    if (f) {
        fprintf(f, "%s %s\n", name, call);
        fclose(f);
    }
}

/* initialization's line: from its start time, to its stop time if the master gave one
 * (inline: FMI 1.0 model exchange initializes otherwise) */
static inline void trace_start(const char *name, double start, int stop_defined, double stop) {
    char text[96];
    if (stop_defined)
        snprintf(text, sizeof text, "initialize from %.17g to %.17g", start, stop);
    else
        snprintf(text, sizeof text, "initialize from %.17g", start);
    trace(name, text);
}

/* a step from the time the FMU is at, as the Reference FMUs check: 1, or 0 and why in text
 * (inline: a model-exchange-only FMI 1.0 shell has no step to check) */
static inline int at_time(double t, double fmu_time, char *text, size_t n) {
    if (fabs(t - fmu_time) <= 1e-9 * (1.0 + fabs(t)))
        return 1;
    snprintf(text, n, "currentCommunicationPoint = %.17g, but the FMU is at t = %.17g", t, fmu_time);
    return 0;
}
#endif
