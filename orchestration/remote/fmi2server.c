/* The FMU's side of a remote slave, in C: one FMI 2.0 co-simulation FMU whose binary the
 * master's process cannot load, above all a Windows DLL run under wine (wine.py). It
 * speaks the frames of wire.py on its standard input and output, and only the calls that
 * need no model description: the master (wine.py) reads the FMU's model description and
 * sends value references, so nothing here parses XML or JSON.
 *
 *   master -> server                                  server -> master
 *   NCALL   u8 method, its arguments (below)          DONE    "null"
 *   NDEFINE u16 port, u8 kind, u32 n, n x u32 vr      LOG     u8 status, JSON [category, message]
 *   STEP, SET_GET, BYE    as wire.py                  STEPPED, FAILED, READY   as wire.py
 *
 *   methods: LOAD (texts: library, model identifier), INSTANTIATE (texts: instance name,
 *   GUID, resource location), ENTER (f64 start, f64 stop or NaN), EXIT, SET (u8 kind,
 *   u32 n, n x u32 vr, the values), CLOSE (terminated and freed as the state allows).
 *   kinds: 0 Real (f64), 1 Integer (i32), 2 Boolean (i32, fmi2Boolean), 3 String (texts).
 *   A text is a u32 length and UTF-8 bytes. Numbers are little-endian, as on x86-64.
 *
 * The FMU may write to standard output: the server keeps its own copy of the stream and
 * points standard output at standard error before the library is loaded. No global state:
 * everything is in one Server. C99; compiled by wine.py with mingw-w64 for win64, and with
 * gcc for linux64 by the tests, which run the same protocol without wine. */
#ifndef _WIN32
#define _POSIX_C_SOURCE 200809L  /* dup, strnlen, dlopen under -std=c99 */
#endif
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2FunctionTypes.h"

#ifdef _WIN32
#include <fcntl.h>
#include <io.h>
#define WIN32_LEAN_AND_MEAN
#include <windows.h>
typedef HANDLE Stream;
#else
#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>
typedef int Stream;
#endif

enum { CALL_N = 6, DEFINE_N = 7, STEP = 3, SET_GET = 4, BYE = 5 };
enum { DONE = 10, LOG = 11, STEPPED = 12, FAILED = 13, READY = 14 };
enum { LOAD = 1, INSTANTIATE = 2, ENTER = 3, EXIT = 4, SET = 5, CLOSE = 6 };
enum { K_REAL = 0, K_INTEGER = 1, K_BOOLEAN = 2, K_STRING = 3 };
enum { NONE_STATE = 0, INSTANTIATED = 1, INITIALIZATION = 2, INITIALIZED = 3 };
#define MAX_FRAME (64u << 20)
#define MAX_TEXT (1u << 20)

typedef struct { unsigned char *data; size_t size, cap; } Bytes;
typedef struct { const unsigned char *p; size_t n, at; int bad; } Reader;

typedef struct {
    int kind;
    uint32_t n;
    fmi2ValueReference *vr;
    void *values;          /* n doubles or ints; for strings n fmi2String */
    char **texts;          /* strings: this server's copies */
} Port;

typedef struct {
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *free_instance;
    fmi2SetupExperimentTYPE *setup_experiment;
    fmi2EnterInitializationModeTYPE *enter_initialization;
    fmi2ExitInitializationModeTYPE *exit_initialization;
    fmi2TerminateTYPE *terminate;
    fmi2DoStepTYPE *do_step;
    fmi2GetBooleanStatusTYPE *get_boolean_status;
    fmi2GetRealStatusTYPE *get_real_status;
    fmi2GetRealTYPE *get_real;
    fmi2GetIntegerTYPE *get_integer;
    fmi2GetBooleanTYPE *get_boolean;
    fmi2GetStringTYPE *get_string;
    fmi2SetRealTYPE *set_real;
    fmi2SetIntegerTYPE *set_integer;
    fmi2SetBooleanTYPE *set_boolean;
    fmi2SetStringTYPE *set_string;
} Functions;

typedef struct {
    Stream in, out;
    Bytes frame, reply, log;
    void *library;
    Functions f;
    unsigned char callbacks[sizeof(fmi2CallbackFunctions)]; /* its members are const: filled once */
    fmi2Component c;
    int state, worst, errors_logged;
    double time;
    Port *ports;
    size_t nports;
    char failed_call[64], failed_message[1024];
    int failed_status;
} Server;

/* -- bytes in and out ------------------------------------------------------------------ */
static int put(Bytes *b, const void *data, size_t n) {
    if (b->size + n > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap < b->size + n) cap *= 2;
        unsigned char *grown = realloc(b->data, cap);
        if (!grown) return -1;
        b->data = grown;
        b->cap = cap;
    }
    if (n) memcpy(b->data + b->size, data, n);
    b->size += n;
    return 0;
}
static void put_u8(Bytes *b, unsigned v) { unsigned char x = (unsigned char)v; put(b, &x, 1); }
static void put_f64(Bytes *b, double v) { put(b, &v, 8); }
static void put_text(Bytes *b, const char *s) {
    uint32_t n = (uint32_t)strnlen(s ? s : "", MAX_TEXT);
    put(b, &n, 4);
    put(b, s ? s : "", n);
}
/* JSON string of ``s``: bytes above 0x7f as \u00XX (Latin-1), so the master always gets valid UTF-8 */
static void put_json_string(Bytes *b, const char *s) {
    put(b, "\"", 1);
    for (; s && *s; s++) {
        unsigned char ch = (unsigned char)*s;
        char esc[8];
        if (ch == '"' || ch == '\\') { esc[0] = '\\'; esc[1] = (char)ch; put(b, esc, 2); }
        else if (ch < 0x20 || ch > 0x7e) { snprintf(esc, sizeof esc, "\\u%04x", ch); put(b, esc, 6); }
        else put(b, &ch, 1);
    }
    put(b, "\"", 1);
}

static int read_all(Stream in, void *buf, size_t n) {
    unsigned char *p = buf;
    while (n) {
#ifdef _WIN32
        DWORD got = 0;
        if (!ReadFile(in, p, n > (1u << 30) ? (1u << 30) : (DWORD)n, &got, NULL) || got == 0) return -1;
#else
        ssize_t got = read(in, p, n);
        if (got <= 0) return -1;
#endif
        p += got;
        n -= (size_t)got;
    }
    return 0;
}
static int write_all(Stream out, const void *buf, size_t n) {
    const unsigned char *p = buf;
    while (n) {
#ifdef _WIN32
        DWORD done = 0;
        if (!WriteFile(out, p, n > (1u << 30) ? (1u << 30) : (DWORD)n, &done, NULL) || done == 0) return -1;
#else
        ssize_t done = write(out, p, n);
        if (done <= 0) return -1;
#endif
        p += done;
        n -= (size_t)done;
    }
    return 0;
}

/* A frame is begun with its op (a u32 length to fill in, then the op) and sent whole. */
static void begin(Bytes *b, unsigned op) { b->size = 0; put(b, "\0\0\0\0", 4); put_u8(b, op); }
static int send_frame(Server *s, Bytes *b) {
    uint32_t n = (uint32_t)(b->size - 4);
    memcpy(b->data, &n, 4);
    return write_all(s->out, b->data, b->size);
}

static uint8_t get_u8(Reader *r) {
    if (r->at + 1 > r->n) { r->bad = 1; return 0; }
    return r->p[r->at++];
}
static void get_raw(Reader *r, void *out, size_t n) {
    if (r->at + n > r->n) { r->bad = 1; memset(out, 0, n); return; }
    memcpy(out, r->p + r->at, n);
    r->at += n;
}
static uint16_t get_u16(Reader *r) { uint16_t v; get_raw(r, &v, 2); return v; }
static uint32_t get_u32(Reader *r) { uint32_t v; get_raw(r, &v, 4); return v; }
static double get_f64(Reader *r) { double v; get_raw(r, &v, 8); return v; }
static char *get_text(Reader *r) {   /* a copy, NUL-terminated; NULL when the message is short */
    uint32_t n = get_u32(r);
    if (r->bad || n > MAX_TEXT || r->at + n > r->n) { r->bad = 1; return NULL; }
    char *s = malloc((size_t)n + 1);
    if (!s) { r->bad = 1; return NULL; }
    memcpy(s, r->p + r->at, n);
    s[n] = '\0';
    r->at += n;
    return s;
}

/* -- failures: what FAILED will say --------------------------------------------------- */
static int failed(Server *s, const char *call, int status) {
    snprintf(s->failed_call, sizeof s->failed_call, "%s", call);
    s->failed_status = status;
    s->failed_message[0] = '\0';
    if (status > s->worst) s->worst = status;
    return -1;
}
static int refused(Server *s, const char *what) {
    snprintf(s->failed_message, sizeof s->failed_message, "%s", what);
    s->failed_call[0] = '\0';
    return -1;
}
static int checked(Server *s, const char *call, fmi2Status status) {
    return status > fmi2Warning ? failed(s, call, (int)status) : 0;
}
static void send_failed(Server *s) {
    Bytes *b = &s->reply;
    char number[64];
    begin(b, FAILED);
    if (s->failed_message[0]) {
        put(b, "{\"message\":", 11);
        put_json_string(b, s->failed_message);
    } else {
        put(b, "{\"call\":", 8);
        put_json_string(b, s->failed_call);
        snprintf(number, sizeof number, ",\"status\":%d,\"time\":", s->failed_status);
        put(b, number, strlen(number));
        if (isfinite(s->time)) snprintf(number, sizeof number, "%.17g", s->time);
        else snprintf(number, sizeof number, "null");
        put(b, number, strlen(number));
    }
    put(b, "}", 1);
    send_frame(s, b);
}

/* -- the FMU's callbacks ---------------------------------------------------------------- */
static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    Server *s = env;
    char text[4096];
    va_list args;
    (void)instance;
    va_start(args, message);
    vsnprintf(text, sizeof text, message ? message : "", args);
    va_end(args);
    if ((int)status >= fmi2Error) s->errors_logged++;
    begin(&s->log, LOG);
    put_u8(&s->log, (unsigned)status > 255 ? 255 : (unsigned)status);
    put(&s->log, "[", 1);
    put_json_string(&s->log, category ? category : "");
    put(&s->log, ",", 1);
    put_json_string(&s->log, text);
    put(&s->log, "]", 1);
    send_frame(s, &s->log);
}

/* -- the library -------------------------------------------------------------------------- */
typedef void (*Function)(void);

static Function symbol(Server *s, const char *name) {
#ifdef _WIN32
    return (Function)(void (*)(void))GetProcAddress((HMODULE)s->library, name);
#else
    void *p = dlsym(s->library, name);
    Function f;
    memcpy(&f, &p, sizeof f);   /* ISO C has no cast from void* to a function pointer */
    return f;
#endif
}

static int load(Server *s, Reader *r) {
    char *path = get_text(r), *model = get_text(r);
    int rc = 0;
    if (r->bad) { rc = refused(s, "a malformed LOAD"); goto done; }
    (void)model;
#ifdef _WIN32
    s->library = LoadLibraryExA(path, NULL, LOAD_WITH_ALTERED_SEARCH_PATH);
#else
    s->library = dlopen(path, RTLD_NOW | RTLD_LOCAL);
#endif
    if (!s->library) {
        char what[700];
        snprintf(what, sizeof what, "cannot load the library %s", path);
        rc = refused(s, what);
        goto done;
    }
    struct { const char *name; Function *to; } want[] = {
        {"fmi2Instantiate", (Function *)&s->f.instantiate}, {"fmi2FreeInstance", (Function *)&s->f.free_instance},
        {"fmi2SetupExperiment", (Function *)&s->f.setup_experiment},
        {"fmi2EnterInitializationMode", (Function *)&s->f.enter_initialization},
        {"fmi2ExitInitializationMode", (Function *)&s->f.exit_initialization},
        {"fmi2Terminate", (Function *)&s->f.terminate}, {"fmi2DoStep", (Function *)&s->f.do_step},
        {"fmi2GetBooleanStatus", (Function *)&s->f.get_boolean_status},
        {"fmi2GetRealStatus", (Function *)&s->f.get_real_status},
        {"fmi2GetReal", (Function *)&s->f.get_real}, {"fmi2GetInteger", (Function *)&s->f.get_integer},
        {"fmi2GetBoolean", (Function *)&s->f.get_boolean}, {"fmi2GetString", (Function *)&s->f.get_string},
        {"fmi2SetReal", (Function *)&s->f.set_real}, {"fmi2SetInteger", (Function *)&s->f.set_integer},
        {"fmi2SetBoolean", (Function *)&s->f.set_boolean}, {"fmi2SetString", (Function *)&s->f.set_string},
    };
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        *want[i].to = symbol(s, want[i].name);
        if (!*want[i].to) {
            char what[200];
            snprintf(what, sizeof what, "the library has no function %s (FMI 2.0 section 2.1.1)", want[i].name);
            rc = refused(s, what);
            goto done;
        }
    }
done:
    free(path);
    free(model);
    return rc;
}

static int instantiate(Server *s, Reader *r) {
    char *name = get_text(r), *guid = get_text(r), *resources = get_text(r);
    int rc = 0;
    if (r->bad || !s->library) rc = refused(s, r->bad ? "a malformed INSTANTIATE" : "no library loaded");
    else if (s->state != NONE_STATE) rc = refused(s, "instantiated already");
    else {
        fmi2CallbackFunctions cb = {logger, calloc, free, NULL, s};
        memcpy(s->callbacks, &cb, sizeof cb);
        s->c = s->f.instantiate(name, fmi2CoSimulation, guid, resources,
                                (const fmi2CallbackFunctions *)(void *)s->callbacks, fmi2False, fmi2True);
        if (!s->c) rc = failed(s, "fmi2Instantiate", fmi2Error);
        else s->state = INSTANTIATED;
    }
    free(name);
    free(guid);
    free(resources);
    return rc;
}

/* -- typed values ---------------------------------------------------------------------- */
static size_t width(int kind) { return kind == K_REAL ? sizeof(fmi2Real) : sizeof(fmi2Integer); }

static int port_alloc(Port *p, int kind, uint32_t n) {
    p->kind = kind;
    p->n = n;
    p->vr = calloc(n ? n : 1, sizeof *p->vr);
    p->values = calloc(n ? n : 1, kind == K_STRING ? sizeof(fmi2String) : width(kind));
    p->texts = kind == K_STRING ? calloc(n ? n : 1, sizeof(char *)) : NULL;
    return p->vr && p->values && (kind != K_STRING || p->texts) ? 0 : -1;
}
static void port_free(Port *p) {
    if (p->texts) for (uint32_t i = 0; i < p->n; i++) free(p->texts[i]);
    free(p->texts);
    free(p->vr);
    free(p->values);
    memset(p, 0, sizeof *p);
}

/* the port's values from the message, then one fmi2Set<Type> */
static int port_set(Server *s, Port *p, Reader *r) {
    if (p->kind == K_STRING) {
        for (uint32_t i = 0; i < p->n; i++) {
            char *t = get_text(r);
            if (!t) return refused(s, "a malformed string value");
            free(p->texts[i]);
            p->texts[i] = t;
            ((fmi2String *)p->values)[i] = t;
        }
    } else {
        get_raw(r, p->values, (size_t)p->n * width(p->kind));
        if (r->bad) return refused(s, "values cut short");
    }
    switch (p->kind) {
    case K_REAL: return checked(s, "fmi2SetReal", s->f.set_real(s->c, p->vr, p->n, p->values));
    case K_INTEGER: return checked(s, "fmi2SetInteger", s->f.set_integer(s->c, p->vr, p->n, p->values));
    case K_BOOLEAN: return checked(s, "fmi2SetBoolean", s->f.set_boolean(s->c, p->vr, p->n, p->values));
    default: return checked(s, "fmi2SetString", s->f.set_string(s->c, p->vr, p->n, p->values));
    }
}

/* one fmi2Get<Type>, its values onto the reply */
static int port_get(Server *s, Port *p, Bytes *out) {
    int rc;
    switch (p->kind) {
    case K_REAL: rc = checked(s, "fmi2GetReal", s->f.get_real(s->c, p->vr, p->n, p->values)); break;
    case K_INTEGER: rc = checked(s, "fmi2GetInteger", s->f.get_integer(s->c, p->vr, p->n, p->values)); break;
    case K_BOOLEAN: rc = checked(s, "fmi2GetBoolean", s->f.get_boolean(s->c, p->vr, p->n, p->values)); break;
    default: rc = checked(s, "fmi2GetString", s->f.get_string(s->c, p->vr, p->n, p->values)); break;
    }
    if (rc) return rc;
    if (p->kind == K_STRING) for (uint32_t i = 0; i < p->n; i++) put_text(out, ((fmi2String *)p->values)[i]);
    else put(out, p->values, (size_t)p->n * width(p->kind));
    return 0;
}

static int read_vrs(Reader *r, Port *p) {
    for (uint32_t i = 0; i < p->n; i++) p->vr[i] = get_u32(r);
    return r->bad ? -1 : 0;
}

static int set_values(Server *s, Reader *r) {
    Port p = {0};
    int kind = get_u8(r);
    uint32_t n = get_u32(r);
    int rc;
    if (r->bad || kind > K_STRING || n > r->n) return refused(s, "a malformed SET");
    if (port_alloc(&p, kind, n) || read_vrs(r, &p)) rc = refused(s, "a malformed SET");
    else rc = port_set(s, &p, r);
    port_free(&p);
    return rc;
}

static int define(Server *s, Reader *r) {
    uint16_t id = get_u16(r);
    int kind = get_u8(r);
    uint32_t n = get_u32(r);
    if (r->bad || kind > K_STRING || n > r->n) return refused(s, "a malformed NDEFINE");
    if (id >= s->nports) {
        Port *grown = realloc(s->ports, ((size_t)id + 1) * sizeof *grown);
        if (!grown) return refused(s, "out of memory");
        memset(grown + s->nports, 0, ((size_t)id + 1 - s->nports) * sizeof *grown);
        s->ports = grown;
        s->nports = (size_t)id + 1;
    }
    port_free(&s->ports[id]);
    if (port_alloc(&s->ports[id], kind, n) || read_vrs(r, &s->ports[id])) return refused(s, "a malformed NDEFINE");
    return 0;
}

static Port *port_of(Server *s, Reader *r) {
    uint16_t id = get_u16(r);
    return !r->bad && id < s->nports && s->ports[id].vr ? &s->ports[id] : NULL;
}

/* wire.py's writes: u16 count, then per port its id and values */
static int writes(Server *s, Reader *r) {
    uint16_t n = get_u16(r);
    for (uint16_t i = 0; i < n; i++) {
        Port *p = port_of(s, r);
        if (!p) return refused(s, "a write to a port not defined");
        if (port_set(s, p, r)) return -1;
    }
    return 0;
}

/* wire.py's reads: u16 count, then the ports' ids; the values onto the reply */
static int reads(Server *s, Reader *r, Bytes *out) {
    uint16_t n = get_u16(r);
    for (uint16_t i = 0; i < n; i++) {
        Port *p = port_of(s, r);
        if (!p) return refused(s, "a read of a port not defined");
        if (port_get(s, p, out)) return -1;
    }
    return 0;
}

/* -- the calls -------------------------------------------------------------------------- */
static int enter(Server *s, Reader *r) {
    double start = get_f64(r), stop = get_f64(r);
    if (r->bad || s->state != INSTANTIATED) return refused(s, r->bad ? "a malformed ENTER" : "not instantiated");
    s->time = start;
    if (checked(s, "fmi2SetupExperiment",
                s->f.setup_experiment(s->c, fmi2False, 0.0, start, isfinite(stop) ? fmi2True : fmi2False,
                                      isfinite(stop) ? stop : 0.0)))
        return -1;
    if (checked(s, "fmi2EnterInitializationMode", s->f.enter_initialization(s->c))) return -1;
    s->state = INITIALIZATION;
    return 0;
}

/* As the in-process slave (fmi/__init__.py terminate_and_free): after a fatal status no
 * call; after an error, or before initialization is complete, only freeing. */
static void close_instance(Server *s) {
    int state = s->state;
    s->state = NONE_STATE;
    if (state == NONE_STATE || s->worst >= fmi2Fatal) return;
    if (s->worst < fmi2Error && state == INITIALIZED) s->f.terminate(s->c);
    s->f.free_instance(s->c);
    s->c = NULL;
}

static int call(Server *s, Reader *r) {
    switch (get_u8(r)) {
    case LOAD: return load(s, r);
    case INSTANTIATE: return instantiate(s, r);
    case ENTER: return enter(s, r);
    case EXIT:
        if (s->state != INITIALIZATION) return refused(s, "not in initialization mode");
        if (checked(s, "fmi2ExitInitializationMode", s->f.exit_initialization(s->c))) return -1;
        s->state = INITIALIZED;
        return 0;
    case SET: return s->state == NONE_STATE ? refused(s, "not instantiated") : set_values(s, r);
    case CLOSE: close_instance(s); return 0;
    default: return refused(s, "no such call");
    }
}

/* After a discard: a stop the FMU asks for is fmi2Terminated, with no error logged in the
 * same step (FMI 2.0 section 4.2.3; the in-process slave's rule, fmi/fmi2.py). */
static int asks_to_stop(Server *s, double *when) {
    fmi2Boolean terminated = fmi2False;
    fmi2Real last = 0.0;
    if (s->f.get_boolean_status(s->c, fmi2Terminated, &terminated) != fmi2OK || !terminated) return 0;
    *when = s->f.get_real_status(s->c, fmi2LastSuccessfulTime, &last) == fmi2OK ? last : NAN;
    return 1;
}

static int step(Server *s, Reader *r, Bytes *out) {
    double t = get_f64(r), H = get_f64(r), when = NAN;
    int stopped = 0;
    if (r->bad || s->state != INITIALIZED) return refused(s, r->bad ? "a malformed STEP" : "not initialized");
    if (writes(s, r)) return -1;
    s->time = t;
    int logged = s->errors_logged;
    fmi2Status status = s->f.do_step(s->c, t, H, fmi2True);
    if (status > fmi2Warning) {
        if (status == fmi2Discard && s->errors_logged == logged && asks_to_stop(s, &when)) stopped = 1;
        else return failed(s, "fmi2DoStep", (int)status);
    }
    begin(out, STEPPED);
    put_u8(out, (unsigned)stopped);
    put_f64(out, when);
    return reads(s, r, out);
}

static int set_get(Server *s, Reader *r, Bytes *out) {
    if (s->state == NONE_STATE) return refused(s, "not instantiated");
    if (writes(s, r)) return -1;
    begin(out, STEPPED);
    put_u8(out, 0);
    put_f64(out, NAN);
    return reads(s, r, out);
}

static int serve(Server *s) {
    static const char ready[] = "{\"protocol\":1}";
    begin(&s->reply, READY);
    put(&s->reply, ready, sizeof ready - 1);
    if (send_frame(s, &s->reply)) return 1;
    for (;;) {
        uint32_t size;
        if (read_all(s->in, &size, 4) || size == 0 || size > MAX_FRAME) return 1;
        if (s->frame.cap < size) {
            unsigned char *grown = realloc(s->frame.data, size);
            if (!grown) return 1;
            s->frame.data = grown;
            s->frame.cap = size;
        }
        if (read_all(s->in, s->frame.data, size)) return 1;
        unsigned op = s->frame.data[0];
        Reader r = {s->frame.data + 1, size - 1, 0, 0};
        int rc;
        if (op == BYE) return 0;
        begin(&s->reply, DONE);
        if (op == STEP) rc = step(s, &r, &s->reply);
        else if (op == SET_GET) rc = set_get(s, &r, &s->reply);
        else {
            rc = op == CALL_N ? call(s, &r) : op == DEFINE_N ? define(s, &r) : refused(s, "unknown message");
            begin(&s->reply, DONE);
            put(&s->reply, "null", 4);
        }
        if (rc) send_failed(s);
        else if (send_frame(s, &s->reply)) return 1;
    }
}

int main(void) {
    Server *s = calloc(1, sizeof *s);
    if (!s) return 1;
    s->time = NAN;
#ifdef _WIN32
    HANDLE me = GetCurrentProcess();  /* copies of the streams: the C runtime's fd 1 is pointed elsewhere */
    if (!DuplicateHandle(me, GetStdHandle(STD_INPUT_HANDLE), me, &s->in, 0, FALSE, DUPLICATE_SAME_ACCESS) ||
        !DuplicateHandle(me, GetStdHandle(STD_OUTPUT_HANDLE), me, &s->out, 0, FALSE, DUPLICATE_SAME_ACCESS))
        return 1;
    SetStdHandle(STD_OUTPUT_HANDLE, GetStdHandle(STD_ERROR_HANDLE));  /* the FMU's prints: to stderr */
    SetStdHandle(STD_INPUT_HANDLE, NULL);
    _dup2(2, 1);
#else
    s->in = dup(0);
    s->out = dup(1);
    dup2(2, 1);
    int null = open("/dev/null", O_RDONLY);
    if (null >= 0) { dup2(null, 0); close(null); }
#endif
    int rc = serve(s);
    close_instance(s);
    for (size_t i = 0; i < s->nports; i++) port_free(&s->ports[i]);
    free(s->ports);
    free(s->frame.data);
    free(s->reply.data);
    free(s->log.data);
    free(s);
    return rc;
}
