"""The master against hand-written loops, multi-rate stepping, a third party's FMU with
its own names and units, failures mid-run, and every kind of bad input."""
import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from fmpy.util import read_csv

from fmus.common.trajectory import helix
from orchestration.resolve import resolve
from orchestration.run import simulate
from orchestration.scenario import load
from study import cli
from study.inprocess import paper_loop

ROOT = Path(__file__).resolve().parent.parent
BASE = ROOT / "scenarios" / "paper" / "_base.yaml"
BUILD = ROOT / "build" / "fmus"


def scenario(tmp_path, text, name="s.yaml"):
    p = tmp_path / name
    p.write_text(text.replace("BASE", str(BASE)).replace("BUILD", str(BUILD)))
    return p


def run_resolved(path, sets=()):
    loaded = load(path, sets)
    r = resolve(loaded)
    series, error = simulate(r)
    assert error is None, error
    return r, series


def eta_columns(series, comp="plant", var="eta"):
    return np.column_stack([series.column(f"{comp}.{var}[{i}]") for i in range(1, 7)])


@pytest.mark.parametrize("algorithm, d", [("gauss-seidel", 1), ("jacobi", 3)])
def test_master_equals_the_hand_written_loop(fmus, tmp_path, algorithm, d):
    """Gauss-Seidel equals the in-process paper loop; Jacobi equals the same loop with every
    component fed the previous communication point's outputs (its delays). Under Jacobi the
    acceleration reaches the TDC three samples after the command that produced it (controller
    -> plant -> sensors -> controller), so its lambda is three samples (delay_samples = 3)."""
    p = scenario(tmp_path, f"extends: BASE\nstop_time: 8.0\nalgorithm: {algorithm}\n"
                           f"components:\n  controller:\n    parameters: {{delay_samples: {d}}}\n")
    r, series = run_resolved(p)
    rows = paper_loop(0.01, T=8.0, algorithm=algorithm, delay_samples=d)
    eta = eta_columns(series)
    assert len(eta) == len(rows) + 1
    expected = np.array([row[1] for row in rows])
    assert np.max(np.abs(eta[:-1] - expected)) < 1e-9
    tau = np.column_stack([series.column(f"controller.tau[{i}]") for i in range(1, 7)])
    assert np.max(np.abs(tau[:-1] - np.array([row[3] for row in rows]))) < 1e-9


def test_gauss_seidel_and_jacobi_differ_by_the_delays(fmus, tmp_path):
    _, gs = run_resolved(scenario(tmp_path, "extends: BASE\nstop_time: 4.0\n"))
    _, ja = run_resolved(scenario(tmp_path, "extends: BASE\nstop_time: 4.0\nalgorithm: jacobi\ncomponents:\n"
                                            "  controller:\n    parameters: {delay_samples: 3}\n", "j.yaml"))
    # Jacobi's controller sees the reference one step late: its recorded eta_ref lags by one row
    ref_gs = eta_columns(gs, "reference", "eta_ref")
    ref_ja = eta_columns(ja, "reference", "eta_ref")
    assert np.array_equal(ref_ja[1:-1], ref_gs[:-2])
    assert not np.allclose(eta_columns(gs), eta_columns(ja), atol=1e-9)


def test_multi_rate_component_holds_between_its_steps(fmus, tmp_path):
    p = scenario(tmp_path, "extends: BASE\nstop_time: 2.0\ncomponents:\n  reference:\n    step_multiple: 10\n")
    _, series = run_resolved(p)
    x_ref = series.column("reference.eta_ref[1]")
    for k in range(200):
        assert x_ref[k] == helix(0.01 * (k - k % 10))[0][0]


def test_vector_shorthand_parameters_and_set_overrides(fmus, tmp_path):
    p = scenario(tmp_path, "extends: BASE\nstop_time: 0.5\n")
    loaded = load(p, ["plant.current[1]=0.5", "step=0.1", "controller.sample_period=0.1",
                            "controller.Kp=[1, 1, 1, 1, 1, 1]"])
    r = resolve(loaded)
    assert r.step == 0.1 and r.n_steps == 5
    assert r.components["plant"].values["current[1]"] == 0.5
    assert [r.components["controller"].values[f"Kp[{i}]"] for i in range(1, 7)] == [1.0] * 6
    assert r.components["plant"].values["eta0[6]"] == pytest.approx(math.pi / 2)
    assert r.components["sensors"].values["seed"] == 1  # the scenario seed reaches 'seed' parameters


def test_third_party_controller_with_other_names_and_unit_transformations(fmus, third_party, tmp_path):
    """A vendor's PD with its own names, positions in mm and force in kN, wired with linear
    transformations (factor 1000 into y and r for x, y, z; factor 1000 out of F), equals our PD."""
    from fmus.common.spheroid import reference_vehicle, rigid_body_diagonal
    M_RB = rigid_body_diagonal(reference_vehicle())
    ours = scenario(tmp_path, "extends: BASE\nstop_time: 3.0\ncomponents:\n  controller:\n"
                              "    fmu: BUILD/PDController.fmu\n", "ours.yaml")
    mm = "[1000.0, 1000.0, 1000.0, 1.0, 1.0, 1.0]"
    theirs = scenario(tmp_path, f"""extends: BASE
stop_time: 3.0
components:
  controller:
    fmu: {third_party['VendorController']}
    sampled: true        # it computes tau_k in doStep(t_k), as docs/interfaces.md asks of controllers
    parameters:          # another FMU replaces the component whole: only its own names
      mass: {M_RB}
      use_estimate: 0
connections:
  - plant.eta -> sensors.eta_true
  - plant.eta_dot -> sensors.eta_dot_true
  - plant.eta_ddot -> sensors.eta_ddot_true
  - {{from: sensors.eta, to: controller.y, factor: {mm}}}
  - sensors.eta_dot -> controller.yd
  - sensors.eta_ddot -> controller.ydd
  - {{from: reference.eta_ref, to: controller.r, factor: {mm}}}
  - reference.eta_ref_dot -> controller.rd
  - reference.eta_ref_ddot -> controller.rdd
  - {{from: controller.F, to: plant.tau, factor: 1000.0}}
metrics:
  actual: plant.eta
  reference: reference.eta_ref
  command: plant.tau
""", "theirs.yaml")
    _, a = run_resolved(ours)
    _, b = run_resolved(theirs)
    assert np.max(np.abs(eta_columns(a) - eta_columns(b))) < 1e-9
    assert np.max(np.abs(eta_columns(a)[-1] - eta_columns(a)[0])) > 1.0  # it did move


def test_cli_writes_every_output(fmus, tmp_path):
    p = scenario(tmp_path, "extends: BASE\nstop_time: 1.0\nname: short\n")
    out = tmp_path / "out"
    assert cli.main([str(p), "--out", str(out), "--mat", "--quiet", "--plots", "all"]) == 0
    for f in ("results.csv", "results.mat", "metrics.json", "scenario.resolved.yaml",
              "plots/errors.png", "plots/control.png", "plots/path.png"):
        assert (out / f).exists(), f
    assert not list(out.glob(".*.partial"))  # every file renamed into place when complete
    rows = read_csv(str(out / "results.csv"))
    assert rows.dtype.names[0] == "time" and "plant.eta[1]" in rows.dtype.names
    assert len(rows) == 101 and rows["time"][-1] == 1.0
    m = json.loads((out / "metrics.json").read_text())
    assert set(m["tracking"]["per_axis"]) == {"x", "y", "z", "phi", "theta", "psi"}
    assert len(m["control"]["tau_rms"]) == 6 and m["wall_time_s"] > 0
    prov = yaml.safe_load((out / "scenario.resolved.yaml").read_text())["provenance"]
    assert len(prov["fmus"]["plant"]["sha256"]) == 64 and prov["seed"] == 1
    from scipy.io import loadmat
    mat = loadmat(str(out / "results.mat"))
    assert "plant_eta_1" in mat and mat["time"].size == 101


@pytest.mark.parametrize("plots, figures", [("none", []), ("summary", ["errors.png"]),
                                            ("all", ["control.png", "errors.png", "path.png"])])
def test_only_the_figures_asked_for_are_drawn(fmus, tmp_path, plots, figures):
    p = scenario(tmp_path, "extends: BASE\nstop_time: 0.2\n")
    out = tmp_path / "out"
    (out / "plots").mkdir(parents=True)
    (out / "plots" / "path3d.png").write_bytes(b"an earlier run's figure")
    args = [str(p), "--out", str(out), "--quiet"] + ([] if plots == "summary" else ["--plots", plots])
    assert cli.main(args) == 0
    drawn = sorted(f.name for f in (out / "plots").glob("*.png"))
    assert drawn == figures  # an earlier run's figure never stands beside these results


def test_same_scenario_same_results_bit_for_bit(fmus, tmp_path):
    p = scenario(tmp_path, "extends: BASE\nstop_time: 1.0\ncomponents:\n  sensors:\n    parameters:\n"
                           "      sigma_eta: [0.001, 0.001, 0.001, 0.0017, 0.0017, 0.0017]\n")
    outs = [tmp_path / "a", tmp_path / "b"]
    for o in outs:
        assert cli.main([str(p), "--out", str(o), "--quiet", "--no-plots"]) == 0
    assert (outs[0] / "results.csv").read_bytes() == (outs[1] / "results.csv").read_bytes()


@pytest.mark.parametrize("raising, status, words", [(0, "discard", "pump pressure lost at t = 0.50 s"),
                                                     (1, "fatal", "pump controller crashed")])
def test_fmu_error_mid_run_leaves_partial_results_and_a_message(fmus, third_party, tmp_path, capsys,
                                                               raising, status, words):
    """Discard, or fatal (after which FMI allows no further call, not even freeing: the master
    must not crash on the way out)."""
    p = scenario(tmp_path, f"""step: 0.1
stop_time: 2.0
components:
  pump:
    fmu: {third_party['FailingAt']}
    parameters: {{fail_time: 0.5, raise_exception: {raising}}}
  plant:
    fmu: BUILD/UnderwaterVehicle.fmu
connections:
  - pump.y -> plant.tau[1]
""")
    out = tmp_path / "out"
    assert cli.main([str(p), "--out", str(out), "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "component 'pump'" in err and "FailingAt.fmu" in err and "t = 0.5" in err
    assert words in err and status in err
    rows = read_csv(str(out / "results.csv"))
    assert list(rows["time"]) == pytest.approx([0.0, 0.1, 0.2, 0.3, 0.4])
    assert "error" in json.loads((out / "metrics.json").read_text())


# -- bad input: one line naming the file and the key, exit 2, nothing written ---------

BAD = {
    "yaml_syntax": ("extends: BASE\nstep: [0.01\n", "YAML syntax error", ":3"),
    "unknown_key": ("extends: BASE\nstpe: 0.01\n", "unknown key 'stpe' (did you mean 'step'?)", ":2"),
    "unknown_component_key": ("extends: BASE\ncomponents:\n  plant:\n    paramters: {}\n",
                              "did you mean 'parameters'", ":4"),
    "missing_fmu": ("extends: BASE\ncomponents:\n  plant:\n    fmu: nowhere/Plant.fmu\n",
                    "components.plant.fmu: no FMU file", ":4"),
    "unknown_component": ("extends: BASE\nconnections:\n  - plnat.eta -> sensors.eta_true\n",
                          "no component 'plnat' (did you mean 'plant'?)", ":3"),
    "unknown_variable": ("extends: BASE\nconnections:\n  - plant.etaa -> sensors.eta_true\n",
                         "has no variable 'etaa' (did you mean 'eta'", ":3"),
    "unknown_parameter": ("extends: BASE\ncomponents:\n  controller:\n    parameters: {Kpp: 1.0}\n",
                          "'controller' has no variable 'Kpp' (did you mean 'Kp'", ":4"),
    "driven_twice": ("extends: BASE\nconnections:\n  - plant.eta -> sensors.eta_true\n"
                     "  - reference.eta_ref -> sensors.eta_true\n", "is already driven by plant.eta[1]", ":4"),
    "input_to_input": ("extends: BASE\nconnections:\n  - sensors.eta_true -> controller.eta\n",
                       "an input connected to an input", ":3"),
    "to_an_output": ("extends: BASE\nconnections:\n  - controller.tau -> sensors.eta\n",
                     "sensors.eta[1] is output, not an input", ":3"),
    "unequal_vectors": ("extends: BASE\nconnections:\n  - plant.current -> sensors.eta_true\n",
                        "3 outputs to 6 inputs", ":3"),
    "unequal_vectors_out": ("extends: BASE\nconnections:\n  - plant.eta -> plant.current\n",
                            "6 outputs to 3 inputs", ":3"),
    "short_vector_parameter": ("extends: BASE\ncomponents:\n  controller:\n    parameters: {Kp: [1, 2, 3]}\n",
                               "3 values for Kp[1..6]", ":4"),
    "zero_step": ("extends: BASE\nstep: 0\n", "the macro step must be positive", ":2"),
    "stop_not_whole_steps": ("extends: BASE\nstop_time: 32.005\n", "whole number", ":2"),
    "step_multiple_not_integer": ("extends: BASE\ncomponents:\n  reference:\n    step_multiple: 2.5\n",
                                  "step_multiple", ":4"),
    "wrong_type": ("extends: BASE\ncomponents:\n  plant:\n    parameters: {m: heavy}\n",
                   "m is Real; 'heavy' is not a number", ":4"),
    "sample_period_disagrees": ("extends: BASE\ncomponents:\n  controller:\n    parameters: {sample_period: 0.1}\n",
                                "sample_period = 0.1 s, but the component steps every 0.01 s", ":4"),
    "no_such_period_parameter": ("extends: BASE\ncomponents:\n  controller:\n    sample_period_parameter: lam\n",
                                 "sample_period_parameter = 'lam': expected a Real parameter", ":4"),
    "sampled_loop_without_order": ("extends: BASE\norder: null\nconnections:\n  - controller.tau -> sensors.eta_true\n"
                                   "  - sensors.eta -> controller.eta\n", "form a loop", ""),
}


def test_type_mismatch_is_bad_input(fmus, c_fmus, tmp_path, capsys):
    p = scenario(tmp_path, f"""step: 0.1
stop_time: 1.0
components:
  ft: {{fmu: {c_fmus['Feedthrough']}}}
  plant: {{fmu: BUILD/UnderwaterVehicle.fmu}}
connections:
  - plant.eta[1] -> ft.int_in
""")
    assert cli.main([str(p), "--quiet"]) == 2
    assert "plant.eta[1] (Real) -> ft.int_in (Integer): only the same type is connected, or an integer into a " \
           "Real/Float64" in capsys.readouterr().err


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_is_one_clear_line_and_writes_nothing(fmus, tmp_path, capsys, case):
    text, words, line = BAD[case]
    p = scenario(tmp_path, text, f"{case}.yaml")
    out = tmp_path / "out"
    out.mkdir()
    (out / "results.csv").write_text("an earlier result\n")
    assert cli.main([str(p), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "Traceback" not in err, err
    assert words in err, err
    assert f"{case}.yaml{line}" in err, err
    assert (out / "results.csv").read_text() == "an earlier result\n"
    assert sorted(p.name for p in out.iterdir()) == ["results.csv"]


def test_bad_set_override_names_the_key(fmus, tmp_path, capsys):
    p = scenario(tmp_path, "extends: BASE\n")
    assert cli.main([str(p), "--set", "stoptime=3", "--quiet"]) == 2
    assert "did you mean 'stop_time'" in capsys.readouterr().err


def test_debug_shows_the_traceback(fmus, tmp_path):
    p = scenario(tmp_path, "extends: BASE\nstep: -1\n")
    from orchestration.errors import ScenarioError
    with pytest.raises(ScenarioError):
        cli.main([str(p), "--debug"])


def test_fmi3_component_runs_beside_fmi2(fmus, third_party, tmp_path):
    """Gain3 (FMI 3.0, y = k u computed in doStep: a sampled component) fed by the plant's x:
    in every row y = 3 x, both recorded at the row's own time; at the stop time, where no
    step samples again, the gain holds its last sample (docs/scenarios.md)."""
    p = scenario(tmp_path, f"""step: 0.1
stop_time: 1.0
components:
  plant:
    fmu: BUILD/UnderwaterVehicle.fmu
    parameters: {{nu0: [1, 0, 0, 0, 0, 0]}}
  gain:
    fmu: {third_party['Gain3']}
    sampled: true      # it computes y = k u in doStep: its output after doStep(t) is its sample of t
    parameters: {{k: 3.0}}
connections:
  - plant.eta[1] -> gain.u
record:
  - plant.eta[1]
  - gain.y
""")
    r, series = run_resolved(p)
    assert r.components["gain"].model_description.fmiVersion.startswith("3.")
    x, y = series.column("plant.eta[1]"), series.column("gain.y")
    assert x[0] == 0.0 and x[-1] > 0.5
    assert list(y[:-1]) == [3.0 * v for v in x[:-1]] and y[-1] == y[-2]


def test_the_specialized_gauss_seidel_step_equals_the_general_one(fmus):
    """GaussSeidel._plain_step is step() with its calls looked up once: the paper's noisy
    loop in a current gives the same bits through either."""
    from orchestration.observer import TimeSeries
    from orchestration.run import build_execution
    r = resolve(load(ROOT / "scenarios" / "paper" / "helix_lambda0.1_current_noise.yaml"))
    runs = []
    for plain in (True, False):
        ex = build_execution(r)
        series = TimeSeries(r.record)
        ex.add_observer(series)
        ex.initialize()
        if not plain:
            ex.algorithm.plain = ()  # the general step
        ex.run()
        ex.close()
        runs.append((series.data[:series.rows], bool(ex.algorithm.plain)))
    assert runs[0][1] and not runs[1][1]  # the paper loop takes the specialized step; forced off, the other
    assert np.array_equal(runs[0][0], runs[1][0])
