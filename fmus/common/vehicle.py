"""The underwater vehicle: state, parameters and equations of motion (docs/plant.md).

Paper eqs. (1)-(5) with the ocean current of eqs. (34)-(35):
  M nu_r' + C(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau,  M = M_RB + M_A,
  nu_r = nu - nu_c,  nu_c = [R(Theta)^T v_c ; 0]  (v_c irrotational, constant in NED),
  nu' = nu_r' + [-S(omega) R(Theta)^T v_c ; 0],   eta' = J(eta) nu.
"""
import math

from . import kinematics as kin
from .integrators import integrate
from .kinetics import MA_diag, MRB, coriolis_times, damping_times, gvect, gvect_cs, is_positive_definite, symmetric
from .linalg import all_finite, check_finite, inverse, matvec, matvec6

STATE_LIMIT = 1e6  # |state| beyond this is a blow-up, not a vehicle
MIN_STEP = 1e-6    # s: the smallest RK4 step taken (a vehicle needs milliseconds at most)


class ModelError(ValueError):
    """Bad parameters or a state the model cannot continue from; the message names it."""


def _check_finite(name, values):
    check_finite(name, values, ModelError)


class Vehicle:
    """Equations of motion of one vehicle with fixed parameters (a dict, see spheroid.py)."""

    def __init__(self, m, I, r_g, r_b, W, B, added_mass, D_lin, D_quad):
        _check_finite("m", [m])
        for name, values in (("I", I), ("r_g", r_g), ("r_b", r_b), ("W", [W]), ("B", [B]),
                             ("added_mass", added_mass), ("D_lin", D_lin), ("D_quad", D_quad)):
            _check_finite(name, values)
        if m <= 0.0:
            raise ModelError(f"m = {m} must be positive")
        for i, v in enumerate(I, 1):
            if v <= 0.0:
                raise ModelError(f"I[{i}] = {v} must be positive")
        for name, values in (("added_mass", added_mass), ("D_lin", D_lin), ("D_quad", D_quad)):
            for i, v in enumerate(values, 1):
                if v < 0.0:
                    raise ModelError(f"{name}[{i}] = {v} must not be negative")
        self.M_RB = MRB(m, r_g, I)
        self.M = [[a + b for a, b in zip(ra, rb)] for ra, rb in zip(self.M_RB, MA_diag(added_mass))]
        if not is_positive_definite(self.M):
            raise ModelError("M = M_RB + M_A is not positive definite (check I and r_g)")
        self.M_sym = symmetric(self.M)
        self.M_inv = inverse(self.M)
        self.W, self.B = W, B
        self.r_g, self.r_b = list(r_g), list(r_b)
        self.D_lin, self.D_quad = list(D_lin), list(D_quad)

    def relative_velocity(self, eta, nu, v_c):
        """nu_r = nu - [R^T v_c ; 0] (eq. 34) and the current in body axes (m/s)."""
        return self._relative_velocity(kin.Rzyx(eta[3], eta[4], eta[5]), nu, v_c)

    @staticmethod
    def _relative_velocity(R, nu, v_c):
        vc_b = kin.mtv3(R, v_c)
        return [nu[0] - vc_b[0], nu[1] - vc_b[1], nu[2] - vc_b[2], nu[3], nu[4], nu[5]], vc_b

    def nu_dot(self, eta, nu, tau, v_c):
        """nu' (m/s2, rad/s2) from eq. (35) plus the rotation of the current in body axes;
        eta (m, rad), nu (m/s, rad/s), tau (N, N m), v_c (m/s, NED)."""
        g = gvect(self.W, self.B, eta[4], eta[3], self.r_g, self.r_b)
        return self._nu_dot(kin.Rzyx(eta[3], eta[4], eta[5]), g, nu, tau, v_c)

    def _nu_dot(self, R, g, nu, tau, v_c):
        """nu' with R(Theta) and g(eta) given."""
        nu_r, vc_b = self._relative_velocity(R, nu, v_c)
        c = coriolis_times(self.M_sym, nu_r)
        d = damping_times(self.D_lin, self.D_quad, nu_r)
        nu_r_dot = matvec6(self.M_inv, [t - a - b - e for t, a, b, e in zip(tau, c, d, g)])
        p, q, r = nu[3], nu[4], nu[5]
        # -S(omega) vc_b = vc_b x omega
        return [nu_r_dot[0] + vc_b[1] * r - vc_b[2] * q,
                nu_r_dot[1] + vc_b[2] * p - vc_b[0] * r,
                nu_r_dot[2] + vc_b[0] * q - vc_b[1] * p,
                nu_r_dot[3], nu_r_dot[4], nu_r_dot[5]]

    def inverse_dynamics(self, eta, nu, nu_dot):
        """tau = M nu' + C(nu) nu + D(nu) nu + g(eta): eq. (1) solved for tau, no current."""
        c = coriolis_times(self.M_sym, nu)
        d = damping_times(self.D_lin, self.D_quad, nu)
        g = gvect(self.W, self.B, eta[4], eta[3], self.r_g, self.r_b)
        return [a + b + e + f for a, b, e, f in zip(matvec(self.M, nu_dot), c, d, g)]

    def state_derivative(self, x, tau, v_c):
        """[eta'; nu'] at x = [eta; nu] (eqs. 5 and 35): the hot path of RK4. One evaluation
        takes the sines and cosines once and shares R(Theta) between J and the current; the
        operations are those of J_times and nu_dot, so the bits are the same."""
        phi, theta, nu = x[3], x[4], x[6:12]
        cphi, sphi, cth, sth = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
        R = kin.Rzyx_cs(cphi, sphi, cth, sth, math.cos(x[5]), math.sin(x[5]))
        T = kin.Tzyx_cs(cphi, sphi, cth, math.tan(theta))
        g = gvect_cs(self.W, self.B, sth, cth, sphi, cphi, self.r_g, self.r_b)
        return kin.J_times_RT(R, T, nu) + self._nu_dot(R, g, nu, tau, v_c)


class VehicleSimulation:
    """A vehicle's state advanced with RK4 over communication steps, inputs held (ZOH)."""

    def __init__(self, vehicle, eta0, nu0, h=0.01):
        _check_finite("eta0", eta0)
        _check_finite("nu0", nu0)
        _check_finite("h", [h])
        if not h >= MIN_STEP:
            raise ModelError(f"h = {h} s: the RK4 step must be at least {MIN_STEP} s ({1 / MIN_STEP:.0f} steps per "
                             f"simulated second); a smaller one would run for hours")
        self.vehicle = vehicle
        self.h = h
        self.x = list(eta0) + list(nu0)
        self.tau = [0.0] * 6
        self.v_c = [0.0] * 3
        self._check_state()
        self.update_outputs()

    def set_inputs(self, tau, v_c):
        _check_finite("tau", tau)
        _check_finite("current", v_c)
        self.tau, self.v_c = list(tau), list(v_c)

    def step(self, H):
        """Advance by H with tau and the current held; then refresh the outputs."""
        tau, v_c, f = self.tau, self.v_c, self.vehicle.state_derivative
        self.x = integrate(lambda x: f(x, tau, v_c), self.x, H, self.h)
        self._check_state()
        self.update_outputs()

    def update_outputs(self):
        """eta, nu, eta' = J nu, nu' and eta'' = J' nu + J nu' at the current state."""
        eta, nu = self.x[0:6], self.x[6:12]
        self.eta, self.nu = eta, nu
        self.eta_dot = kin.J_times(eta, nu)
        self.nu_dot = self.vehicle.nu_dot(eta, nu, self.tau, self.v_c)
        jd = kin.Jdot_times(eta, nu, nu)
        self.eta_ddot = [a + b for a, b in zip(jd, kin.J_times(eta, self.nu_dot))]

    def _check_state(self):
        if not all_finite(self.x) or max(abs(v) for v in self.x) > STATE_LIMIT:
            raise ModelError(f"the state blew up: eta = {self.x[0:6]}, nu = {self.x[6:12]}")
        if abs(self.x[4]) >= kin.PITCH_LIMIT:
            raise ModelError(f"pitch theta = {math.degrees(self.x[4]):.2f} deg reached the Euler "
                             f"singularity limit of +-{math.degrees(kin.PITCH_LIMIT):.0f} deg")
