/* vehicle.py and integrators.py: the vehicle's equations of motion, paper eqs. (1)-(5)
 * with the ocean current of eqs. (34)-(35), advanced by RK4.
 *   M nu_r' + C(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau,  M = M_RB + M_A,
 *   nu_r = nu - [R^T v_c ; 0],  nu' = nu_r' + [-S(omega) R^T v_c ; 0],  eta' = J(eta) nu. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "maths.h"

const double STATE_LIMIT = 1e6;  /* |state| beyond this is a blow-up, not a vehicle */
const double MIN_STEP = 1e-6;    /* s: the smallest RK4 step taken */

static int not_finite(const char *name, const double *v, size_t n, char *msg, size_t size)
{
    int i = first_not_finite(v, n);
    if (i < 0)
        return 0;
    char x[32];
    py_float(x, sizeof x, v[i]);
    snprintf(msg, size, "%s[%d] = %s is not finite", name, i + 1, x);
    return -1;
}

static int negative(const char *name, const double *v, size_t n, int strict, char *msg, size_t size)
{
    for (size_t i = 0; i < n; i++)
        if (strict ? v[i] <= 0.0 : v[i] < 0.0) {
            char x[32];
            py_float(x, sizeof x, v[i]);
            snprintf(msg, size, "%s[%d] = %s must %s", name, (int)i + 1, x, strict ? "be positive" : "not be negative");
            return -1;
        }
    return 0;
}

/* vehicle.py's _coupling: finite, zero diagonal; copied to 6 x 6 */
static int coupling(const char *name, const double c[36], double out[6][6], char *msg, size_t size)
{
    for (int k = 0; k < 36; k++)
        if (!isfinite(c[k])) {
            char x[32];
            py_float(x, sizeof x, c[k]);
            snprintf(msg, size, "%s[%d,%d] = %s is not finite", name, k / 6 + 1, k % 6 + 1, x);
            return -1;
        }
    for (int i = 0; i < 6; i++)
        if (c[7 * i] != 0.0) {
            char x[32], base[32];
            py_float(x, sizeof x, c[7 * i]);
            snprintf(base, sizeof base, "%.*s", (int)(strlen(name) - strlen("_coupling")), name);
            snprintf(msg, size, "%s[%d,%d] = %s must be 0: the diagonal is in %s", name, i + 1, i + 1, x, base);
            return -1;
        }
    memcpy(out, c, 36 * sizeof(double));
    return 0;
}

int vehicle_init(Vehicle *v, const VehicleParameters *p, char *msg, size_t size)
{
    const struct { const char *name; const double *values; size_t n; } all[] = {
        {"m", &p->m, 1}, {"I", p->I, 3}, {"r_g", p->r_g, 3}, {"r_b", p->r_b, 3}, {"W", &p->W, 1},
        {"B", &p->B, 1}, {"added_mass", p->added_mass, 6}, {"D_lin", p->D_lin, 6}, {"D_quad", p->D_quad, 6},
        {"I_prod", p->I_prod, 3}};
    for (size_t k = 0; k < sizeof all / sizeof all[0]; k++)
        if (not_finite(all[k].name, all[k].values, all[k].n, msg, size))
            return -1;
    if (p->m <= 0.0) {
        char x[32];
        py_float(x, sizeof x, p->m);
        snprintf(msg, size, "m = %s must be positive", x);
        return -1;
    }
    if (negative("I", p->I, 3, 1, msg, size) || negative("added_mass", p->added_mass, 6, 0, msg, size) ||
        negative("D_lin", p->D_lin, 6, 0, msg, size) || negative("D_quad", p->D_quad, 6, 0, msg, size))
        return -1;
    double A[6][6];
    if (coupling("added_mass_coupling", p->added_mass_coupling, A, msg, size) ||
        coupling("D_lin_coupling", p->D_lin_coupling, v->D_L_c, msg, size) ||
        coupling("D_quad_coupling", p->D_quad_coupling, v->D_Q_c, msg, size))
        return -1;
    for (int i = 0; i < 6; i++)      /* kinetics.MA: diag(added_mass) + coupling */
        for (int j = 0; j < 6; j++)
            A[i][j] = (i == j ? p->added_mass[i] : 0.0) + A[i][j];
    double MA[6][6];
    symmetric6(A, MA);               /* its symmetric part */
    MRB(p->m, p->r_g, p->I, p->I_prod, v->M_RB);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            v->M[i][j] = v->M_RB[i][j] + MA[i][j];  /* M_RB + M_A */
    if (!is_positive_definite6(v->M)) {
        snprintf(msg, size, "M = M_RB + M_A is not positive definite (check I, I_prod, r_g and the added mass)");
        return -1;
    }
    symmetric6(v->M, v->M_sym);
    if (inverse6(v->M, v->M_inv)) {
        snprintf(msg, size, "singular matrix");
        return -1;
    }
    v->W = p->W;
    v->B = p->B;
    memcpy(v->r_g, p->r_g, sizeof v->r_g);
    memcpy(v->r_b, p->r_b, sizeof v->r_b);
    memcpy(v->D_lin, p->D_lin, sizeof v->D_lin);
    memcpy(v->D_quad, p->D_quad, sizeof v->D_quad);
    v->damping_coupled = 0;          /* the off-diagonal damping only where a vehicle has some */
    for (int k = 0; k < 36; k++)
        if ((&v->D_L_c[0][0])[k] != 0.0 || (&v->D_Q_c[0][0])[k] != 0.0)
            v->damping_coupled = 1;
    return 0;
}

/* vehicle.py: Vehicle.damping, D(nu_r) nu_r with the off-diagonal terms */
static void damping(const Vehicle *v, const double nu[6], double d[6])
{
    damping_times(v->D_lin, v->D_quad, nu, d);
    if (v->damping_coupled) {
        double dc[6];
        coupling_times(v->D_L_c, v->D_Q_c, nu, dc);
        for (int i = 0; i < 6; i++)
            d[i] = d[i] + dc[i];
    }
}

/* nu' with R(Theta) and g(eta) given: eq. (35) plus the rotation of the current */
static void nu_dot_Rg(const Vehicle *v, const double R[3][3], const double g[6], const double nu[6],
                      const double tau[6], const double v_c[3], double out[6])
{
    double vc_b[3], nu_r[6], c[6], d[6], f[6], nu_r_dot[6];
    mtv3(R, v_c, vc_b);                              /* eq. (34): the current in body axes */
    for (int i = 0; i < 6; i++)
        nu_r[i] = i < 3 ? nu[i] - vc_b[i] : nu[i];
    coriolis_times(v->M_sym, nu_r, c);
    damping(v, nu_r, d);
    for (int i = 0; i < 6; i++)
        f[i] = tau[i] - c[i] - d[i] - g[i];
    matvec6(v->M_inv, f, nu_r_dot);
    double p = nu[3], q = nu[4], r = nu[5];          /* -S(omega) vc_b = vc_b x omega */
    out[0] = nu_r_dot[0] + vc_b[1] * r - vc_b[2] * q;
    out[1] = nu_r_dot[1] + vc_b[2] * p - vc_b[0] * r;
    out[2] = nu_r_dot[2] + vc_b[0] * q - vc_b[1] * p;
    out[3] = nu_r_dot[3];
    out[4] = nu_r_dot[4];
    out[5] = nu_r_dot[5];
}

void vehicle_nu_dot(const Vehicle *v, const double eta[6], const double nu[6], const double tau[6],
                    const double v_c[3], double out[6])
{
    double g[6], R[3][3];
    gvect(v->W, v->B, eta[4], eta[3], v->r_g, v->r_b, g);
    Rzyx(eta[3], eta[4], eta[5], R);
    nu_dot_Rg(v, R, g, nu, tau, v_c, out);
}

void vehicle_inverse_dynamics(const Vehicle *v, const double eta[6], const double nu[6], const double nu_dot[6],
                              double tau[6])
{
    double c[6], d[6], g[6], Mn[6];
    coriolis_times(v->M_sym, nu, c);
    damping(v, nu, d);
    gvect(v->W, v->B, eta[4], eta[3], v->r_g, v->r_b, g);
    matvec(&v->M[0][0], 6, 6, nu_dot, Mn);
    for (int i = 0; i < 6; i++)
        tau[i] = Mn[i] + c[i] + d[i] + g[i];         /* eq. (1) solved for tau */
}

void vehicle_state_derivative(const Vehicle *v, const double x[12], const double tau[6], const double v_c[3],
                              double out[12])
{
    double phi = x[3], theta = x[4], R[3][3], T[3][3], g[6];
    double cphi = cos(phi), sphi = sin(phi), cth = cos(theta), sth = sin(theta);
    Rzyx_cs(cphi, sphi, cth, sth, cos(x[5]), sin(x[5]), R);
    Tzyx_cs(cphi, sphi, cth, tan(theta), T);
    gvect_cs(v->W, v->B, sth, cth, sphi, cphi, v->r_g, v->r_b, g);
    J_times_RT(R, T, x + 6, out);                    /* eq. (5) */
    nu_dot_Rg(v, R, g, x + 6, tau, v_c, out + 6);    /* eq. (35) */
}

/* integrators.py: one classical RK4 step of x' = f(x) */
static void rk4_step(const VehicleSimulation *s, double x[12], double h)
{
    double k1[12], k2[12], k3[12], k4[12], y[12];
    const Vehicle *v = &s->vehicle;
    vehicle_state_derivative(v, x, s->tau, s->v_c, k1);
    for (int i = 0; i < 12; i++) y[i] = x[i] + 0.5 * h * k1[i];
    vehicle_state_derivative(v, y, s->tau, s->v_c, k2);
    for (int i = 0; i < 12; i++) y[i] = x[i] + 0.5 * h * k2[i];
    vehicle_state_derivative(v, y, s->tau, s->v_c, k3);
    for (int i = 0; i < 12; i++) y[i] = x[i] + h * k3[i];
    vehicle_state_derivative(v, y, s->tau, s->v_c, k4);
    double h6 = h / 6.0;
    for (int i = 0; i < 12; i++)
        x[i] = x[i] + h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

static int check_state(const VehicleSimulation *s, char *msg, size_t size)
{
    double m = 0.0;
    int finite = all_finite(s->x, 12);
    for (int i = 0; finite && i < 12; i++)
        if (fabs(s->x[i]) > m)
            m = fabs(s->x[i]);
    if (!finite || m > STATE_LIMIT) {
        char eta[256], nu[256];
        py_list(eta, sizeof eta, s->x, 6);
        py_list(nu, sizeof nu, s->x + 6, 6);
        snprintf(msg, size, "the state blew up: eta = %s, nu = %s", eta, nu);
        return -1;
    }
    if (fabs(s->x[4]) >= PITCH_LIMIT) {
        const double deg = 180.0 / 3.141592653589793;  /* math.degrees */
        snprintf(msg, size, "pitch theta = %.2f deg reached the Euler singularity limit of +-%.0f deg",
                 s->x[4] * deg, PITCH_LIMIT * deg);
        return -1;
    }
    return 0;
}

int simulation_init(VehicleSimulation *s, const double eta0[6], const double nu0[6], double h, char *msg, size_t size)
{
    if (not_finite("eta0", eta0, 6, msg, size) || not_finite("nu0", nu0, 6, msg, size) ||
        not_finite("h", &h, 1, msg, size))
        return -1;
    if (!(h >= MIN_STEP)) {
        char x[32], m[32];
        py_float(x, sizeof x, h);
        py_float(m, sizeof m, MIN_STEP);
        snprintf(msg, size, "h = %s s: the RK4 step must be at least %s s (%.0f steps per simulated second); "
                 "a smaller one would run for hours", x, m, 1.0 / MIN_STEP);
        return -1;
    }
    s->h = h;
    memcpy(s->x, eta0, 6 * sizeof(double));
    memcpy(s->x + 6, nu0, 6 * sizeof(double));
    memset(s->tau, 0, sizeof s->tau);
    memset(s->v_c, 0, sizeof s->v_c);
    if (check_state(s, msg, size))
        return -1;
    simulation_update_outputs(s);
    return 0;
}

int simulation_set_inputs(VehicleSimulation *s, const double tau[6], const double v_c[3], char *msg, size_t size)
{
    if (not_finite("tau", tau, 6, msg, size) || not_finite("current", v_c, 3, msg, size))
        return -1;
    memcpy(s->tau, tau, sizeof s->tau);
    memcpy(s->v_c, v_c, sizeof s->v_c);
    return 0;
}

int simulation_step(VehicleSimulation *s, double H, char *msg, size_t size)
{
    /* integrators.substeps: floor(H/h) steps of h (within 1e-9 of an integer counts), then the rest */
    double h = s->h;
    long n = (long)(H / h + 1e-9);
    double rest = H - (double)n * h;
    for (long k = 0; k < n; k++)
        rk4_step(s, s->x, h);
    if (rest > 1e-9 * h)
        rk4_step(s, s->x, rest);
    if (check_state(s, msg, size))
        return -1;
    simulation_update_outputs(s);
    return 0;
}

int simulation_set_state(VehicleSimulation *s, const double x[12], char *msg, size_t size)
{
    memcpy(s->x, x, sizeof s->x);
    if (check_state(s, msg, size))
        return -1;
    simulation_update_outputs(s);
    return 0;
}

void simulation_update_outputs(VehicleSimulation *s)
{
    double jd[6], jn[6];
    memcpy(s->eta, s->x, sizeof s->eta);
    memcpy(s->nu, s->x + 6, sizeof s->nu);
    J_times(s->eta, s->nu, s->eta_dot);
    vehicle_nu_dot(&s->vehicle, s->eta, s->nu, s->tau, s->v_c, s->nu_dot);
    Jdot_times(s->eta, s->nu, s->nu, jd);
    J_times(s->eta, s->nu_dot, jn);
    for (int i = 0; i < 6; i++)
        s->eta_ddot[i] = jd[i] + jn[i];              /* eta'' = J' nu + J nu' */
}
