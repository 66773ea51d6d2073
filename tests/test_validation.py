"""The validation harness: our TDC passes, the PD fails what its errors break, a vendor's
controller with its own names and units passes through a map, misbehaving controllers are
contained, and bad input is refused with clear messages."""
import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from orchestration.errors import BadInput
from study import cli
from study.validation.harness import validate

ROOT = Path(__file__).resolve().parent.parent
VALIDATION = ROOT / "scenarios" / "validation"
HELIX = [f"helix_{c}" for c in ("nominal", "hydro0.5", "hydro1.5", "current", "noise", "initial_error")]
STEPS = [f"step_{a}" for a in ("x", "y", "z", "phi", "theta", "psi")]


@pytest.fixture(scope="session")
def tdc(fmus, tmp_path_factory):
    out = tmp_path_factory.mktemp("tdc")
    return validate(fmus["TDCController"], out=out, jobs=2, log=lambda *a: None, vehicles=["spheroid"]) + (out,)


def test_our_tdc_passes_the_shipped_suite(tdc):
    report, code, out = tdc
    assert code == 0 and report["passed"]
    assert [c["name"] for c in report["cases"]] == HELIX + STEPS
    for f in ("report.md", "report.html", "report.json", "junit.xml"):
        assert (out / f).exists()
    suite = ET.parse(out / "junit.xml").getroot()
    assert suite.get("tests") == "14" and suite.get("failures") == "0"  # 12 cases, the static checks, the smoke case
    assert json.loads((out / "report.json").read_text())["passed"] is True
    assert all(p["in_unit_disc"] for p in report["condition_26"]["plants"])
    assert all((out / c["plot"]).exists() for c in report["cases"])


def test_step_response_is_the_critically_damped_one(tdc):
    """Kp = 2.25, Kd = 3: (s + 1.5)^2, 2 % settling in 5.834 / 1.5 s, no overshoot."""
    report, _, _ = tdc
    for c in report["cases"]:
        if c["name"].startswith("step_"):
            m = {k["name"]: k["value"] for k in c["criteria"]}
            assert m["settling_time_max_s"] == pytest.approx(5.8339 / 1.5, abs=0.02)
            assert m["overshoot_max"] < 1e-6


def test_pd_fails_the_cases_its_errors_break(fmus, tmp_path):
    report, code = validate(fmus["PDController"], out=tmp_path, jobs=2, log=lambda *a: None, vehicles=["spheroid"])
    assert code == 1
    verdict = {c["name"]: c["passed"] for c in report["cases"]}
    assert not any(verdict[n] for n in HELIX) and all(verdict[n] for n in STEPS)
    nominal = next(c for c in report["cases"] if c["name"] == "helix_nominal")
    assert "position_error_max_m" in nominal["reason"]
    suite = ET.parse(tmp_path / "junit.xml").getroot()
    failures = [tc.get("name") for tc in suite if tc.find("failure") is not None]
    assert failures == HELIX


VENDOR_MAP = """description: the vendor's time-delay controller, positions in mm, command in kN
ports:
  eta: {variable: y, factor: [1000, 1000, 1000, 1, 1, 1]}
  eta_dot: yd
  eta_ddot: ydd
  eta_ref: {variable: r, factor: [1000, 1000, 1000, 1, 1, 1]}
  eta_ref_dot: rd
  eta_ref_ddot: rdd
  tau: {variable: F, factor: 1000}
parameters:
  use_estimate: 1
  dt: 0.01
inertia_parameter: mass
"""


def test_vendor_controller_with_its_own_names_and_units_passes_with_a_map(fmus, third_party, tmp_path):
    m = tmp_path / "map.yaml"
    m.write_text(VENDOR_MAP)
    code = cli.main(["validate", "--vehicle", "spheroid", str(third_party["VendorController"]), "--map", str(m), "--out",
                     str(tmp_path / "out"), "--quiet"])
    assert code == 0
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert report["passed"] and report["condition_26"]["M_bar"][0] == pytest.approx(268.344, abs=1e-3)


MISBEHAVING_SUITE = """description: two short cases, the first of which makes the controller misbehave
defaults: {timeout_s: 8}
cases:
  helix_short: {scenario: VALIDATION/helix_nominal.yaml, set: ["stop_time=4.0"]}
  step_x_short: {scenario: VALIDATION/step.yaml, set: ["reference.amplitude[1]=1.0", "stop_time=3.0"],
                 criteria: {final_position_error_m: 10.0}}
"""


@pytest.mark.parametrize("mode, reason", [
    (1, "fatal"),                                     # raises in doStep: pythonfmu reports fmi2Fatal
    (2, "its process ended (killed by signal SIGABRT"),  # os.abort() in the FMU
    (4, "NaN"),                                       # outputs NaN
])
def test_a_misbehaving_controller_fails_with_the_reason_and_the_suite_completes(fmus, third_party, tmp_path, mode, reason):
    """(Its mode 3, a hang, is in test_validation_hostile.py.)"""
    suite = tmp_path / "suite.yaml"
    suite.write_text(MISBEHAVING_SUITE.replace("VALIDATION", str(VALIDATION)))
    m = tmp_path / "map.yaml"
    m.write_text(f"parameters: {{mode: {mode}}}\n")
    report, code = validate(third_party["Misbehaving"], m, suite, out=tmp_path / "out", jobs=2, log=lambda *a: None)
    assert code == 1
    helix, step = report["cases"]
    assert not helix["passed"] and reason in helix["reason"], helix["reason"]
    assert step["passed"], step["reason"]  # the other case ran to its end regardless
    assert not (tmp_path / "out" / "cases" / helix["name"] / "run2").exists()  # a failed case is not run again


@pytest.mark.parametrize("mode", [5, 6, 8])
def test_a_hostile_controller_is_contained_and_reported(fmus, third_party, tmp_path, mode):
    """Issue 12, findings 14-16: a controller that starts a setsid daemon and a forked child
    (5), floods stdout with 1.5 GiB (6) or ends the process (8). The suite completes with a
    report, each failure says why, and no process of the controller's outlives its case.
    Its mode 7 (kill -1) is the
    C controller's mode 6 in test_validation_hostile.py, which proves it is confined first."""
    import resource

    from test_sandbox import _alive_with
    suite = tmp_path / "suite.yaml"
    suite.write_text(MISBEHAVING_SUITE.replace("VALIDATION", str(VALIDATION)))
    (tmp_path / "map.yaml").write_text(f"parameters: {{mode: {mode}}}\n")
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    report, code = validate(third_party["Misbehaving"], tmp_path / "map.yaml", suite, out=tmp_path / "out", jobs=2,
                            log=lambda *a: None)
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss < 200_000  # kB: the flood stayed on disk
    assert not _alive_with("import time; time.sleep(600)")
    helix, step = report["cases"]
    assert step["passed"], step["reason"]
    assert (tmp_path / "out" / "report.md").exists()
    finished = {c["name"]: c["passed"] for c in helix["criteria"]}["finished"]
    if mode == 5:  # contained: the case runs to its end, and not into the timeout
        assert finished and "timed out" not in (helix["reason"] or ""), helix["reason"]
    elif mode == 6:
        assert "the FMU wrote more than a file may hold to stdout.log" in helix["reason"], helix["reason"]
        log = tmp_path / "out" / "cases" / "helix_short" / "run1" / "controller" / "stdout.log"
        assert log.stat().st_size == 256 << 20
    else:
        assert "its process ended (exit code 0, before the run's end)" in helix["reason"], helix["reason"]


def test_a_relative_out_folder_works(fmus, tmp_path, monkeypatch):
    """Issue 12, finding 13: with a relative --out every case failed (FileNotFoundError on
    spec.json), even for our TDC."""
    suite = tmp_path / "suite.yaml"
    suite.write_text(MISBEHAVING_SUITE.replace("VALIDATION", str(VALIDATION)))
    monkeypatch.chdir(tmp_path)
    code = cli.main(["validate", str(fmus["TDCController"]), "--suite", str(suite), "--out", "rel/out", "--quiet"])
    assert code == 0
    assert json.loads((tmp_path / "rel" / "out" / "report.json").read_text())["passed"] is True


def test_the_budget_is_a_multiple_of_what_the_reference_needs_with_a_floor(tmp_path):
    from study.validation.suite import load_suite
    for ref, expected in ((1.0, 60.0), (5.0, 100.0)):
        (tmp_path / "s.yaml").write_text(f"defaults: {{reference_cpu_time_s: {ref}}}\n"
                                         f"cases:\n  a: {{scenario: {VALIDATION}/helix_nominal.yaml}}\n")
        assert load_suite(tmp_path / "s.yaml").cases[0].timeout_s == expected
    (tmp_path / "s.yaml").write_text(f"defaults: {{reference_wall_time_s: 1}}\n"
                                     f"cases:\n  a: {{scenario: {VALIDATION}/helix_nominal.yaml}}\n")
    with pytest.raises(BadInput, match="renamed reference_cpu_time_s"):
        load_suite(tmp_path / "s.yaml")



@pytest.mark.parametrize("map_text, words", [
    (None, "eta[1] -> 'eta[1]': the FMU has no such variable"),                    # a missing port
    ("ports:\n  eta: y\n  eta_dot: yd\n  eta_ddot: ydd\n  eta_ref: F\n", "-> 'F[1]' is output; expected an input"),
    ("ports:\n  eta: yy\n", "eta[1] -> 'yy[1]': the FMU has no such variable (close: y[1]"),
    ("ports:\n  etta: y\n", "ports.etta: not a standard port (did you mean 'eta'?)"),
    ("parameters: {masss: 1}\n", "parameters.masss: the FMU has no such variable"),
])
def test_bad_input_is_refused_with_a_clear_message(fmus, third_party, tmp_path, capsys, map_text, words):
    args = ["validate", "--vehicle", "spheroid", str(third_party["VendorController"]), "--out", str(tmp_path / "out"), "--quiet"]
    if map_text is not None:
        (tmp_path / "map.yaml").write_text(map_text)
        args += ["--map", str(tmp_path / "map.yaml")]
    assert cli.main(args) == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err, err
    assert not (tmp_path / "out" / "report.json").exists()


def test_sample_period_must_be_whole_plant_steps(fmus, tmp_path, capsys):
    assert cli.main(["validate", "--vehicle", "spheroid", str(fmus["TDCController"]), "--sample-period", "0.015", "--out",
                     str(tmp_path), "--quiet"]) == 2
    assert "not a whole number" in capsys.readouterr().err


@pytest.mark.parametrize("map_text, words", [
    ("parameters: {use_estimate: 1.5}\n", "use_estimate is Integer; 1.5 is not a whole number"),
    ("parameters: {use_estimate: 1, dt: yes}\n", "dt is Real; True is not a number"),
])
def test_map_parameters_are_typed_as_the_master_types_them(fmus, third_party, tmp_path, capsys, map_text, words):
    (tmp_path / "map.yaml").write_text(map_text + "ports: {eta: y, eta_dot: yd, eta_ddot: ydd, eta_ref: r, "
                                       "eta_ref_dot: rd, eta_ref_ddot: rdd, tau: F}\n")
    assert cli.main(["validate", "--vehicle", "spheroid", str(third_party["VendorController"]), "--map", str(tmp_path / "map.yaml"),
                     "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err, err


def test_a_controller_input_the_master_cannot_drive_is_refused_as_the_master_would(fmus, c_fmus, tmp_path, capsys):
    """Feedthrough's int_in as eta[1]: the plant's Real cannot drive an Integer, in
    validate as in orchestrate.py."""
    (tmp_path / "map.yaml").write_text("ports:\n  eta[1]: int_in\n")
    assert cli.main(["validate", "--vehicle", "spheroid", str(c_fmus["Feedthrough"]), "--map", str(tmp_path / "map.yaml"),
                     "--out", str(tmp_path / "out"), "--quiet"]) == 2
    assert "eta[1] -> 'int_in' is Integer: only the same type is connected" in capsys.readouterr().err


@pytest.mark.parametrize("kind, text, words", [
    ("map", "ports:\n  eta: {variable: y, factor: .nan}\n", "ports.eta.factor = nan: expected a finite number"),
    ("suite", "cases:\n  a: {scenario: VALIDATION/helix_nominal.yaml, timeout_s: -1}\n",
     "suite.yaml:2: cases.a.timeout_s: expected a positive number of seconds, not -1"),
    ("suite", "description: d\ncasess: {}\n", "suite.yaml:2: unknown key 'casess' (did you mean 'cases'?)"),
    ("suite", "cases:\n  a: {scenario: VALIDATION/helix_nominal.yaml, critera: {}}\n",
     "suite.yaml:2: unknown key 'cases.a.critera' (did you mean 'criteria'?)"),
    ("map", "ports:\n  eta: 3\n", "map.yaml:2: ports.eta: expected the FMU's variable name, a mapping with 'variable'"),
    ("map", "port: {}\n", "map.yaml:1: unknown key 'port' (did you mean 'ports'?)"),
    ("suite", "cases:\n  a: {scenario: /etc/passwd}\n", "/etc/passwd: a scenario is a YAML mapping"),
])
def test_a_bad_map_or_suite_is_bad_input_not_the_fmus_fault(fmus, third_party, tmp_path, capsys, kind, text, words):
    f = tmp_path / f"{kind}.yaml"
    f.write_text(text.replace("VALIDATION", str(VALIDATION)))
    fmu = third_party["VendorController"] if kind == "map" else fmus["TDCController"]
    assert cli.main(["validate", str(fmu), f"--{kind}", str(f), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err, err
