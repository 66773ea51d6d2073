"""Many scenarios at once, each in its own process (local processes by default).

    results = run_many(paths, out_root, jobs=None)   # -> [CaseResult], in the order given

A scenario that is bad input or fails is reported in its CaseResult and the others run
on. Runs are independent and deterministic, so the results do not depend on ``jobs``.
"""
import multiprocessing
import os
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path


@dataclass
class CaseResult:
    name: str
    file: str
    out_dir: str
    labels: dict = field(default_factory=dict)
    metrics: dict = field(default_factory=dict)
    error: str = None


def scenario_files(folder):
    """The runnable scenarios of a folder: its *.yaml files, except partials named _*.yaml."""
    return sorted(p for p in Path(folder).glob("*.yaml") if not p.name.startswith("_"))


def run_case(path, out_root, overrides=()):
    from .run import run
    from .scenario import ScenarioError, load, resolve
    try:
        data, source = load(path, overrides)
        resolved = resolve(data, source)
    except ScenarioError as e:
        return CaseResult(Path(path).stem, str(path), "", error=f"bad input: {e}")
    out = Path(out_root) / resolved.name
    result = run(resolved, out, plots=False)
    return CaseResult(resolved.name, str(path), str(out), dict(data.get("labels") or {}), result.metrics,
                      result.error)


def run_many(paths, out_root, jobs=None, overrides=(), quiet=False):
    paths = [Path(p) for p in paths]
    jobs = max(1, min(jobs or os.cpu_count() or 1, len(paths)))
    from . import build
    build.build()  # once, before the workers: they must not race to build the same FMU
    bar = None
    if not quiet and sys.stderr.isatty():
        from tqdm import tqdm
        bar = tqdm(total=len(paths), unit="run", leave=False, file=sys.stderr)
    results = {}
    if jobs == 1:
        for p in paths:
            results[p] = run_case(p, out_root, overrides)
            bar and bar.update(1)
    else:
        # spawn: a fresh interpreter per worker, no FMU state inherited from this process
        with ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
            futures = {pool.submit(run_case, p, out_root, overrides): p for p in paths}
            for f in as_completed(futures):
                p = futures[f]
                try:
                    results[p] = f.result()
                except Exception as e:  # a worker that died: report it, keep the rest
                    results[p] = CaseResult(p.stem, str(p), "", error=f"worker failed: {e!r}")
                bar and bar.update(1)
    if bar:
        bar.close()
    return [results[p] for p in paths]
