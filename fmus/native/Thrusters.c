/* A vehicle's thrusters (fmus/actuators/Thrusters.py, thrusters.c): tau_c allocated by the
 * pseudo-inverse, limited, lagged. Co-simulation: the lag solved exactly over the step and
 * u its mean over it, as the twin. Model exchange: the lag state `thrust` is the continuous
 * state, `thrust_rate` its derivative, u and tau follow it; tau_limited and saturated are
 * discrete, updated in Event Mode (the importer's after new inputs), since the limits only
 * bend the command: it stays continuous in tau_c and needs no event indicator. */
#include <math.h>
#include <string.h>

#include "Thrusters_vars.h"
#include "maths.h"

#define NT (V_thrust_rate - V_thrust)  /* the vehicle's thrusters */

typedef struct {
    double T[6 * NT], T_pinv[NT * 6];
    double x[NT];    /* the lag state: thrust */
    double u_c[NT];  /* the command within the limits, of the inputs as set */
    int beyond;      /* how many thrusters u_c saturates */
} State;

#include "model.h"

static void copy(double *to, const double *from, int n) { memcpy(to, from, (size_t)n * sizeof(double)); }

/* u_c of tau_c: allocated, limited (Thrusters._command) */
static int command(Instance *in)
{
    State *s = STATE(in);
    double raw[NT];
    if (check_input(in, "tau_c", R(in, tau_c), 6))
        return -1;
    matvec(s->T_pinv, NT, 6, R(in, tau_c), raw);
    s->beyond = beyond_limits(raw, R(in, u_min), R(in, u_max), NT);
    saturate_thrust(raw, R(in, u_min), R(in, u_max), NT, I(in, saturation), s->u_c);
    return 0;
}

/* "position[2,1] = nan is not finite": a parameter vector (columns 1) or n x 3 matrix */
static int check_parameter(Instance *in, const char *name, const double *v, int n, int columns)
{
    int k = first_not_finite(v, (size_t)n);
    if (k < 0)
        return 0;
    char x[32];
    py_float(x, sizeof x, v[k]);
    if (columns == 1)
        return FAIL(in, "%s[%d] = %s is not finite", name, k + 1, x);
    return FAIL(in, "%s[%d,%d] = %s is not finite", name, k / columns + 1, k % columns + 1, x);
}

/* the command's discrete outputs: how many thrusters it saturates, and T u_c */
static void limited_outputs(Instance *in)
{
    I(in, saturated) = STATE(in)->beyond;
    matvec(STATE(in)->T, 6, NT, STATE(in)->u_c, R(in, tau_limited));
}

int model_setup(Instance *in)
{
    State *s = STATE(in);
    if (check_parameter(in, "position", R(in, position), 3 * NT, 3) ||
        check_parameter(in, "direction", R(in, direction), 3 * NT, 3) ||
        check_parameter(in, "u_max", R(in, u_max), NT, 1) || check_parameter(in, "u_min", R(in, u_min), NT, 1))
        return -1;
    char x[32], y[32];
    double T_u = *R(in, time_constant);
    if (!(T_u >= 0.0)) {
        py_float(x, sizeof x, T_u);
        return FAIL(in, "time_constant = %s s must not be negative", x);
    }
    if (I(in, saturation) != THRUST_CLIP && I(in, saturation) != THRUST_SCALE)
        return FAIL(in, "saturation = %d: expected 0 (clip) or 1 (scale)", I(in, saturation));
    for (int k = 0; k < NT; k++) {
        double lo = R(in, u_min)[k], hi = R(in, u_max)[k];
        if (!(lo <= 0.0 && 0.0 <= hi)) {
            py_float(x, sizeof x, lo);
            py_float(y, sizeof y, hi);
            return FAIL(in, "u_min[%d] = %s, u_max[%d] = %s: expected u_min <= 0 <= u_max", k + 1, x, k + 1, y);
        }
    }
    if (in->model_exchange && T_u == 0.0)
        return FAIL(in, "time_constant = 0.0 s: the thrusters have no lag state to integrate; model exchange "
                        "needs time_constant > 0 (co-simulation takes 0)");
    allocation_matrix(R(in, position), R(in, direction), NT, s->T);
    if (pseudo_inverse(s->T, NT, s->T_pinv))
        return FAIL(in, "the thrusters do not reach all six degrees of freedom (T T^T is singular): check their "
                        "positions and directions");
    memset(s->x, 0, sizeof s->x);
    if (command(in))
        return -1;
    thrust_rate(s->x, s->u_c, NT, T_u, R(in, thrust_rate));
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
    State *s = STATE(in);
    double T_u = *R(in, time_constant);
    if (command(in))
        return -1;
    limited_outputs(in);
    mean_over_step(s->x, s->u_c, NT, H, T_u, R(in, u));
    lag(s->x, s->u_c, NT, H, T_u);
    matvec(s->T, 6, NT, R(in, u), R(in, tau));
    copy(R(in, thrust), s->x, NT);
    thrust_rate(s->x, s->u_c, NT, T_u, R(in, thrust_rate));
    return 0;
}

void model_release(Instance *in) { (void)in; }

/* -- model exchange ---------------------------------------------------------------------- */

/* the outputs of the state and the command: u = thrust, tau = T thrust, and the rate */
static void publish(Instance *in)
{
    State *s = STATE(in);
    copy(R(in, thrust), s->x, NT);
    copy(R(in, u), s->x, NT);
    matvec(s->T, 6, NT, s->x, R(in, tau));
    thrust_rate(s->x, s->u_c, NT, *R(in, time_constant), R(in, thrust_rate));
}

static void get_states(Instance *in, double *x) { copy(x, STATE(in)->x, NT); }

static int set_states(Instance *in, const double *x)
{
    int k = first_not_finite(x, NT);
    if (k >= 0) {
        char v[32];
        py_float(v, sizeof v, x[k]);
        return FAIL(in, "state thrust[%d] = %s is not finite", k + 1, v);
    }
    copy(STATE(in)->x, x, NT);
    publish(in);
    return 0;
}

static int inputs_set(Instance *in)
{
    if (command(in))
        return -1;
    publish(in);
    return 0;
}

static void derivatives(Instance *in, double *dx) { copy(dx, R(in, thrust_rate), NT); }

/* Event Mode: the discrete outputs take the command as it is now */
static double event(Instance *in)
{
    limited_outputs(in);
    return INFINITY;
}

static const Continuous CONTINUOUS = {NT, get_states, set_states, inputs_set, derivatives, NULL, event};

MODEL_ME(State, CONTINUOUS);
