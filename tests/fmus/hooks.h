/* The hooks a model file of these tests defines, for fmi1_shell.c and fmi2_shell.c alike:
 * included by the shell after its Instance. The hooks speak FMI 2.0's status names. */
static void model_start(Instance *m);                   /* the start values, at instantiation and reset */
static fmi2Status model_initialize(Instance *m);        /* leaving initialization */
static void model_update(Instance *m);                  /* the outputs and derivatives of r, i, b, s */
static void model_indicators(const Instance *m, double *z);  /* model exchange: the event indicators */
static void model_event(Instance *m);                   /* model exchange: the event iteration */
static fmi2Status model_step(Instance *m, double t, double h);  /* co-simulation: one step from t */
