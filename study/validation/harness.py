"""The whole validation: static checks, a smoke case, every case twice, the criteria, the
paper's condition (26), the reports, the exit code.

Who computes what (docs/security.md): the controller under test runs alone in a sandbox,
behind a remote slave's proxy (orchestration/remote); each case's master, plant, recording
and files run in a process of the harness's (case.py); this process judges those files.
The controller can reach none of them, so it cannot write its own verdict.

Time is budgeted on what the kernel measures of the controller's process, not on the wall
clock: its CPU seconds and the seconds it spends in calls asleep or blocked (a hang), each
at most the case's ``timeout_s``. A busy machine slows a case without using up either. A
case process that runs past a generous wall-clock backstop is the harness's problem (the
machine, or this project), reported as not judged, never as the controller's failure.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import threading
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any, Callable

import numpy as np

from fmus import build, vehicles
from orchestration import archive, plots
from orchestration.errors import BadInput
from orchestration.runfolder import DEFAULT_ROOT, RunFolder
from orchestration.sandbox import SandboxUnavailable, layer, read_regular, tail
from orchestration.scenario import load
from orchestration.yamlio import missing

from .. import condition26
from ..tracking import tracking_errors
from .criteria import evaluate, measure
from .ports import controller_spec, default_sample_period, inertia_estimate, static_checks
from .reports import write_reports
from .suite import Case, load_suite

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_SUITE = ROOT / "scenarios" / "validation" / "suite.yaml"
OWN = ("report.json", "report.md", "report.html", "junit.xml", "cases", "smoke")  # what a validation writes in --out
SMOKE_S, SMOKE_BUDGET_S = 1.0, 20.0  # the smoke case: the first case's first second, 20 s of budget
PASS, FAIL, NOT_RUN, NOT_JUDGED = "pass", "fail", "not run", "not judged"
EXIT = {PASS: 0, FAIL: 1, NOT_JUDGED: 3, NOT_RUN: 3}


def default_folder(fmu: Path | str) -> Path:
    return DEFAULT_ROOT / f"validation-{Path(fmu).stem}"


def sandbox_layer(wanted: str) -> str:
    """The layer the controller will run in: bwrap unless asked otherwise; a machine that
    cannot make it is refused, naming bubblewrap and the option that runs without."""
    try:
        return layer(wanted)
    except SandboxUnavailable as e:
        raise SandboxUnavailable(f"{e}; validate runs the controller under test in a sandbox: install bubblewrap "
                                 f"(apt-get install bubblewrap), or give --no-sandbox to run it unisolated on "
                                 f"purpose") from None


@dataclass
class CaseRun:
    """How one run of one case ended, as the harness's case process recorded it."""
    status: dict
    reason: str | None = None
    verdict_blocked: str | None = None   # why the case cannot be judged (the harness's own problem)

    @property
    def timed_out(self) -> bool:
        return bool(self.status.get("timed_out"))


class Cases:
    """Runs case processes, at most ``jobs`` at a time; a Ctrl-C kills them at once."""

    def __init__(self, spec: Any, fmu: Path, sp: float, inertia_name: str | None, sandbox: str,
                 swap: dict | None = None):
        self.spec, self.fmu, self.sp, self.inertia_name, self.sandbox = spec, fmu, sp, inertia_name, sandbox
        self.swap = dict(swap or {})
        self.running: set[subprocess.Popen] = set()
        self.lock = threading.Lock()
        self.stopping = False

    def spec_json(self, case: Case, stop_time: float | None = None) -> dict:
        params = dict(self.spec.parameters)
        if case.inertia is not None and self.inertia_name:  # the suite tells the controller the vehicle's M_RB
            params = {n: v for n, v in params.items() if n.split("[")[0] != self.inertia_name}
            params[self.inertia_name] = case.inertia
        sets = case.set + [f"step={self.sp}"] + ([f"stop_time={stop_time}"] if stop_time is not None else [])
        return {"scenario": str(case.scenario), "set": sets, "fmu": str(self.fmu.resolve()),
                "ports": {p: asdict(v) for p, v in self.spec.ports.items()}, "parameters": params,
                "sample_period_parameter": self.spec.sample_period_parameter,
                "plant_fmu": self.swap.get(case.plant_fmu, case.plant_fmu),
                "thrusters_fmu": self.swap.get(case.thrusters_fmu, case.thrusters_fmu), "swap": self.swap,
                "layer": self.sandbox,
                "budget": {"cpu_s": case.timeout_s, "blocked_s": case.timeout_s}}

    def run(self, case: Case, folder: Path, stop_time: float | None = None) -> CaseRun:
        fresh_folder(folder)
        (folder / "spec.json").write_text(json.dumps(self.spec_json(case, stop_time), indent=1))
        backstop = backstop_s(case.timeout_s)
        with open(folder / "case-process.log", "wb") as log:
            with self.lock:
                if self.stopping:
                    return CaseRun({}, None, "interrupted")
                proc = subprocess.Popen([sys.executable, "-m", "study.validation.case", str(folder / "spec.json")],
                                        stdin=subprocess.DEVNULL, stdout=log, stderr=log, cwd=ROOT,
                                        start_new_session=True)
                self.running.add(proc)
            try:
                proc.wait(timeout=backstop)
            except subprocess.TimeoutExpired:
                _kill(proc)
                return CaseRun({}, None, f"its case process ran past the harness's backstop of {backstop:g} s of "
                                         f"wall time while the controller was within its budget: the machine is "
                                         f"too busy, or the harness hangs")
            except BaseException:  # Ctrl-C: the case goes with us
                _kill(proc)
                raise
            finally:
                with self.lock:
                    self.running.discard(proc)
        if self.stopping:
            return CaseRun({}, None, "interrupted")
        data = read_regular(folder / "case.json", 1 << 20)
        if proc.returncode != 0 or data is None:
            why = tail(folder / "case-process.log", 3)
            return CaseRun({}, None, f"the harness's case process failed (exit code {proc.returncode}): {why}")
        status = json.loads(data)
        return CaseRun(status, _reason(status))

    def stop(self) -> None:
        with self.lock:
            self.stopping = True
            for proc in list(self.running):
                _kill(proc)


def backstop_s(timeout_s: float) -> float:
    """A case process's wall-clock backstop: far beyond what the controller's budget allows."""
    return 4 * timeout_s + 120.0


def _kill(proc: subprocess.Popen) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)  # its own session: it and what it started
    except (ProcessLookupError, PermissionError):
        pass
    proc.wait()


def fresh_folder(folder: Path) -> None:
    """``folder`` empty and new, whatever was there (a link is removed, never followed)."""
    if folder.is_symlink() or folder.is_file():
        folder.unlink()
    elif folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)


def _reason(status: dict) -> str | None:
    used = status.get("controller") or {}
    error = status.get("error")
    if status.get("timed_out"):
        return (f"timed out: {used.get('failure')} (CPU {_s(used.get('cpu_s'))}, asleep or blocked "
                f"{_s(used.get('blocked_s'))}, wall {_s(status.get('wall_time_s'))})")
    if used.get("log_flood"):
        flood = f"the FMU wrote more than a file may hold to {', '.join(used['log_flood'])}"
        error = f"{error}; {flood}" if error else flood
    return error


def _s(x: Any) -> str:
    return f"{x:.2f} s" if isinstance(x, (int, float)) else "?"


def clear_out(out: Path) -> None:
    """What an earlier validation wrote into ``out`` (its reports and cases), removed first:
    a validation interrupted now must not leave another FMU's verdict beside its cases."""
    out.mkdir(parents=True, exist_ok=True)
    for name in OWN:
        p = out / name
        if p.is_symlink() or p.is_file():
            p.unlink()
        elif p.is_dir():
            shutil.rmtree(p)


def validate(fmu: Path | str, map_path: Path | str | None = None, suite_path: Path | str | None = None,
             sample_period: float | None = None, out: Path | str | None = None, jobs: int | None = None,
             log: Callable[..., Any] = print, vehicles: list[str] | None = None, sandbox: str = "bwrap",
             keep_going: bool = False, swap: dict | None = None) -> tuple[dict, int]:
    """Returns (report dict, exit code: 0 pass, 1 fail, 3 not judged or interrupted). Bad
    input raises BadInput (exit code 2). ``vehicles``: the names of the suite's vehicles to
    run (default: all); ``sandbox``: the controller's sandbox layer (orchestration/sandbox:
    'bwrap', or 'none' to run it unisolated on purpose); ``keep_going``: every case runs,
    also after one timed out; ``swap``: FMU files swapped for others in the cases' scenarios
    (``--native``)."""
    fmu = Path(fmu)
    chosen = sandbox_layer(sandbox)
    build.build()  # the reference plants, the suite's other FMUs and ours, before anything reads them
    if missing(fmu):
        raise BadInput(f"{fmu}: no such FMU file")
    archive.check(fmu, "FMU")  # before anything unpacks or parses it
    spec = controller_spec(fmu, map_path)
    suite = load_suite(suite_path or DEFAULT_SUITE).only(vehicles)
    sp = float(sample_period) if sample_period is not None else default_sample_period(fmu)
    findings = static_checks(spec, sp, suite.plant_steps)
    fatal = [f for f in findings if f.fatal]
    if fatal:
        raise BadInput("\n".join(f.message for f in fatal))
    out = Path(out or default_folder(fmu)).resolve()
    clear_out(out)
    inertia_name = (spec.inertia_parameter or "M_bar") if inertia_estimate(spec) is not None else None
    runner = Cases(spec, fmu, sp, inertia_name, chosen, swap)
    report: dict[str, Any] = {
              "fmu": str(fmu), "sha256": hashlib.sha256(fmu.read_bytes()).hexdigest(), "map": spec.map_file,
              "suite": str(suite.file), "sample_period_s": sp, "sandbox": chosen, "protected": chosen == "bwrap",
              "static_checks": [asdict(f) for f in findings], "static_checks_passed": all(f.ok for f in findings),
              "vehicles": suite.vehicles, "condition_26": condition_26(spec, suite), "interrupted": False}
    report["smoke"] = None
    try:
        results = _run_all(runner, suite, out, max(1, jobs or 2), keep_going, log, report)
    except KeyboardInterrupt:
        runner.stop()
        report["interrupted"] = True
        results = [_not_run(c, "interrupted (Ctrl-C)") for c in suite.cases]
    report["cases"] = results
    report["verdict"] = verdict(report)
    report["passed"] = report["verdict"] == PASS
    write_reports(report, out)
    return report, 130 if report["interrupted"] else EXIT[report["verdict"]]


def verdict(report: dict) -> str:
    results = [c["result"] for c in report["cases"]]
    if not report["static_checks_passed"] or FAIL in results or (report["smoke"] or {}).get("result") == FAIL:
        return FAIL
    for kind in (NOT_JUDGED, NOT_RUN):
        if kind in results:
            return kind
    return PASS


def _run_all(runner: Cases, suite: Any, out: Path, jobs: int, keep_going: bool, log: Callable, report: dict) -> list:
    """The smoke case (into report["smoke"]), then every case twice (determinism): after a
    case that timed out, the cases not started yet are not run (unless ``keep_going``)."""
    first_case = suite.cases[0]
    smoke_case = replace(first_case, timeout_s=min(first_case.timeout_s, SMOKE_BUDGET_S))
    smoke_run = runner.run(smoke_case, out / "smoke", stop_time=_start_time(first_case) + SMOKE_S)
    smoke = {"case": first_case.name, "stop_time_s": SMOKE_S,
             "result": PASS if smoke_run.reason is None and smoke_run.verdict_blocked is None else
             (NOT_JUDGED if smoke_run.verdict_blocked else FAIL),
             "reason": smoke_run.verdict_blocked or smoke_run.reason}
    report["smoke"] = smoke
    log(f"{smoke['result'].upper():<10} smoke ({first_case.name}, its first {SMOKE_S:g} s)"
        + (f": {smoke['reason']}" if smoke["reason"] else ""))
    if smoke_run.timed_out and not keep_going:
        why = "not run: the smoke case timed out (--keep-going runs every case)"
        for c in suite.cases:
            log(f"{NOT_RUN.upper():<10} {c.name}: {why}")
        return [_not_run(c, why) for c in suite.cases]
    stop = threading.Event()
    stopped_by: list[str] = []

    def one(item: tuple[Case, int]) -> CaseRun | None:
        case, k = item
        if stop.is_set():
            return None
        r = runner.run(case, out / "cases" / case.name / f"run{k}")
        if r.timed_out and not keep_going and not stop.is_set():
            stopped_by.append(case.name)
            stop.set()
        return r

    with ThreadPoolExecutor(jobs) as pool:
        try:
            first = list(pool.map(one, [(case, 1) for case in suite.cases]))
            again = [c for c, r in zip(suite.cases, first)
                     if r is not None and r.reason is None and not r.verdict_blocked]
            second = dict(zip([c.name for c in again], pool.map(one, [(case, 2) for case in again])))
        except KeyboardInterrupt:
            runner.stop()  # the running cases killed now, the others not started
            raise
    results = []
    for case, r1 in zip(suite.cases, first):
        skipped = f"not run: case {stopped_by[0]} timed out before it started (--keep-going runs every case)" \
            if stopped_by else "not run"
        if r1 is None:
            results.append(_not_run(case, skipped))
        else:
            results.append(_judge(case, out / "cases" / case.name, r1, second.get(case.name),
                                  f"its second run (determinism) was {skipped}"))
        res = results[-1]
        log(f"{res['result'].upper():<10} {case.name}" + (f": {res['reason']}" if res["reason"] else ""))
    return results


def _start_time(case: Case) -> float:
    return float(load(case.scenario, case.set).data.get("start_time", 0.0))


def _not_run(case: Case, why: str) -> dict:
    return {"name": case.name, "vehicle": case.vehicle, "thrusters": case.thrusters_fmu is not None,
            "description": case.description, "criteria": [], "reason": why, "plot": None, "result": NOT_RUN,
            "passed": False, "controller": {}}


def _read(run_dir: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    run = RunFolder(run_dir).read()
    return run.time, run.metric_signal("actual"), run.metric_signal("reference"), run.metric_signal("command")


def _judge(case: Case, case_dir: Path, r1: CaseRun, r2: CaseRun | None, no_second: str | None) -> dict:
    """The case's verdict from its two runs' files; ``r2`` None when the second run was not
    run (``no_second`` says why). What cannot be judged is not called a failure."""
    res: dict[str, Any] = {"name": case.name, "vehicle": case.vehicle, "thrusters": case.thrusters_fmu is not None,
           "description": case.description, "criteria": [], "reason": None, "plot": None,
           "controller": r1.status.get("controller") or {}}
    if r1.verdict_blocked:
        res.update(result=NOT_JUDGED, passed=False, reason=r1.verdict_blocked)
        return res
    s1, reasons = r1.status, []
    criteria: list[tuple[str, Any, Any, bool]] = []
    finished = r1.reason is None and s1.get("rows", 0) > 0
    if r1.reason:
        reasons.append(r1.reason)
    criteria.append(("finished", None, None, finished))
    data = _read(case_dir / "run1") if finished else None
    finite = data is not None and all(np.all(np.isfinite(x)) for x in data[1:])
    criteria.append(("finite", None, None, finite))
    if finished and not finite:
        reasons.append("NaN or inf in the recorded state, reference or command")
    open_question = None
    if r2 is None or r2.verdict_blocked:
        open_question = no_second if r2 is None else f"its second run could not be judged: {r2.verdict_blocked}"
    else:
        same = finished and r2.reason is None and \
            (case_dir / "run1" / "results.csv").read_bytes() == (case_dir / "run2" / "results.csv").read_bytes()
        criteria.append(("deterministic", None, None, same))
        if finished and not same:
            reasons.append(f"second run: {r2.reason}" if r2.reason else
                           "the second run gave other results than the first")
    if data is not None and finished and finite:
        step = any(k in case.criteria for k in ("settling_time_max_s", "overshoot_max"))
        measured = measure(*data, s1.get("wall_time_s", math.nan), step_response=step,
                           cpu_time=r1.status.get("controller", {}).get("cpu_s"))
        for k, v, limit, ok in evaluate(case, measured):
            criteria.append((k, v, limit, ok))
            if not ok:
                reasons.append(f"{k} = {v:.4g} exceeds {limit:.4g}")
        res["plot"] = _plot(case, data, case_dir / "errors.png")
    else:
        criteria += [(k, None, limit, False) for k, limit in case.criteria.items()]
    failed = not all(ok for *_, ok in criteria)
    res["result"] = FAIL if failed else (NOT_JUDGED if r2 is not None else NOT_RUN) if open_question else PASS
    res["passed"] = res["result"] == PASS
    res["reason"] = "; ".join(reasons) if failed else open_question
    res["criteria"] = [{"name": k, "value": v, "threshold": lim, "passed": ok} for k, v, lim, ok in criteria]
    return res


def _plot(case: Case, data: tuple, path: Path) -> str:
    t, actual, ref, _ = data
    plots.errors_figure(t, tracking_errors(actual, ref), ["position", "attitude"], case.name, path)
    return str(path.relative_to(path.parents[2]))


def condition_26(spec: Any, suite: Any) -> dict | None:
    """Eigenvalues of I - M^-1 M_bar for each reference plant (eq. 26), when the FMU's
    inertia estimate is a parameter: the spheroid's with the FMU's M_bar and its added
    mass scaled as in the hydro cases; every other vehicle's with its own diag(M_RB),
    which the suite gives the controller."""
    M_bar = inertia_estimate(spec)
    if M_bar is None:
        return None
    out = []
    plants = [("spheroid", k, label, M_bar, None) for k, label in
              ((1.0, "nominal"), (0.5, "added mass x0.5"), (1.5, "added mass x1.5"))]
    plants += [(v, 1.0, "nominal", vehicles.load(v).rigid_body_diagonal, vehicles.load(v).parameters)
               for v in suite.vehicles if v != "spheroid"]
    for vehicle, k, label, Mb, params in plants:
        if vehicle not in suite.vehicles:
            continue
        eig = condition26.eigenvalues(Mb, k, params)
        out.append({"vehicle": vehicle, "plant": label, "M_bar": list(Mb),
                    "eigenvalues": [z.real if abs(z.imag) < 1e-12 else str(z) for z in eig],
                    "in_unit_disc": bool(np.all(np.abs(eig) < 1.0))})
    return {"M_bar": M_bar, "plants": out}
