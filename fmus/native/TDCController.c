/* The time-delay controller, paper eq. (33) (fmus/controller/TDCController.py and
 * fmus/common/control.py: TimeDelayControl):
 *   tau_k = tau_{k-d} + M_bar J(eta_k)^-1 (u_k - a_k),  u_k of eq. (11),
 * a_k the measured eta'' (acceleration_source 0) or the backward difference of eta'
 * (1, the paper's section 5); d = delay_samples, 1 under Gauss-Seidel. With
 * applied_feedback 1, the tau_applied input takes the last command's place in the history
 * (TimeDelayControl.applied: what saturating actuators applied for it). */
#include <stdlib.h>

#include "TDCController_vars.h"
#include "maths.h"

enum { MAX_DELAY_SAMPLES = 100000 };

typedef struct {
    double M_bar[6], Kp[6], Kd[6], tau_max[6], lam, tau[6];
    double (*history)[6];  /* tau_{k-d} .. tau_{k-1}, a ring of d commands from `oldest` */
    int d, oldest, source, have_prev, applied_feedback;
    double eta_dot_prev[6];
} State;

#include "model.h"
#include "controller.h"

void model_release(Instance *in)
{
    free(STATE(in)->history);
    STATE(in)->history = NULL;
}

static int make_law(Instance *in)
{
    State *s = STATE(in);
    double M_bar[6];
    if (checked_inertia_estimate(in, M_bar))
        return -1;
    int source = I(in, acceleration_source), d = I(in, delay_samples);
    if (source != 0 && source != 1)
        return FAIL(in, "acceleration_source = %d must be 0 or 1", source);
    if (d < 1 || d > MAX_DELAY_SAMPLES)
        return FAIL(in, "delay_samples = %d must be from 1 to %d", d, MAX_DELAY_SAMPLES);
    int feedback = I(in, applied_feedback);
    if (feedback != 0 && feedback != 1)
        return FAIL(in, "applied_feedback = %d must be 0 or 1", feedback);
    if (check_input(in, "tau_initial", R(in, tau_initial), 6))
        return -1;
    model_release(in);
    s->history = malloc((size_t)d * sizeof *s->history);
    if (!s->history)
        return FAIL(in, "no memory for %d samples of tau", d);
    memcpy(s->M_bar, M_bar, sizeof s->M_bar);
    memcpy(s->Kp, R(in, Kp), sizeof s->Kp);
    memcpy(s->Kd, R(in, Kd), sizeof s->Kd);
    memcpy(s->tau_max, R(in, tau_max), sizeof s->tau_max);
    s->lam = *R(in, sample_period);
    saturate(R(in, tau_initial), s->tau_max, s->tau);
    for (int k = 0; k < d; k++)
        memcpy(s->history[k], s->tau, sizeof s->tau);
    s->d = d;
    s->oldest = 0;
    s->source = source;
    s->have_prev = 0;
    s->applied_feedback = feedback;
    return 0;
}

static int before_update(Instance *in)
{
    State *s = STATE(in);
    if (!s->applied_feedback)
        return 0;
    if (check_input(in, "tau_applied", R(in, tau_applied), 6))
        return -1;
    memcpy(s->history[(s->oldest + s->d - 1) % s->d], R(in, tau_applied), sizeof s->tau);  /* the newest */
    return 0;
}

static void initial_output(const Instance *in, double tau[6]) { memcpy(tau, STATE(in)->tau, 6 * sizeof(double)); }

static void update(Instance *in, const double *const sig[6], double tau[6])
{
    State *s = STATE(in);
    const double *eta = sig[0], *eta_dot = sig[1], *eta_ddot = sig[2];
    double u[6], e[6], a[6], w[6], v[6], raw[6];
    tracking_acceleration(eta, eta_dot, sig[3], sig[4], sig[5], s->Kp, s->Kd, u, e);
    for (int k = 0; k < 6; k++)  /* a_k: the backward difference, or the measured eta'' */
        a[k] = s->source == 1 && s->have_prev ? (eta_dot[k] - s->eta_dot_prev[k]) / s->lam : eta_ddot[k];
    for (int k = 0; k < 6; k++)
        w[k] = u[k] - a[k];
    Jinv_times(eta, w, v);
    const double *tp = s->history[s->oldest];
    for (int k = 0; k < 6; k++)
        raw[k] = tp[k] + s->M_bar[k] * v[k];
    saturate(raw, s->tau_max, s->tau);
    memcpy(s->history[s->oldest], s->tau, sizeof s->tau);  /* the newest replaces the oldest */
    s->oldest = (s->oldest + 1) % s->d;
    memcpy(s->eta_dot_prev, eta_dot, sizeof s->eta_dot_prev);
    s->have_prev = 1;
    memcpy(tau, s->tau, sizeof s->tau);
}

/* FMU state: the ring of delayed commands the State points to */
static size_t heap_size(const Instance *in)
{
    return STATE(in)->history ? (size_t)STATE(in)->d * sizeof *STATE(in)->history : 0;
}

static void heap_save(const Instance *in, unsigned char *out) { memcpy(out, STATE(in)->history, heap_size(in)); }

static int heap_load(Instance *in, const unsigned char *bytes, size_t n)
{
    State *s = STATE(in);
    s->history = NULL;  /* the saved pointer: not this instance's memory */
    if (n == 0)
        return 0;
    if (n != (size_t)s->d * sizeof *s->history)
        return FAIL(in, "the FMU state holds %zu bytes of delayed commands for delay_samples = %d", n, s->d);
    s->history = malloc(n);
    if (!s->history)
        return FAIL(in, "no memory for %d samples of tau", s->d);
    memcpy(s->history, bytes, n);
    return 0;
}

static const HeapState HEAP = {heap_size, heap_save, heap_load};

MODEL_WITH(State, .heap = &HEAP);
