"""Campaigns: many runs, on local processes by default or on a Dask cluster.

Two kinds (docs/campaigns.md):
- a campaign file: one base scenario, a grid and/or Monte Carlo draws (``plan``), run by
  ``run_campaign`` into runs.csv, summary.md and campaign.resolved.yaml, resumable;
- a list of scenario files (``lists.run_many``): one results folder per scenario and a
  campaign.csv, as the paper report runs its folder.

The pieces: ``plan`` (the file -> runs), ``worker`` (one run, where it runs), ``pool``
(local processes or Dask), ``store`` (runs.csv, resume, provenance), ``summary``.
"""
from __future__ import annotations

import fcntl
import shutil
import signal
import sys
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable

import yaml

from .. import analysis, checkpoint
from ..errors import BadInput, CampaignError, RunFailure
from ..observer import TimeSeries
from ..resolve import resolve
from ..run import check_core, step_through
from .lists import NOT_RUN, CaseResult, not_run, run_many, scenario_files, summary_table  # noqa
from .plan import is_campaign_file, read  # noqa: F401
from .pool import DaskPool, LocalPool, Lost, PoolError  # noqa: F401
from .store import LEADING, RunsTable, StoreError, check_resumable, provenance, write_atomically, write_folder
from .summary import passes, write_summary
from .worker import OK, Task, digest, files_of


@dataclass
class Report:
    total: int
    recorded: int
    failed: int
    new: int
    interrupted: str | None  # why the campaign ended before its last run, or None
    out: Path


OWN = ("runs.csv", "runs.parquet", "summary.md", "campaign.resolved.yaml", "figures", "runs", "prefix")  # written


class Unrecorded(Exception):
    """A finished run that could not be written down (a full disk): the campaign stops."""


def run_campaign(campaign: Any, out: Path | str, pool: Any, resume: bool = False, quiet: bool = False,
                 argv: Iterable[str] = (), prepare: Callable | None = None, overwrite: bool = False,
                 core: str = "auto") -> Report:
    """Run the campaign's runs that ``out`` does not hold yet; -> Report. ``prepare``: the
    CLI's hook, called with each grid point's first scenario (it builds our FMUs);
    ``overwrite``: first remove what an earlier campaign wrote into ``out`` (OWN); ``core``:
    each run's step loop (run.step_through; the same results, so not in the plan)."""
    check_core(core)
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    lock = _lock(out)
    try:
        scenarios, metrics = _check_first_runs(campaign, prepare)
        table = RunsTable(out / "runs.csv", LEADING + campaign.axes + metrics)
        files = {}
        for s in scenarios.values():
            files.update(files_of(s))
        done = _open(out, table, provenance(campaign, files, argv), resume, overwrite)
        prefix = None
        if campaign.from_time is not None and campaign.shared_prefix and len(done) < len(campaign.runs):
            prefix = _shared_prefix(campaign, scenarios[campaign.runs[0].index], out)
            files[str(prefix)] = digest(prefix)  # shipped with the runs, like their FMUs
        remote = isinstance(pool, DaskPool)
        blobs = {sha: Path(p).read_bytes() for p, sha in files.items()} if remote else None
        tasks = [Task(r.index, r.id, scenarios.get(r.index) or r.scenario(), campaign.timeout, campaign.keep_runs,
                      files if remote else None, from_checkpoint=str(prefix) if prefix else None, core=core)
                 for r in campaign.runs if r.id not in done]
        recorder = _Recorder(campaign, out, table, done, quiet)
        interrupted = unrecorded = None
        old_term = signal.signal(signal.SIGTERM, _as_interrupt) if _main_thread() else None
        try:
            pool.run(tasks, recorder, blobs)
        except KeyboardInterrupt:
            interrupted = "interrupted"
        except Lost as e:
            interrupted = str(e)
        except Unrecorded as e:  # a full disk: the runs in flight are lost, the others stay recorded
            unrecorded = e
        finally:
            if old_term is not None:
                signal.signal(signal.SIGTERM, old_term)
            recorder.close()
        rows = list(table.finished().values())
        try:
            write_summary(campaign, out, rows, metrics, " ".join(argv) or "run_campaign")
            _parquet(table.path)
        except OSError as e:
            if unrecorded is None:
                raise RunFailure(f"{out}: the summary could not be written: {e.strerror or e}; runs.csv holds "
                                 f"{len(rows)} runs") from None
            unrecorded.args = (f"{unrecorded}; nor could the summary be written",)
        if unrecorded is not None:
            raise RunFailure(f"{unrecorded}: the campaign stopped with {len(rows)} of {len(campaign.runs)} runs "
                             f"recorded; --resume with the same --out runs the rest once there is room") from None
        return Report(len(campaign.runs), len(rows), sum(r["status"] != OK for r in rows), recorder.new,
                      interrupted, out)
    finally:
        lock.close()


def _shared_prefix(campaign: Any, scenario: Any, out: Path) -> Path:
    """The part every run shares, up to ``from_time``, run once here (with the first run's
    scenario: before from_time they are all the same); the checkpoint every run goes on from
    (orchestration/checkpoint.py), in OUT/prefix/."""
    resolved = resolve(scenario)
    try:
        k = checkpoint.tick_at(resolved, campaign.from_time)
        checkpoint.check_savable(resolved, "from_time")
    except BadInput as e:
        raise CampaignError(f"{campaign.file}: from_time: {e}") from None
    folder = out / "prefix"
    folder.mkdir(exist_ok=True)
    saver = checkpoint.Saver({k: folder / checkpoint.file_name(resolved, k)}, resolved, TimeSeries(resolved.record))
    _, error, stopped = step_through(resolved, saver=saver, until=k)
    if error or stopped or not saver.written:
        raise RunFailure(f"{campaign.file}: the runs' shared part up to from_time = {campaign.from_time:g} s did not "
                         f"finish: {error or stopped}; shared_prefix: false runs each run in full")
    return saver.written[0]


def _check_first_runs(campaign: Any, prepare: Callable | None) -> tuple[dict, list[str]]:
    """({index: Scenario} of each grid point's first run, resolved here before any run
    starts so that a bad key is one error, not N failed rows; runs.csv's metric columns)."""
    scenarios = {}
    for run in campaign.runs[::campaign.samples]:
        s = scenarios[run.index] = run.scenario()
        if prepare:
            prepare(s)
        try:
            resolved = resolve(s)
        except BadInput as e:
            raise CampaignError(f"{campaign.file}: run {run.id} ({_values_text(run.values)}): {e}") from None
    return scenarios, analysis.column_names(resolved.metrics)


def _open(out: Path, table: RunsTable, prov: dict, resume: bool, overwrite: bool) -> dict:
    """The runs ``out`` holds already ({id: row}), after the checks that make resuming safe."""

    if overwrite:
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
    return done


class _Recorder:
    """What happens as each run finishes: its row appended, its folder written (keep_runs),
    the progress bar moved (runs done, failed, time left)."""

    def __init__(self, campaign: Any, out: Path, table: RunsTable, done: dict, quiet: bool):
        self.campaign, self.out, self.table = campaign, out, table
        self.new, self.failed = 0, sum(1 for r in done.values() if r["status"] != OK)
        self.bar = _bar(len(campaign.runs), len(done), quiet)

    def __call__(self, o: Any) -> None:
        run = self.campaign.runs[o.index]
        try:
            self.table.append({"run": o.id, "status": o.status, "pass": passes(self.campaign, o.status, o.metrics),
                               "reason": " ".join(o.reason.split()), "wall_s": round(o.wall_s, 3), **run.values,
                               **o.metrics})
            if o.folder:
                write_folder(self.out / "runs" / o.id, o.folder)
        except OSError as e:
            raise Unrecorded(f"{self.table.path}: {e.strerror or e} while recording run {o.id}") from None
        self.new += 1
        self.failed += o.status != OK
        if self.bar:
            self.bar.set_postfix(failed=self.failed, refresh=False)
            self.bar.update(1)

    def close(self) -> None:
        if self.bar:
            self.bar.close()


def _values_text(values: dict) -> str:
    return ", ".join(f"{k} = {v}" for k, v in values.items())[:200]


def _as_interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt


def _main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


def _lock(out: Path) -> Any:
    """One campaign at a time writes into a folder."""
    f = open(out / ".campaign.lock", "w")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        f.close()
        raise StoreError(f"{out}: another campaign is writing into this folder") from None
    return f


def _bar(total: int, already: int, quiet: bool) -> Any:
    if quiet or not sys.stderr.isatty():
        return None
    from tqdm import tqdm  # here: only with a terminal
    return tqdm(total=total, initial=already, unit="run", file=sys.stderr, smoothing=0.1,
                bar_format="{l_bar}{bar}| {n_fmt}/{total_fmt} runs [{elapsed}<{remaining}{postfix}]")


def _parquet(csv_path: Path) -> None:
    """runs.parquet beside runs.csv, when pyarrow is installed."""
    try:
        import pyarrow.csv  # optional: .[parquet]
        import pyarrow.parquet
    except ImportError:
        return
    part = csv_path.with_name(".runs.parquet.partial")
    pyarrow.parquet.write_table(pyarrow.csv.read_csv(csv_path), part)
    part.replace(csv_path.with_name("runs.parquet"))
