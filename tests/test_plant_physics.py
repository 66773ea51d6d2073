"""The plant's maths against independent results: analytic solutions, conservation
laws, and a matrix-form implementation written here and integrated by scipy."""
import math

import numpy as np
import pytest
from reference_model import MatrixModel
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from fmus.common import kinematics as kin
from fmus.common.spheroid import lamb_k_factors, reference_vehicle
from fmus.common.vehicle import ModelError, Vehicle, VehicleSimulation


def vehicle(**over):
    p = reference_vehicle()
    p.update(over)
    return Vehicle(**p)


def run(sim, T, H=0.1):
    for _ in range(int(round(T / H))):
        sim.step(H)
    return sim


def test_reference_vehicle_matches_the_table():
    k1, k2, kp = lamb_k_factors(1.0, 0.25)
    assert (k1, k2, kp) == pytest.approx((0.081557, 0.859761, 0.607938), abs=1e-6)
    v = reference_vehicle()
    assert v["m"] == pytest.approx(268.344, abs=1e-3)
    assert v["I"] == pytest.approx([6.7086, 57.0232, 57.0232], abs=1e-4)
    assert v["added_mass"] == pytest.approx([21.885, 230.712, 230.712, 0.0, 34.667, 34.667], abs=1e-3)
    assert v["D_quad"] == pytest.approx([20.13, 402.5, 402.5, 1.0, 68.33, 68.33], rel=5e-4)  # the table rounds
    assert v["W"] == v["B"] == pytest.approx(v["m"] * 9.81)


def rigid_body_invariants(m, I_g, r_g, x):
    """Kinetic energy, inertial momentum and angular momentum about the inertial origin."""
    eta, nu = np.array(x[:6]), np.array(x[6:])
    R = Rotation.from_euler("ZYX", eta[[5, 4, 3]]).as_matrix()
    v, w = nu[:3], nu[3:]
    r_g = np.array(r_g)
    v_cg = R @ (v + np.cross(w, r_g))
    p = m * v_cg
    r_cg = eta[:3] + R @ r_g
    h = np.cross(r_cg, p) + R @ (np.diag(I_g) @ w)
    T = 0.5 * m * v_cg @ v_cg + 0.5 * w @ np.diag(I_g) @ w
    return T, p, h


def test_free_rigid_body_conserves_energy_momentum_and_angular_momentum():
    m, I_g, r_g = 200.0, [10.0, 40.0, 55.0], [0.05, -0.02, 0.1]
    veh = vehicle(m=m, I=I_g, r_g=r_g, W=0.0, B=0.0, added_mass=[0.0] * 6,
                  D_lin=[0.0] * 6, D_quad=[0.0] * 6)
    sim = VehicleSimulation(veh, [1.0, -2.0, 0.5, 0.1, -0.2, 0.3], [0.5, -0.3, 0.2, 0.4, 0.3, -0.5])
    T0, p0, h0 = rigid_body_invariants(m, I_g, r_g, sim.x)
    run(sim, 10.0)
    T1, p1, h1 = rigid_body_invariants(m, I_g, r_g, sim.x)
    assert abs(T1 - T0) / T0 < 1e-7
    assert np.linalg.norm(p1 - p0) / np.linalg.norm(p0) < 1e-7
    assert np.linalg.norm(h1 - h0) / np.linalg.norm(h0) < 1e-7


def test_linear_surge_damping_decays_exponentially():
    """(m + X_u') u' = -d u: u = u0 exp(-d t / (m + X_u')), with m = 200 kg and an added mass
    of 20 kg given here, so that the inertia is not the code's own (issue 17)."""
    d, m, a = 10.0, 200.0, 20.0
    veh = vehicle(m=m, W=m * 9.81, B=m * 9.81, added_mass=[a, 0, 0, 0, 0, 0], D_lin=[d, 0, 0, 0, 0, 0],
                  D_quad=[0.0] * 6)
    sim = VehicleSimulation(veh, [0.0] * 6, [1.5, 0, 0, 0, 0, 0])
    for k in range(1, 101):
        sim.step(0.1)
        t = 0.1 * k
        assert sim.nu[0] == pytest.approx(1.5 * math.exp(-d * t / (m + a)), abs=1e-8)


def test_constant_surge_thrust_reaches_the_drag_balance_speed():
    tau = 150.0
    ref = reference_vehicle()
    dl, dq = ref["D_lin"][0], ref["D_quad"][0]
    u_star = (-dl + math.sqrt(dl * dl + 4.0 * dq * tau)) / (2.0 * dq)
    sim = VehicleSimulation(vehicle(), [0.0] * 6, [0.0] * 6)
    sim.set_inputs([tau, 0, 0, 0, 0, 0], [0, 0, 0])
    run(sim, 200.0, H=1.0)
    assert dl * sim.nu[0] + dq * sim.nu[0] * abs(sim.nu[0]) == pytest.approx(tau, rel=1e-6)
    assert sim.nu[0] == pytest.approx(u_star, rel=1e-6)


def test_full_model_matches_an_independent_matrix_model_under_solve_ivp():
    p = reference_vehicle()
    p.update(r_g=[0.02, -0.01, 0.05], r_b=[0.0, 0.0, -0.02], W=p["W"] * 1.01)
    tau = np.array([80.0, -40.0, 30.0, 2.0, -8.0, 10.0])
    v_c = np.array([0.3, -0.2, 0.1])
    eta0 = np.array([1.0, 2.0, -1.0, 0.05, -0.1, 0.4])
    nu0 = np.array([0.2, 0.1, -0.05, 0.02, 0.03, -0.04])
    ref = MatrixModel(p)
    x0 = np.concatenate([eta0, nu0 - np.concatenate([ref.R(eta0).T @ v_c, np.zeros(3)])])
    times = np.arange(1, 21) * 1.0
    sol = solve_ivp(ref.rhs, (0, 20), x0, args=(tau, v_c), method="DOP853",
                    rtol=1e-11, atol=1e-12, t_eval=times)
    sim = VehicleSimulation(Vehicle(**p), list(eta0), list(nu0))
    sim.set_inputs(list(tau), list(v_c))
    for k, t in enumerate(times):
        sim.step(1.0)
        eta_ref = sol.y[:6, k]
        nu_ref = sol.y[6:, k] + np.concatenate([ref.R(eta_ref).T @ v_c, np.zeros(3)])
        assert np.max(np.abs(np.array(sim.eta) - eta_ref)) < 1e-6, t
        assert np.max(np.abs(np.array(sim.nu) - nu_ref)) < 1e-6, t
    # the accelerations of the outputs against the matrix model at the final state
    x = np.concatenate([sim.eta, np.array(sim.nu) - np.concatenate([ref.R(sim.eta).T @ v_c, np.zeros(3)])])
    d = ref.rhs(0, x, tau, v_c)
    assert np.allclose(sim.eta_dot, d[:6], atol=1e-12)
    h = 1e-6  # eta'' by central differences of eta' along the trajectory
    xp, xm = x + h * ref.rhs(0, x, tau, v_c), x - h * ref.rhs(0, x, tau, v_c)
    eta_ddot_fd = (ref.rhs(0, xp, tau, v_c)[:6] - ref.rhs(0, xm, tau, v_c)[:6]) / (2 * h)
    assert np.allclose(sim.eta_ddot, eta_ddot_fd, atol=1e-6)


def test_coriolis_forms_agree_and_do_no_work():
    """Fossen's m2c(M, nu) equals the textbook C_RB + C_A of the matrix model; the expanded
    coriolis_times used in the RK4 equals m2c(M, nu) nu; and nu^T C(nu) nu = 0."""
    from fmus.common.kinetics import coriolis_times, m2c
    p = reference_vehicle()
    p.update(r_g=[0.02, -0.01, 0.05])
    veh, ref = Vehicle(**p), MatrixModel(p)
    nu = np.array([0.7, -0.2, 0.3, 0.1, -0.4, 0.25])
    C = np.array(m2c(veh.M, list(nu)))
    assert np.allclose(C, ref.C(nu), atol=1e-12)
    assert np.allclose(coriolis_times(veh.M_sym, list(nu)), C @ nu, atol=1e-12)
    assert abs(nu @ C @ nu) < 1e-12


def test_vehicle_in_a_current_ends_up_drifting_with_the_water():
    v_c = [0.7071, 0.7071, 0.0]
    sim = VehicleSimulation(vehicle(), [0.0] * 6, [0.0] * 6)
    sim.set_inputs([0.0] * 6, v_c)
    run(sim, 300.0, H=1.0)
    nu_r, _ = sim.vehicle.relative_velocity(sim.eta, sim.nu, v_c)
    assert max(abs(v) for v in nu_r) < 1e-3
    assert sim.eta_dot[:3] == pytest.approx(v_c, abs=1e-3)


def test_jacobian_helpers_against_numpy():
    eta = [0.0, 0.0, 0.0, 0.3, -0.4, 2.0]
    nu = [0.5, -0.2, 0.1, 0.3, -0.1, 0.2]
    ref = MatrixModel(reference_vehicle())
    J = ref.J(eta)
    assert np.allclose(kin.J_times(eta, nu), J @ nu, atol=1e-14)
    assert np.allclose(kin.Jinv_times(eta, nu), np.linalg.solve(J, nu), atol=1e-14)
    # J' by differentiating J(eta(t)) along eta' = J nu
    h = 1e-6
    e = np.array(eta)
    ed = J @ nu
    Jdot = (ref.J(e + h * ed) - ref.J(e - h * ed)) / (2 * h)
    assert np.allclose(kin.Jdot_times(eta, nu, nu), Jdot @ nu, atol=1e-8)


@pytest.mark.parametrize("angle, wrapped", [(0.0, 0.0), (math.pi, math.pi), (-math.pi, math.pi),
                                            (3 * math.pi / 2, -math.pi / 2), (7.0, 7.0 - 2 * math.pi)])
def test_ssa_wraps_to_minus_pi_pi(angle, wrapped):
    assert kin.ssa(angle) == pytest.approx(wrapped, abs=1e-12)


@pytest.mark.parametrize("over, word", [
    ({"m": 0.0}, "m = 0.0"), ({"I": [1.0, -1.0, 1.0]}, "I[2]"),
    ({"added_mass": [-1.0, 0, 0, 0, 0, 0]}, "added_mass[1]"),
    ({"D_quad": [0, 0, -2.0, 0, 0, 0]}, "D_quad[3]"), ({"W": float("nan")}, "W[1] = nan")])
def test_bad_parameters_raise_with_the_name(over, word):
    with pytest.raises(ModelError, match=word.replace("[", r"\[").replace("]", r"\]")):
        vehicle(**over)


def test_euler_singularity_is_an_error():
    sim = VehicleSimulation(vehicle(), [0.0] * 6, [0.0] * 6)
    sim.set_inputs([0, 0, 0, 0, 400.0, 0], [0, 0, 0])
    with pytest.raises(ModelError, match="singularity"):
        run(sim, 30.0)


def test_the_fused_state_derivative_is_the_equations_bit_for_bit():
    """Vehicle.state_derivative (the RK4 hot path, written out for speed) equals kin.J_times
    and Vehicle.nu_dot, the equations one function each, to the last bit: 2000 random
    states, commands and currents, on the reference vehicle and on one with an offset CG,
    buoyancy off the CG and different damping per axis."""
    rng = np.random.default_rng(17)
    vehicles = [vehicle(), vehicle(r_g=[0.05, -0.02, 0.1], r_b=[0.01, 0.02, -0.05], B=2700.0,
                                   D_lin=[10.0, 40.0, 30.0, 2.0, 8.0, 9.0],
                                   D_quad=[20.0, 400.0, 350.0, 1.0, 60.0, 70.0])]
    for _ in range(1000):
        x = list(rng.normal(0.0, [5, 5, 5, 0.5, 0.5, 3, 1, 1, 1, 0.5, 0.5, 0.5]))
        tau, v_c = list(rng.normal(0.0, 300.0, 6)), list(rng.normal(0.0, 1.0, 3))
        for veh in vehicles:
            expected = kin.J_times(x[0:6], x[6:12]) + veh.nu_dot(x[0:6], x[6:12], tau, v_c)
            got = veh.state_derivative(x, tau, v_c)
            assert [float(a).hex() for a in got] == [float(b).hex() for b in expected]


def test_eta_ddot_is_jdot_and_j_bit_for_bit():
    """kin.eta_ddot (the plant's output eta'', trigonometry shared) equals
    Jdot_times(eta, nu, nu) + J_times(eta, nu') to the last bit on 2000 random states."""
    rng = np.random.default_rng(23)
    for _ in range(2000):
        eta, nu, nu_dot = list(rng.normal(0, [5, 5, 5, 0.5, 0.5, 3])), list(rng.normal(0, 1, 6)), list(rng.normal(0, 1, 6))
        expected = [a + b for a, b in zip(kin.Jdot_times(eta, nu, nu), kin.J_times(eta, nu_dot))]
        assert [x.hex() for x in kin.eta_ddot(eta, nu, nu_dot)] == [float(x).hex() for x in expected]
