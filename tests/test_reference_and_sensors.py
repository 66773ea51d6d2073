"""The helix against the paper's formulas and finite differences; the sensors' noise
against Table 1's statistics and the seed."""
import math

import numpy as np
import pytest
from fmi_helpers import FMICallException, SingleFMU, vec
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from fmus.common.trajectory import arc_length, helix

A = math.sqrt(1 - 0.3 ** 2) / 10.0


@pytest.mark.parametrize("name", ["HelixTrajectory", "NavigationSensors"])
def test_fmus_are_valid(fmus, name):
    assert validate_fmu(str(fmus[name])) == []


@pytest.mark.parametrize("t0", [5.0, 27.0, 32.0])
def test_arc_length_and_its_rate_are_continuous_at_the_joints(t0):
    before, after = arc_length(t0 - 1e-9), arc_length(t0 + 1e-9)
    assert before[0] == pytest.approx(after[0], abs=1e-7)
    assert before[1] == pytest.approx(after[1], abs=1e-6)


def test_arc_length_profile_matches_the_paper():
    assert arc_length(32.0)[0] == pytest.approx(54.0, abs=1e-12)
    assert arc_length(5.0) == (5.0, 2.0, 0.0)
    assert arc_length(16.0)[0] == 5.0 + 2.0 * 11.0
    assert arc_length(2.0)[0] == pytest.approx(0.08 * 8 - 0.008 * 16)
    assert arc_length(40.0) == (54.0, 0.0, 0.0)


@pytest.mark.parametrize("t", [0.5, 3.0, 12.0, 28.5, 31.0])
def test_speed_along_the_path_is_ds_dt(t):
    _, eta_dot, _ = helix(t)
    assert math.hypot(*eta_dot[:3]) == pytest.approx(arc_length(t)[1], rel=1e-12)


@pytest.mark.parametrize("t", [1.0, 4.0, 10.0, 29.0])
def test_derivatives_against_finite_differences(t):
    h = 1e-5
    (ep, dp, _), (em, dm, _), (_, d, dd) = helix(t + h), helix(t - h), helix(t)
    assert np.allclose((np.array(ep) - em) / (2 * h), d, atol=1e-7)
    assert np.allclose((np.array(dp) - dm) / (2 * h), dd, atol=1e-6)


def test_helix_fmu_against_hand_computed_values(fmus):
    res = simulate_fmu(str(fmus["HelixTrajectory"]), stop_time=6.0, output_interval=1.0,
                       output=vec("eta_ref") + ["eta_ref_dot[3]"])
    row0 = [res[n][0] for n in vec("eta_ref")]
    assert row0 == pytest.approx([10.0, 0.0, 0.0, 0.0, 0.0, math.pi / 2])
    # sampled convention: doStep(t_k, H) outputs the sample of t_k, so the row fmpy records
    # after doStep(5, 1), at t = 6 s, holds the reference of t = 5 s (s = 5 m)
    k = list(res["time"]).index(6.0)
    assert [res[n][k] for n in vec("eta_ref")] == pytest.approx(
        [10 * math.cos(5 * A), 10 * math.sin(5 * A), 1.5, 0, 0, math.pi / 2 + 5 * A])
    assert res["eta_ref_dot[3]"][k] == pytest.approx(0.3 * 2.0)


def test_helix_parameters(fmus):
    res = simulate_fmu(str(fmus["HelixTrajectory"]), stop_time=1.0, output_interval=1.0,
                       start_values={"r": 5.0, "center[3]": 2.0, "psi_offset": 0.0},
                       output=["eta_ref[1]", "eta_ref[3]", "eta_ref[6]"])
    assert (res["eta_ref[1]"][0], res["eta_ref[3]"][0], res["eta_ref[6]"][0]) == (5.0, 2.0, 0.0)


TABLE1 = {"sigma_eta_ddot": [5e-2] * 6, "sigma_eta_dot": [1e-2] * 6,
          "sigma_eta": [1e-3, 1e-3, 1e-3, 1.7e-3, 1.7e-3, 1.7e-3]}


def sensor_run(fmus, unzipped, seed, n, sigmas=TABLE1, truth=None):
    params = {f"{k}[{i}]": v for k, vals in sigmas.items() for i, v in enumerate(vals, 1)}
    params["seed"] = seed
    f = SingleFMU(fmus["NavigationSensors"], unzipped(fmus["NavigationSensors"]), "sensors", initialize=False)
    f.slave.setupExperiment(startTime=0.0)
    f.slave.enterInitializationMode()
    f.set({k: v for k, v in params.items() if k != "seed"})
    f.slave.setInteger([f.vr["seed"]], [seed])
    f.slave.exitInitializationMode()
    truth = truth or {}
    f.set(truth)
    names = vec("eta") + vec("eta_dot") + vec("eta_ddot")
    out = []
    for _ in range(n):
        f.step(0.01)
        out.append(f.get(names))
    f.close()
    return np.array(out)


def test_sensors_fmu_alone_through_simulate_fmu(fmus):
    """Constant truth, no noise: every sample equals it; with Table 1's position noise on x the
    samples scatter around it by about 1 mm."""
    truth = {"eta_true[1]": 2.0, "eta_dot_true[2]": -0.5, "eta_ddot_true[6]": 0.25}
    res = simulate_fmu(str(fmus["NavigationSensors"]), stop_time=1.0, output_interval=0.01, start_values=truth,
                       output=["eta[1]", "eta_dot[2]", "eta_ddot[6]"])
    assert set(res["eta[1]"]) == {2.0} and set(res["eta_dot[2]"]) == {-0.5} and set(res["eta_ddot[6]"]) == {0.25}
    noisy = simulate_fmu(str(fmus["NavigationSensors"]), stop_time=10.0, output_interval=0.01,
                         start_values={**truth, "sigma_eta[1]": 1e-3}, output=["eta[1]"])["eta[1]"][1:]
    assert abs(np.mean(noisy) - 2.0) < 4e-3 / math.sqrt(len(noisy)) and 0.9e-3 < np.std(noisy) < 1.1e-3


def test_sensors_pass_through_without_noise(fmus, unzipped):
    truth = {"eta_true[2]": 3.5, "eta_dot_true[6]": -0.25, "eta_ddot_true[1]": 1e-3}
    out = sensor_run(fmus, unzipped, 0, 3, sigmas={}, truth=truth)
    assert (out[:, 1] == 3.5).all() and (out[:, 11] == -0.25).all() and (out[:, 12] == 1e-3).all()
    assert np.count_nonzero(out) == 9


def test_sensor_noise_has_table1_statistics(fmus, unzipped):
    n = 4000
    out = sensor_run(fmus, unzipped, 7, n, truth={"eta_true[1]": 2.0})
    sigma = np.array(TABLE1["sigma_eta"] + TABLE1["sigma_eta_dot"] + TABLE1["sigma_eta_ddot"])
    truth = np.zeros(18)
    truth[0] = 2.0
    # mean within 4 standard errors, std within 5 % (chi-square spread at n = 4000 is 1.1 %)
    assert np.all(np.abs(out.mean(axis=0) - truth) < 4 * sigma / math.sqrt(n))
    assert np.allclose(out.std(axis=0, ddof=1), sigma, rtol=0.05)
    # independent channels: the largest correlation is of the order of 1/sqrt(n)
    c = np.corrcoef(out.T) - np.eye(18)
    assert np.abs(c).max() < 5 / math.sqrt(n)


def test_same_seed_same_noise_bit_for_bit_other_seed_other_noise(fmus, unzipped):
    a, b, c = (sensor_run(fmus, unzipped, s, 50) for s in (3, 3, 4))
    assert np.array_equal(a, b)
    assert not np.any(a == c)


def test_negative_sigma_is_an_error(fmus, unzipped):
    f = SingleFMU(fmus["NavigationSensors"], unzipped(fmus["NavigationSensors"]), "s", initialize=False)
    with pytest.raises(FMICallException):
        f.initialize({"sigma_eta_dot[5]": -1e-3})
    assert "sigma_eta_dot[5] = -0.001 must not be negative" in f.messages()


def test_sensor_nan_input_is_an_error(fmus, unzipped):
    f = SingleFMU(fmus["NavigationSensors"], unzipped(fmus["NavigationSensors"]), "s")
    f.set({"eta_true[3]": float("inf")})
    with pytest.raises(FMICallException):
        f.step(0.01)
    assert "eta_true[3] = inf is not finite" in f.messages()


def test_bad_helix_parameter_is_an_error(fmus, unzipped):
    f = SingleFMU(fmus["HelixTrajectory"], unzipped(fmus["HelixTrajectory"]), "r", initialize=False)
    with pytest.raises(FMICallException):
        f.initialize({"b": 1.2})
    assert "b = 1.2 must satisfy |b| < 1" in f.messages()
