"""The validation harness's case processes, in this process so that a mutation run sees
them: a case process's work (study/validation/case.py: execute, main, the bounded log; a
vehicle case with its thrusters, a controller that fails, hangs or ends its process), the
case runner (harness.Cases: the spec it writes, its own session, a case process that
fails, the backstop, a stop before and while a case runs), the run of all cases (the smoke
case first, every case twice, a smoke case or a case that times out, Ctrl-C, a vehicle's
inertia), condition (26) and the folders the harness owns. Against the scenario text by
hand (rows, stop time, parameters), the same loop with the controller in this process (bit
for bit), closed-form and scipy eigenvalues, and the messages of docs/validation.md. The
plants are the native twins (validate --native), so that nothing here loads a pythonfmu
FMU. The harness kills only the session it made for a case process (the backstop, a stop):
no test here signals anything."""
import hashlib
import json
from pathlib import Path
from types import SimpleNamespace

import pytest

from orchestration.errors import BadInput
from orchestration.resolve import resolve
from orchestration.run import run
from orchestration.runfolder import RunFolder
from orchestration.sandbox import SandboxUnavailable
from orchestration.scenario import load
from study.validation import case as case_process
from study.validation import harness
from study.validation.ports import controller_spec
from study.validation.suite import Case, substitute_controller

ROOT = Path(__file__).resolve().parent.parent
HELIX = ROOT / "scenarios" / "validation" / "helix_nominal.yaml"
SP = 0.01  # the sample period the harness is given: the helix's plant step, so one row per step
# the budget of the cases that hang: it caps the controller's CPU seconds from its process's
# start too (RLIMIT_CPU), and a mutation run's tracing made 1 s too few for the start-up
BUDGET = 5.0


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


def ran_scenario(folder):
    """The scenario as the case ran it (scenario.resolved.yaml), and its FMU files by component."""
    ran = RunFolder(folder).read().scenario
    return ran, {name: f["path"] for name, f in ran["provenance"]["fmus"].items()}


# -- the bounded log ----------------------------------------------------------------------
def test_the_log_holds_whole_lines_up_to_its_bound_and_says_once_where_it_was_cut(tmp_path):
    log = case_process.BoundedLog(tmp_path / "fmu.log", limit=16)
    me = SimpleNamespace(name="c")
    for message in ("  one \n", "two", "three", ""):  # "[c] one\n", "[c] two\n": 16 bytes, the bound exactly
        log(me, 0, "info", message)
    log.file.close()
    assert (tmp_path / "fmu.log").read_text() == "[c] one\n[c] two\n... (the rest cut: more than the log may hold)\n"
    assert log.cut and log.left == 0
    once = case_process.BoundedLog(tmp_path / "once.log", limit=8)
    once(me, 0, "info", "one")
    once(me, 0, "info", "two")  # the first line cut says so at once
    once.file.close()
    assert (tmp_path / "once.log").read_text() == "[c] one\n... (the rest cut: more than the log may hold)\n"
    odd = case_process.BoundedLog(tmp_path / "odd.log")
    odd(me, 0, "info", "bytes \udcff that were not UTF-8")  # as surrogateescape decodes them
    odd.file.close()
    assert (tmp_path / "odd.log").read_text() == "[c] bytes ? that were not UTF-8\n"
    assert case_process.LOG_LIMIT == 8 << 20 and not case_process.BoundedLog(tmp_path / "b.log").cut


# -- what the harness hands its case process ----------------------------------------------
def test_the_spec_gives_the_case_its_period_stop_time_swap_budget_and_the_vehicles_inertia(c_fmus, tmp_path):
    cases = runner(c_fmus, tmp_path, {"a.fmu": "b.fmu", "t.fmu": "u.fmu"}, mode=3, inertia_name="mode",
                   **{"mode[2]": 7, "target": "x"})
    c = helix(set=["plant.current=[0.1, 0, 0]"], timeout_s=7.5, plant_fmu="a.fmu", thrusters_fmu="t.fmu",
              inertia=[1.0, 2.0])
    s = cases.spec_json(c, 2.5)
    assert s["set"] == ["plant.current=[0.1, 0, 0]", "step=0.01", "stop_time=2.5"]
    assert s["parameters"] == {"mode": [1.0, 2.0], "target": "x"}  # the suite's M_RB in place of the map's mode
    assert (s["plant_fmu"], s["thrusters_fmu"]) == ("b.fmu", "u.fmu")
    assert s["swap"] == {"a.fmu": "b.fmu", "t.fmu": "u.fmu"}
    assert (s["scenario"], s["fmu"], s["layer"]) == (str(HELIX), str(c_fmus["Hostile"].resolve()), "none")
    assert s["budget"] == {"cpu_s": 7.5, "blocked_s": 7.5}
    assert s["ports"]["tau[3]"] == {"standard": "tau[3]", "variable": "tau[3]", "factor": 1.0, "offset": 0.0}
    assert s["sample_period_parameter"] is None
    plain = runner(c_fmus, tmp_path, None, mode=3).spec_json(helix(inertia=[1.0]))
    assert plain["parameters"] == {"mode": 3} and plain["set"] == ["step=0.01"]  # no inertia name: the map's
    assert cases.spec_json(helix())["parameters"] == {"mode": 3, "mode[2]": 7, "target": "x"}  # no inertia given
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
    ran, fmus = ran_scenario(tmp_path / "case")
    ctl = ran["components"]["controller"]
    assert (ctl["fmu"], ctl["runs_in"], ctl["parameters"]) == (str(c_fmus["Hostile"].resolve()), "process", {"mode": 0})
    assert fmus.pop("controller") == ctl["fmu"] and set(fmus) == {"reference", "sensors", "plant"}
    assert set(fmus.values()) <= set(native.values())  # the spec's swap: the native twins
    assert not (tmp_path / "case" / "plots").exists()  # the harness draws its own figure of a case


def test_a_vehicle_case_has_its_plant_and_thrusters_and_the_controller_in_its_sandbox(c_fmus, native, tmp_path):
    """A case of the suite's BlueROV2 Heavy through its thrusters, the controller under
    bwrap, the map's sample_period_parameter false (the master sets no period)."""
    from study.validation.suite import load_suite
    c = next(c for c in load_suite(harness.DEFAULT_SUITE).only(["bluerov2_heavy"]).cases if c.thrusters_fmu)
    (tmp_path / "map.yaml").write_text(json.dumps({"parameters": {"mode": 0}, "sample_period_parameter": False}))
    cases = harness.Cases(controller_spec(c_fmus["Hostile"], tmp_path / "map.yaml"), c_fmus["Hostile"], SP, None,
                          "bwrap", native)
    path = spec_file(cases, tmp_path / "case", c, 0.2)
    spec = json.loads(path.read_text())
    status = case_process.execute(path)
    assert (status["error"], status["rows"], status["controller"]["layer"]) == (None, 21, "bwrap"), status
    ran, fmus = ran_scenario(tmp_path / "case")
    ctl = ran["components"]["controller"]
    assert (ctl["runs_in"], ctl["sample_period_parameter"]) == ("sandbox", False)
    assert (fmus["plant"], fmus["thrusters"]) == (spec["plant_fmu"], spec["thrusters_fmu"])
    assert {spec["plant_fmu"], spec["thrusters_fmu"]} <= set(native.values())
    assert "thrusters.tau -> plant.tau" in ran["connections"]


def test_a_controller_that_fails_is_the_cases_error_and_its_log_is_kept(c_fmus, native, tmp_path):
    """Hostile mode 7 logs at every step and fails at t = 1 s (tests/fmus/Hostile.c)."""
    path = spec_file(runner(c_fmus, tmp_path, native, mode=7), tmp_path / "case", helix(), 2.0)
    status = case_process.execute(path)
    assert status["error"].startswith("FMU error: ") and "controller" in status["error"], status["error"]
    assert (status["rows"], status["stop_time"]) == (100, 2.0)  # t = 0 .. 0.99, not the failed step's start
    assert (tmp_path / "case" / "fmu.log").read_text().startswith("[controller] ")


def test_a_controller_that_hangs_is_stopped_at_the_cases_budget(c_fmus, native, tmp_path):
    """Hostile mode 5 sleeps in its first doStep: its budget asleep, then it is stopped."""
    path = spec_file(runner(c_fmus, tmp_path, native, mode=5), tmp_path / "case", helix(timeout_s=BUDGET), 0.5)
    status = case_process.execute(path)
    assert status["timed_out"] and status["rows"] == 0, status  # a failed step's start is not recorded
    assert status["error"].startswith("FMU error: ") and f"more than the {BUDGET:g} s allowed" in status["error"]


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
    assert not (folder / "old.txt").exists() and (folder / "results.csv").exists() and not cases.running


def test_a_case_process_is_a_session_of_its_own_started_in_the_project(c_fmus, native, tmp_path, monkeypatch):
    """Its own session, so that a Ctrl-C or the backstop kills it and what it started, and
    nothing else; started from the project's folder, with no terminal input."""
    import subprocess
    seen = []

    class Recorded(subprocess.Popen):
        def __init__(self, argv, **kw):
            seen.append((argv, kw))
            super().__init__(argv, **kw)
    monkeypatch.setattr(harness.subprocess, "Popen", Recorded)
    assert runner(c_fmus, tmp_path, native).run(helix(), tmp_path / "run1", stop_time=0.1).reason is None
    (argv, kw), = seen
    assert argv[1:] == ["-m", "study.validation.case", str(tmp_path / "run1" / "spec.json")]
    assert (kw["start_new_session"], kw["cwd"], kw["stdin"]) == (True, harness.ROOT, subprocess.DEVNULL)


def test_a_case_process_past_the_backstop_is_killed_and_blocks_the_verdict(c_fmus, native, tmp_path, monkeypatch):
    """The backstop (far beyond the budget) lowered to 1 s; the controller hangs within its
    30 s budget: the case is the harness's problem, not the controller's failure."""
    monkeypatch.setattr(harness, "backstop_s", lambda timeout_s: 1.0)
    cases = runner(c_fmus, tmp_path, native, mode=5)
    r = cases.run(helix(timeout_s=30.0), tmp_path / "run1", stop_time=0.5)
    assert (r.status, r.reason) == ({}, None) and not cases.running
    assert r.verdict_blocked == ("its case process ran past the harness's backstop of 1 s of wall time while the "
                                 "controller was within its budget: the machine is too busy, or the harness hangs")


def test_a_stop_while_a_case_runs_ends_it_as_interrupted(c_fmus, native, tmp_path):
    import threading
    import time
    cases = runner(c_fmus, tmp_path, native, mode=5)
    ended = []
    t = threading.Thread(target=lambda: ended.append(cases.run(helix(timeout_s=30.0), tmp_path / "run1", 0.5)))
    t.start()
    while not cases.running and t.is_alive():
        time.sleep(0.05)
    cases.stop()
    t.join(60)
    assert not t.is_alive() and not cases.running
    (r,) = ended
    assert (r.status, r.reason, r.verdict_blocked) == ({}, None, "interrupted")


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
    assert r.verdict_blocked is None and r.status["error"].startswith("FMU error: ") and r.status["rows"] == 50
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
  helix_short: {{scenario: {HELIX}, set: ["start_time=START", "stop_time=2.0"]}}
  helix_again: {{scenario: {HELIX}, set: ["stop_time=1.2"], criteria: {{final_position_error_m: 10.0}}}}
"""


def validated(c_fmus, native, tmp_path, mode, timeout=8, start=0.5, suite=SUITE, fmu=None, jobs=2, log=None,
              **kw):
    """validate on the Hostile FMU in ``mode`` (or ``fmu``), the native plants, no sandbox
    unless asked: (report, exit code, the lines it logged)."""
    (tmp_path / "suite.yaml").write_text(suite.replace("TIMEOUT", str(timeout)).replace("START", str(start)))
    (tmp_path / "map.yaml").write_text(json.dumps({"parameters": {"mode": mode}}))
    lines = []
    report, code = harness.validate(fmu or c_fmus["Hostile"], None if fmu else tmp_path / "map.yaml",
                                    tmp_path / "suite.yaml", out=tmp_path / "out", jobs=jobs,
                                    log=log or lines.append, swap=native, **{"sandbox": "none", **kw})
    return report, code, lines


def test_every_case_runs_twice_after_the_smoke_case_and_the_report_says_where(c_fmus, native, tmp_path):
    """The smoke case: the first case's first second from its start (0.5 s here); then each
    case twice (determinism), on the native plants the swap gives."""
    report, code, lines = validated(c_fmus, native, tmp_path, 0, sample_period=SP)
    assert code == 0 and report["verdict"] == "pass" and report["passed"], report
    assert (report["sandbox"], report["protected"], report["interrupted"]) == ("none", False, False)
    fmu = c_fmus["Hostile"]
    assert (report["fmu"], report["sha256"]) == (str(fmu), hashlib.sha256(fmu.read_bytes()).hexdigest())
    assert (report["map"], report["suite"]) == (str(tmp_path / "map.yaml"), str(tmp_path / "suite.yaml"))
    assert (report["sample_period_s"], report["vehicles"], report["condition_26"]) == (SP, ["spheroid"], None)
    assert report["static_checks_passed"] and report["static_checks"] and all(f["ok"] for f in report["static_checks"])
    assert json.loads((tmp_path / "out" / "report.json").read_text()) == json.loads(json.dumps(report))
    assert {"report.md", "report.html", "junit.xml"} <= {p.name for p in (tmp_path / "out").iterdir()}
    assert report["smoke"] == {"case": "helix_short", "stop_time_s": 1.0, "result": "pass", "reason": None}
    assert lines == ["PASS       smoke (helix_short, its first 1 s)", "PASS       helix_short", "PASS       helix_again"]
    out = tmp_path / "out"
    smoke = (out / "smoke" / "results.csv").read_text().splitlines()
    assert len(smoke) == 1 + 101 and smoke[1].startswith("0.5,") and smoke[-1].startswith("1.5,")
    for name, rows in (("helix_short", 151), ("helix_again", 121)):
        one, two = (out / "cases" / name / f"run{k}" / "results.csv" for k in (1, 2))
        assert len(one.read_text().splitlines()) == 1 + rows and one.read_bytes() == two.read_bytes()
        plant = ran_scenario(one.parent)[1]["plant"]
        assert plant in native.values(), plant
    assert [c["name"] for c in report["cases"]] == ["helix_short", "helix_again"]
    for c in report["cases"]:
        assert c["plot"].startswith(f"cases/{c['name']}/") and (out / c["plot"]).is_file()
        assert c["passed"] and c["result"] == "pass" and c["controller"]["layer"] == "none"


def test_a_smoke_case_that_times_out_leaves_every_case_not_run_unless_told_to_keep_going(c_fmus, native, tmp_path):
    """Hostile mode 5 hangs in its first doStep: the smoke case times out at its budget."""
    report, code, lines = validated(c_fmus, native, tmp_path, 5, timeout=BUDGET)
    why = "not run: the smoke case timed out (--keep-going runs every case)"
    assert code == 1 and report["smoke"]["result"] == "fail" and "timed out" in report["smoke"]["reason"]
    assert report["cases"] == [{"name": name, "vehicle": "spheroid", "thrusters": False, "description": "",
                                "criteria": [], "reason": why, "plot": None, "result": "not run", "passed": False,
                                "controller": {}} for name in ("helix_short", "helix_again")]
    assert lines[1:] == [f"NOT RUN    helix_short: {why}", f"NOT RUN    helix_again: {why}"]
    assert not (tmp_path / "out" / "cases").exists()
    report, code, lines = validated(c_fmus, native, tmp_path, 5, timeout=BUDGET, keep_going=True)
    assert code == 1 and [c["result"] for c in report["cases"]] == ["fail", "fail"]
    assert all("timed out" in c["reason"] for c in report["cases"]) and len(lines) == 3
    assert not any((tmp_path / "out" / "cases" / name / "run2").exists() for name in ("helix_short", "helix_again"))


def test_a_case_that_times_out_leaves_the_cases_not_started_not_run_in_the_sandbox(c_fmus, native, tmp_path):
    """Hostile mode 10 hangs from t = 1.1 s: the smoke case (to 1 s) passes, the first case
    times out (no second run), the next, not started yet (one job), is not run. Under bwrap."""
    report, code, lines = validated(c_fmus, native, tmp_path, 10, timeout=BUDGET, start=0.0, jobs=1, sandbox="bwrap")
    assert (report["sandbox"], report["protected"], report["smoke"]["result"]) == ("bwrap", True, "pass")
    first, second = report["cases"]
    assert first["result"] == "fail" and "timed out" in first["reason"] and first["controller"]["layer"] == "bwrap"
    why = "not run: case helix_short timed out before it started (--keep-going runs every case)"
    assert (second["result"], second["reason"], code) == ("not run", why, 1)
    assert lines[1:] == [f"FAIL       helix_short: {first['reason']}", f"NOT RUN    helix_again: {why}"]
    assert not (tmp_path / "out" / "cases" / "helix_short" / "run2").exists()


def test_a_ctrl_c_leaves_every_case_not_run_and_the_report_written(c_fmus, native, tmp_path):
    """KeyboardInterrupt where Ctrl-C would raise it: here from the log, after the smoke case."""
    def log(line):
        raise KeyboardInterrupt
    report, code, _ = validated(c_fmus, native, tmp_path, 0, log=log)
    assert (code, report["interrupted"], report["verdict"], report["passed"]) == (130, True, "not run", False)
    assert [(c["name"], c["result"], c["reason"]) for c in report["cases"]] == [
        ("helix_short", "not run", "interrupted (Ctrl-C)"), ("helix_again", "not run", "interrupted (Ctrl-C)")]
    assert json.loads((tmp_path / "out" / "report.json").read_text())["interrupted"] is True


def test_a_smoke_case_the_harness_cannot_run_is_not_judged(c_fmus, native, tmp_path):
    """A set that loads but does not resolve (no such plant parameter): the case process
    fails, which is the harness's input at fault, never the controller's."""
    suite = SUITE.replace('"start_time=START"', '"plant.no_such_parameter=1"')
    report, code, lines = validated(c_fmus, native, tmp_path, 0, suite=suite)
    smoke = report["smoke"]
    assert (smoke["result"], code, report["verdict"]) == ("not judged", 3, "not judged"), report
    assert smoke["reason"].startswith("the harness's case process failed (exit code 3): ScenarioError: ")
    assert lines[0] == f"NOT JUDGED smoke (helix_short, its first 1 s): {smoke['reason']}"


def test_a_controller_told_the_vehicles_inertia(native, tmp_path):
    """A vehicle's case tells a controller with M_bar[1..6] (the native TDC) the vehicle's
    diag(M_RB) (docs/validation.md); condition (26) is given for that vehicle."""
    from fmus import vehicles
    from fmus.native import build as native_build
    blue = vehicles.load("bluerov2_heavy").rigid_body_diagonal
    suite = (f"description: one case on the BlueROV2 Heavy\ndefaults: {{timeout_s: 8}}\ncases:\n"
             f"  helix_short: {{scenario: {HELIX}, set: [\"stop_time=0.3\"]}}\n"
             f"vehicles:\n  bluerov2_heavy: {{cases: {{helix_short: {{set: [\"reference.speed_scale=0.25\"]}}}}}}\n")
    report, code, _ = validated(None, native, tmp_path, 0, suite=suite, fmu=native_build.fmu_path("TDCController"),
                                vehicles=["bluerov2_heavy"])
    assert code == 0 and [c["name"] for c in report["cases"]] == ["bluerov2_heavy/helix_short"], report
    spec = json.loads((tmp_path / "out" / "cases" / "bluerov2_heavy" / "helix_short" / "run1" / "spec.json").read_text())
    assert spec["parameters"]["M_bar"] == blue
    assert [(p["vehicle"], p["M_bar"]) for p in report["condition_26"]["plants"]] == [("bluerov2_heavy", blue)]


def test_bad_input_is_refused_before_anything_runs(c_fmus, native, tmp_path):
    with pytest.raises(BadInput) as e:
        harness.validate(tmp_path / "none.fmu", sandbox="none", out=tmp_path / "out", log=lambda *a: None)
    assert str(e.value) == f"{tmp_path / 'none.fmu'}: no such FMU file" and not (tmp_path / "out").exists()
    (tmp_path / "not.fmu").write_text("not a zip")
    with pytest.raises(BadInput) as e:
        harness.validate(tmp_path / "not.fmu", sandbox="none", out=tmp_path / "out", log=lambda *a: None)
    assert str(e.value).startswith(f"{tmp_path / 'not.fmu'}: not a readable FMU (a zip file): ")
    with pytest.raises(BadInput) as e:  # a fatal static check: the period is not whole plant steps
        validated(c_fmus, native, tmp_path, 0, sample_period=0.015)
    assert "0.015" in str(e.value) and not (tmp_path / "out").exists()
