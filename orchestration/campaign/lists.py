"""Many scenarios at once: local processes by default, a Dask cluster when one machine is
not enough.

    results = run_many(paths, out_root, jobs=None)                       # local processes
    results = run_many(paths, out_root, scheduler="tcp://10.0.0.5:8786")  # a Dask cluster

Either way each run is ``run_case`` in a fresh or reused worker process, and returns a
CaseResult; a scenario that is bad input or fails is reported there and the others run on.
The FMUs must exist before the runs start (the CLI's prepare hook builds ours).
Runs are independent and deterministic, so the results do not depend on where they ran.
Dask workers need this project installed and the scenario, FMU and output folders at the
same paths as here (a shared filesystem); restart them after rebuilding the FMUs
(pythonfmu's module cache keeps a loaded FMU's code for the life of a process).
"""
import multiprocessing
import os
import signal
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import BadInput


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


def run_case(path, out_root, overrides=(), folder=None):
    """One run into out_root/<folder> (default: its name)."""
    from ..run import run
    from ..scenario import load
    from ..resolve import resolve
    try:
        resolved = resolve(load(path, overrides))
    except BadInput as e:
        return CaseResult(Path(path).stem, str(path), "", error=f"bad input: {e}")
    out = Path(out_root) / (folder or resolved.name)
    result = run(resolved, out, plots="none")
    error = result.error or (f"{INTERRUPTED}: {result.stopped}" if result.interrupted else None)
    return CaseResult(resolved.name, str(path), str(out), dict(resolved.data.get("labels") or {}), result.metrics,
                      error)


INTERRUPTED, NOT_RUN = "interrupted", "not run: the campaign was interrupted"


def run_many(paths, out_root, jobs=None, overrides=(), quiet=False, scheduler=None):
    paths = [Path(p).resolve() for p in paths]
    out_root = Path(out_root).resolve()
    jobs = max(1, min(jobs or os.cpu_count() or 1, len(paths)))
    bar = None
    cases = [(p, p.stem) for p in paths]  # until their names are read: Ctrl-C may come first
    results = {}  # filled as runs finish, so that an interruption keeps every finished one
    try:
        cases = list(zip(paths, unique_folders(paths, overrides)))
        if not quiet and sys.stderr.isatty():
            from tqdm import tqdm
            bar = tqdm(total=len(paths), unit="run", leave=False, file=sys.stderr)
        if scheduler:
            _on_dask(cases, out_root, overrides, scheduler, bar, results)
        elif jobs == 1:
            for i, (p, folder) in enumerate(cases):
                results[i] = run_case(p, out_root, overrides, folder)
                bar and bar.update(1)
                if results[i].error and results[i].error.startswith(INTERRUPTED):
                    break  # Ctrl-C ended this run: the campaign ends too
        else:
            # spawn: a fresh interpreter per worker, no FMU state inherited from this process
            with ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn"),
                                     initializer=_ignore_sigint) as pool:
                futures = {}
                try:
                    # workers start while submitting: with SIGINT ignored here they start ignoring it,
                    # so that a Ctrl-C before their initializer cannot kill one (a broken pool)
                    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
                    try:
                        for i, (p, folder) in enumerate(cases):
                            futures[pool.submit(run_case, p, out_root, overrides, folder)] = (i, p)
                    finally:
                        signal.signal(signal.SIGINT, previous)
                    _collect(futures, as_completed, bar, results)
                except KeyboardInterrupt:  # the workers, in the same process group, end their runs too
                    pool.shutdown(wait=True, cancel_futures=True)
                    _collect({f: c for f, c in futures.items() if f.done() and not f.cancelled()},
                             lambda fs: list(fs), None, results)
    except KeyboardInterrupt:
        pass
    finally:
        if bar:
            bar.close()
    return [results.get(i) or not_run(p) for i, (p, _) in enumerate(cases)]


def not_run(path):
    return CaseResult(path.stem, str(path), "", error=NOT_RUN)


def _ignore_sigint():
    """A worker between runs ignores Ctrl-C (its run in progress ends cleanly on it, run.py),
    so that the pool stays whole while the parent stops the campaign. It leaves, when the
    pool ends it, as fmi.exit_process does."""
    import atexit
    import signal
    from ..fmi import leave_now
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    atexit.register(leave_now, 0)


def unique_folders(paths, overrides=()):
    """Each run's folder: its scenario's name, made unique (name-2, name-3, ...) where two
    scenarios share one, so that no run writes into another's folder."""
    from ..scenario import load
    folders, seen = [], {}
    for p in paths:
        try:
            name = str(load(p, overrides).data["name"])
        except BadInput:
            name = p.stem  # reported as bad input by its run
        seen[name] = seen.get(name, 0) + 1
        folders.append(name if seen[name] == 1 else f"{name}-{seen[name]}")
    return folders


class CampaignError(BadInput):
    pass


def _collect(futures, completed, bar, results):
    """Into ``results`` {index: CaseResult} as the futures (concurrent.futures or Dask; each
    -> (index, path)) finish."""
    for f in completed(futures):
        i, p = futures[f]
        try:
            results[i] = f.result()
        except Exception as e:  # a worker that died: report it, keep the rest
            results[i] = CaseResult(p.stem, str(p), "", error=f"worker failed: {e!r}")
        bar and bar.update(1)


def _on_dask(cases, out_root, overrides, scheduler, bar, results):
    try:
        from distributed import Client, as_completed as dask_completed
    except ImportError:
        raise CampaignError("--scheduler needs Dask: pip install -e '.[dask]'")
    try:
        client = Client(scheduler, timeout="10s")  # distributed retries a refused connection until then
    except (OSError, TimeoutError) as e:
        raise CampaignError(f"cannot reach the Dask scheduler at {scheduler}: {e}")
    with client:
        futures = {client.submit(run_case, p, out_root, tuple(overrides), folder, pure=False,
                                 key=f"run-{p.stem}-{i}"): (i, p) for i, (p, folder) in enumerate(cases)}
        try:
            _collect(futures, dask_completed, bar, results)
        except KeyboardInterrupt:
            client.cancel(list(futures))
            raise


def summary_table(results, out):
    """campaign.csv (one row per run: name, error, the tracking metrics) and campaign.json."""
    import csv
    import json
    from dataclasses import asdict
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    keys = ["position_error_max_m", "position_error_rms_m", "attitude_error_max_rad", "attitude_error_rms_rad"]
    with open(out / ".campaign.csv.partial", "w", newline="") as f:  # renamed when complete
        w = csv.writer(f)
        w.writerow(["name", "file", "error"] + keys)
        for r in results:
            tr = r.metrics.get("tracking", {})
            w.writerow([r.name, r.file, r.error or ""] + [repr(tr[k]) if k in tr else "" for k in keys])
    (out / ".campaign.json.partial").write_text(json.dumps([asdict(r) for r in results], indent=1) + "\n")
    for name in ("campaign.csv", "campaign.json"):
        os.replace(out / f".{name}.partial", out / name)
    return out / "campaign.csv"
