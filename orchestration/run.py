"""Run a resolved scenario: slaves loaded, execution built, stepped, results written.

    result = run(resolved, out_dir)     # -> RunResult (error is None on success)
"""
import hashlib
import json
import platform
import shutil
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import yaml

from . import fmi
from .algorithm import ALGORITHMS
from .execution import Execution
from .metrics import compute
from .observer import TimeSeries, write_csv, write_mat


@dataclass
class RunResult:
    series: TimeSeries
    metrics: dict
    out_dir: Path
    error: str = None
    wall_time: float = 0.0


def build_execution(resolved, on_log=None):
    ex = Execution(resolved.start_time, resolved.step, resolved.n_steps)
    try:
        for cname, path in resolved.fmus.items():
            ex.add_component(cname, fmi.load(path, cname, on_log), resolved.step_multiples[cname])
    except Exception:
        ex.close()
        raise
    for c in resolved.connections:
        ex.connect(c.src, c.src_var, c.dst, c.dst_var, c.factor, c.offset)
    for cname, var in resolved.record:  # observed outputs join the components' read buffers
        comp = ex.components[cname]
        if var not in comp.input_names:
            comp.need_output(var)
    return ex


def simulate(resolved, progress=None, on_log=None):
    """(series, error message or None): on an FMU failure, what was recorded until then."""
    ex = build_execution(resolved, on_log)
    series = TimeSeries(resolved.record)
    ex.add_observer(series)
    algorithm = ALGORITHMS[resolved.algorithm](resolved.order)
    error = None
    try:
        ex.initialize(resolved.values, algorithm)
        ex.run(algorithm, progress)
    except fmi.FMIError as e:
        error = str(e)
    finally:
        ex.close()
    return series, error


def run(resolved, out_dir, mat=False, plots=True, progress=None, on_log=None):
    t0 = time.perf_counter()
    series, error = simulate(resolved, progress, on_log)
    wall = time.perf_counter() - t0
    simulated = series.time[series.rows - 1] - resolved.start_time if series.rows else 0.0
    metrics = compute(series, resolved.metrics, wall, simulated)
    if error:
        metrics["error"] = error
    out_dir = Path(out_dir)
    if error and not series.rows:  # failed before the first row: keep any earlier result intact
        return RunResult(series, metrics, out_dir, error, wall)
    out_dir.mkdir(parents=True, exist_ok=True)
    write_csv(out_dir / "results.csv", series)
    if mat:
        write_mat(out_dir / "results.mat", series)
    (out_dir / "metrics.json").write_text(json.dumps(metrics, indent=2) + "\n")
    if plots and series.rows:
        from .plots import columns, run_figures
        if (out_dir / "plots").exists():
            shutil.rmtree(out_dir / "plots")
        m = resolved.metrics
        t = series.time[:series.rows]
        run_figures(t, columns(series, m.get("actual")), columns(series, m.get("reference")),
                    columns(series, m.get("command")), out_dir / "plots", resolved.name)
    (out_dir / "scenario.resolved.yaml").write_text(resolved_yaml(resolved, wall))
    return RunResult(series, metrics, out_dir, error, wall)


def sha256(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def resolved_yaml(resolved, wall_time):
    """The scenario after extends and --set, with provenance."""
    import fmpy
    import numpy
    import pythonfmu
    data = {k: v for k, v in resolved.data.items() if not k.startswith("_")}
    data["provenance"] = {
        "scenario_file": resolved.file,
        "fmus": {c: {"path": str(p), "sha256": sha256(p), "guid": resolved.model_descriptions[c].guid,
                     "generation_tool": resolved.model_descriptions[c].generationTool}
                 for c, p in resolved.fmus.items()},
        "versions": {"python": platform.python_version(), "fmpy": fmpy.__version__,
                     "pythonfmu": pythonfmu.__version__, "numpy": numpy.__version__},
        "seed": resolved.seed,
        "wall_time_s": wall_time,
        "platform": platform.platform(),
        "command": " ".join(sys.argv),
    }
    return yaml.safe_dump(data, sort_keys=False)
