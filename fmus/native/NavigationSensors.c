/* The navigation sensors (fmus/sensors/NavigationSensors.py, noise.c): the truth plus
 * zero-mean Gaussian noise, one draw per channel per sample (the paper's Table 1). */
#include <string.h>

#include "NavigationSensors_vars.h"
#include "maths.h"

typedef struct {
    Rng rng;
    double sigma[18];
    int silent;
} State;

#include "model.h"

static const char *const NAMES[3] = {"eta", "eta_dot", "eta_ddot"};

static void pass_through(Instance *in)
{
    memcpy(R(in, eta), R(in, eta_true), 6 * sizeof(double));
    memcpy(R(in, eta_dot), R(in, eta_dot_true), 6 * sizeof(double));
    memcpy(R(in, eta_ddot), R(in, eta_ddot_true), 6 * sizeof(double));
}

int model_setup(Instance *in)
{
    State *s = STATE(in);
    const double *sig[3] = {R(in, sigma_eta), R(in, sigma_eta_dot), R(in, sigma_eta_ddot)};
    s->silent = 1;
    for (int k = 0; k < 3; k++) {
        char name[32];
        snprintf(name, sizeof name, "sigma_%s", NAMES[k]);
        if (check_input(in, name, sig[k], 6))
            return -1;
        for (int j = 0; j < 6; j++) {
            if (sig[k][j] < 0.0) {
                char x[32];
                py_float(x, sizeof x, sig[k][j]);
                return FAIL(in, "%s[%d] = %s must not be negative", name, j + 1, x);
            }
            s->sigma[6 * k + j] = sig[k][j];
            if (sig[k][j] != 0.0)
                s->silent = 0;
        }
    }
    rng_seed(&s->rng, I(in, seed));
    pass_through(in);  /* before the first sample: the truth, no noise drawn */
    return 0;
}

int model_before_first_step(Instance *in)
{
    pass_through(in);
    return 0;
}

int model_step(Instance *in, double t, double H)
{
    (void)t, (void)H;
    State *s = STATE(in);
    const double *truth[3] = {R(in, eta_true), R(in, eta_dot_true), R(in, eta_ddot_true)};
    double *measured[3] = {R(in, eta), R(in, eta_dot), R(in, eta_ddot)};
    for (int k = 0; k < 3; k++) {
        char name[32];
        snprintf(name, sizeof name, "%s_true", NAMES[k]);
        if (check_input(in, name, truth[k], 6))
            return -1;
    }
    for (int k = 0; k < 3; k++)
        for (int j = 0; j < 6; j++)  /* every channel draws, even with sigma 0: the streams stay aligned */
            measured[k][j] = s->silent ? truth[k][j] : truth[k][j] + s->sigma[6 * k + j] * rng_gauss(&s->rng);
    return 0;
}

void model_release(Instance *in) { (void)in; }

MODEL(State);
