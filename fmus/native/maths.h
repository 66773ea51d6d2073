/* The components' maths in C99, function for function as fmus/common/ has it in Python
 * (the same names, the same equation numbers, the same floating-point operations in the
 * same order), so that a native FMU gives the bits of its pythonfmu twin. Vectors are
 * double arrays: eta[6] = (x, y, z, phi, theta, psi), nu[6] = (u, v, w, p, q, r).
 * Build with -ffp-contract=off: a fused multiply-add would change the last bits. */
#ifndef TDC_MATHS_H
#define TDC_MATHS_H

#include <stddef.h>

/* kinematics.py: eq. (5), eta' = J(eta) nu, Z-Y-X Euler angles */
extern const double PITCH_LIMIT;               /* 89 deg: T_zyx is singular at +-90 deg */
double ssa(double angle);                      /* smallest signed angle, (-pi, pi] */
void Rzyx_cs(double cphi, double sphi, double cth, double sth, double cpsi, double spsi, double R[3][3]);
void Rzyx(double phi, double theta, double psi, double R[3][3]);
void Tzyx_cs(double cphi, double sphi, double cth, double tth, double T[3][3]);
void Tzyx(double phi, double theta, double T[3][3]);
void Tzyx_inv(double phi, double theta, double Ti[3][3]);
void mv3(const double A[3][3], const double x[3], double y[3]);
void mtv3(const double A[3][3], const double x[3], double y[3]);
void J_times_RT(const double R[3][3], const double T[3][3], const double nu[6], double out[6]);
void J_times(const double eta[6], const double nu[6], double out[6]);
void Jinv_times(const double eta[6], const double v[6], double out[6]);
void Jdot_times(const double eta[6], const double nu[6], const double v[6], double out[6]);

/* linalg.py */
void matvec(const double *A, size_t n, size_t m, const double *x, double *y);   /* sum() order */
void matvec6(const double A[6][6], const double x[6], double y[6]);
int inverse6(const double A[6][6], double Ainv[6][6]);          /* Gauss-Jordan; -1: singular */
int all_finite(const double *v, size_t n);
int first_not_finite(const double *v, size_t n);                /* index, or -1 */

/* kinetics.py: eqs. (1)-(4) */
void MRB(double m, const double r_g[3], const double I_g[3], const double I_prod[3], double M[6][6]); /* eq. (2) */
void symmetric6(const double M[6][6], double S[6][6]);
int is_positive_definite6(const double M[6][6]);
void coriolis_times(const double Ms[6][6], const double nu[6], double out[6]);   /* C(nu) nu, eq. (3) */
void damping_times(const double D_lin[6], const double D_quad[6], const double nu[6], double out[6]); /* eq. (4) */
void coupling_times(const double L[6][6], const double Q[6][6], const double nu[6], double out[6]);
void gvect_cs(double W, double B, double sth, double cth, double sphi, double cphi,
              const double r_g[3], const double r_b[3], double g[6]);
void gvect(double W, double B, double theta, double phi, const double r_g[3], const double r_b[3], double g[6]);

/* vehicle.py: eqs. (1)-(5), (34)-(35) */
typedef struct {
    double M_RB[6][6], M[6][6], M_sym[6][6], M_inv[6][6];
    double W, B, r_g[3], r_b[3], D_lin[6], D_quad[6];
    double D_L_c[6][6], D_Q_c[6][6];  /* off-diagonal damping, used when damping_coupled */
    int damping_coupled;
} Vehicle;

typedef struct {
    double m, I[3], r_g[3], r_b[3], W, B, added_mass[6], D_lin[6], D_quad[6];
    double I_prod[3], added_mass_coupling[36], D_lin_coupling[36], D_quad_coupling[36];  /* row-major 6 x 6 */
} VehicleParameters;

extern const double STATE_LIMIT, MIN_STEP;
/* 0, or -1 with the reason in msg (the Python ModelError's text) */
int vehicle_init(Vehicle *v, const VehicleParameters *p, char *msg, size_t size);
void vehicle_nu_dot(const Vehicle *v, const double eta[6], const double nu[6], const double tau[6],
                    const double v_c[3], double out[6]);
void vehicle_inverse_dynamics(const Vehicle *v, const double eta[6], const double nu[6], const double nu_dot[6],
                              double tau[6]);
void vehicle_state_derivative(const Vehicle *v, const double x[12], const double tau[6], const double v_c[3],
                              double out[12]);

typedef struct {
    Vehicle vehicle;
    double h, x[12], tau[6], v_c[3];
    double eta[6], nu[6], eta_dot[6], nu_dot[6], eta_ddot[6];
} VehicleSimulation;

int simulation_init(VehicleSimulation *s, const double eta0[6], const double nu0[6], double h, char *msg, size_t size);
int simulation_set_inputs(VehicleSimulation *s, const double tau[6], const double v_c[3], char *msg, size_t size);
int simulation_step(VehicleSimulation *s, double H, char *msg, size_t size);
void simulation_update_outputs(VehicleSimulation *s);
/* model exchange: the state (eta, nu) set by an integrator, checked as after a step, and the outputs */
int simulation_set_state(VehicleSimulation *s, const double x[12], char *msg, size_t size);

/* control.py: eqs. (11), (33) */
void tracking_acceleration(const double eta[6], const double eta_dot[6], const double eta_ref[6],
                           const double eta_ref_dot[6], const double eta_ref_ddot[6], const double Kp[6],
                           const double Kd[6], double u[6], double e[6]);
void saturate(const double tau[6], const double tau_max[6], double out[6]);

/* trajectory.py: the paper's helix (section 4) */
void arc_length(double t, double *s, double *sd, double *sdd);
void helix(double t, double r, double b, const double center[3], double psi_offset, double k,
           double eta[6], double eta_dot[6], double eta_ddot[6]);

/* thrusters.py: T (6 x n) and T^+ (n x 6) row-major; positions r and directions d n x 3 */
enum { THRUST_CLIP = 0, THRUST_SCALE = 1 };
void allocation_matrix(const double *r, const double *d, size_t n, double *T);
int pseudo_inverse(const double *T, size_t n, double *T_pinv);  /* -1: T T^T singular */
int beyond_limits(const double *u, const double *lo, const double *hi, size_t n);
void saturate_thrust(const double *u, const double *lo, const double *hi, size_t n, int mode, double *out);
void lag(double *u, const double *u_c, size_t n, double H, double T_u);  /* u after H, in place */
void mean_over_step(const double *u, const double *u_c, size_t n, double H, double T_u, double *out);
void thrust_rate(const double *u, const double *u_c, size_t n, double T_u, double *out);

/* noise.py: MT19937 seeded as Python's random.seed(int), random() and the Box-Muller
 * pairs of Python 3's random.gauss */
typedef struct {
    unsigned long mt[624];
    int index;
    int has_next;
    double next;
} Rng;
void rng_seed(Rng *r, long seed);
double rng_random(Rng *r);
double rng_gauss(Rng *r);

/* Python's repr of a float and of a list of floats, for messages identical to the twins' */
void py_float(char *buf, size_t size, double x);
void py_list(char *buf, size_t size, const double *v, size_t n);

#endif
