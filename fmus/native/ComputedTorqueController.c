/* The computed-torque baseline (fmus/common/control.py: ComputedTorqueControl), inverse
 * dynamics with a nominal model and no knowledge of the current:
 *   tau = M J^-1 (u - J' nu) + C(nu) nu + D(nu) nu + g(eta),  nu = J^-1 eta'. */
#include "ComputedTorqueController_vars.h"
#include "maths.h"

typedef struct {
    Vehicle vehicle;
    double Kp[6], Kd[6], tau_max[6];
} State;

#include "model.h"
#include "controller.h"
#include "vehicle_parameters.h"

void model_release(Instance *in) { (void)in; }

static int make_law(Instance *in)
{
    State *s = STATE(in);
    VehicleParameters p;
    read_vehicle_parameters(in, &p);
    if (vehicle_init(&s->vehicle, &p, in->msg, sizeof in->msg))
        return -1;
    memcpy(s->Kp, R(in, Kp), sizeof s->Kp);
    memcpy(s->Kd, R(in, Kd), sizeof s->Kd);
    memcpy(s->tau_max, R(in, tau_max), sizeof s->tau_max);
    return 0;
}

static int before_update(Instance *in)
{
    (void)in;
    return 0;
}

static void initial_output(const Instance *in, double tau[6])
{
    (void)in;
    memset(tau, 0, 6 * sizeof(double));  /* zero until the first sample */
}

static void update(Instance *in, const double *const sig[6], double tau[6])
{
    const State *s = STATE(in);
    const double *eta = sig[0];
    double u[6], e[6], nu[6], jd[6], w[6], nu_dot[6], raw[6];
    tracking_acceleration(eta, sig[1], sig[3], sig[4], sig[5], s->Kp, s->Kd, u, e);
    Jinv_times(eta, sig[1], nu);
    Jdot_times(eta, nu, nu, jd);
    for (int k = 0; k < 6; k++)
        w[k] = u[k] - jd[k];
    Jinv_times(eta, w, nu_dot);
    vehicle_inverse_dynamics(&s->vehicle, eta, nu, nu_dot, raw);
    saturate(raw, s->tau_max, tau);
}

MODEL(State);
