"""The paper's scenarios against the independent closed loop of tests/reference_loop.py
(the paper and Fossen's textbook in numpy, nothing of fmus/ or the master): the tracking
metrics agree to 0.1 % (issue 17 asks 1 %). Seen on 2026-12-13: 1e-11 to 6e-5 relative.
The two differ by round-off, by the reference's RK4 on the relative velocity and by its
finite-difference J'. The point is that each metric comes from an independent source, not
from the code under test."""
from pathlib import Path

import pytest
from reference_loop import reference_metrics

import study  # noqa: F401  (registers the tracking analysis)
from orchestration.analysis import compute
from orchestration.resolve import resolve
from orchestration.run import simulate
from orchestration.scenario import load

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "scenarios" / "paper"


def vehicle_parameters(md):
    """The plant's parameter values as the FMU declares them (data, not code)."""
    start = {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter"}
    vec = lambda name, n: [start[f"{name}[{i}]"] for i in range(1, n + 1)]
    return {"m": start["m"], "I": vec("I", 3), "r_g": vec("r_g", 3), "r_b": vec("r_b", 3), "W": start["W"],
            "B": start["B"], "added_mass": vec("added_mass", 6), "D_lin": vec("D_lin", 6), "D_quad": vec("D_quad", 6)}


@pytest.mark.parametrize("name", ["helix_lambda0.01", "helix_lambda0.1", "helix_lambda0.01_current",
                                  "helix_lambda0.1_current"])
def test_the_paper_scenarios_agree_with_the_independent_loop(fmus, name):
    r = resolve(load(PAPER / f"{name}.yaml"))
    series, error = simulate(r)
    assert error is None
    ours = compute(series, r.metrics, 1.0, 32.0)["tracking"]
    v_c = [r.components["plant"].values.get(f"current[{i}]", 0.0) for i in range(1, 4)]
    theirs = reference_metrics(vehicle_parameters(r.components["plant"].model_description), r.step, v_c)
    for key, value in theirs.items():
        assert ours[key] == pytest.approx(value, rel=1e-3), (key, ours[key], value)


def test_with_table_1_noise_the_error_statistics_agree_with_the_independent_loop(fmus):
    """Fig. 14's run (lambda = 0.1 s, the current, Table 1's sensor noise), 8 s, six seeds
    each: ours (the sensors FMU's generator, scenario seeds 1-6) against the independent
    loop with numpy's generator (seeds 101-106): other noise numbers, the same statistics.
    The mean RMS position and attitude errors agree within three standard errors of their
    difference (seen on 2026-12-13: 1.2 and 0.6 standard errors), and the noise raises our
    mean RMS position error above the independent noise-free value by more than two
    standard errors (seen: 5). The seeds are fixed, so the test is deterministic."""
    import numpy as np
    from reference_loop import metrics, paper_loop
    path, stop, n = PAPER / "helix_lambda0.1_current_noise.yaml", 8.0, 6
    r = resolve(load(path, [f"stop_time={stop}"]))
    sensors = r.components["sensors"].values
    sigmas = [[sensors[f"{name}[{i}]"] for i in range(1, 7)] for name in ("sigma_eta", "sigma_eta_dot", "sigma_eta_ddot")]
    v_c = [r.components["plant"].values.get(f"current[{i}]", 0.0) for i in range(1, 4)]
    params = vehicle_parameters(r.components["plant"].model_description)
    keys = ("position_error_rms_m", "attitude_error_rms_rad")
    ours, theirs = [], []
    for seed in range(1, n + 1):
        run = resolve(load(path, [f"stop_time={stop}", f"seed={seed}"]))
        series, error = simulate(run)
        assert error is None
        m = compute(series, run.metrics, 1.0, stop)["tracking"]
        ours.append([m[k] for k in keys])
        _, actual, reference = paper_loop(params, 0.1, stop, v_c, noise=sigmas, seed=100 + seed)
        m = metrics(actual, reference)
        theirs.append([m[k] for k in keys])
    ours, theirs = np.array(ours), np.array(theirs)
    se = np.sqrt(ours.var(axis=0, ddof=1) / n + theirs.var(axis=0, ddof=1) / n)
    for j, key in enumerate(keys):
        assert abs(ours[:, j].mean() - theirs[:, j].mean()) <= 3 * se[j], (key, ours[:, j], theirs[:, j])
    _, actual, reference = paper_loop(params, 0.1, stop, v_c)
    quiet = metrics(actual, reference)["position_error_rms_m"]
    assert ours[:, 0].mean() - quiet > 2 * ours[:, 0].std(ddof=1) / np.sqrt(n)


@pytest.mark.parametrize("name", ["tdc_hydro0.5_lambda0.01", "tdc_hydro1.5_lambda0.1", "tdc_hydro1.5_lambda0.01",
                                  "tdc_current_lambda0.1"])
def test_the_robustness_runs_agree_with_the_independent_loop(fmus, name):
    """The robustness cases of the TDC (the plant's added mass and damping scaled, or the
    current), 8 s each: the independent loop is given the plant's parameters as the
    scenario sets them (read from the resolved values, not computed), and the controller
    keeps the nominal M_bar in both. The tracking metrics agree to 0.1 %."""
    stop = 8.0
    r = resolve(load(ROOT / "scenarios" / "robustness" / f"{name}.yaml", [f"stop_time={stop}"]))
    series, error = simulate(r)
    assert error is None
    ours = compute(series, r.metrics, 1.0, stop)["tracking"]
    params = vehicle_parameters(r.components["plant"].model_description)
    plant = r.components["plant"].values
    for key in ("added_mass", "D_lin", "D_quad"):
        params[key] = [plant.get(f"{key}[{i}]", params[key][i - 1]) for i in range(1, 7)]
    v_c = [plant.get(f"current[{i}]", 0.0) for i in range(1, 4)]
    theirs = reference_metrics(params, r.step, v_c, stop=stop)
    for key, value in theirs.items():
        assert ours[key] == pytest.approx(value, rel=1e-3), (key, ours[key], value)
