"""The maths of fmus/common and the tracking metrics, function by function, against
independent references: hand-computed values, numpy and scipy, the paper's equations,
CPython's random module, exact solutions. These tests import the maths directly (no
FMU), so that the mutation run (docs/testing.md) sees each of them."""
import math
import random

import numpy as np
import pytest
from reference_model import MatrixModel
from scipy.spatial.transform import Rotation

from fmus.common import control, integrators, linalg, trajectory
from fmus.common.noise import GaussianNoise
from fmus.common.spheroid import reference_vehicle
from fmus.common.vehicle import ModelError, Vehicle
from orchestration import analysis
from study import tracking as metrics

RNG = np.random.default_rng(5)


def J(eta):
    """J(eta) = diag(R, T) from scipy's rotations and T's definition (reference_model)."""
    return MatrixModel(reference_vehicle()).J(eta)


# -- control laws (eqs. 11 and 33) ----------------------------------------------------

def test_tracking_acceleration_is_eq_11_with_the_heading_wrapped():
    eta = [1.0, 2.0, 3.0, 0.1, 0.2, 3.0]
    ref = [1.5, 1.0, 3.25, 0.0, 0.3, -3.0]   # psi error -6.0 wraps to 2 pi - 6.0
    u, e = control.tracking_acceleration(eta, [0.1] * 6, ref, [0.3] * 6, [0.01, 0.02, 0.03, 0.04, 0.05, 0.06],
                                         [2.0] * 6, [3.0] * 6)
    e_hand = [0.5, -1.0, 0.25, -0.1, 0.1, 2 * math.pi - 6.0]
    assert e == pytest.approx(e_hand, abs=1e-15)
    assert u == pytest.approx([a + 3.0 * 0.2 + 2.0 * b for a, b in zip([0.01, 0.02, 0.03, 0.04, 0.05, 0.06], e_hand)],
                              abs=1e-15)


def test_saturate_clamps_each_axis_and_zero_means_no_limit():
    assert control.saturate([5.0, -5.0, 0.5, -7.0, 100.0, -1e9], [1.0, 2.0, 1.0, 0.0, 100.0, 3.0]) == \
        [1.0, -2.0, 0.5, -7.0, 100.0, -3.0]


@pytest.mark.parametrize("d", [1, 3])
def test_the_tdc_is_eq_33_with_lambda_d_samples(d):
    """tau_k = tau_(k-d) + M_bar J(eta_k)^-1 (u_k - eta''_k), computed here with numpy."""
    M_bar, Kp, Kd = [200.0, 300.0, 400.0, 10.0, 50.0, 60.0], [2.25] * 6, [3.0] * 6
    law = control.TimeDelayControl(M_bar, Kp, Kd, 0.01, [0.0] * 6, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0], delay_samples=d)
    taus = [np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])] * d
    for _ in range(6):
        eta, eta_dot, eta_ddot = RNG.normal(0, 0.3, 6), RNG.normal(0, 0.3, 6), RNG.normal(0, 0.3, 6)
        ref, ref_dot, ref_ddot = RNG.normal(0, 0.3, 6), RNG.normal(0, 0.3, 6), RNG.normal(0, 0.3, 6)
        e = ref - eta
        u = ref_ddot + 3.0 * (ref_dot - eta_dot) + 2.25 * e
        expected = taus[-d] + np.array(M_bar) * np.linalg.solve(J(eta), u - eta_ddot)
        got = law.update(list(eta), list(eta_dot), list(eta_ddot), list(ref), list(ref_dot), list(ref_ddot))
        assert got == pytest.approx(expected, rel=1e-9, abs=1e-9)
        taus.append(np.array(got))


def test_the_tdc_fed_the_applied_force_puts_it_in_its_commands_place():
    """eq. (33) with tau_applied: tau_k = tau_applied + M_bar J^-1 (u_k - a_k); at eta = 0,
    J = I, and with zero gains and reference u_k = 0: tau_k = tau_applied - M_bar a_k."""
    M_bar, a = [2.0, 3.0, 4.0, 5.0, 6.0, 7.0], [0.1, -0.2, 0.3, -0.4, 0.5, -0.6]
    zero = [0.0] * 6
    for d in (1, 2):
        law = control.TimeDelayControl(M_bar, zero, zero, 0.01, zero, [9.0] * 6, delay_samples=d)
        law.update(zero, zero, zero, zero, zero, zero)  # tau_0 = tau_initial = 9: the history holds 9s
        applied = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
        law.applied(applied)  # in the place of tau_0
        tau = law.update(zero, zero, a, zero, zero, zero)
        base = applied if d == 1 else [9.0] * 6  # d = 2: tau_(k-2), the initial command
        assert tau == [b - m * x for b, m, x in zip(base, M_bar, a)]


def test_the_tdc_backward_difference_and_saturated_history():
    """acceleration_source = 1: a_k = (eta'_k - eta'_(k-1)) / lambda after the first sample
    (which takes eta''); the saturated command is the one remembered."""
    law = control.TimeDelayControl([1.0] * 6, [0.0] * 6, [0.0] * 6, 0.1, [0.5] * 6, [0.0] * 6, acceleration_source=1)
    zero = [0.0] * 6
    tau1 = law.update(zero, [0.1] * 6, [-2.0] * 6, zero, zero, zero)  # a = eta'' = -2: tau = 0 + 2, saturated
    assert tau1 == [0.5] * 6
    tau2 = law.update(zero, [0.3] * 6, [99.0] * 6, zero, zero, zero)  # a = (0.3 - 0.1) / 0.1 = 2: 0.5 - 2
    assert tau2 == pytest.approx([-0.5] * 6)  # -1.5, saturated at -0.5
    assert law.acceleration_sample([0.3] * 6, [7.0] * 6) == pytest.approx([0.0] * 6)


def test_pd_integral_sums_lambda_times_the_error():
    """z_k = z_(k-1) + lambda e_k (rectangle rule); tau = M_bar J^-1 (u + Ki z); at eta = 0
    J = I, so by hand: e = 1, lambda = 0.1, Ki = 2: z = 0.1 then 0.2."""
    law = control.PDControl([10.0] * 6, [0.0] * 6, [0.0] * 6, [2.0] * 6, 0.1, [0.0] * 6)
    zero, ref = [0.0] * 6, [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]
    assert law.update(zero, zero, zero, ref, zero, zero) == pytest.approx([2.0, 2.0, 2.0, 0.0, 0.0, 0.0])
    assert law.update(zero, zero, zero, ref, zero, zero) == pytest.approx([4.0, 4.0, 4.0, 0.0, 0.0, 0.0])


def test_computed_torque_makes_the_independent_model_follow_u():
    """With the model exact (no current), the computed torque law's tau applied to the
    numpy model gives eta'' = u (eq. 11's acceleration), checked through J and J'."""
    p = reference_vehicle()
    law = control.ComputedTorqueControl(Vehicle(**p), [2.25] * 6, [3.0] * 6, [0.0] * 6)
    ref_m = MatrixModel(p)
    eta = np.array([1.0, 2.0, 0.5, 0.1, -0.2, 0.7])
    nu = np.array([0.5, 0.1, -0.2, 0.05, 0.02, -0.1])
    eta_dot = J(eta) @ nu
    ref, ref_dot, ref_ddot = eta + 0.2, eta_dot + 0.1, np.full(6, 0.05)
    tau = law.update(list(eta), list(eta_dot), [0.0] * 6, list(ref), list(ref_dot), list(ref_ddot))
    u, _ = control.tracking_acceleration(list(eta), list(eta_dot), list(ref), list(ref_dot), list(ref_ddot),
                                         [2.25] * 6, [3.0] * 6)
    x_dot = ref_m.rhs(0.0, np.concatenate([eta, nu]), np.array(tau), np.zeros(3))
    h = 1e-6  # J' nu by a central difference of J along eta' (independent of kinematics.Jdot_times)
    Jdot = (J(eta + h * eta_dot) - J(eta - h * eta_dot)) / (2 * h)
    assert Jdot @ nu + J(eta) @ x_dot[6:] == pytest.approx(u, abs=1e-6)


# -- the helix (section 4) -------------------------------------------------------------

def test_arc_length_profile_is_continuous_and_reaches_54_m_at_rest():
    for t in (5.0, 27.0, 32.0):
        before, after = trajectory.arc_length(t - 1e-9), trajectory.arc_length(t + 1e-9)
        assert before == pytest.approx(after, abs=1e-6)
    assert trajectory.arc_length(32.0) == (pytest.approx(54.0, abs=1e-9), 0.0, 0.0)
    assert trajectory.arc_length(40.0) == trajectory.arc_length(32.0)
    assert trajectory.arc_length(-1.0) == (0.0, 0.0, 0.0)
    assert trajectory.arc_length(15.0) == (25.0, 2.0, 0.0)
    assert trajectory.arc_length(2.0) == pytest.approx((0.08 * 8 - 0.008 * 16, 0.24 * 4 - 0.032 * 8, 0.96 - 0.384))


@pytest.mark.parametrize("t", [1.3, 4.9, 12.0, 28.5, 31.0])
def test_helix_derivatives_are_its_finite_differences_and_its_speed_is_s_dot(t):
    h = 1e-5
    eta, eta_dot, eta_ddot = trajectory.helix(t)
    (ep, dp, _), (em, dm, _) = trajectory.helix(t + h), trajectory.helix(t - h)
    assert eta_dot == pytest.approx([(a - b) / (2 * h) for a, b in zip(ep, em)], abs=1e-6)
    assert eta_ddot == pytest.approx([(a - b) / (2 * h) for a, b in zip(dp, dm)], abs=1e-5)
    s, sd, _ = trajectory.arc_length(t)
    assert math.hypot(*eta_dot[:3]) == pytest.approx(sd, rel=1e-12)
    r, b = 10.0, 0.3
    a = math.sqrt(1 - b * b) / r
    assert eta == pytest.approx([r * math.cos(a * s), r * math.sin(a * s), b * s, 0.0, 0.0, math.pi / 2 + a * s])


def test_helix_center_and_heading_offset():
    eta, _, _ = trajectory.helix(0.0, r=5.0, b=0.0, center=(1.0, 2.0, 3.0), psi_offset=0.25)
    assert eta == [6.0, 2.0, 3.0, 0.0, 0.0, 0.25]


# -- noise (Table 1) -----------------------------------------------------------------

def test_noise_is_cpythons_gauss_stream_channel_by_channel():
    """GaussianNoise draws as random.Random(seed).gauss() does (Box-Muller pairs), every
    channel on every sample, sigma 0 included."""
    n = GaussianNoise([1.0, 0.0, 2.0], seed=42)
    ref = random.Random(42)
    for _ in range(5):
        z = [ref.gauss(0.0, 1.0) for _ in range(3)]
        assert n.sample([10.0, 20.0, 30.0]) == [10.0 + z[0], 20.0 + 0.0 * z[1], 30.0 + 2.0 * z[2]]
    assert GaussianNoise([0.0] * 3, seed=1).sample([1.0, 2.0, 3.0]) == [1.0, 2.0, 3.0]


# -- integration ---------------------------------------------------------------------

def test_rk4_step_is_the_fourth_order_taylor_polynomial_on_a_linear_system():
    """For x' = A x one RK4 step is (I + hA + (hA)^2/2 + (hA)^3/6 + (hA)^4/24) x."""
    A = np.array([[0.0, 1.0], [-4.0, -0.3]])
    x, h = np.array([1.0, -0.5]), 0.05
    hA = h * A
    P = np.eye(2) + hA + hA @ hA / 2 + hA @ hA @ hA / 6 + hA @ hA @ hA @ hA / 24
    got = integrators.rk4_step(lambda y: list(A @ np.array(y)), list(x), h)
    assert got == pytest.approx(P @ x, rel=1e-14)


@pytest.mark.parametrize("H, h, steps", [(0.1, 0.01, [0.01] * 10), (0.025, 0.01, [0.01, 0.01, 0.005]),
                                          (0.005, 0.01, [0.005]), (0.01, 0.01, [0.01])])
def test_substeps_split_a_communication_step(H, h, steps):
    assert integrators.substeps(H, h) == pytest.approx(steps, abs=1e-15)
    assert len(integrators.substeps(H, h)) == len(steps)


def test_integrate_matches_the_exponential_decay():
    """x' = -2 x over 1 s in 100 RK4 steps: RK4's amplification (1 + z + z^2/2 + z^3/6 +
    z^4/24)^100, z = -0.02, to round-off; exp(-2) within its fourth-order error."""
    x = integrators.integrate(lambda y: [-2.0 * y[0]], [1.0], 1.0, 0.01)
    z = -0.02
    assert x[0] == pytest.approx((1 + z + z * z / 2 + z ** 3 / 6 + z ** 4 / 24) ** 100, rel=1e-13)
    assert x[0] == pytest.approx(math.exp(-2.0), rel=1e-8)


# -- linear algebra -------------------------------------------------------------------

def test_linalg_against_numpy():
    a, b = RNG.normal(size=3), RNG.normal(size=3)
    assert linalg.matvec(linalg.Smtrx(list(a)), list(b)) == pytest.approx(np.cross(a, b), abs=1e-15)
    A = RNG.normal(size=(6, 6)) + 6 * np.eye(6)
    x = RNG.normal(size=6)
    assert linalg.matvec(A.tolist(), list(x)) == pytest.approx(A @ x, rel=1e-14)
    assert linalg.matvec6(A.tolist(), list(x)) == pytest.approx(A @ x, rel=1e-14)
    assert np.array(linalg.matmul(A.tolist(), A.tolist())) == pytest.approx(A @ A, rel=1e-13)
    assert np.array(linalg.inverse(A.tolist())) == pytest.approx(np.linalg.inv(A), rel=1e-10, abs=1e-12)
    B = [[1.0, 2.0], [3.0, 4.0]]
    assert linalg.block(B, B, B, B)[1] == [3.0, 4.0, 3.0, 4.0]
    with pytest.raises(ValueError):
        linalg.inverse([[1.0, 2.0], [2.0, 4.0]])


def test_finite_checks_name_the_value():
    assert linalg.all_finite([1.0, -2.0]) and not linalg.all_finite([1.0, math.nan]) \
        and not linalg.all_finite([math.inf])
    with pytest.raises(ModelError, match=r"tau\[2\] = nan"):
        linalg.check_finite("tau", [1.0, math.nan], ModelError)


# -- tracking metrics -----------------------------------------------------------------

def test_metrics_by_hand():
    """Two rows: errors (3, 4, 0 | 0.3, 0, 0.4 + 2 pi wrapped to 0.4) and all zero."""
    actual = np.array([[0.0, 0.0, 0.0, 0.0, 0.0, -2 * math.pi], [1.0, 1.0, 1.0, 0.1, 0.1, 0.1]])
    ref = np.array([[3.0, 4.0, 0.0, 0.3, 0.0, 0.4], [1.0, 1.0, 1.0, 0.1, 0.1, 0.1]])
    e = metrics.tracking_errors(actual, ref)
    assert e[0] == pytest.approx([3.0, 4.0, 0.0, 0.3, 0.0, 0.4])
    s = metrics.summarize(e)
    assert s["position_error_max_m"] == pytest.approx(5.0)
    assert s["position_error_rms_m"] == pytest.approx(math.sqrt(25.0 / 2))
    assert s["attitude_error_max_rad"] == pytest.approx(0.5)
    assert s["attitude_error_rms_rad"] == pytest.approx(math.sqrt(0.25 / 2))
    assert s["per_axis"]["y"] == {"max": pytest.approx(4.0), "rms": pytest.approx(math.sqrt(8.0))}
    assert math.isnan(metrics.rms([]))


def test_heading_error_of_exactly_minus_pi_is_pi():
    e = metrics.tracking_errors(np.zeros((1, 6)), np.array([[0, 0, 0, 0, 0, -math.pi]]))
    assert e[0, 5] == math.pi


def test_integer_signals_give_float_errors():
    """Whole-number signals (a CSV of integers, an Integer output): the wrapped heading error
    2 pi - 6 of headings 3 and -3 rad is kept, not truncated to an integer."""
    for actual, reference in (([[0, 0, 0, 0, 0, 3]], [[1, 2, 0, 0, 0, -3]]), ([[0, 0, 0, 0, 0, -3]], [[0, 0, 0, 0, 0, 3]])):
        e = metrics.tracking_errors(actual, reference)
        assert e.dtype == np.float64
        assert e[0, 5] == pytest.approx(math.copysign(2 * math.pi - 6, actual[0][5]), rel=1e-12)  # -6 -> 2 pi - 6


def test_vehicle_refuses_bad_parameters_with_their_names():
    p = reference_vehicle()
    for key, value, says in [("m", 0.0, "m = 0.0 must be positive"), ("I", [1.0, -1.0, 1.0], "I[2]"),
                             ("D_lin", [0.0, 0.0, -1.0, 0.0, 0.0, 0.0], "D_lin[3]"), ("W", math.inf, "W")]:
        with pytest.raises(ModelError, match=re_escape(says)):
            Vehicle(**{**p, key: value})


def re_escape(s):
    import re
    return re.escape(s)


def test_rotation_helpers_agree_with_scipy():
    from fmus.common import kinematics as kin
    phi, theta, psi = 0.3, -0.4, 2.0
    R = Rotation.from_euler("ZYX", [psi, theta, phi]).as_matrix()
    assert np.array(kin.Rzyx(phi, theta, psi)) == pytest.approx(R, abs=1e-15)
    v = RNG.normal(size=3)
    assert kin.mv3(R.tolist(), list(v)) == pytest.approx(R @ v, abs=1e-15)
    assert kin.mtv3(R.tolist(), list(v)) == pytest.approx(R.T @ v, abs=1e-15)
    assert kin.ssa(3 * math.pi) == pytest.approx(math.pi) and kin.ssa(-math.pi) == pytest.approx(math.pi)
    assert kin.ssa(0.5) == 0.5 and kin.ssa(-0.5) == -0.5


# -- guards and edges the mutation run found unchecked ------------------------------------

def odd_vehicle():
    """A vehicle with nothing symmetric to hide behind: CG and CB off the origin, W != B,
    a different damping on every axis."""
    return {**reference_vehicle(), "r_g": [0.05, -0.02, 0.1], "r_b": [0.01, 0.02, -0.05], "B": 2700.0,
            "D_lin": [10.0, 40.0, 30.0, 2.0, 8.0, 9.0], "D_quad": [20.0, 400.0, 350.0, 1.0, 60.0, 70.0]}


@pytest.mark.parametrize("name", ["m", "I", "r_g", "r_b", "W", "B", "added_mass", "D_lin", "D_quad"])
def test_a_parameter_that_is_not_finite_is_named(name):
    p = reference_vehicle()
    scalar = not isinstance(p[name], list)
    p[name] = math.nan if scalar else [p[name][0], math.nan] + list(p[name][2:])
    with pytest.raises(ModelError) as e:
        Vehicle(**p)
    assert str(e.value) == f"{name}[{1 if scalar else 2}] = nan is not finite"


def test_the_parameter_bounds_are_the_documented_ones():
    p = reference_vehicle()
    Vehicle(**{**p, "m": 0.5})  # any positive mass
    with pytest.raises(ModelError, match=re_escape("I[1] = 0.0 must be positive")):
        Vehicle(**{**p, "I": [0.0, 1.0, 1.0]})
    Vehicle(**{**p, "added_mass": [0.0] * 6, "D_lin": [0.0] * 6, "D_quad": [0.0] * 6})  # zero is allowed


@pytest.mark.parametrize("where, value, says", [("eta0", [0, math.inf, 0, 0, 0, 0], "eta0[2] = inf is not finite"),
                                                ("nu0", [math.nan] + [0] * 5, "nu0[1] = nan is not finite"),
                                                ("h", math.nan, "h[1] = nan is not finite"),
                                                ("tau", [0, 0, math.nan, 0, 0, 0], "tau[3] = nan is not finite"),
                                                ("current", [0, math.inf, 0], "current[2] = inf is not finite")])
def test_a_simulation_input_that_is_not_finite_is_named(where, value, says):
    from fmus.common.vehicle import VehicleSimulation
    args = {"eta0": [0.0] * 6, "nu0": [0.0] * 6, "h": 0.01}
    with pytest.raises(ModelError) as e:
        if where in args:
            VehicleSimulation(Vehicle(**reference_vehicle()), **{**args, where: value})
        else:
            sim = VehicleSimulation(Vehicle(**reference_vehicle()), **args)
            sim.set_inputs(value if where == "tau" else [0.0] * 6, value if where == "current" else [0.0] * 3)
    assert str(e.value) == says


def test_the_state_guards_and_their_messages():
    from fmus.common import kinematics as kin
    from fmus.common.vehicle import STATE_LIMIT, VehicleSimulation
    sim = VehicleSimulation(Vehicle(**reference_vehicle()), [0.0] * 6, [0.0] * 6)
    sim.x = [1.0, 2.0, 3.0, 0.0, 0.0, 0.0, math.nan, 0.0, 0.0, 0.0, 0.0, 0.0]
    with pytest.raises(ModelError) as e:
        sim._check_state()
    assert str(e.value) == ("the state blew up: eta = [1.0, 2.0, 3.0, 0.0, 0.0, 0.0], "
                            "nu = [nan, 0.0, 0.0, 0.0, 0.0, 0.0]")
    sim.x = [STATE_LIMIT] + [0.0] * 11  # at the limit: still a vehicle
    sim._check_state()
    sim.x = [0.0] * 4 + [kin.PITCH_LIMIT, 0.3] + [0.0] * 6
    with pytest.raises(ModelError) as e:
        sim._check_state()
    assert str(e.value) == "pitch theta = 89.00 deg reached the Euler singularity limit of +-89 deg"


def test_is_positive_definite_on_hand_made_matrices():
    from fmus.common.kinetics import is_positive_definite
    assert is_positive_definite([[0.5, 0.0], [0.0, 0.5]])
    assert is_positive_definite([[1.0, 0.9], [0.9, 1.0]])
    assert not is_positive_definite([[1.0, 2.0], [2.0, 1.0]])   # eigenvalues 3 and -1
    assert not is_positive_definite([[1.0, 1.0], [1.0, 1.0]])   # singular
    assert not is_positive_definite([[-1.0, 0.0], [0.0, 1.0]])


def test_relative_velocity_and_inverse_dynamics_against_the_numpy_model():
    """nu_r = nu - [R^T v_c; 0] (eq. 34) with scipy's R; tau = M nu' + C(nu) nu + D(nu) nu
    + g(eta) (eq. 1) with reference_model's C and g, on a vehicle with offsets."""
    p = odd_vehicle()
    veh, ref = Vehicle(**p), MatrixModel(p)
    eta = np.array([1.0, -2.0, 3.0, 0.2, -0.35, 1.1])
    nu, nu_dot, v_c = RNG.normal(0, 0.5, 6), RNG.normal(0, 0.5, 6), np.array([0.4, -0.3, 0.1])
    nu_r, vc_b = veh.relative_velocity(list(eta), list(nu), list(v_c))
    R = Rotation.from_euler("ZYX", eta[[5, 4, 3]]).as_matrix()
    assert vc_b == pytest.approx(R.T @ v_c, abs=1e-15)
    assert nu_r == pytest.approx(nu - np.concatenate([R.T @ v_c, np.zeros(3)]), abs=1e-15)
    D = (np.array(p["D_lin"]) + np.array(p["D_quad"]) * np.abs(nu)) * nu
    expected = ref.M @ nu_dot + ref.C(nu) @ nu + D + ref.g(eta)
    assert veh.inverse_dynamics(list(eta), list(nu), list(nu_dot)) == pytest.approx(expected, rel=1e-12, abs=1e-9)


def test_substeps_edges():
    assert integrators.substeps(0.3, 0.1) == [0.1, 0.1, 0.1]  # 0.3 / 0.1 = 2.9999999999999996: three steps
    assert len(integrators.substeps(0.010000001, 0.01)) == 2  # a remainder of 1e-9 s is a step
    assert integrators.substeps(0.01 + 1e-15, 0.01) == [0.01]  # below 1e-9 h it is round-off


def test_inverse_of_a_small_pivot_and_the_singular_message():
    assert linalg.inverse([[0.5, 0.0], [0.0, 0.25]]) == [[2.0, 0.0], [0.0, 4.0]]
    with pytest.raises(ValueError, match="^singular matrix$"):
        linalg.inverse([[0.0, 0.0], [0.0, 1.0]])


def test_ssa_near_minus_pi():
    from fmus.common import kinematics as kin
    assert kin.ssa(-3.0) == pytest.approx(-3.0, abs=1e-15)
    assert kin.ssa(-math.pi + 0.5) == pytest.approx(-math.pi + 0.5, abs=1e-15)


def test_the_tdc_default_is_one_sample():
    """delay_samples defaults to 1: tau_k builds on tau_(k-1)."""
    zero = [0.0] * 6
    law = control.TimeDelayControl([1.0] * 6, zero, zero, 0.01, zero, zero)
    law.update(zero, zero, [-1.0] * 6, zero, zero, zero)             # tau_1 = 0 + 1
    assert law.update(zero, zero, [-1.0] * 6, zero, zero, zero) == [2.0] * 6  # tau_2 = tau_1 + 1


def test_arc_length_at_the_joints_is_exact():
    assert trajectory.arc_length(0.5)[0] == pytest.approx(0.08 * 0.125 - 0.008 * 0.0625)
    assert trajectory.arc_length(5.0) == (5.0, 2.0, 0.0)
    assert trajectory.arc_length(27.0) == (49.0, 2.0, 0.0)


class _Series:
    """What metrics.compute reads of a recording: rows and columns by name."""

    def __init__(self, columns):
        self.columns, self.rows = columns, len(next(iter(columns.values())))

    def column(self, name):
        return np.asarray(self.columns[name], float)


def test_compute_gives_tracking_control_and_the_real_time_factor():
    cols = {f"p.eta[{i}]": [0.0, 0.0] for i in range(1, 7)}
    cols.update({f"r.ref[{i}]": [0.0, 0.0] for i in range(1, 7)})
    cols["r.ref[1]"], cols["r.ref[2]"] = [3.0, 0.0], [4.0, 0.0]
    cols.update({f"c.tau[{i}]": [float(i), -2.0 * i] for i in range(1, 7)})
    spec = {"actual": [("p", f"eta[{i}]") for i in range(1, 7)],
            "reference": [("r", f"ref[{i}]") for i in range(1, 7)],
            "command": [("c", f"tau[{i}]") for i in range(1, 7)]}
    m = analysis.compute(_Series(cols), spec, 2.0, 10.0)
    assert m["tracking"]["position_error_max_m"] == 5.0
    assert m["control"]["tau_max_abs"] == [2.0 * i for i in range(1, 7)]
    assert m["control"]["tau_rms"] == pytest.approx([math.sqrt((i * i + 4 * i * i) / 2) for i in range(1, 7)])
    assert m["wall_time_s"] == 2.0 and m["real_time_factor"] == 5.0
    assert analysis.compute(_Series(cols), spec, 0.0, 10.0)["real_time_factor"] == math.inf
    assert "tracking" not in analysis.compute(_Series(cols), {"command": spec["command"]}, 1.0, 1.0)


def test_the_smallest_rk4_step_is_allowed_and_a_smaller_one_named():
    from fmus.common.vehicle import MIN_STEP, VehicleSimulation
    VehicleSimulation(Vehicle(**reference_vehicle()), [0.0] * 6, [0.0] * 6, MIN_STEP)
    with pytest.raises(ModelError) as e:
        VehicleSimulation(Vehicle(**reference_vehicle()), [0.0] * 6, [0.0] * 6, 5e-7)
    assert str(e.value) == ("h = 5e-07 s: the RK4 step must be at least 1e-06 s (1000000 steps per simulated "
                            "second); a smaller one would run for hours")


def test_compute_reads_only_the_signals_it_is_given():
    cols = {f"p.eta[{i}]": [0.0, 1.0] for i in range(1, 7)}
    actual = [("p", f"eta[{i}]") for i in range(1, 7)]
    m = analysis.compute(_Series(cols), {"actual": actual}, 0.5, 10.0)  # no reference, no command
    assert "tracking" not in m and "control" not in m
    assert m["real_time_factor"] == 20.0
    both = analysis.compute(_Series(cols), {"actual": actual, "reference": actual}, 1.0, 1.0)
    assert both["tracking"]["position_error_max_m"] == 0.0 and "control" not in both
