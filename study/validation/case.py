"""One validation case, in a process of the harness's (trusted: it runs only this project's
code and the reference FMUs): the scenario with the controller under test as a remote
slave (orchestration/remote), alone in its sandbox, while the plant, the reference, the
recording and the files the harness judges stay here, out of the controller's reach.

    python -m study.validation.case SPEC.json     (started by harness.py, one per case run)

It writes, beside SPEC.json: the run folder (results.csv, metrics.json, ...), case.json
(how the case ended, what the controller's process used, as the kernel measured it) and
fmu.log (what the controller logged, bounded). The controller's stdout and stderr go to
controller/stdout.log and controller/stderr.log, created here before its sandbox starts.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from orchestration.remote import Budget, Host
from orchestration.resolve import resolve
from orchestration.run import run
from orchestration.scenario import load

from .ports import ControllerSpec, Port
from .suite import substitute_controller, substitute_vehicle

LOG_LIMIT = 8 << 20  # bytes of fmu.log: a controller that logs more is cut there, and the case says so


class BoundedLog:
    def __init__(self, path: Path, limit: int = LOG_LIMIT):
        self.file, self.left, self.cut = open(path, "w", buffering=1, errors="replace"), limit, False

    def __call__(self, slave: Any, status: int, category: str, message: str) -> None:
        line = f"[{slave.name}] {message.strip()}\n"
        if len(line) > self.left:
            if not self.cut:
                self.file.write("... (the rest cut: more than the log may hold)\n")
            self.cut = True
            return
        self.left -= len(line)
        self.file.write(line)


def execute(spec_file: Path) -> dict:
    spec = json.loads(spec_file.read_text())
    out = spec_file.parent
    log = BoundedLog(out / "fmu.log")
    scenario = load(spec["scenario"], spec["set"], spec.get("swap"))
    cs = ControllerSpec(Path(spec["fmu"]), {k: Port(**v) for k, v in spec["ports"].items()}, spec["parameters"],
                        sample_period_parameter=spec["sample_period_parameter"])
    if spec.get("plant_fmu"):
        substitute_vehicle(scenario.data, spec["plant_fmu"], spec.get("thrusters_fmu"))
    substitute_controller(scenario.data, cs)
    scenario.data["components"]["controller"]["runs_in"] = "process" if spec["layer"] == "none" else "sandbox"
    resolved = resolve(scenario)
    host = Host(namespaces=spec["layer"], budget=Budget(**spec["budget"]), folder=out / "controller")
    result = run(resolved, out, plots="none", on_log=log, hosts={"sandbox": host, "process": host})
    used = host.stats.get("controller", {})
    return {"error": f"FMU error: {result.error}" if result.error else None, "wall_time_s": result.wall_time,
            "rows": result.series.rows, "stop_time": resolved.start_time + resolved.n_steps * resolved.step,
            "timed_out": bool(used.get("timed_out")), "log_cut": log.cut, "controller": used}


def main(spec_file: Path) -> int:
    """The case process's exit code: 0 with case.json written beside ``spec_file``; 3, with
    one line on stderr and no case.json, when the case could not be run at all."""
    try:
        status = execute(spec_file)
    except Exception as e:  # a bad scenario or a harness bug: the harness says so, as its own failure
        print(f"{type(e).__name__}: {e}", file=sys.stderr)
        return 3
    (spec_file.parent / "case.json").write_text(json.dumps(status))
    return 0


if __name__ == "__main__":
    from orchestration.fmi import exit_process
    exit_process(main(Path(sys.argv[1])))
