"""One run of a campaign, where a worker runs it: a local process or a Dask worker.

    outcome = execute(task)              # -> Outcome: status, reason, metrics, wall time
    outcome = execute(task, blobs)       # no shared disk: the FMU and input files as bytes

A worker keeps its FMUs loaded between runs (fmi.Reuse, one per thread) and instantiates
them anew for each. The outcome is all the client writes: a worker writes nothing that
the client must read, so a cluster needs no shared disk.
"""
from __future__ import annotations

import copy
import hashlib
import math
import os
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .. import analysis, checkpoint, fmi
from ..errors import BadInput
from ..resolve import resolve
from ..run import run, step_through
from ..scenario import Scenario

OK, FAILED, TIMEOUT, DIVERGED, STOPPED, BAD_INPUT = "ok", "failed", "timeout", "diverged", "stopped early", "bad input"


@dataclass
class Task:
    index: int
    id: str
    scenario: Any             # a scenario.Scenario, this run's values applied
    timeout: float
    keep: bool = False        # return the run's results folder too
    files: dict | None = None  # {path on the client: sha256}: files the worker gets as blobs
    analyses: list = field(default_factory=analysis.modules)  # the client's analyses, imported here too
    from_checkpoint: str | None = None  # a shared prefix's checkpoint to go on from (its path on the client)
    core: str = "auto"        # the step loop: auto, c or python (run.step_through)


@dataclass
class Outcome:
    index: int
    id: str
    status: str
    reason: str = ""
    metrics: dict = field(default_factory=dict)   # flat: the registered analyses' columns
    wall_s: float = 0.0
    folder: dict | None = None  # {file name: bytes} of the run's folder, when kept


class RunTimeout(Exception):
    pass


_local = threading.local()


def _reuse() -> fmi.Reuse:
    if not hasattr(_local, "reuse"):
        _local.reuse = fmi.Reuse()
    return _local.reuse


def execute(task: Task, blobs: dict | None = None) -> Outcome:
    """Run ``task`` here; every failure becomes an Outcome, nothing raises."""
    t0 = time.perf_counter()
    try:
        analysis.load_modules(task.analyses)
        local = local_copies(task.files, blobs) if task.files else {}
        scenario = localize(task.scenario, local) if local else task.scenario
        resolved = resolve(scenario)
        cp = local.get(task.from_checkpoint, task.from_checkpoint) if task.from_checkpoint else None
        start = checkpoint.read(cp, resolved) if cp and not task.keep else None  # run() reads it when keep
    except BadInput as e:
        return Outcome(task.index, task.id, BAD_INPUT, str(e), wall_s=time.perf_counter() - t0)
    deadline = t0 + task.timeout

    def progress(k: int) -> None:
        if time.perf_counter() > deadline:
            raise RunTimeout()

    folder = None
    try:
        if task.keep:
            with tempfile.TemporaryDirectory(prefix="tdc-cosim-run-") as d:
                r = run(resolved, Path(d) / task.id, plots="none", progress=progress, loader=_reuse().load,
                        from_checkpoint=cp, core=task.core)
                series, error, stopped = r.series, r.error, r.stopped
                folder = {p.name: p.read_bytes() for p in (Path(d) / task.id).iterdir() if p.is_file()}
        else:
            series, error, stopped = step_through(resolved, progress, loader=_reuse().load, start=start,
                                                  core=task.core)
    except RunTimeout:
        return Outcome(task.index, task.id, TIMEOUT, f"longer than timeout = {task.timeout:g} s of wall time",
                       wall_s=time.perf_counter() - t0)
    except BadInput as e:
        return Outcome(task.index, task.id, BAD_INPUT, str(e), wall_s=time.perf_counter() - t0)
    except Exception as e:  # anything else a run raises is this run's failure, not the campaign's
        return Outcome(task.index, task.id, FAILED, f"{type(e).__name__}: {e}", wall_s=time.perf_counter() - t0)
    wall = time.perf_counter() - t0
    metrics = analysis.columns(analysis.compute(series, resolved.metrics, wall, 0.0)) if series.rows else {}
    status, reason = OK, ""
    if error:
        status, reason = FAILED, error
    elif stopped:
        status, reason = STOPPED, stopped
    elif not all(math.isfinite(v) for v in metrics.values()):
        status, reason = DIVERGED, "NaN or inf in the metrics: " + ", ".join(
            k for k, v in metrics.items() if not math.isfinite(v))[:300]
    return Outcome(task.index, task.id, status, reason, metrics, wall, folder)


# -- files without a shared disk ------------------------------------------------------

def digest(path: Path | str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def files_of(scenario: Any) -> dict[str, str]:
    """{path: sha256} of the files a scenario's runs read: its FMUs and input tables."""
    out = {}
    for comp in scenario.data.get("components", {}).values():
        for key in ("fmu", "input_file"):
            if isinstance(comp, dict) and comp.get(key) and Path(comp[key]).is_file():
                out.setdefault(comp[key], None)
    return {p: digest(p) for p in out}


def local_copies(files: dict, blobs: dict | None) -> dict[str, str]:
    """{path on the client: its copy in this machine's cache}, written from ``blobs``
    ({sha256: bytes}) once per file and machine."""
    cache = Path(tempfile.gettempdir()) / "tdc-cosim-campaign-files"
    local = {}
    for path, sha in files.items():
        target = cache / sha / Path(path).name
        if not target.exists():
            if not blobs or sha not in blobs:
                raise BadInput(f"{path}: the client sent no copy of it")
            data = blobs[sha]
            if hashlib.sha256(data).hexdigest() != sha:
                raise BadInput(f"{path}: the copy the client sent is damaged (sha256 differs)")
            target.parent.mkdir(parents=True, exist_ok=True)
            part = target.with_name(f".{target.name}.{os.getpid()}.{threading.get_ident()}")
            part.write_bytes(data)
            os.replace(part, target)  # whole or not at all, when two workers write it at once
        local[path] = str(target)
    return local


def localize(scenario: Any, local: dict[str, str]) -> Any:
    """The scenario with its files' paths swapped for their local copies (local_copies)."""
    return Scenario(_swap_paths(scenario.data, local), scenario.source, scenario.file)


def _swap_paths(data: dict, local: dict) -> dict:
    data = copy.deepcopy(data)
    for comp in data.get("components", {}).values():
        for key in ("fmu", "input_file"):
            if isinstance(comp, dict) and comp.get(key) in local:
                comp[key] = local[comp[key]]
    return data

