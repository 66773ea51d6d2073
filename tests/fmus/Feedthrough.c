/* Every FMI 2.0 type in and straight out (direct feedthrough), and a parameter of each.
 * Real: 0 real_in, 1 real_out, 2 real_param.  Integer: 0 int_in, 1 int_out, 2 enum_in,
 * 3 enum_out, 4 int_param.  Boolean: 0 bool_in, 1 bool_out, 2 bool_param.
 * String: 0 string_in, 1 string_out, 2 string_param. */
#define NR 3
#define NI 5
#define NB 3
#define NS 3
#define NX 0
#define NZ 0
#define IS_INPUT(kind, vr) ((kind) == 'I' ? ((vr) == 0 || (vr) == 2) : (vr) == 0) /* the *_in */
#ifndef SHELL /* an FMI 1.0 twin (<Model>1.c) includes this file with its own shell */
#define SHELL "fmi2_shell.c"
#endif
#include SHELL

static void model_start(Instance *m) {
    m->r[0] = 0.0, m->r[2] = 0.0;
    m->i[0] = 0, m->i[2] = 1, m->i[4] = 0;
    m->b[0] = 0, m->b[2] = 0;
    snprintf(m->s[0], STRLEN, "%s", "");
    snprintf(m->s[2], STRLEN, "%s", "Set me!");
}
static fmi2Status model_initialize(Instance *m) { (void)m; return fmi2OK; }
static void model_update(Instance *m) {
    m->r[1] = m->r[0];
    m->i[1] = m->i[0];
    m->i[3] = m->i[2];
    m->b[1] = m->b[0];
    snprintf(m->s[1], STRLEN, "%s", m->s[0]);
}
static void model_indicators(const Instance *m, double *z) { (void)m, (void)z; }
static void model_event(Instance *m) { (void)m; }
static fmi2Status model_step(Instance *m, double t, double h) { (void)m, (void)t, (void)h; return fmi2OK; }
