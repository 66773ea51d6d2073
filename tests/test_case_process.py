"""The validation harness's case processes, in this process so that a mutation run sees
them: a case process's work (study/validation/case.py: execute, main, the bounded log),
the case runner (harness.Cases: the spec it writes, a case process that fails, one not
started after a stop), the run of all cases (the smoke case first, every case twice, a
smoke case that timed out stopping the rest), and the folders the harness owns. Against
the scenario text by hand (rows, stop time, parameters), the same loop with the controller
in this process (bit for bit), and the messages of docs/validation.md. The plants are the
native twins (validate --native), so that nothing here loads a pythonfmu FMU."""
import json
from pathlib import Path
from types import SimpleNamespace

import pytest

from orchestration.errors import BadInput
from orchestration.resolve import resolve
from orchestration.run import run
from orchestration.sandbox import SandboxUnavailable
from orchestration.scenario import load
from study.validation import case as case_process
from study.validation import harness
from study.validation.ports import controller_spec
from study.validation.suite import Case, substitute_controller

ROOT = Path(__file__).resolve().parent.parent
HELIX = ROOT / "scenarios" / "validation" / "helix_nominal.yaml"
SP = 0.01  # the sample period the harness is given: the helix's plant step, so one row per step


@pytest.fixture(scope="module")
def native():
    from study.cli import native_swap
    return native_swap()


def runner(c_fmus, tmp_path, swap, mode=0, sandbox="none", inertia_name=None, **more):
    """harness.Cases for the Hostile test FMU (tests/fmus/Hostile.c) in ``mode``."""
    (tmp_path / "map.yaml").write_text(json.dumps({"parameters": {"mode": mode, **more}}))
    spec = controller_spec(c_fmus["Hostile"], tmp_path / "map.yaml")
    return harness.Cases(spec, c_fmus["Hostile"], SP, inertia_name, sandbox, swap)


def helix(**kw):
    return Case(name="helix", scenario=HELIX, **kw)


def spec_file(cases, folder, c, stop_time):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "spec.json").write_text(json.dumps(cases.spec_json(c, stop_time)))
    return folder / "spec.json"


# -- the bounded log ----------------------------------------------------------------------
def test_the_log_holds_whole_lines_up_to_its_bound_and_says_once_where_it_was_cut(tmp_path):
    log = case_process.BoundedLog(tmp_path / "fmu.log", limit=16)
    me = SimpleNamespace(name="c")
    for message in ("  one \n", "two", "three", ""):  # "[c] one\n", "[c] two\n": 16 bytes, the bound exactly
        log(me, 0, "info", message)
    log.file.close()
    assert (tmp_path / "fmu.log").read_text() == "[c] one\n[c] two\n... (the rest cut: more than the log may hold)\n"
    assert log.cut and log.left == 0
    assert case_process.LOG_LIMIT == 8 << 20 and not case_process.BoundedLog(tmp_path / "b.log").cut


# -- what the harness hands its case process ----------------------------------------------
def test_the_spec_gives_the_case_its_period_stop_time_swap_budget_and_the_vehicles_inertia(c_fmus, tmp_path):
    cases = runner(c_fmus, tmp_path, {"a.fmu": "b.fmu"}, mode=3, inertia_name="mode")
    c = helix(set=["plant.current=[0.1, 0, 0]"], timeout_s=7.5, plant_fmu="a.fmu", thrusters_fmu="t.fmu",
              inertia=[1.0, 2.0])
    s = cases.spec_json(c, 2.5)
    assert s["set"] == ["plant.current=[0.1, 0, 0]", "step=0.01", "stop_time=2.5"]
    assert s["parameters"] == {"mode": [1.0, 2.0]}  # the suite's M_RB in place of the map's value
    assert (s["plant_fmu"], s["thrusters_fmu"], s["swap"]) == ("b.fmu", "t.fmu", {"a.fmu": "b.fmu"})
    assert (s["scenario"], s["fmu"], s["layer"]) == (str(HELIX), str(c_fmus["Hostile"].resolve()), "none")
    assert s["budget"] == {"cpu_s": 7.5, "blocked_s": 7.5}
    assert s["ports"]["tau[3]"] == {"standard": "tau[3]", "variable": "tau[3]", "factor": 1.0, "offset": 0.0}
    assert s["sample_period_parameter"] is None
    plain = runner(c_fmus, tmp_path, None, mode=3).spec_json(helix(inertia=[1.0]))
    assert plain["parameters"] == {"mode": 3} and plain["set"] == ["step=0.01"]  # no inertia name: the map's
    assert (plain["plant_fmu"], plain["thrusters_fmu"], plain["swap"]) == (None, None, {})
    assert runner(c_fmus, tmp_path, None, inertia_name="mode").spec_json(helix())["parameters"] == {"mode": 0}


# -- a case process's work ----------------------------------------------------------------
def test_a_case_records_the_loop_as_this_process_runs_it_and_says_how_it_ended(c_fmus, native, tmp_path):
    """0.5 s at 0.01 s: 51 rows; the controller behind its proxy gives the bits of the same
    loop with the controller in this process."""
    cases = runner(c_fmus, tmp_path, native)
    path = spec_file(cases, tmp_path / "case", helix(), 0.5)
    status = case_process.execute(path)
    assert (status["error"], status["rows"], status["stop_time"], status["timed_out"], status["log_cut"]) == \
        (None, 51, 0.5, False, False)
    assert status["controller"]["layer"] == "none" and status["controller"]["calls"] > 50
    assert status["wall_time_s"] > 0
    assert {p.name for p in (tmp_path / "case" / "controller").iterdir()} >= {"stdout.log", "stderr.log"}
    scenario = load(HELIX, ["step=0.01", "stop_time=0.5"], native)
    substitute_controller(scenario.data, cases.spec)
    run(resolve(scenario), tmp_path / "here", plots="none")
    assert (tmp_path / "case" / "results.csv").read_bytes() == (tmp_path / "here" / "results.csv").read_bytes()


def test_a_controller_that_fails_is_the_cases_error_and_its_log_is_kept(c_fmus, native, tmp_path):
    """Hostile mode 7 logs at every step and fails at t = 1 s (tests/fmus/Hostile.c)."""
    path = spec_file(runner(c_fmus, tmp_path, native, mode=7), tmp_path / "case", helix(), 2.0)
    status = case_process.execute(path)
    assert status["error"].startswith("FMU error: ") and "controller" in status["error"], status["error"]
    assert 2 <= status["rows"] < 201 and status["stop_time"] == 2.0
    assert (tmp_path / "case" / "fmu.log").read_text().startswith("[controller] ")


def test_the_case_process_writes_its_status_or_one_line_and_exit_code_3(c_fmus, native, tmp_path, capsys):
    cases = runner(c_fmus, tmp_path, native)
    path = spec_file(cases, tmp_path / "case", helix(), 0.2)
    assert case_process.main(path) == 0
    written = json.loads((tmp_path / "case" / "case.json").read_text())
    assert (written["error"], written["rows"], written["stop_time"]) == (None, 21, 0.2)
    bad = spec_file(cases, tmp_path / "bad", helix(set=["no_such_key=1"]), 0.2)
    assert case_process.main(bad) == 3 and not (tmp_path / "bad" / "case.json").exists()
    err = capsys.readouterr().err
    assert err.startswith("ScenarioError: ") and err.count("\n") == 1 and "no_such_key" in err, err


# -- the case runner ----------------------------------------------------------------------
def test_a_case_run_is_a_process_of_its_own_in_a_fresh_folder(c_fmus, native, tmp_path):
    cases = runner(c_fmus, tmp_path, native)
    folder = tmp_path / "run1"
    folder.mkdir()
    (folder / "old.txt").write_text("an earlier run's")
    r = cases.run(helix(), folder, stop_time=0.3)
    assert (r.reason, r.verdict_blocked, r.timed_out) == (None, None, False)
    assert (r.status["rows"], r.status["stop_time"], r.status["error"]) == (31, 0.3, None)
    assert json.loads((folder / "spec.json").read_text()) == json.loads(json.dumps(cases.spec_json(helix(), 0.3)))
    assert not (folder / "old.txt").exists() and (folder / "results.csv").exists()


def test_a_case_process_that_fails_blocks_the_verdict_and_says_why(c_fmus, native, tmp_path):
    cases = runner(c_fmus, tmp_path, native)
    r = cases.run(helix(set=["no_such_key=1"]), tmp_path / "run1", stop_time=0.3)
    assert r.status == {} and r.reason is None
    assert r.verdict_blocked.startswith("the harness's case process failed (exit code 3): ScenarioError: "), \
        r.verdict_blocked
    assert "no_such_key" in r.verdict_blocked


def test_after_a_stop_no_case_process_starts(c_fmus, native, tmp_path):
    cases = runner(c_fmus, tmp_path, native)
    cases.stop()
    r = cases.run(helix(), tmp_path / "run1", stop_time=0.3)
    assert (r.status, r.reason, r.verdict_blocked) == ({}, None, "interrupted")
    assert not (tmp_path / "run1" / "case.json").exists() and not cases.running


def test_a_controller_that_ends_its_process_is_the_cases_reason(c_fmus, native, tmp_path):
    """Hostile mode 1 ends its process with exit(0) at t = 0.5 s (after writing files into
    its 'target', here a folder of the test's): the case ends there, its reason said."""
    (tmp_path / "target").mkdir()
    cases = runner(c_fmus, tmp_path, native, mode=1, target=str(tmp_path / "target"))
    r = cases.run(helix(), tmp_path / "run1", stop_time=1.0)
    assert r.verdict_blocked is None and r.status["error"].startswith("FMU error: ")
    assert r.reason is not None and "its process ended" in r.reason, r.reason


# -- the folders the harness owns ---------------------------------------------------------
def test_a_fresh_folder_replaces_a_file_a_link_or_a_folder_without_following_the_link(tmp_path):
    kept = tmp_path / "kept"
    kept.mkdir()
    (kept / "x").write_text("not the harness's")
    for what in ("file", "link", "folder", "nothing"):
        f = tmp_path / what
        if what == "file":
            f.write_text("x")
        elif what == "link":
            f.symlink_to(kept)
        elif what == "folder":
            (f / "deep").mkdir(parents=True)
            (f / "deep" / "y").write_text("y")
        harness.fresh_folder(f)
        assert f.is_dir() and not f.is_symlink() and not any(f.iterdir()), what
    assert (kept / "x").read_text() == "not the harness's"
    harness.fresh_folder(tmp_path / "a" / "b")
    assert (tmp_path / "a" / "b").is_dir()


def test_clear_out_removes_what_a_validation_writes_and_nothing_else(tmp_path):
    out = tmp_path / "out"
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "cases").mkdir()
    harness.clear_out(out)  # made when missing
    for name in ("report.json", "report.md", "report.html", "junit.xml", "mine.txt"):
        (out / name).write_text(name)
    (out / "cases" / "helix").mkdir(parents=True)
    (out / "smoke").symlink_to(elsewhere / "cases")
    harness.clear_out(out)
    assert sorted(p.name for p in out.iterdir()) == ["mine.txt"] and (elsewhere / "cases").is_dir()


def test_the_default_folder_and_the_sandbox_refusal(tmp_path, monkeypatch):
    from orchestration.runfolder import DEFAULT_ROOT
    assert harness.default_folder("x/y/Ctl.fmu") == DEFAULT_ROOT / "validation-Ctl"
    assert harness.sandbox_layer("none") == "none"

    def unavailable(wanted):
        raise SandboxUnavailable(f"no {wanted} here")
    monkeypatch.setattr(harness, "layer", unavailable)
    with pytest.raises(SandboxUnavailable) as e:
        harness.sandbox_layer("bwrap")
    assert str(e.value) == ("no bwrap here; validate runs the controller under test in a sandbox: install "
                            "bubblewrap (apt-get install bubblewrap), or give --no-sandbox to run it unisolated on "
                            "purpose")


# -- condition (26) for the suite's plants -------------------------------------------------
def test_condition_26_is_given_for_each_reference_plant_the_suite_runs(c_fmus):
    """The spheroid (CG at the origin, so M_RB and M_A diagonal) with M_bar = M_RB: I -
    M^-1 M_bar is diagonal, k a_i / (m_i + k a_i), for k = 1, 0.5, 1.5 (eq. 30 in numbers).
    Another vehicle is told its own diag(M_RB): its eigenvalues are 1 - mu for the
    generalized eigenvalues mu of (diag(M_RB), M), from scipy."""
    import numpy as np
    import scipy.linalg

    from fmus import vehicles
    from fmus.native import build as native_build
    from study import condition26
    from study.validation.ports import ControllerSpec
    native_build.build(["TDCController"])
    tdc = native_build.fmu_path("TDCController")  # an FMU with M_bar[1..6]
    p = vehicles.load("spheroid").parameters
    rigid = [p["m"]] * 3 + list(p["I"])

    def c26(m_bar, *names):
        return harness.condition_26(ControllerSpec(tdc, {}, {"M_bar": m_bar}), SimpleNamespace(vehicles=list(names)))
    c = c26(rigid, "spheroid")
    assert c["M_bar"] == rigid
    assert [(e["vehicle"], e["plant"], e["M_bar"], e["in_unit_disc"]) for e in c["plants"]] == [
        ("spheroid", "nominal", rigid, True), ("spheroid", "added mass x0.5", rigid, True),
        ("spheroid", "added mass x1.5", rigid, True)]
    for e, k in zip(c["plants"], (1.0, 0.5, 1.5)):
        by_hand = sorted(k * a / (r + k * a) for r, a in zip(rigid, p["added_mass"]))
        assert e["eigenvalues"] == pytest.approx(by_hand, rel=1e-12, abs=1e-15)
    blue = vehicles.load("bluerov2_heavy")
    c = c26(rigid, "bluerov2_heavy")
    assert [(e["vehicle"], e["plant"], e["M_bar"]) for e in c["plants"]] == [
        ("bluerov2_heavy", "nominal", list(blue.rigid_body_diagonal))]
    mu = scipy.linalg.eigvals(np.diag(blue.rigid_body_diagonal), condition26.plant_inertia(1.0, blue.parameters))
    assert sorted(e for e in c["plants"][0]["eigenvalues"]) == pytest.approx(sorted(1 - mu.real), abs=1e-12)
    assert c["plants"][0]["in_unit_disc"] == bool(np.all(np.abs(1 - mu) < 1))
    # an estimate 3 times M_RB: 1 - 3 m_i / (m_i + k a_i), below -1 where k a_i < m_i / 2
    big = c26([3 * r for r in rigid], "spheroid")["plants"]
    outside = [any(abs(1 - 3 * r / (r + k * a)) >= 1 for r, a in zip(rigid, p["added_mass"])) for k in (1, 0.5, 1.5)]
    assert [not e["in_unit_disc"] for e in big] == outside and any(outside)
    assert harness.condition_26(controller_spec(c_fmus["Hostile"]), SimpleNamespace(vehicles=["spheroid"])) is None


# -- the run of all cases -----------------------------------------------------------------
SUITE = f"""description: two short cases
defaults: {{timeout_s: TIMEOUT}}
cases:
  helix_short: {{scenario: {HELIX}, set: ["stop_time=1.5"]}}
  helix_again: {{scenario: {HELIX}, set: ["stop_time=1.2"], criteria: {{final_position_error_m: 10.0}}}}
"""


def validated(c_fmus, native, tmp_path, mode, timeout=8, **kw):
    (tmp_path / "suite.yaml").write_text(SUITE.replace("TIMEOUT", str(timeout)))
    (tmp_path / "map.yaml").write_text(json.dumps({"parameters": {"mode": mode}}))
    lines = []
    report, code = harness.validate(c_fmus["Hostile"], tmp_path / "map.yaml", tmp_path / "suite.yaml",
                                    out=tmp_path / "out", jobs=2, log=lines.append, sandbox="none", swap=native, **kw)
    return report, code, lines


def test_every_case_runs_twice_after_the_smoke_case_and_the_report_says_where(c_fmus, native, tmp_path):
    """The smoke case: the first case's first second; then each case twice (determinism)."""
    report, code, lines = validated(c_fmus, native, tmp_path, 0)
    assert code == 0 and report["verdict"] == "pass", report
    assert (report["sandbox"], report["protected"]) == ("none", False)
    assert report["smoke"] == {"case": "helix_short", "stop_time_s": 1.0, "result": "pass", "reason": None}
    assert lines == ["PASS       smoke (helix_short, its first 1 s)", "PASS       helix_short", "PASS       helix_again"]
    out = tmp_path / "out"
    assert len((out / "smoke" / "results.csv").read_text().splitlines()) == 1 + 101
    for name, rows in (("helix_short", 151), ("helix_again", 121)):
        one, two = (out / "cases" / name / f"run{k}" / "results.csv" for k in (1, 2))
        assert len(one.read_text().splitlines()) == 1 + rows and one.read_bytes() == two.read_bytes()
    assert [c["name"] for c in report["cases"]] == ["helix_short", "helix_again"]
    for c in report["cases"]:
        assert c["plot"].startswith(f"cases/{c['name']}/") and (out / c["plot"]).is_file()
        assert c["passed"] and c["result"] == "pass" and c["controller"]["layer"] == "none"


def test_a_smoke_case_that_times_out_leaves_every_case_not_run_unless_told_to_keep_going(c_fmus, native, tmp_path):
    """Hostile mode 5 hangs in its first doStep: the smoke case times out at its budget."""
    report, code, lines = validated(c_fmus, native, tmp_path, 5, timeout=1)
    why = "not run: the smoke case timed out (--keep-going runs every case)"
    assert code == 1 and report["smoke"]["result"] == "fail" and "timed out" in report["smoke"]["reason"]
    assert report["cases"] == [{"name": name, "vehicle": "spheroid", "thrusters": False, "description": "",
                                "criteria": [], "reason": why, "plot": None, "result": "not run", "passed": False,
                                "controller": {}} for name in ("helix_short", "helix_again")]
    assert lines[1:] == [f"NOT RUN    helix_short: {why}", f"NOT RUN    helix_again: {why}"]
    assert not (tmp_path / "out" / "cases").exists()


def test_a_bad_fmu_path_is_bad_input_before_anything_runs(tmp_path):
    with pytest.raises(BadInput) as e:
        harness.validate(tmp_path / "none.fmu", sandbox="none", out=tmp_path / "out", log=lambda *a: None)
    assert str(e.value) == f"{tmp_path / 'none.fmu'}: no such FMU file" and not (tmp_path / "out").exists()
