/* The paper's helical reference (fmus/reference/HelixTrajectory.py, trajectory.c):
 * in co-simulation the outputs for t_k, held over [t_k, t_k + H); in model exchange the
 * outputs at the time the importer sets. */
#include <math.h>
#include <string.h>

#include "HelixTrajectory_vars.h"
#include "maths.h"

typedef struct {
    int unused;
} State;

#include "model.h"

static void sample(Instance *in, double t)
{
    helix(t, *R(in, r), *R(in, b), R(in, center), *R(in, psi_offset), *R(in, speed_scale), R(in, eta_ref), R(in, eta_ref_dot),
          R(in, eta_ref_ddot));
}

int model_setup(Instance *in)
{
    if (check_input(in, "center", R(in, center), 3))
        return -1;
    char x[32];
    if (!(*R(in, r) > 0.0)) {
        py_float(x, sizeof x, *R(in, r));
        return FAIL(in, "r = %s m must be positive", x);
    }
    if (!(fabs(*R(in, b)) < 1.0)) {
        py_float(x, sizeof x, *R(in, b));
        return FAIL(in, "b = %s must satisfy |b| < 1 (a = sqrt(1 - b^2) / r)", x);
    }
    if (!(*R(in, speed_scale) > 0.0)) {
        py_float(x, sizeof x, *R(in, speed_scale));
        return FAIL(in, "speed_scale = %s must be positive", x);
    }
    sample(in, in->start_time);
    return 0;
}

int model_before_first_step(Instance *in)
{
    (void)in;
    return 0;
}

int model_step(Instance *in, double t, double H)
{
    (void)H;
    sample(in, t);
    return 0;
}

void model_release(Instance *in) { (void)in; }

static void time_set(Instance *in) { sample(in, in->time); }

static const Continuous CONTINUOUS = {0, NULL, NULL, NULL, NULL, time_set, NULL};

MODEL_ME(State, CONTINUOUS);
