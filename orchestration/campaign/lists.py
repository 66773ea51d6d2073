"""Many scenario files at once (``orchestrate.py campaign FOLDER ...``, the study's reports),
on the run engine every campaign uses: each scenario a ``Task`` that ``worker.execute``
runs on a ``LocalPool`` (spawned processes; a crashed worker costs only its run, a run past
its timeout is killed) or a ``DaskPool`` (no shared disk: the FMUs go as bytes, each run's
folder comes back as bytes and is written here).

    results = run_many(paths, out_root)                                  # local processes
    results = run_many(paths, out_root, scheduler="tcp://10.0.0.5:8786")  # a Dask cluster

Each run writes out_root/<its name>/ (names made unique); a scenario that is bad input or
fails is reported in its CaseResult and the others run on. Ctrl-C ends the campaign: the
runs in flight are stopped and reported as not run, the finished ones stay. The FMUs must
exist before the runs start (the CLI's prepare hook builds ours).
"""
from __future__ import annotations

import csv
import json
import os
import sys
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Iterable

from .. import analysis
from ..errors import BadInput
from ..run import check_core
from ..scenario import load
from .pool import DaskPool, LocalPool
from .store import write_folder
from .worker import BAD_INPUT, DIVERGED, OK, STOPPED, Task, files_of

DEFAULT_TIMEOUT = 3600.0  # s of one run's wall time
NOT_RUN = "not run: the campaign was interrupted"


@dataclass
class CaseResult:
    name: str
    file: str
    out_dir: str
    labels: dict = field(default_factory=dict)
    metrics: dict = field(default_factory=dict)
    error: str | None = None


def scenario_files(folder: Path | str) -> list[Path]:
    """The runnable scenarios of a folder: its *.yaml files, except partials named _*.yaml."""
    return sorted(p for p in Path(folder).glob("*.yaml") if not p.name.startswith("_"))


def not_run(path: Path) -> CaseResult:
    return CaseResult(path.stem, str(path), "", error=NOT_RUN)


def run_many(paths_given: Iterable[Path | str], out_root: Path | str, jobs: int | None = None,
             overrides: Iterable[str] = (), quiet: bool = False, scheduler: str | None = None,
             timeout: float = DEFAULT_TIMEOUT, swap: dict | None = None, core: str = "auto") -> list[CaseResult]:
    """Every scenario of ``paths`` run, its folder in out_root; one CaseResult each, in order;
    ``swap``: FMU files swapped for others (scenario.load); ``core``: each run's step loop
    (run.step_through)."""
    check_core(core)
    paths = [Path(p).resolve() for p in paths_given]
    out_root = Path(out_root).resolve()
    results: dict[int, CaseResult] = {}  # filled as runs finish: an interruption keeps every finished one
    bar = None
    try:
        folders = unique_folders(paths, overrides)
        tasks = []
        for i, (p, folder) in enumerate(zip(paths, folders)):
            try:
                tasks.append(Task(i, folder, load(p, overrides, swap), timeout, keep=True, core=core))
            except BadInput as e:
                results[i] = CaseResult(p.stem, str(p), "", error=f"bad input: {e}")
        blobs = None
        if scheduler:  # no shared disk: the files every run reads, sent once
            files = {}
            for t in tasks:
                files.update(files_of(t.scenario))
            blobs = {sha: Path(f).read_bytes() for f, sha in files.items()}
            for t in tasks:
                t.files = files
        if not quiet and sys.stderr.isatty():
            from tqdm import tqdm  # here: only with a terminal
            bar = tqdm(total=len(paths), initial=len(results), unit="run", leave=False, file=sys.stderr)
        by_index = {t.index: t for t in tasks}

        def done(o: Any) -> None:
            results[o.index] = _result(paths[o.index], out_root / o.id, by_index[o.index], o)
            if bar:
                bar.update(1)
        pool = DaskPool(scheduler) if scheduler else LocalPool(min(jobs or os.cpu_count() or 1, max(1, len(tasks))))
        pool.run(tasks, done, blobs)
    except KeyboardInterrupt:
        pass
    finally:
        if bar:
            bar.close()
    return [results.get(i) or not_run(p) for i, p in enumerate(paths)]


def _result(path: Path, out: Path, task: Task, o) -> CaseResult:
    """A finished run's CaseResult, its folder written here from what the worker sent."""
    data = task.scenario.data
    if o.status == BAD_INPUT:
        return CaseResult(path.stem, str(path), "", error=f"bad input: {o.reason}")
    if o.folder:
        write_folder(out, o.folder)
    metrics = json.loads(o.folder["metrics.json"]) if o.folder and "metrics.json" in o.folder else {}
    error = None if o.status in (OK, STOPPED, DIVERGED) else o.reason or o.status  # it ran to its end
    return CaseResult(str(data["name"]), str(path), str(out) if o.folder else "", dict(data.get("labels") or {}),
                      metrics, error)


def unique_folders(paths: list[Path], overrides: Iterable[str] = ()) -> list[str]:
    """Each run's folder: its scenario's name, made unique (name-2, name-3, ...) where two
    scenarios share one, so that no run writes into another's folder."""
    folders, seen = [], {}
    for p in paths:
        try:
            name = str(load(p, overrides).data["name"])
        except BadInput:
            name = p.stem  # reported as bad input by its run
        seen[name] = seen.get(name, 0) + 1
        folders.append(name if seen[name] == 1 else f"{name}-{seen[name]}")
    return folders


def summary_table(results: list[CaseResult], out: Path | str, keys: Iterable[str] = ()) -> Path:
    """campaign.csv (one row per run: name, error, and the registered analyses' columns
    ``keys`` of each run's metrics) and campaign.json."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    keys = list(keys or [])
    with open(out / ".campaign.csv.partial", "w", newline="") as f:  # renamed when complete
        w = csv.writer(f)
        w.writerow(["name", "file", "error"] + keys)
        for r in results:
            flat = analysis.columns(r.metrics) if r.metrics else {}
            w.writerow([r.name, r.file, r.error or ""] + [repr(flat[k]) if k in flat else "" for k in keys])
    (out / ".campaign.json.partial").write_text(json.dumps([asdict(r) for r in results], indent=1) + "\n")
    for name in ("campaign.csv", "campaign.json"):
        os.replace(out / f".{name}.partial", out / name)
    return out / "campaign.csv"
