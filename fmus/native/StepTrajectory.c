/* A step reference for validation (fmus/reference/StepTrajectory.py): eta_ref = initial
 * before t_step, initial + amplitude from t_step on; rates zero. In model exchange the
 * step is a time event at t_step. */
#include <math.h>
#include <string.h>

#include "StepTrajectory_vars.h"
#include "maths.h"

typedef struct {
    int unused;
} State;

#include "model.h"

static void sample(Instance *in, double t)
{
    int on = t >= *R(in, t_step) - 1e-12;
    for (int k = 0; k < 6; k++) {
        R(in, eta_ref)[k] = R(in, initial)[k] + (on ? R(in, amplitude)[k] : 0.0);
        R(in, eta_ref_dot)[k] = 0.0;
        R(in, eta_ref_ddot)[k] = 0.0;
    }
}

int model_setup(Instance *in)
{
    if (check_input(in, "initial", R(in, initial), 6) || check_input(in, "amplitude", R(in, amplitude), 6))
        return -1;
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

/* Event Mode: the outputs at in->time; the step's time while it is ahead */
static double event(Instance *in)
{
    sample(in, in->time);
    return in->time < *R(in, t_step) - 1e-12 ? *R(in, t_step) : INFINITY;
}

static const Continuous CONTINUOUS = {0, NULL, NULL, NULL, NULL, NULL, event};

MODEL_ME(State, CONTINUOUS);
