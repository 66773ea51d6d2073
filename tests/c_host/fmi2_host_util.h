/* What the small FMI 2.0 hosts of this folder share: the FMI types they need, a logger that
 * prints to stderr, a one-line failure, and dlsym with a missing symbol named. A host
 * defines HOST_NAME (its program name) before including this. */
#ifndef FMI2_HOST_UTIL_H
#define FMI2_HOST_UTIL_H

#include <dlfcn.h>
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

static void logger(void *env, const char *name, int status, const char *category, const char *message, ...)
{
    va_list ap;
    (void)env, (void)category;
    fprintf(stderr, "[%s %d] ", name, status);
    va_start(ap, message);
    vfprintf(stderr, message, ap);
    va_end(ap);
    fputc('\n', stderr);
}

static int fail(const char *what)
{
    fprintf(stderr, HOST_NAME ": %s\n", what);
    return 1;
}

/* the symbol, or NULL with *missing set and the name printed */
static void *sym(void *lib, const char *name, int *missing)
{
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, HOST_NAME ": no %s\n", name);
        *missing = 1;
    }
    return f;
}

/* binaries/linux64/<id>.so of an unpacked FMU, or NULL (printed) */
static void *open_binary(const char *dir, const char *id)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", dir, id);
    void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib)
        fail(dlerror());
    return lib;
}

#endif
