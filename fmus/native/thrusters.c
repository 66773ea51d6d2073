/* thrusters.py: the allocation tau = T u (Fossen 2021, sec. 11.2.1), its least-squares
 * inverse T^+ = T^T (T T^T)^-1, the thrusters' limits and their first-order lag
 * T_u u' = u_c - u. Matrices are row-major: T is 6 x n, T^+ n x 6. */
#include <math.h>

#include "maths.h"

void allocation_matrix(const double *r, const double *d, size_t n, double *T)
{
    for (size_t k = 0; k < n; k++) {
        const double *rk = r + 3 * k, *dk = d + 3 * k;
        double col[6] = {dk[0], dk[1], dk[2], rk[1] * dk[2] - rk[2] * dk[1], rk[2] * dk[0] - rk[0] * dk[2],
                         rk[0] * dk[1] - rk[1] * dk[0]};
        for (int i = 0; i < 6; i++)
            T[(size_t)i * n + k] = col[i];
    }
}

/* A inv far from I: a numerically singular T T^T */
static int rank_deficient(const double A[6][6], const double inv[6][6])
{
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double s = 0.0;
            for (int k = 0; k < 6; k++)
                s += A[i][k] * inv[k][j];
            if (fabs(s - (i == j ? 1.0 : 0.0)) > 1e-6)
                return 1;
        }
    return 0;
}

int pseudo_inverse(const double *T, size_t n, double *T_pinv)
{
    double TTt[6][6], inv[6][6];
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double s = 0.0;
            for (size_t k = 0; k < n; k++)
                s += T[(size_t)i * n + k] * T[(size_t)j * n + k];
            TTt[i][j] = s;
        }
    if (inverse6(TTt, inv) || !all_finite(&inv[0][0], 36) || rank_deficient(TTt, inv))
        return -1;
    for (size_t k = 0; k < n; k++)
        for (int i = 0; i < 6; i++) {
            double s = 0.0;
            for (int j = 0; j < 6; j++)
                s += T[(size_t)j * n + k] * inv[j][i];
            T_pinv[k * 6 + (size_t)i] = s;
        }
    return 0;
}

int beyond_limits(const double *u, const double *lo, const double *hi, size_t n)
{
    int count = 0;
    for (size_t k = 0; k < n; k++)
        count += !(lo[k] <= u[k] && u[k] <= hi[k]);
    return count;
}

void saturate_thrust(const double *u, const double *lo, const double *hi, size_t n, int mode, double *out)
{
    if (mode == THRUST_CLIP) {
        for (size_t k = 0; k < n; k++) {
            double m = lo[k] > u[k] ? lo[k] : u[k];  /* Python's min(max(x, lo), hi) */
            out[k] = hi[k] < m ? hi[k] : m;
        }
        return;
    }
    double s = 1.0;
    for (size_t k = 0; k < n; k++) {
        double f = u[k] > hi[k] ? hi[k] / u[k] : u[k] < lo[k] ? lo[k] / u[k] : s;
        s = f < s ? f : s;
    }
    for (size_t k = 0; k < n; k++)
        out[k] = s * u[k];
}

void lag(double *u, const double *u_c, size_t n, double H, double T_u)
{
    if (T_u == 0.0) {
        for (size_t k = 0; k < n; k++)
            u[k] = u_c[k];
        return;
    }
    double a = exp(-H / T_u);
    for (size_t k = 0; k < n; k++)
        u[k] = u_c[k] + (u[k] - u_c[k]) * a;
}

void mean_over_step(const double *u, const double *u_c, size_t n, double H, double T_u, double *out)
{
    double f = T_u == 0.0 ? 0.0 : T_u / H * -expm1(-H / T_u);
    for (size_t k = 0; k < n; k++)
        out[k] = T_u == 0.0 ? u_c[k] : u_c[k] + (u[k] - u_c[k]) * f;
}

void thrust_rate(const double *u, const double *u_c, size_t n, double T_u, double *out)
{
    for (size_t k = 0; k < n; k++)
        out[k] = T_u == 0.0 ? 0.0 : (u_c[k] - u[k]) / T_u;
}
