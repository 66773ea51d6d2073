/* control.py: the tracking law of eq. (11) and the saturation every controller shares;
 * the controllers' updates (eq. 33 and the baselines) are in their FMU files. */
#include "maths.h"

void tracking_acceleration(const double eta[6], const double eta_dot[6], const double eta_ref[6],
                           const double eta_ref_dot[6], const double eta_ref_ddot[6], const double Kp[6],
                           const double Kd[6], double u[6], double e[6])
{
    for (int i = 0; i < 6; i++)
        e[i] = eta_ref[i] - eta[i];
    e[5] = ssa(e[5]);  /* the heading error wrapped: a turn never goes the long way round */
    for (int i = 0; i < 6; i++)
        u[i] = eta_ref_ddot[i] + Kd[i] * (eta_ref_dot[i] - eta_dot[i]) + Kp[i] * e[i];
}

void saturate(const double tau[6], const double tau_max[6], double out[6])
{
    for (int i = 0; i < 6; i++) {
        double t = tau[i], m = tau_max[i];
        if (m > 0.0) {  /* max(-m, min(m, t)) as Python evaluates it */
            double lo = t < m ? t : m;
            out[i] = lo > -m ? lo : -m;
        } else {
            out[i] = t;
        }
    }
}
