"""Controllers: the law against eq. (33) term by term, each FMU alone against hand-computed
values, closed loops through the FMUs, bad input."""
import math

import numpy as np
import pytest
from fmi_helpers import FMICallException, SingleFMU, closed_loop, tracking_errors
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu
from reference_model import MatrixModel

from fmus.common.control import TimeDelayControl
from fmus.common.spheroid import reference_vehicle, rigid_body_diagonal
from fmus.common.trajectory import helix
from fmus.common.vehicle import Vehicle, VehicleSimulation

M_RB = rigid_body_diagonal(reference_vehicle())
CONTROLLERS = ["TDCController", "PDController", "ComputedTorqueController"]


def J_numpy(eta):
    return MatrixModel(reference_vehicle()).J(eta)


@pytest.mark.parametrize("name", CONTROLLERS)
def test_controller_fmus_are_valid(fmus, name):
    assert validate_fmu(str(fmus[name])) == []


def test_tdc_equals_eq33_term_by_term():
    """tau = M_RB J^-1(t) u(t) + tau(t - lambda) - M_RB J^-1 eta''(t - lambda), where the
    acceleration sample is the one tau(t - lambda) produced, measured at t_k (with J there)."""
    rng = np.random.default_rng(1)
    Kp, Kd = rng.uniform(1, 3, 6), rng.uniform(1, 4, 6)
    law = TimeDelayControl(M_RB, Kp, Kd, 0.1, [0.0] * 6, [5.0, -3.0, 1.0, 0.2, -0.4, 0.3])
    tau_prev = np.array(law.tau)
    for _ in range(5):
        eta = rng.uniform(-0.5, 0.5, 6)
        eta_dot, eta_ddot = rng.normal(size=6), rng.normal(size=6)
        ref, ref_d, ref_dd = rng.uniform(-0.5, 0.5, 6), rng.normal(size=6), rng.normal(size=6)
        u = ref_dd + Kd * (ref_d - eta_dot) + Kp * (ref - eta)  # eq. (11); errors < pi, no wrap
        Jinv = np.linalg.inv(J_numpy(eta))
        expected = np.diag(M_RB) @ Jinv @ u + tau_prev - np.diag(M_RB) @ Jinv @ eta_ddot
        tau = law.update(list(eta), list(eta_dot), list(eta_ddot), list(ref), list(ref_d), list(ref_dd))
        assert np.allclose(tau, expected, rtol=1e-12, atol=1e-9)
        tau_prev = expected


def test_tdc_wraps_the_heading_error():
    law = TimeDelayControl(M_RB, [1.0] * 6, [0.0] * 6, 0.01, [0.0] * 6, [0.0] * 6)
    eta = [0, 0, 0, 0, 0, math.pi - 0.1]
    tau = law.update(eta, [0] * 6, [0] * 6, [0, 0, 0, 0, 0, -math.pi + 0.1], [0] * 6, [0] * 6)
    assert tau[5] == pytest.approx(M_RB[5] * 0.2)  # +0.2 rad, not -2 pi + 0.2


def test_tdc_remembers_the_saturated_command():
    law = TimeDelayControl(M_RB, [1.0] * 6, [1.0] * 6, 0.01, [100.0] * 6, [0.0] * 6)
    ref = [10.0, 0, 0, 0, 0, 0]
    assert law.update([0] * 6, [0] * 6, [0] * 6, ref, [0] * 6, [0] * 6)[0] == 100.0
    # next sample: tau_{k-1} is 100 (applied), not 2683 (computed): 100 + m (10 - 0) clipped
    law.tau_max = [0.0] * 6
    assert law.update([0] * 6, [0] * 6, [0] * 6, ref, [0] * 6, [0] * 6)[0] == pytest.approx(100 + M_RB[0] * 10)


def test_tdc_backward_difference_acceleration():
    law = TimeDelayControl(M_RB, [0.0] * 6, [0.0] * 6, 0.1, [0.0] * 6, [0.0] * 6, acceleration_source=1)
    law.update([0] * 6, [0.0] * 6, [9.0] * 6, [0] * 6, [0] * 6, [0] * 6)  # first sample: the input
    assert law.tau[0] == pytest.approx(-M_RB[0] * 9.0)
    tau = law.update([0] * 6, [0.2] + [0.0] * 5, [9.0] * 6, [0] * 6, [0] * 6, [0] * 6)
    assert tau[0] == pytest.approx(-M_RB[0] * 9.0 - M_RB[0] * (0.2 / 0.1))  # ignores the 9


def test_tdc_alone_integrates_a_constant_error(fmus):
    """eta = 0, reference x = 1 m: u = Kp, so tau_1 grows by M_bar_1 Kp_1 each sample."""
    res = simulate_fmu(str(fmus["TDCController"]), stop_time=0.05, output_interval=0.01,
                       start_values={"eta_ref[1]": 1.0}, output=["tau[1]", "tau[2]"])
    for k, (t, tau1, tau2) in enumerate(zip(res["time"], res["tau[1]"], res["tau[2]"])):
        assert tau1 == pytest.approx(k * M_RB[0] * 2.25) and tau2 == 0.0


def test_pd_alone(fmus):
    res = simulate_fmu(str(fmus["PDController"]), stop_time=0.03, output_interval=0.01,
                       start_values={"eta_ref[3]": 2.0, "eta_ref_dot[3]": 0.5}, output=["tau[3]"])
    assert list(res["tau[3]"][1:]) == pytest.approx([M_RB[2] * (2.25 * 2.0 + 3.0 * 0.5)] * 3)


def test_computed_torque_alone(fmus):
    """At rest, level: tau = M u with M = M_RB + M_A (no C, D or g at rest)."""
    p = reference_vehicle()
    res = simulate_fmu(str(fmus["ComputedTorqueController"]), stop_time=0.02, output_interval=0.01,
                       start_values={"eta_ref_ddot[1]": 1.0, "eta_ref[6]": 0.1}, output=["tau[1]", "tau[6]"])
    assert res["tau[1]"][-1] == pytest.approx(p["m"] + p["added_mass"][0])
    assert res["tau[6]"][-1] == pytest.approx((p["I"][2] + p["added_mass"][5]) * 2.25 * 0.1)


def test_tdc_closed_loop_tracks_the_helix_at_lambda_0_01(fmus, unzipped):
    pos, att = tracking_errors(closed_loop(fmus, unzipped, 0.01))
    assert pos < 5e-3 and att < 0.01


def scaled_hydrodynamics(k):
    p = reference_vehicle()
    return {f"{name}[{i}]": k * v for name in ("added_mass", "D_lin", "D_quad")
            for i, v in enumerate(p[name], 1)}


@pytest.mark.parametrize("k", [0.5, 1.5])
def test_tdc_is_robust_to_scaled_hydrodynamics(fmus, unzipped, k):
    pos, att = tracking_errors(closed_loop(fmus, unzipped, 0.01, plant_params=scaled_hydrodynamics(k)))
    assert pos < 1e-2 and att < 0.02


def test_computed_torque_with_the_true_model_is_near_ideal(fmus, unzipped):
    pos, att = tracking_errors(closed_loop(fmus, unzipped, 0.01, controller="ComputedTorqueController"))
    assert pos < 2e-3


def test_computed_torque_on_a_mismatched_plant_does_far_worse_than_tdc(fmus, unzipped):
    plant = scaled_hydrodynamics(1.5)
    ct = tracking_errors(closed_loop(fmus, unzipped, 0.01, controller="ComputedTorqueController",
                                     plant_params=plant))
    tdc = tracking_errors(closed_loop(fmus, unzipped, 0.01, plant_params=plant))
    assert ct[0] > 10 * tdc[0] and ct[1] > 10 * tdc[1]


def run_in_process(lam, pair_with_older_sample, T=32.0):
    """The TDC loop on the maths alone; optionally pairing tau_{k-1} with the acceleration
    sampled one period earlier (produced by tau_{k-2}), the pairing eq. (33) rules out."""
    p = reference_vehicle()
    sim = VehicleSimulation(Vehicle(**p), helix(0.0)[0], [0.0] * 6)
    law = TimeDelayControl(M_RB, [2.25] * 6, [3.0] * 6, lam, [0.0] * 6, [0.0] * 6)
    older = list(sim.eta_ddot)
    worst = 0.0
    for k in range(int(round(T / lam))):
        r, rd, rdd = helix(k * lam)
        worst = max(worst, math.dist(r[:3], sim.eta[:3]))
        a = older if pair_with_older_sample else sim.eta_ddot
        older = list(sim.eta_ddot)
        sim.set_inputs(law.update(sim.eta, sim.eta_dot, a, r, rd, rdd), [0.0] * 3)
        sim.step(lam)
    return worst


def test_tdc_pairing_stays_bounded_at_lambda_0_1_and_the_older_pairing_diverges(fmus, unzipped):
    pos, att = tracking_errors(closed_loop(fmus, unzipped, 0.1))
    assert pos < 0.05 and att < 0.1
    from fmus.common.vehicle import ModelError
    with pytest.raises(ModelError):  # blows up into the Euler singularity or beyond
        run_in_process(0.1, pair_with_older_sample=True)


# -- bad input -------------------------------------------------------------------

@pytest.mark.parametrize("name", CONTROLLERS)
@pytest.mark.parametrize("lam", [0.0, -0.01])
def test_non_positive_sample_period_is_an_error(fmus, unzipped, name, lam):
    f = SingleFMU(fmus[name], unzipped(fmus[name]), "c", initialize=False)
    with pytest.raises(FMICallException):
        f.initialize({"sample_period": lam})
    assert f"sample_period = {lam} s must be positive" in f.messages()


@pytest.mark.parametrize("name", CONTROLLERS)
def test_mismatched_step_is_an_error_naming_both(fmus, unzipped, name):
    f = SingleFMU(fmus[name], unzipped(fmus[name]), "c", {"sample_period": 0.1})
    with pytest.raises(FMICallException):
        f.step(0.01)
    assert "H = 0.01 s" in f.messages() and "sample_period = 0.1 s" in f.messages()
    g = SingleFMU(fmus[name], unzipped(fmus[name]), "c", {"sample_period": 0.1})
    g.step(0.1 + 1e-15)  # rounding is fine


@pytest.mark.parametrize("name", CONTROLLERS)
def test_nan_input_is_an_error(fmus, unzipped, name):
    f = SingleFMU(fmus[name], unzipped(fmus[name]), "c")
    f.set({"eta_dot[4]": float("nan")})
    with pytest.raises(FMICallException):
        f.step(0.01)
    assert "eta_dot[4] = nan is not finite" in f.messages()


@pytest.mark.parametrize("d", [0, 2 ** 31 - 1])
def test_tdc_delay_samples_out_of_range_is_an_error(fmus, unzipped, d):
    """Found by tests/test_fmi_fuzz.py: d = 2^31 - 1 made the history of d commands take
    all 24 GiB of the machine; now 1 <= d <= 100000, said in one message."""
    f = SingleFMU(fmus["TDCController"], unzipped(fmus["TDCController"]), "c", initialize=False)
    with pytest.raises(FMICallException):
        f.initialize({"delay_samples": d})
    assert f"delay_samples = {d} must be from 1 to 100000" in f.messages()


def test_tdc_with_lambda_of_d_samples_pairs_the_command_of_d_samples_ago():
    """delay_samples = d: tau_k = tau_{k-d} + M_bar J^-1 (u_k - a_k), eq. (33) with lambda = d samples."""
    law = TimeDelayControl(M_RB, [1.0] * 6, [0.0] * 6, 0.01, [0.0] * 6, [0.0] * 6, delay_samples=2)
    taus = []
    for k in range(5):
        ref = [float(k + 1), 0, 0, 0, 0, 0]
        taus.append(law.update([0] * 6, [0] * 6, [0] * 6, ref, [0] * 6, [0] * 6)[0])
    prev = lambda k: taus[k - 2] if k >= 2 else 0.0
    assert taus == pytest.approx([prev(k) + M_RB[0] * (k + 1) for k in range(5)])
