/* kinematics.py: paper eq. (5), eta' = J(eta) nu, J(eta) = diag(R_zyx, T_zyx). */
#include <math.h>

#include "maths.h"

const double PITCH_LIMIT = 89.0 * (3.141592653589793 / 180.0);  /* math.radians(89.0) */

double ssa(double angle)
{
    const double pi = 3.141592653589793;
    double a = fmod(angle + pi, 2.0 * pi);
    if (a <= 0.0)
        a += 2.0 * pi;
    return a - pi;
}

void Rzyx_cs(double cphi, double sphi, double cth, double sth, double cpsi, double spsi, double R[3][3])
{
    R[0][0] = cpsi * cth;
    R[0][1] = -spsi * cphi + cpsi * sth * sphi;
    R[0][2] = spsi * sphi + cpsi * cphi * sth;
    R[1][0] = spsi * cth;
    R[1][1] = cpsi * cphi + sphi * sth * spsi;
    R[1][2] = -cpsi * sphi + sth * spsi * cphi;
    R[2][0] = -sth;
    R[2][1] = cth * sphi;
    R[2][2] = cth * cphi;
}

void Rzyx(double phi, double theta, double psi, double R[3][3])
{
    Rzyx_cs(cos(phi), sin(phi), cos(theta), sin(theta), cos(psi), sin(psi), R);
}

void Tzyx_cs(double cphi, double sphi, double cth, double tth, double T[3][3])
{
    T[0][0] = 1.0; T[0][1] = sphi * tth; T[0][2] = cphi * tth;
    T[1][0] = 0.0; T[1][1] = cphi;       T[1][2] = -sphi;
    T[2][0] = 0.0; T[2][1] = sphi / cth; T[2][2] = cphi / cth;
}

void Tzyx(double phi, double theta, double T[3][3])
{
    Tzyx_cs(cos(phi), sin(phi), cos(theta), tan(theta), T);
}

void Tzyx_inv(double phi, double theta, double Ti[3][3])
{
    double cphi = cos(phi), sphi = sin(phi), cth = cos(theta), sth = sin(theta);
    Ti[0][0] = 1.0; Ti[0][1] = 0.0;   Ti[0][2] = -sth;
    Ti[1][0] = 0.0; Ti[1][1] = cphi;  Ti[1][2] = cth * sphi;
    Ti[2][0] = 0.0; Ti[2][1] = -sphi; Ti[2][2] = cth * cphi;
}

void mv3(const double A[3][3], const double x[3], double y[3])
{
    double y0 = A[0][0] * x[0] + A[0][1] * x[1] + A[0][2] * x[2];
    double y1 = A[1][0] * x[0] + A[1][1] * x[1] + A[1][2] * x[2];
    double y2 = A[2][0] * x[0] + A[2][1] * x[1] + A[2][2] * x[2];
    y[0] = y0; y[1] = y1; y[2] = y2;
}

void mtv3(const double A[3][3], const double x[3], double y[3])
{
    double y0 = A[0][0] * x[0] + A[1][0] * x[1] + A[2][0] * x[2];
    double y1 = A[0][1] * x[0] + A[1][1] * x[1] + A[2][1] * x[2];
    double y2 = A[0][2] * x[0] + A[1][2] * x[1] + A[2][2] * x[2];
    y[0] = y0; y[1] = y1; y[2] = y2;
}

void J_times_RT(const double R[3][3], const double T[3][3], const double nu[6], double out[6])
{
    double a[3], b[3];
    mv3(R, nu, a);
    mv3(T, nu + 3, b);
    for (int i = 0; i < 3; i++) {
        out[i] = a[i];
        out[3 + i] = b[i];
    }
}

void J_times(const double eta[6], const double nu[6], double out[6])
{
    double R[3][3], T[3][3];
    Rzyx(eta[3], eta[4], eta[5], R);
    Tzyx(eta[3], eta[4], T);
    J_times_RT(R, T, nu, out);
}

void Jinv_times(const double eta[6], const double v[6], double out[6])
{
    double R[3][3], Ti[3][3], a[3], b[3];
    Rzyx(eta[3], eta[4], eta[5], R);
    Tzyx_inv(eta[3], eta[4], Ti);
    mtv3(R, v, a);
    mv3(Ti, v + 3, b);
    for (int i = 0; i < 3; i++) {
        out[i] = a[i];
        out[3 + i] = b[i];
    }
}

void Jdot_times(const double eta[6], const double nu[6], const double v[6], double out[6])
{
    double phi = eta[3], theta = eta[4], R[3][3], Tdot[3][3], a[3], b[3];
    Rzyx(phi, theta, eta[5], R);
    double p = nu[3], q = nu[4], r = nu[5];
    double w_x_v[3] = {q * v[2] - r * v[1], r * v[0] - p * v[2], p * v[1] - q * v[0]};  /* S(omega) v1 */
    double cphi = cos(phi), sphi = sin(phi), cth = cos(theta), sth = sin(theta);
    double tth = sth / cth;
    double phid = p + (sphi * q + cphi * r) * tth;  /* Euler rates from T(phi, theta) omega */
    double thd = cphi * q - sphi * r;
    double sec2 = 1.0 / (cth * cth);
    Tdot[0][0] = 0.0;
    Tdot[0][1] = cphi * tth * phid + sphi * sec2 * thd;
    Tdot[0][2] = -sphi * tth * phid + cphi * sec2 * thd;
    Tdot[1][0] = 0.0;
    Tdot[1][1] = -sphi * phid;
    Tdot[1][2] = -cphi * phid;
    Tdot[2][0] = 0.0;
    Tdot[2][1] = (cphi * phid + sphi * tth * thd) / cth;
    Tdot[2][2] = (-sphi * phid + cphi * tth * thd) / cth;
    mv3(R, w_x_v, a);
    mv3(Tdot, v + 3, b);
    for (int i = 0; i < 3; i++) {
        out[i] = a[i];
        out[3 + i] = b[i];
    }
}
