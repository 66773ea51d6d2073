"""One case in its own process: a controller that crashes (a segfault in its binary),
hangs or leaks takes down only that process. The parent keeps a timeout and a memory
limit on it and reads what it left: case.json, results.csv, fmu.log (written line by
line, so a crash leaves the FMU's last words).

    python -m study.validation.sandbox SPEC.json     (the child's side)
"""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

MEMORY_LIMIT = 8 * 2 ** 30  # bytes of address space for one case


def run_in_sandbox(spec, out_dir, timeout):
    """Run one case; returns (status dict, reason or None)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "spec.json").write_text(json.dumps(spec, indent=1))
    for f in ("case.json", "results.csv", "metrics.json", "fmu.log"):
        (out_dir / f).unlink(missing_ok=True)

    def limit():
        import resource
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))

    t0 = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "study.validation.sandbox", str(out_dir / "spec.json")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True,
                            preexec_fn=limit if os.name == "posix" else None,
                            cwd=str(Path(__file__).resolve().parents[2]))
    try:
        _, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        return {"wall_time_s": time.perf_counter() - t0}, f"timed out after {timeout:g} s (the FMU hangs?){_log_tail(out_dir)}"
    wall = time.perf_counter() - t0
    status = json.loads((out_dir / "case.json").read_text()) if (out_dir / "case.json").exists() else {}
    status.setdefault("wall_time_s", wall)
    if proc.returncode < 0:
        name = signal.Signals(-proc.returncode).name
        return status, f"the case process crashed: killed by signal {name} ({-proc.returncode}){_log_tail(out_dir)}"
    if proc.returncode != 0 and not status.get("error"):
        tail = " | ".join(err.decode(errors="replace").strip().splitlines()[-3:])
        return status, f"the case process failed (exit code {proc.returncode}): {tail}{_log_tail(out_dir)}"
    return status, status.get("error")


def _log_tail(out_dir, n=5):
    log = Path(out_dir) / "fmu.log"
    if not log.exists():
        return ""
    lines = [l for l in log.read_text(errors="replace").splitlines() if l.strip()]
    return ("; the FMU logged: " + " | ".join(lines[-n:])) if lines else ""


def child(spec_file):
    """One case: the scenario with the controller under test, run into this folder."""
    from orchestration.run import run
    from orchestration.scenario import load, resolve
    from .ports import ControllerSpec, Port
    from .suite import substitute_controller
    spec = json.loads(Path(spec_file).read_text())
    out = Path(spec_file).parent
    log = open(out / "fmu.log", "a", buffering=1)

    def on_log(slave, status, category, message):
        log.write(f"[{slave.name}] {message.strip()}\n")

    scenario = load(spec["scenario"], spec["set"])
    cs = ControllerSpec(Path(spec["fmu"]), {k: Port(**v) for k, v in spec["ports"].items()}, spec["parameters"],
                        sample_period_parameter=spec["sample_period_parameter"])
    substitute_controller(scenario.data, cs)
    resolved = resolve(scenario)
    result = run(resolved, out, plots="none", on_log=on_log)
    status = {"error": f"FMU error: {result.error}" if result.error else None, "wall_time_s": result.wall_time,
              "rows": result.series.rows, "stop_time": resolved.start_time + resolved.n_steps * resolved.step}
    (out / "case.json").write_text(json.dumps(status))


if __name__ == "__main__":
    from orchestration.fmi import exit_process
    try:
        child(sys.argv[1])
    except Exception as e:  # bad scenario or harness bug: say it, exit non-zero
        print(f"{type(e).__name__}: {e}", file=sys.stderr)
        exit_process(3)
    exit_process(0)
