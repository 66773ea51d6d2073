/* The model.h hooks the three controllers share (fmus/common/controller_slave.py): the
 * standard ports of docs/interfaces.md, the checks of sample_period, Kp, Kd and tau_max,
 * the sample-period check of doStep and the zero-order hold of tau. A controller file
 * defines make_law(), initial_output() and update() and includes this after model.h. */
#include <math.h>
#include <string.h>

static const double STEP_TOLERANCE = 1e-9;  /* relative: H may differ from sample_period by rounding only */
static const char *const SIGNALS[6] = {"eta", "eta_dot", "eta_ddot", "eta_ref", "eta_ref_dot", "eta_ref_ddot"};

static int make_law(Instance *in);
static int before_update(Instance *in);
static void initial_output(const Instance *in, double tau[6]);
static void update(Instance *in, const double *const signals[6], double tau[6]);

static int not_negative(Instance *in, const char *name, const double *v, int n)
{
    if (check_input(in, name, v, n))
        return -1;
    for (int k = 0; k < n; k++)
        if (v[k] < 0.0) {
            char list[256];
            py_list(list, sizeof list, v, (size_t)n);
            return FAIL(in, "%s = %s must not be negative", name, list);
        }
    return 0;
}

#ifdef V_M_bar
/* "M_bar = [...] must be positive" (ControllerSlave.checked_inertia_estimate) */
static int checked_inertia_estimate(Instance *in, double M_bar[6])
{
    const double *v = R(in, M_bar);
    if (check_input(in, "M_bar", v, 6))
        return -1;
    for (int k = 0; k < 6; k++)
        if (v[k] <= 0.0) {
            char list[256];
            py_list(list, sizeof list, v, 6);
            return FAIL(in, "M_bar = %s must be positive", list);
        }
    memcpy(M_bar, v, 6 * sizeof(double));
    return 0;
}
#endif

int model_setup(Instance *in)
{
    double lam = *R(in, sample_period);
    if (!(lam > 0.0)) {
        char x[32];
        py_float(x, sizeof x, lam);
        return FAIL(in, "sample_period = %s s must be positive", x);
    }
    if (not_negative(in, "Kp", R(in, Kp), 6) || not_negative(in, "Kd", R(in, Kd), 6) ||
        not_negative(in, "tau_max", R(in, tau_max), 6) || make_law(in))
        return -1;
    initial_output(in, R(in, tau));
    return 0;
}

int model_before_first_step(Instance *in)
{
    (void)in;
    return 0;
}

int model_step(Instance *in, double t, double H)
{
    (void)t;
    if (before_update(in))
        return -1;
    double lam = *R(in, sample_period);
    if (fabs(H - lam) > STEP_TOLERANCE * lam) {
        char h[32], l[32];
        py_float(h, sizeof h, H);
        py_float(l, sizeof l, lam);
        return FAIL(in, "doStep with step size H = %s s, but sample_period = %s s: a sampled controller must be "
                    "stepped at its sample period", h, l);
    }
    const double *const signals[6] = {R(in, eta), R(in, eta_dot), R(in, eta_ddot),
                                      R(in, eta_ref), R(in, eta_ref_dot), R(in, eta_ref_ddot)};
    for (int k = 0; k < 6; k++)
        if (check_input(in, SIGNALS[k], signals[k], 6))
            return -1;
    double tau[6];
    update(in, signals, tau);
    memcpy(R(in, tau), tau, sizeof tau);
    return 0;
}
