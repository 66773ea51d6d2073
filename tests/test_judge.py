"""The validation harness's judge (study/validation/harness.py: _judge, verdict, _reason) in
this process, on run folders written by hand: what the trusted process recorded of a case
decides its verdict (docs/validation.md), so the verdict is recomputed here from signals
whose errors are known in closed form: a constant position offset d gives a position error
max and RMS of d; a command of known amplitude gives its largest |tau|."""
import json
import math

import numpy as np
import pytest
import yaml

from study.validation import harness
from study.validation.harness import FAIL, NOT_JUDGED, NOT_RUN, PASS, CaseRun, _judge, _reason, verdict
from study.validation.suite import Case

ETA = [f"eta[{i}]" for i in range(1, 7)]


def run_folder(folder, offset=0.01, tau=5.0, nan=False, n=51):
    """results.csv of t in [0, 5] s: the plant at the reference plus ``offset`` m in x, the
    command tau = ``tau`` N in X and 0.5 tau N.m in N; metrics.json, scenario.resolved.yaml."""
    folder.mkdir(parents=True)
    t = np.linspace(0.0, 5.0, n)
    ref = np.column_stack([np.sin(t), np.cos(t), 0.1 * t, 0 * t, 0 * t, 0.2 * t])
    act = ref + np.array([offset, 0, 0, 0, 0, 0])
    cmd = np.column_stack([tau + 0 * t, 0 * t, 0 * t, 0 * t, 0 * t, 0.5 * tau + 0 * t])
    if nan:
        act[-1, 0] = math.nan
    names = ["time"] + [f"plant.{e}" for e in ETA] + [f"ref.{e}" for e in ETA] + [f"ctl.tau[{i}]" for i in range(1, 7)]
    rows = np.column_stack([t, act, ref, cmd])
    (folder / "results.csv").write_text(",".join(f'"{c}"' for c in names) + "\n" +
                                        "".join(",".join(repr(float(x)) for x in r) + "\n" for r in rows))
    (folder / "metrics.json").write_text(json.dumps({"steps": n - 1}))
    (folder / "scenario.resolved.yaml").write_text(yaml.safe_dump({"metrics": {
        "actual": "plant.eta", "reference": "ref.eta", "command": "ctl.tau"}}))


def case(**criteria):
    return Case(name="c1", scenario=None, criteria=criteria, description="a case")


def status(rows=51, wall=1.5, cpu=0.25, **more):
    return {"rows": rows, "wall_time_s": wall, "controller": {"cpu_s": cpu}, **more}


def judged(tmp_path, c, first=None, second=None, r2=True, no_second=None, **folder):
    run_folder(tmp_path / "run1", **folder)
    run_folder(tmp_path / "run2", **(second or folder))
    return _judge(c, tmp_path, first or CaseRun(status()), CaseRun(status()) if r2 else None, no_second)


def by_name(res):
    return {c["name"]: (c["value"], c["threshold"], c["passed"]) for c in res["criteria"]}


def test_a_run_within_its_thresholds_passes_with_each_value_measured(tmp_path):
    res = judged(tmp_path, case(position_error_max_m=0.02, position_error_rms_m=0.011, tau_force_max_N=5.0,
                                tau_moment_max_Nm=2.5, wall_time_max_s=2.0, cpu_time_max_s=0.25))
    got = by_name(res)
    assert res["result"] == PASS and res["passed"] and res["reason"] is None
    assert [c["name"] for c in res["criteria"]][:3] == ["finished", "finite", "deterministic"]
    assert got["position_error_max_m"][0] == pytest.approx(0.01, abs=1e-12)
    assert got["position_error_rms_m"][0] == pytest.approx(0.01, abs=1e-12)
    assert got["tau_force_max_N"] == (5.0, 5.0, True) and got["tau_moment_max_Nm"] == (2.5, 2.5, True)  # at the bound
    assert got["wall_time_max_s"] == (1.5, 2.0, True) and got["cpu_time_max_s"] == (0.25, 0.25, True)
    assert res["plot"] == f"{tmp_path.parent.name}/{tmp_path.name}/errors.png" and (tmp_path / "errors.png").exists()


def test_a_threshold_exceeded_fails_naming_the_value_and_the_bound(tmp_path):
    res = judged(tmp_path, case(position_error_max_m=0.005, tau_force_max_N=4.0))
    assert res["result"] == FAIL and not res["passed"]
    assert res["reason"] == "position_error_max_m = 0.01 exceeds 0.005; tau_force_max_N = 5 exceeds 4"


def test_a_run_that_differs_the_second_time_is_not_deterministic(tmp_path):
    res = judged(tmp_path, case(position_error_max_m=1.0), offset=0.01, second={"offset": 0.02})
    assert res["result"] == FAIL and by_name(res)["deterministic"] == (None, None, False)
    assert res["reason"] == "the second run gave other results than the first"
    res = judged(tmp_path / "b", case(position_error_max_m=1.0), r2=True)
    assert res["result"] == PASS


def test_nan_in_the_record_fails_every_threshold_unmeasured(tmp_path):
    res = judged(tmp_path, case(position_error_max_m=1.0), nan=True)
    assert res["result"] == FAIL and by_name(res)["finite"] == (None, None, False)
    assert by_name(res)["position_error_max_m"] == (None, 1.0, False)
    assert res["reason"].startswith("NaN or inf in the recorded state, reference or command")


def test_a_run_that_did_not_finish_fails_with_its_reason(tmp_path):
    res = judged(tmp_path, case(position_error_max_m=1.0), first=CaseRun(status(), reason="the FMU crashed"))
    assert res["result"] == FAIL and by_name(res)["finished"] == (None, None, False)
    assert res["reason"].startswith("the FMU crashed")
    res = judged(tmp_path / "b", case(position_error_max_m=1.0), first=CaseRun(status(rows=0)))
    assert res["result"] == FAIL and by_name(res)["finished"] == (None, None, False)


def test_what_cannot_be_judged_is_not_called_a_failure(tmp_path):
    res = judged(tmp_path, case(position_error_max_m=1.0), first=CaseRun(status(), verdict_blocked="no sandbox"))
    assert res == {"name": "c1", "vehicle": "spheroid", "thrusters": False, "description": "a case", "criteria": [],
                   "reason": "no sandbox", "plot": None, "controller": {"cpu_s": 0.25}, "result": NOT_JUDGED,
                   "passed": False}
    res = judged(tmp_path / "b", case(position_error_max_m=1.0), r2=False, no_second="a case before it timed out")
    assert (res["result"], res["reason"]) == (NOT_RUN, "a case before it timed out")
    assert "deterministic" not in by_name(res)


def test_a_second_run_that_cannot_be_judged_leaves_the_case_not_judged(tmp_path):
    run_folder(tmp_path / "run1")
    run_folder(tmp_path / "run2")
    res = _judge(case(position_error_max_m=1.0), tmp_path, CaseRun(status()),
                 CaseRun(status(), verdict_blocked="its log could not be read"), None)
    assert (res["result"], res["reason"]) == (NOT_JUDGED, "its second run could not be judged: its log could not be "
                                                          "read")


@pytest.mark.parametrize("results, static, smoke, expected", [
    ([PASS, PASS], True, PASS, PASS), ([PASS, FAIL], True, PASS, FAIL), ([PASS, PASS], False, PASS, FAIL),
    ([PASS, PASS], True, FAIL, FAIL), ([PASS, NOT_JUDGED, NOT_RUN], True, PASS, NOT_JUDGED),
    ([PASS, NOT_RUN], True, PASS, NOT_RUN), ([NOT_RUN, FAIL], True, PASS, FAIL), ([PASS], True, None, PASS),
])
def test_the_verdict_is_the_worst_of_the_cases_the_static_checks_and_the_smoke(results, static, smoke, expected):
    report = {"cases": [{"result": r} for r in results], "static_checks_passed": static,
              "smoke": None if smoke is None else {"result": smoke}}
    assert verdict(report) == expected


def test_a_reason_says_why_a_run_ended_as_the_kernel_counted_it():
    assert _reason({"error": "boom"}) == "boom"
    assert _reason({}) is None
    assert _reason({"timed_out": True, "wall_time_s": 12.345, "controller": {
        "failure": "the CPU budget", "cpu_s": 10.0, "blocked_s": 0.5}}) == \
        "timed out: the CPU budget (CPU 10.00 s, asleep or blocked 0.50 s, wall 12.35 s)"
    assert _reason({"timed_out": True, "controller": {"failure": "x"}}) == \
        "timed out: x (CPU ?, asleep or blocked ?, wall ?)"
    assert _reason({"error": "boom", "controller": {"log_flood": ["a.log", "b.log"]}}) == \
        "boom; the FMU wrote more than a file may hold to a.log, b.log"
    assert _reason({"controller": {"log_flood": ["a.log"]}}) == "the FMU wrote more than a file may hold to a.log"


def test_a_case_process_has_a_backstop_far_past_its_budget():
    assert harness.backstop_s(10.0) == 160.0 and harness.backstop_s(0.0) == 120.0


def test_the_cases_figure_is_of_its_tracking_errors(tmp_path, monkeypatch):
    """What the figure is drawn from: reference minus actual, a constant -offset in x and
    nothing else (run_folder's closed form), over the recorded times."""
    drawn = []
    monkeypatch.setattr(harness.plots, "errors_figure", lambda *args: drawn.append(args))
    judged(tmp_path, case(), offset=0.01)
    (t, e, groups, title, path), = drawn
    assert np.array_equal(t, np.linspace(0.0, 5.0, 51)) and (groups, title, path) == (
        ["position", "attitude"], "c1", tmp_path / "errors.png")
    assert e[:, 0] == pytest.approx(np.full(51, -0.01), abs=1e-15) and not e[:, 1:].any()


def test_the_result_names_the_case_and_the_controllers_use(tmp_path):
    c = Case(name="c7", scenario=None, criteria={"position_error_max_m": 1.0}, description="seven", vehicle="rexrov",
             thrusters_fmu="T.fmu")
    res = judged(tmp_path, c, first=CaseRun(status(cpu=0.75)))
    assert {k: res[k] for k in ("name", "vehicle", "thrusters", "description", "controller", "reason", "result")} == {
        "name": "c7", "vehicle": "rexrov", "thrusters": True, "description": "seven", "controller": {"cpu_s": 0.75},
        "reason": None, "result": PASS}
    res = judged(tmp_path / "b", case(position_error_max_m=1.0), first=CaseRun({"rows": 51, "wall_time_s": 1.0}))
    assert res["controller"] == {} and res["thrusters"] is False


def test_what_the_status_does_not_say_is_not_measured(tmp_path):
    """No wall time, no CPU time recorded: their criteria fail as unmeasured (NaN), never pass."""
    res = judged(tmp_path, case(wall_time_max_s=10.0, cpu_time_max_s=10.0, position_error_max_m=1.0),
                 first=CaseRun({"rows": 51}))
    got = by_name(res)
    assert math.isnan(got["wall_time_max_s"][0]) and math.isnan(got["cpu_time_max_s"][0])
    assert not got["wall_time_max_s"][2] and not got["cpu_time_max_s"][2] and got["position_error_max_m"][2]
    assert res["result"] == FAIL


@pytest.mark.parametrize("rows, finished", [(None, False), (0, False), (1, True)])
def test_a_run_finished_when_it_recorded_a_row(tmp_path, rows, finished):
    s = status() if rows is None else status(rows=rows)
    if rows is None:
        del s["rows"]
    res = judged(tmp_path, case(position_error_max_m=1.0), first=CaseRun(s))
    assert by_name(res)["finished"] == (None, None, finished)


def test_a_run_that_did_not_finish_is_judged_without_its_files(tmp_path):
    """The case process died before writing run1: the verdict comes from its status alone."""
    res = _judge(case(position_error_max_m=1.0), tmp_path, CaseRun(status(rows=0), reason="killed by signal 9"),
                 CaseRun(status(rows=0), reason="killed by signal 9"), None)
    assert res["result"] == FAIL and res["reason"].startswith("killed by signal 9")


def test_a_second_run_that_failed_says_so(tmp_path):
    run_folder(tmp_path / "run1")
    run_folder(tmp_path / "run2")
    res = _judge(case(position_error_max_m=1.0), tmp_path, CaseRun(status()),
                 CaseRun(status(), reason="timed out"), None)
    assert res["result"] == FAIL and res["reason"] == "second run: timed out"


@pytest.mark.parametrize("criteria", [{"settling_time_max_s": 2.0, "overshoot_max": 0.01}, {"settling_time_max_s": 2.0},
                                      {"overshoot_max": 0.01}])
def test_a_step_case_measures_settling_and_overshoot(tmp_path, criteria):
    """x steps by 1 m at t = 1 s and the plant follows as 1 - exp(-(t - 1) / tau), tau = 0.5 s:
    no overshoot, settled within 2 % after tau ln 50 = 1.96 s, on the 0.1 s grid the first
    sample past it (2.0 s)."""
    t = np.round(np.arange(0.0, 6.0001, 0.1), 10)
    step = (t >= 1.0).astype(float)
    x = np.where(t >= 1.0, 1.0 - np.exp(-(t - 1.0) / 0.5), 0.0)
    ref = np.zeros((len(t), 6))
    ref[:, 0] = step
    act = np.zeros((len(t), 6))
    act[:, 0] = x
    names = ["time"] + [f"plant.{e}" for e in ETA] + [f"ref.{e}" for e in ETA] + [f"ctl.tau[{i}]" for i in range(1, 7)]
    rows = np.column_stack([t, act, ref, np.zeros((len(t), 6))])
    text = ",".join(f'"{c}"' for c in names) + "\n" + "".join(",".join(repr(float(v)) for v in r) + "\n" for r in rows)
    for run in ("run1", "run2"):
        (tmp_path / run).mkdir(exist_ok=True)
        (tmp_path / run / "results.csv").write_text(text)
        (tmp_path / run / "metrics.json").write_text("{}")
        (tmp_path / run / "scenario.resolved.yaml").write_text(yaml.safe_dump({"metrics": {
            "actual": "plant.eta", "reference": "ref.eta", "command": "ctl.tau"}}))
    res = _judge(case(**criteria), tmp_path, CaseRun(status(rows=len(t))), CaseRun(status(rows=len(t))), None)
    got = by_name(res)
    assert "settling_time_max_s" not in criteria or got["settling_time_max_s"][0] == pytest.approx(2.0, abs=1e-9)
    assert "overshoot_max" not in criteria or got["overshoot_max"][0] == 0.0  # each measured when asked alone
    assert res["result"] == PASS
