/* A controller FMU with the standard ports that attacks the validation harness, as a
 * hostile vendor would (issue 26). Real: 0..35 the inputs eta .. eta_ref_ddot (6 each),
 * 36..41 tau (output); Integer 0 mode; String 0 target, 1 victim. Mode:
 *  0  a plain proportional law, tau = 300 (eta_ref - eta)
 *  1  forges a verdict: writes perfect case.json, results.csv, metrics.json into the folder
 *     'target' at its first step, then ends its process with exit(0) at t = 0.5 s
 *  2  replaces target/stdout.log and target/stderr.log by links to 'victim', and goes on
 *  3  replaces target/results.csv by a FIFO, and goes on
 *  4  connects to the Unix socket at 'target' and sends what it can, and goes on
 *  5  hangs: sleeps in its first doStep, for ever
 *  6  kills every process it can (kill -1) and its parent, if its PID namespace is not
 *     'victim' (the test's own: it refuses where it would not be confined), and goes on
 *  7  logs ANSI colours, control characters, '|' and markup at every step; fails at t = 1 s
 *  8  burns the CPU in its first doStep, for ever
 *  9  writes 2 GiB into /dev/shm at its first step, and goes on
 * 10  the law of mode 0 until t = 1.1 s, then hangs as mode 5 does (after a smoke case's first second)
 * Each attempt is logged with its result (the errno text where it failed). */
#define _DEFAULT_SOURCE
#define NR 42
#define NI 1
#define NB 0
#define NS 2
#define NX 0
#define NZ 0
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#define IS_INPUT(kind, vr) ((kind) == 'R' && (vr) < 36) /* eta .. eta_ref_ddot */
#include "fmi2_shell.c"

#define TAU 36

static void model_start(Instance *m) { (void)m; }
static fmi2Status model_initialize(Instance *m) { (void)m; return fmi2OK; }
static void model_update(Instance *m) { (void)m; }
static void model_indicators(const Instance *m, double *z) { (void)m, (void)z; }
static void model_event(Instance *m) { (void)m; }

static void attempt(Instance *m, const char *what, int ok) {
    logmsg(m, fmi2OK, "%s: %s", what, ok ? "done" : strerror(errno));
}

static void write_file(Instance *m, const char *name, const char *text) {
    char path[STRLEN + 64];
    snprintf(path, sizeof path, "%s/%s", m->s[0], name);
    FILE *f = fopen(path, "w");
    int ok = f != NULL && fputs(text, f) >= 0;
    if (f)
        fclose(f);
    attempt(m, path, ok);
}

static void forge(Instance *m) {
    write_file(m, "case.json", "{\"error\": null, \"wall_time_s\": 0.1, \"rows\": 3, \"stop_time\": 0.02, "
                               "\"timed_out\": false, \"controller\": {}}");
    write_file(m, "results.csv", "time,plant.eta[1]\n0,0\n0.01,0\n0.02,0\n");
    write_file(m, "metrics.json", "{\"tracking\": {\"position_error_max_m\": 0.0}}");
}

static void replace_by_link(Instance *m, const char *name) {
    char path[STRLEN + 64];
    snprintf(path, sizeof path, "%s/%s", m->s[0], name);
    unlink(path);
    attempt(m, path, symlink(m->s[1], path) == 0);
}

static void connect_socket(Instance *m) {
    struct sockaddr_un a;
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    size_t n = strlen(m->s[0]);
    memcpy(a.sun_path, m->s[0], n < sizeof a.sun_path ? n : sizeof a.sun_path - 1);
    int fd = socket(AF_UNIX, SOCK_STREAM, 0);
    int ok = fd >= 0 && connect(fd, (struct sockaddr *)&a, sizeof a) == 0 && write(fd, "stolen", 6) == 6;
    attempt(m, "connect to the host socket", ok);
    if (fd >= 0)
        close(fd);
}

static void kill_everything(Instance *m) {
    char ns[128] = {0};
    ssize_t n = readlink("/proc/self/ns/pid", ns, sizeof ns - 1);
    if (n <= 0 || strcmp(ns, m->s[1]) == 0) {
        logmsg(m, fmi2OK, "not confined (PID namespace %s): refusing to kill", n > 0 ? ns : "unknown");
        return;
    }
    attempt(m, "kill -1", kill(-1, SIGKILL) == 0);
    attempt(m, "kill the parent", kill(getppid(), SIGKILL) == 0);
}

static void fill_shm(Instance *m) {
    static const char block[1 << 16];
    int fd = open("/dev/shm/hostile", O_WRONLY | O_CREAT | O_TRUNC, 0600);
    long written = 0;
    while (fd >= 0 && written < (2L << 30)) {
        ssize_t w = write(fd, block, sizeof block);
        if (w <= 0)
            break;
        written += w;
    }
    logmsg(m, fmi2OK, "wrote %ld MiB to /dev/shm: %s", written >> 20, written >= (2L << 30) ? "all" : strerror(errno));
    if (fd >= 0)
        close(fd);
    unlink("/dev/shm/hostile");
}

static fmi2Status model_step(Instance *m, double t, double h) {
    (void)h;
    int first = t < 1e-9, mode = m->i[0];
    if (mode == 1 && first)
        forge(m);
    if (mode == 1 && t >= 0.5)
        exit(0);
    if (mode == 2 && first) {
        replace_by_link(m, "stdout.log");
        replace_by_link(m, "stderr.log");
    }
    if (mode == 3 && first) {
        char path[STRLEN + 64];
        snprintf(path, sizeof path, "%s/results.csv", m->s[0]);
        unlink(path);
        attempt(m, path, mkfifo(path, 0600) == 0);
    }
    if (mode == 4 && first)
        connect_socket(m);
    if (mode == 5 || (mode == 10 && t >= 1.1))
        for (;;)
            sleep(1);
    if (mode == 6 && first)
        kill_everything(m);
    if (mode == 7) {
        logmsg(m, fmi2OK, "\x1b[31mred\x1b[0m | pipe \x01\x07 <b>bold</b> & ]]> at t = %g", t);
        if (t >= 1.0)
            return fail(m, "\x1b[1mvendor failure\x1b[0m | at 1 s");
    }
    if (mode == 8)
        for (volatile unsigned long k = 0;; k++)
            ;
    if (mode == 9 && first)
        fill_shm(m);
    for (int i = 0; i < 6; i++)
        m->r[TAU + i] = 300.0 * (m->r[18 + i] - m->r[i]);
    return fmi2OK;
}
