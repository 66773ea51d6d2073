"""Issue 14: the general plant, the vehicle files, the per-vehicle FMUs, the thrusters and
the validation on every vehicle, each against an independent source: the numpy model of
reference_model.py under scipy, conservation laws, closed forms, the UUV Simulator's own
allocation matrix, hand-computed allocations and lags."""
import math
import zipfile
from xml.etree import ElementTree as ET

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu
from reference_model import MatrixModel
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from fmus import vehicles
from fmus.common import thrusters as thr
from fmus.common.spheroid import reference_vehicle
from fmus.common.vehicle import ModelError, Vehicle, VehicleSimulation

REXROV = vehicles.load("rexrov").parameters
BLUEROV2 = vehicles.load("bluerov2_heavy")


def general_vehicle():
    """RexROV's full M_A and products of inertia, with damping coupled on every axis and
    the CG off the origin: nothing diagonal left to hide behind."""
    p = dict(REXROV)
    rng = np.random.default_rng(7)
    for name, scale in (("D_lin_coupling", 20.0), ("D_quad_coupling", 60.0)):
        C = rng.uniform(-scale, scale, (6, 6))
        np.fill_diagonal(C, 0.0)
        p[name] = C.tolist()
    p["r_g"] = [0.02, -0.01, 0.03]
    return p


def test_the_general_plant_matches_the_independent_matrix_model_under_solve_ivp():
    p = general_vehicle()
    ref = MatrixModel(p)
    tau = np.array([900.0, -400.0, 600.0, 150.0, -200.0, 120.0])
    v_c = np.array([0.3, -0.2, 0.1])
    eta0 = np.array([1.0, 2.0, -1.0, 0.05, -0.1, 0.4])
    nu0 = np.array([0.3, 0.1, -0.05, 0.02, 0.03, -0.04])
    x0 = np.concatenate([eta0, nu0 - np.concatenate([ref.R(eta0).T @ v_c, np.zeros(3)])])
    times = np.arange(1, 11) * 1.0
    sol = solve_ivp(ref.rhs, (0, 10), x0, args=(tau, v_c), method="DOP853", rtol=1e-11, atol=1e-12, t_eval=times)
    sim = VehicleSimulation(Vehicle(**p), list(eta0), list(nu0))
    sim.set_inputs(list(tau), list(v_c))
    for k, t in enumerate(times):
        sim.step(1.0)
        nu_ref = sol.y[6:, k] + np.concatenate([ref.R(sol.y[:6, k]).T @ v_c, np.zeros(3)])
        assert np.max(np.abs(np.array(sim.eta) - sol.y[:6, k])) < 1e-6, t
        assert np.max(np.abs(np.array(sim.nu) - nu_ref)) < 1e-6, t
    assert max(abs(x) for x in sim.nu) > 0.1  # it moved: the comparison meant something


def test_the_general_vehicles_nu_dot_and_inverse_dynamics_are_the_numpy_models():
    """Vehicle.nu_dot (in a current) and inverse_dynamics, the one-function-per-equation
    forms that the computed-torque baseline uses, on the coupled vehicle: eq. (1) with
    reference_model's M, C, D_L + Q (|nu| o nu) and g."""
    p = general_vehicle()
    veh, ref = Vehicle(**p), MatrixModel(p)
    eta = np.array([1.0, -2.0, 3.0, 0.2, -0.35, 1.1])
    nu, nu_dot = np.array([0.4, -0.3, 0.2, 0.05, -0.08, 0.1]), np.array([0.1, 0.2, -0.1, 0.03, 0.01, -0.02])
    tau, v_c = np.array([900.0, -400.0, 600.0, 150.0, -200.0, 120.0]), np.array([0.3, -0.2, 0.1])
    D = ref.D_L @ nu + ref.Q @ (np.abs(nu) * nu)
    expected = ref.M @ nu_dot + ref.C(nu) @ nu + D + ref.g(eta)
    assert veh.inverse_dynamics(list(eta), list(nu), list(nu_dot)) == pytest.approx(expected, rel=1e-12, abs=1e-8)
    x = np.concatenate([eta, nu - np.concatenate([ref.R(eta).T @ v_c, np.zeros(3)])])
    nu_r_dot = ref.rhs(0.0, x, tau, v_c)[6:]
    omega = nu[3:]
    vc_b = ref.R(eta).T @ v_c
    expected = nu_r_dot + np.concatenate([np.cross(vc_b, omega), np.zeros(3)])  # d/dt (R^T v_c) = -omega x R^T v_c
    assert veh.nu_dot(list(eta), list(nu), list(tau), list(v_c)) == pytest.approx(expected, rel=1e-10, abs=1e-12)


def test_a_free_body_with_full_added_mass_conserves_energy_and_impulse():
    """Kirchhoff's equations: with no damping, no restoring force and no current, the
    kinetic energy 1/2 nu^T M nu and the linear impulse R (M11 nu1 + M12 nu2) are constant,
    for any symmetric M (Fossen 2021, sec. 6.3; Lamb, art. 124)."""
    p = dict(REXROV, W=0.0, B=0.0, D_lin=[0.0] * 6, D_quad=[0.0] * 6)
    veh = Vehicle(**p)
    M = np.array(veh.M)
    sim = VehicleSimulation(veh, [0.0, 0.0, 0.0, 0.1, -0.2, 0.3], [0.5, -0.3, 0.2, 0.2, 0.15, -0.25], h=0.005)

    def invariants(x):
        eta, nu = np.array(x[:6]), np.array(x[6:])
        R = Rotation.from_euler("ZYX", eta[[5, 4, 3]]).as_matrix()
        return 0.5 * nu @ M @ nu, R @ (M[:3] @ nu)

    E0, P0 = invariants(sim.x)
    for _ in range(100):
        sim.step(0.1)
    E1, P1 = invariants(sim.x)
    assert abs(E1 - E0) / E0 < 1e-8
    assert np.linalg.norm(P1 - P0) / np.linalg.norm(P0) < 1e-8
    assert abs(sim.x[9] - 0.2) > 0.01  # the coupling turned the body: not a trivial motion


def test_the_bluerov2_reaches_the_drag_balance_speed_of_its_published_damping():
    """Surge thrust F against X_u u + X_|u|u |u| u: u = (-X_u + sqrt(X_u^2 + 4 X_|u|u F)) / (2 X_|u|u),
    heave thrust holding W - B."""
    p = BLUEROV2.parameters
    F = 50.0
    Xu, Xuu = 13.7, 141.0  # von Benzon et al. 2022 (vehicles/bluerov2_heavy.yaml)
    sim = VehicleSimulation(Vehicle(**p), [0.0] * 6, [0.0] * 6)
    sim.set_inputs([F, 0.0, -(p["W"] - p["B"]), 0.0, 0.0, 0.0], [0.0] * 3)
    for _ in range(60):
        sim.step(1.0)
    assert sim.nu[0] == pytest.approx((-Xu + math.sqrt(Xu * Xu + 4 * Xuu * F)) / (2 * Xuu), rel=1e-9)


def test_a_non_symmetric_added_mass_counts_by_its_symmetric_part():
    p = dict(REXROV)
    C = [row[:] for row in p["added_mass_coupling"]]
    C[2][5], C[5][2] = 10.774, 10.775  # RexROV's published pair, before any rounding of ours
    a = Vehicle(**dict(p, added_mass_coupling=C)).M
    C[2][5] = C[5][2] = 0.5 * (10.774 + 10.775)
    assert a == Vehicle(**dict(p, added_mass_coupling=C)).M


@pytest.mark.parametrize("name,values,word", [
    ("added_mass_coupling", lambda C: C[1].__setitem__(1, 5.0),
     "added_mass_coupling[2,2] = 5.0 must be 0: the diagonal is in added_mass"),
    ("D_quad_coupling", lambda C: C[4].__setitem__(4, -1.0), "D_quad_coupling[5,5] = -1.0 must be 0: the diagonal is in D_quad"),
    ("D_lin_coupling", lambda C: C[0].__setitem__(3, math.nan), "D_lin_coupling[1,4] = nan is not finite"),
    ("D_lin_coupling", lambda C: C[3].pop(), "D_lin_coupling must be 6 x 6"),   # six rows, one of five
    ("D_lin_coupling", lambda C: C.pop(), "D_lin_coupling must be 6 x 6"),      # five rows of six
])
def test_bad_coupling_matrices_are_named(name, values, word):
    C = [[0.0] * 6 for _ in range(6)]
    values(C)
    with pytest.raises(ModelError) as e:
        Vehicle(**dict(reference_vehicle(), **{name: C}))
    assert str(e.value) == word


def test_products_of_inertia_are_checked_and_named():
    with pytest.raises(ModelError) as e:
        Vehicle(**dict(reference_vehicle(), I_prod=[0.0, math.inf, 0.0]))
    assert str(e.value).startswith("I_prod[2] = inf")
    # |Ixy| > sqrt(Ix Iy): the inertia tensor, and so M, is not positive definite
    ref = reference_vehicle()
    with pytest.raises(ModelError) as e:
        Vehicle(**dict(ref, I_prod=[2 * math.sqrt(ref["I"][0] * ref["I"][1]) + 50.0, 0.0, 0.0]))
    assert str(e.value) == "M = M_RB + M_A is not positive definite (check I, I_prod, r_g and the added mass)"


def test_the_native_plant_of_a_general_vehicle_is_its_twin_bit_for_bit(fmus):
    """RexROV's native plant with damping coupled on every axis, against the Python FMU."""
    from fmus.native import build as native
    p = general_vehicle()
    start = {f"{n}[{i + 1},{j + 1}]": p[n][i][j] for n in ("D_lin_coupling", "D_quad_coupling")
             for i in range(6) for j in range(6) if i != j}
    start.update({"r_g[1]": 0.02, "r_g[2]": -0.01, "r_g[3]": 0.03, "tau[1]": 900.0, "tau[3]": 600.0,
                  "tau[5]": -200.0, "nu0[1]": 0.3, "nu0[6]": -0.04})
    out = ["eta[1]", "eta[3]", "eta[5]", "nu[2]", "nu[4]", "nu_dot[6]", "eta_ddot[1]"]
    py = simulate_fmu(str(fmus["UnderwaterVehicle_rexrov"]), stop_time=3.0, output_interval=0.5,
                      start_values=start, output=out)
    c = simulate_fmu(str(native.build(["UnderwaterVehicle_rexrov"])["UnderwaterVehicle_rexrov"]), stop_time=3.0,
                     output_interval=0.5, start_values=start, output=out)
    assert all((py[n] == c[n]).all() for n in out) and abs(py["nu[4]"][-1]) > 1e-3


# -- vehicle files ---------------------------------------------------------------------

def test_the_spheroid_file_is_the_reference_vehicle_of_the_paper_scenarios():
    v = vehicles.load("spheroid").parameters
    for k, x in reference_vehicle().items():
        assert np.allclose(v[k], x, rtol=1e-14, atol=0), k


def test_rexrov_is_turned_from_ros_axes_into_fossens():
    """x forward, y left, z up -> y starboard, z down: positions and the CB flip y and z,
    the products I_xy and I_xz flip, I_yz does not; M_A's elements flip when one of their
    two axes (v, w, q, r) is flipped."""
    assert REXROV["r_b"] == [0.0, 0.0, -0.3]                   # the CB 0.3 m above the CG
    assert REXROV["I_prod"] == [1.44, 33.41, -2.6]
    C = REXROV["added_mass_coupling"]
    assert C[0][1] == 6.8773 and C[0][2] == 103.32 and C[0][4] == 165.54 and C[1][2] == 51.29
    assert C[1][3] == -409.44 and C[3][4] == 10.027
    assert REXROV["added_mass"] == [779.79, 1222.0, 3659.9, 534.9, 842.69, 224.32]
    assert REXROV["W"] == pytest.approx(1862.87 * 9.81) and REXROV["B"] == pytest.approx(1028 * 9.81 * 1.83826)


def test_rexrov_allocation_matrix_is_the_uuv_simulators():
    """Our T from the thruster joints against the UUV Simulator's own TAM
    (uuv_thruster_manager/config/rexrov/TAM.yaml, in ROS axes: rows y, z, q, r flip)."""
    t = vehicles.load("rexrov").thrusters
    T = np.array(thr.allocation_matrix(t["positions"], t["directions"]))
    flip = np.array([1, -1, -1, 1, -1, -1])[:, None]
    tam_col1 = [0.15974268848446743, -0.2136101154609486, 0.9637701967007046, 0.4352320257020549,
                0.9430934973994073, 0.13688862492470316]
    tam_col5 = [0.7071068613706476, 0.7071067010024383, 0.0, -0.09121676442931455, 0.09121678511681354,
                -0.6487987634902757]
    assert np.allclose(T[:, 0], (flip[:, 0] * tam_col1), atol=2e-6)
    assert np.allclose(T[:, 4], (flip[:, 0] * tam_col5), atol=2e-6)


@pytest.mark.parametrize("edit,words", [
    (lambda d: d["coefficients"]["m"].pop("source"),
     "coefficients.m: expected {value, unit, and source (paper, table, page) or estimated (how)}"),
    (lambda d: d["coefficients"]["I"].__setitem__("unit", "g.cm2"), "coefficients.I.unit: expected 'kg.m2'"),
    (lambda d: d["coefficients"]["D_lin"].__setitem__("value", [1, 2]), "coefficients.D_lin.value: expected 6 numbers"),
    (lambda d: d.__setitem__("frame", "enu"), "frame: expected one of ['fossen', 'x-forward-y-left-z-up'], not 'enu'"),
    (lambda d: d["coefficients"].__setitem__("mass", {}), "unknown key 'coefficients.mass'"),
    (lambda d: d["coefficients"].pop("D_quad"), "coefficients: 'D_quad' is a required property"),
    (lambda d: d["thrusters"]["units"][0].__setitem__("rpy_deg", [0, 0, 0]),
     "thrusters.units.0: expected {position: [x, y, z], direction: [x, y, z]} or"),
    (lambda d: d["thrusters"]["layout"].clear(), "thrusters.layout: expected where the layout comes from"),
    (lambda d: d["thrusters"]["units"][0].__setitem__("direction", [0, 0, 0]), "thrusters.units[1].direction: a zero vector"),
])
def test_a_bad_vehicle_file_gets_one_line_naming_file_and_key(tmp_path, edit, words):
    import yaml
    data = yaml.safe_load(vehicles.path_of("bluerov2_heavy").read_text())
    edit(data)
    f = tmp_path / "mine.yaml"
    f.write_text(yaml.safe_dump(data))
    with pytest.raises(vehicles.VehicleFileError) as e:
        vehicles.load(f)
    assert str(e.value).startswith(str(f)) and words in str(e.value) and "\n" not in str(e.value)


def test_each_vehicle_builds_a_clean_plant_fmu_with_its_coefficients(fmus):
    for name in vehicles.names():
        fmu = fmus[f"UnderwaterVehicle_{name}"]
        assert validate_fmu(str(fmu)) == [], name
        with zipfile.ZipFile(fmu) as z:
            starts = {sv.get("name"): float(next(iter(sv)).get("start"))
                      for sv in ET.fromstring(z.read("modelDescription.xml")).iter("ScalarVariable")
                      if next(iter(sv)).get("start") is not None}
        p = vehicles.load(name).parameters
        assert starts["m"] == p["m"] and starts["I[3]"] == p["I"][2] and starts["B"] == p["B"]
        assert starts["added_mass_coupling[2,4]"] == p["added_mass_coupling"][1][3]
        assert starts["I_prod[2]"] == p["I_prod"][1]


# -- thrusters -------------------------------------------------------------------------

def test_allocation_by_hand_on_the_bluerov2():
    t = BLUEROV2.thrusters
    T = thr.allocation_matrix(t["positions"], t["directions"])
    s = math.sqrt(0.5)  # front right at (0.156, 0.111, 0.085) pushing (s, -s, 0): r x d by hand
    assert np.allclose([row[0] for row in T], [s, -s, 0.0, 0.085 * s, 0.085 * s, -0.156 * s - 0.111 * s])
    P = thr.pseudo_inverse(T)
    assert np.allclose(np.array(T) @ np.array(P), np.eye(6), atol=1e-12)   # T T^+ = I: fully actuated
    tau = [40.0, 0.0, 0.0, 0.0, 0.0, 0.0]  # pure surge: the four horizontal thrusters alike, 40 / (4 s)
    u = np.array(P) @ tau
    assert np.allclose(u[:4], 40.0 / (4 * s)) and np.allclose(np.array(T) @ u, tau)
    u = [1.0, -2.0, 0.5, 0.0, 3.0, 0.0, 0.0, -1.0]  # thr.applied is T u; its surge by hand
    assert thr.applied(T, u) == pytest.approx(np.array(T) @ u, rel=1e-15, abs=1e-15)
    assert thr.applied(T, u)[0] == pytest.approx(s * (1.0 - 2.0 + 0.5 + 0.0), rel=1e-12)  # surge: the four at +45 or -45 deg


UNDER_ACTUATED = ("the thrusters do not reach all six degrees of freedom (T T^T is singular): check their "
                  "positions and directions")


def test_an_under_actuated_layout_is_refused():
    with pytest.raises(thr.ThrusterError) as e:
        thr.pseudo_inverse(thr.allocation_matrix([[1, 0, 0], [-1, 0, 0]], [[1, 0, 0], [1, 0, 0]]))
    assert str(e.value) == UNDER_ACTUATED


def test_a_nearly_singular_allocation_is_refused_though_its_inverse_is_finite():
    """Two rows of T equal but for 1e-6: T T^T inverts to finite numbers, but (T T^T) inv
    is off the identity by 4e-3 (numpy agrees that the matrix is singular to working precision)."""
    rng = np.random.default_rng(1)
    T = rng.normal(size=(6, 8))
    T[5] = T[4] + 1e-6 * rng.normal(size=8)
    assert np.linalg.cond(T @ T.T) > 1e11
    with pytest.raises(thr.ThrusterError) as e:
        thr.pseudo_inverse(T.tolist())
    assert str(e.value) == UNDER_ACTUATED


def test_saturation_clips_or_scales_by_hand():
    u, lo, hi = [60.0, -50.0, 10.0], [-40.0] * 3, [50.0] * 3
    assert thr.saturate(u, lo, hi, thr.CLIP) == [50.0, -40.0, 10.0]
    assert thr.saturate(u, lo, hi, thr.SCALE) == pytest.approx([48.0, -40.0, 8.0])  # the worst: -50 -> -40, x 0.8
    assert thr.beyond_limits(u, lo, hi) == 2 and thr.beyond_limits([50.0, -40.0, 0.0], lo, hi) == 0  # limits reachable
    assert thr.saturate([100.0, -10.0], [-50.0] * 2, [50.0] * 2, thr.SCALE) == [50.0, -5.0]  # the upper limit binds
    assert thr.saturate([30.0, -10.0], [-50.0] * 2, [50.0] * 2, thr.SCALE) == [30.0, -10.0]  # within: unchanged
    # a thruster that may not push at all (limits 0, 0) and sits at 0 does not scale the others
    assert thr.saturate([0.0, 20.0], [0.0, -50.0], [0.0, 50.0], thr.SCALE) == [0.0, 20.0]


def test_the_lag_its_rate_and_its_mean_are_the_first_order_closed_forms():
    u1 = thr.lag([0.0], [10.0], 0.1, 0.05)[0]
    assert u1 == pytest.approx(10.0 * (1 - math.exp(-2.0)), rel=1e-15)
    mean = thr.mean_over_step([0.0], [10.0], 0.1, 0.05)[0]  # (1/H) int_0^H 10 (1 - e^(-t/T)) dt
    assert mean == pytest.approx(10.0 * (1 - 0.05 / 0.1 * (1 - math.exp(-2.0))), rel=1e-14)
    assert thr.lag([3.0], [10.0], 0.1, 0.0) == [10.0] and thr.mean_over_step([3.0], [10.0], 0.1, 0.0) == [10.0]
    # u' = (u_c - u) / T by hand, and the lag's slope at the start (a difference quotient)
    assert thr.rate([0.0, 4.0], [10.0, -2.0], 0.05) == pytest.approx([200.0, -120.0], rel=1e-15)
    h = 1e-7
    slope = [(x - u) / h for x, u in zip(thr.lag([0.0, 4.0], [10.0, -2.0], h, 0.05), [0.0, 4.0])]
    assert slope == pytest.approx(thr.rate([0.0, 4.0], [10.0, -2.0], 0.05), rel=1e-5)
    assert thr.rate([3.0, 1.0], [10.0, 2.0], 0.0) == [0.0, 0.0]  # no lag: u is u_c at once, it does not move


def test_the_thrusters_fmu_lags_saturates_and_applies(fmus):
    """RexROV's thrusters (T_u = 0.05 s, 2000 N) given a surge command beyond their reach."""
    t = vehicles.load("rexrov").thrusters
    T, P = np.array(thr.allocation_matrix(t["positions"], t["directions"])), np.array(thr.pseudo_inverse(
        thr.allocation_matrix(t["positions"], t["directions"])))
    tau_c = np.array([20000.0, 0, 0, 0, 0, 0])
    u_c = np.clip(P @ tau_c, -2000.0, 2000.0)
    assert np.max(np.abs(P @ tau_c)) > 2000.0  # the command saturates
    res = simulate_fmu(str(fmus["Thrusters_rexrov"]), stop_time=0.3, output_interval=0.1,
                       start_values={"tau_c[1]": 20000.0}, output=[f"u[{k}]" for k in range(1, 9)] +
                       [f"tau[{i}]" for i in range(1, 7)] + ["saturated"])
    assert list(res["saturated"][1:]) == [np.sum(np.abs(P @ tau_c) > 2000.0)] * 3
    state = np.zeros(8)
    for row in res[1:]:  # each step: the mean over it of the exact lag, then the state at its end
        a = math.exp(-0.1 / 0.05)
        mean = u_c + (state - u_c) * (0.05 / 0.1) * (1 - a)
        state = u_c + (state - u_c) * a
        assert np.allclose([row[f"u[{k}]"] for k in range(1, 9)], mean, rtol=1e-12, atol=1e-9)
        assert np.allclose([row[f"tau[{i}]"] for i in range(1, 7)], T @ mean, rtol=1e-12, atol=1e-6)


# -- validation on every vehicle -------------------------------------------------------

@pytest.fixture(scope="module")
def vehicle_reports(fmus, tmp_path_factory):
    from study.validation.harness import validate
    out = {}
    for ctrl in ("TDCController", "PDController"):
        report, code = validate(fmus[ctrl], out=tmp_path_factory.mktemp(ctrl), log=lambda *a: None,
                                vehicles=["bluerov2_heavy", "rexrov"])
        out[ctrl] = (report, code)
    return out


def test_our_tdc_passes_on_every_vehicle_with_and_without_thrusters(vehicle_reports):
    report, code = vehicle_reports["TDCController"]
    assert code == 0, [c["reason"] for c in report["cases"] if not c["passed"]]
    names = {c["name"] for c in report["cases"]}
    assert {"bluerov2_heavy/helix_nominal", "bluerov2_heavy/thrusters/helix_nominal", "rexrov/thrusters/step_z"} <= names
    assert report["vehicles"] == ["bluerov2_heavy", "rexrov"]
    assert all(p["in_unit_disc"] for p in report["condition_26"]["plants"])


def test_the_pd_baseline_fails_the_helix_on_every_vehicle(vehicle_reports):
    report, code = vehicle_reports["PDController"]
    assert code == 1
    helix = [c for c in report["cases"] if "/helix" in c["name"] or "/thrusters/helix" in c["name"]]
    assert len(helix) == 12 and not any(c["passed"] for c in helix)
    worst = max(k["value"] for c in helix for k in c["criteria"] if k["name"] == "position_error_max_m")
    assert worst > 0.5  # metres, not millimetres: no estimate of the dynamics
