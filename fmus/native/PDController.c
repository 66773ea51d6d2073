/* The PD(+I) baseline (fmus/common/control.py: PDControl), the time-delay controller
 * without its estimate: tau_k = M_bar J(eta_k)^-1 (u_k + Ki z_k), z_k the running sum of
 * the tracking error times lambda. */
#include "PDController_vars.h"
#include "maths.h"

typedef struct {
    double M_bar[6], Kp[6], Kd[6], Ki[6], tau_max[6], lam, z[6];
} State;

#include "model.h"
#include "controller.h"

void model_release(Instance *in) { (void)in; }

static int make_law(Instance *in)
{
    State *s = STATE(in);
    if (check_input(in, "Ki", R(in, Ki), 6) || checked_inertia_estimate(in, s->M_bar))
        return -1;
    memcpy(s->Kp, R(in, Kp), sizeof s->Kp);
    memcpy(s->Kd, R(in, Kd), sizeof s->Kd);
    memcpy(s->Ki, R(in, Ki), sizeof s->Ki);
    memcpy(s->tau_max, R(in, tau_max), sizeof s->tau_max);
    s->lam = *R(in, sample_period);
    memset(s->z, 0, sizeof s->z);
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
    State *s = STATE(in);
    double u[6], e[6], w[6], v[6], raw[6];
    tracking_acceleration(sig[0], sig[1], sig[3], sig[4], sig[5], s->Kp, s->Kd, u, e);
    for (int k = 0; k < 6; k++) {
        s->z[k] = s->z[k] + s->lam * e[k];
        w[k] = u[k] + s->Ki[k] * s->z[k];
    }
    Jinv_times(sig[0], w, v);
    for (int k = 0; k < 6; k++)
        raw[k] = s->M_bar[k] * v[k];
    saturate(raw, s->tau_max, tau);
}

MODEL(State);
