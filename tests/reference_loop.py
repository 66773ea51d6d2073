"""The paper's closed loop written again from the paper and Fossen's textbook, for the tests
to check the FMUs and the master against (issue 17). It imports nothing from fmus/ or
orchestration/: the helix from the paper's section 4 (s(t) as numpy polynomials, their
derivatives by numpy), the plant from tests/reference_model.py (numpy matrices, scipy's
rotations, the relative velocity as the state), RK4 written out, and the TDC of eq. (33):

    tau_k = tau_{k-1} + M_RB J(eta_k)^-1 (u_k - eta''_k),
    u_k = eta_d'' + K_D (eta_d' - eta') + K_P (eta_d - eta), the heading error wrapped.

The loop is the paper's sampled-data loop (docs/interfaces.md): at t_k the controller
takes the plant's eta, eta', eta'' of t_k (eta'' is the acceleration under tau_{k-1}),
and the plant integrates [t_k, t_k + lambda) with tau_k held, RK4 steps of h = 0.01 s.
The vehicle's parameter values are an input (the plant FMU's declared defaults)."""
import numpy as np
from numpy.polynomial import Polynomial as P
from reference_model import MatrixModel

R_HELIX, B_HELIX = 10.0, 0.3
A_HELIX = np.sqrt((1 - B_HELIX ** 2) / R_HELIX ** 2)   # the paper: a = sqrt((1 - b^2) / r^2)
# s(t), the paper's three pieces
S_PIECES = [(0.0, 5.0, P([0, 0, 0, 0.08, -0.008])),
            (5.0, 27.0, P([5 - 10, 2])),
            (27.0, 32.0, P([49 * 125 + 100352 * 27 - 5184 * 27 ** 2 + 118 * 27 ** 3 - 27 ** 4,
                            -100352, 5184, -118, 1]) / 125)]


def arc_length(t):
    """(s, s', s'') of the paper's s(t); at rest at s(32) after 32 s."""
    if t >= 32.0:
        return S_PIECES[2][2](32.0), 0.0, 0.0
    for lo, hi, p in S_PIECES:
        if lo <= t < hi or (hi == 27.0 and t == 27.0):
            return p(t), p.deriv()(t), p.deriv(2)(t)
    return 0.0, 0.0, 0.0


def helix(t):
    """eta_ref and its first two time derivatives (the chain rule through s(t))."""
    s, sd, sdd = arc_length(t)
    r, a, b = R_HELIX, A_HELIX, B_HELIX
    pos = lambda s: np.array([r * np.cos(a * s), r * np.sin(a * s), b * s, 0, 0, np.pi / 2 + a * s])
    d1 = np.array([-r * a * np.sin(a * s), r * a * np.cos(a * s), b, 0, 0, a])
    d2 = np.array([-r * a * a * np.cos(a * s), -r * a * a * np.sin(a * s), 0, 0, 0, 0])
    return pos(s), sd * d1, sd * sd * d2 + sdd * d1


class Plant:
    """The vehicle of reference_model.MatrixModel in a constant current: the state is
    (eta, nu_r); nu = nu_r + [R^T v_c ; 0]; outputs eta, eta' = J nu, eta'' = J' nu + J nu'."""

    def __init__(self, params, eta0, v_c=(0.0, 0.0, 0.0), h=0.01):
        self.m = MatrixModel(params)
        self.v_c, self.h = np.array(v_c, float), h
        eta0 = np.array(eta0, float)
        self.x = np.concatenate([eta0, -np.concatenate([self.m.R(eta0).T @ self.v_c, np.zeros(3)])])  # at rest
        self.tau = np.zeros(6)

    def nu(self, x):
        return x[6:] + np.concatenate([self.m.R(x[:6]).T @ self.v_c, np.zeros(3)])

    def step(self, H):
        f = lambda x: self.m.rhs(0.0, x, self.tau, self.v_c)
        for _ in range(int(round(H / self.h))):
            x, h = self.x, self.h
            k1 = f(x)
            k2 = f(x + h / 2 * k1)
            k3 = f(x + h / 2 * k2)
            k4 = f(x + h * k3)
            self.x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)

    def outputs(self):
        """eta, eta', eta'' at the state, the command held: nu' = nu_r' - S(omega) R^T v_c, and
        J' by a central difference of J along the motion (a test tolerance, not the bits)."""
        x = self.x
        eta, nu = x[:6], self.nu(x)
        nu_r_dot = self.m.rhs(0.0, x, self.tau, self.v_c)[6:]
        omega = nu[3:]
        nu_dot = nu_r_dot - np.concatenate([np.cross(omega, self.m.R(eta).T @ self.v_c), np.zeros(3)])
        eta_dot = self.m.J(eta) @ nu
        dt = 1e-6
        J_dot = (self.m.J(eta + dt * eta_dot) - self.m.J(eta - dt * eta_dot)) / (2 * dt)
        return eta, eta_dot, J_dot @ nu + self.m.J(eta) @ nu_dot


def wrap(angle):
    return (angle + np.pi) % (2 * np.pi) - np.pi


def paper_loop(params, lam, stop=32.0, v_c=(0.0, 0.0, 0.0), Kp=2.25, Kd=3.0, noise=None, seed=0):
    """Rows (t, eta, eta_ref) of the paper's loop with the TDC of eq. (33) at sample period
    lam, M_bar = M_RB (the paper's: only the rigid-body inertia). The last row, at the stop
    time, holds the reference's sample of the step before, as the master records it.
    ``noise`` = (sigma_eta, sigma_eta_dot, sigma_eta_ddot), 6 each: the sensors add
    N(0, sigma^2) to what the controller measures (Table 1), drawn here with numpy's
    generator from ``seed``: other numbers than the FMU's, the same statistics."""
    rng = np.random.default_rng(seed)
    eta_ref0, _, _ = helix(0.0)
    plant = Plant(params, eta_ref0, v_c)
    M_RB = plant.m.MRB
    tau = np.zeros(6)
    n = int(round(stop / lam))
    times, actual, reference = [], [], []
    ref = eta_ref0
    for k in range(n + 1):
        t = k * lam
        eta, eta_dot, eta_ddot = plant.outputs()
        if k == n:  # the stop time: nothing samples there; the reference holds its sample of t_{n-1}
            times.append(t), actual.append(eta), reference.append(ref)  # (docs/scenarios.md, results.csv)
            break
        ref, ref_dot, ref_ddot = helix(t)
        times.append(t), actual.append(eta), reference.append(ref)
        if noise is not None:  # what the controller sees: the truth plus the sensors' noise
            eta, eta_dot, eta_ddot = (v + np.asarray(sg) * rng.standard_normal(6)
                                      for v, sg in zip((eta, eta_dot, eta_ddot), noise))
        e = ref - eta
        e[5] = wrap(e[5])
        u = ref_ddot + Kd * (ref_dot - eta_dot) + Kp * e
        tau = tau + M_RB @ np.linalg.solve(plant.m.J(eta), u - eta_ddot)   # eq. (33)
        plant.tau = tau
        plant.step(lam)
    return np.array(times), np.array(actual), np.array(reference)


_RUNS = {}


def reference_metrics(params, lam, v_c=(0.0, 0.0, 0.0), stop=32.0):
    """metrics() of paper_loop(), computed once per (parameters, lambda, current, stop time)
    in a test session (a 32 s loop takes 10 to 20 s)."""
    key = (repr(sorted(params.items())), lam, tuple(v_c), stop)
    if key not in _RUNS:
        _, actual, reference = paper_loop(params, lam, stop=stop, v_c=v_c)
        _RUNS[key] = metrics(actual, reference)
    return _RUNS[key]


def metrics(actual, reference):
    """Position and attitude error max and RMS (the norms of the x, y, z and the wrapped
    angle errors over every row)."""
    e = reference - actual
    e[:, 5] = wrap(e[:, 5])
    pos, att = np.linalg.norm(e[:, :3], axis=1), np.linalg.norm(e[:, 3:], axis=1)
    return {"position_error_max_m": pos.max(), "position_error_rms_m": np.sqrt(np.mean(pos ** 2)),
            "attitude_error_max_rad": att.max(), "attitude_error_rms_rad": np.sqrt(np.mean(att ** 2))}
