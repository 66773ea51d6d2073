"""Campaigns: many runs, on local processes by default or on a Dask cluster.

Two kinds (docs/campaigns.md):
- a campaign file: one base scenario, a grid and/or Monte Carlo draws (``plan``), run by
  ``run_campaign`` into runs.csv, summary.md and campaign.resolved.yaml, resumable;
- a list of scenario files (``lists.run_many``): one results folder per scenario and a
  campaign.csv, as the paper report runs its folder.

The pieces: ``plan`` (the file -> runs), ``worker`` (one run, where it runs), ``pool``
(local processes or Dask), ``store`` (runs.csv, resume, provenance), ``summary``.
"""
import signal
import sys
from dataclasses import dataclass
from pathlib import Path

from ..errors import BadInput
from .lists import INTERRUPTED, NOT_RUN, CampaignError, CaseResult, run_many, scenario_files, summary_table  # noqa
from .plan import is_campaign_file, read  # noqa: F401
from .pool import DaskPool, LocalPool, PoolError  # noqa: F401
from .store import LEADING, RunsTable, StoreError, check_resumable, provenance, write_atomically
from .summary import passes, write_summary
from .worker import OK, Task, files_of, metric_names


@dataclass
class Report:
    total: int
    recorded: int
    failed: int
    new: int
    interrupted: bool
    out: Path


OWN = ("runs.csv", "runs.parquet", "summary.md", "campaign.resolved.yaml", "figures", "runs")  # what a campaign writes


def run_campaign(campaign, out, pool, resume=False, quiet=False, argv=(), prepare=None, overwrite=False):
    """Run the campaign's runs that ``out`` does not hold yet; -> Report. ``prepare``: the
    CLI's hook, called with each grid point's first scenario (it builds our FMUs);
    ``overwrite``: first remove what an earlier campaign wrote into ``out`` (OWN)."""
    from ..scenario import resolve
    import yaml
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    lock = _lock(out)
    try:
        scenarios = {}
        for run in campaign.runs[::campaign.samples]:  # each grid point's first run, checked before any runs
            s = scenarios[run.index] = run.scenario()
            if prepare:
                prepare(s)
            try:
                resolved = resolve(s)
            except BadInput as e:
                raise CampaignError(f"{campaign.file}: run {run.id} ({_values_text(run.values)}): {e}") from None
        command = resolved.metrics.get("command") or []
        metrics = metric_names(len(command)) if command else metric_names(0)
        columns = LEADING + campaign.axes + metrics
        table = RunsTable(out / "runs.csv", columns)
        remote = isinstance(pool, DaskPool)
        files = {}
        for s in scenarios.values():
            files.update(files_of(s))
        prov = provenance(campaign, files, argv)
        if overwrite:
            import shutil
            for name in OWN:
                shutil.rmtree(out / name, ignore_errors=True) if (out / name).is_dir() else \
                    (out / name).unlink(missing_ok=True)
        if resume:
            check_resumable(out, prov)
        elif table.path.exists() and table.path.stat().st_size:
            raise StoreError(f"{table.path} exists: --resume completes that campaign, --overwrite starts it anew, "
                             f"or another --out")
        done = table.finished()
        if not resume:
            write_atomically(out / "campaign.resolved.yaml", yaml.safe_dump(prov, sort_keys=False, width=100))
        table.start()
        todo = [r for r in campaign.runs if r.id not in done]
        blobs = {sha: Path(p).read_bytes() for p, sha in files.items()} if remote else None
        tasks = (Task(r.index, r.id, scenarios.get(r.index) or r.scenario(), campaign.timeout, campaign.keep_runs,
                      files if remote else None) for r in todo)
        bar = _bar(len(campaign.runs), len(done), quiet)
        counts = {"new": 0, "failed": sum(1 for r in done.values() if r["status"] != OK)}

        def finished(o):
            run = campaign.runs[o.index]
            table.append({"run": o.id, "status": o.status, "pass": passes(campaign, o.status, o.metrics),
                          "reason": " ".join(o.reason.split()), "wall_s": round(o.wall_s, 3), **run.values,
                          **o.metrics})
            if o.folder:
                _write_folder(out / "runs" / o.id, o.folder)
            counts["new"] += 1
            counts["failed"] += o.status != OK
            if bar:
                bar.set_postfix(failed=counts["failed"], refresh=False)
                bar.update(1)

        interrupted = False
        old_term = signal.signal(signal.SIGTERM, _as_interrupt) if _main_thread() else None
        try:
            pool.run(list(tasks), finished, blobs)
        except KeyboardInterrupt:
            interrupted = True
        finally:
            if old_term is not None:
                signal.signal(signal.SIGTERM, old_term)
            if bar:
                bar.close()
        rows = list(table.finished().values())
        write_summary(campaign, out, rows, metrics, " ".join(argv) or "run_campaign")
        _parquet(table.path)
        return Report(len(campaign.runs), len(rows), sum(r["status"] != OK for r in rows), counts["new"],
                      interrupted, out)
    finally:
        lock.close()


def _values_text(values):
    return ", ".join(f"{k} = {v}" for k, v in values.items())[:200]


def _as_interrupt(signum, frame):
    raise KeyboardInterrupt


def _main_thread():
    import threading
    return threading.current_thread() is threading.main_thread()


def _lock(out):
    """One campaign at a time writes into a folder."""
    import fcntl
    f = open(out / ".campaign.lock", "w")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        f.close()
        raise StoreError(f"{out}: another campaign is writing into this folder") from None
    return f


def _bar(total, already, quiet):
    if quiet or not sys.stderr.isatty():
        return None
    from tqdm import tqdm
    return tqdm(total=total, initial=already, unit="run", file=sys.stderr, smoothing=0.1,
                bar_format="{l_bar}{bar}| {n_fmt}/{total_fmt} runs [{elapsed}<{remaining}{postfix}]")


def _write_folder(folder, files):
    folder.mkdir(parents=True, exist_ok=True)
    for name, data in files.items():
        write_atomically(folder / name, data)


def _parquet(csv_path):
    """runs.parquet beside runs.csv, when pyarrow is installed."""
    try:
        import pyarrow.csv
        import pyarrow.parquet
    except ImportError:
        return
    part = csv_path.with_name(".runs.parquet.partial")
    pyarrow.parquet.write_table(pyarrow.csv.read_csv(csv_path), part)
    part.replace(csv_path.with_name("runs.parquet"))
