"""The master from Python (a notebook, a script): what ``orchestrate.py`` does, as calls.

    from orchestration import api
    r = api.simulate("scenario.yaml", set=["stop_time=5"])      # a path, a dict, or a Scenario
    r.results["plant.eta[1]"], r.metrics["wall_time_s"], r.dataframe()
    c = api.campaign("campaign.yaml", out="results/c")           # runs.csv as an array too

docs/api.md has a worked example; its code runs in the tests.
"""
from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np

from . import campaign as engine
from . import checkpoint
from .analysis import compute
from .errors import BadInput, RunFailure
from .resolve import resolve
from .run import run, step_through
from .scenario import Scenario, Source, apply_set, check_schema, load, load_data
from .structure import SystemStructure


@dataclass
class Result:
    """One run: ``results`` a numpy structured array (a field per recorded signal, "time"
    first); ``metrics`` metrics.json's content; ``folder`` the run folder, if one was
    written; ``error`` the FMU error that ended it early, or None; ``stopped`` why it ended
    before its stop time, or None; ``structure`` what ran."""
    results: np.ndarray
    metrics: dict
    folder: Path | None
    error: str | None
    stopped: str | None
    structure: SystemStructure

    def dataframe(self) -> Any:
        """The results as a pandas DataFrame indexed by time (pandas must be installed)."""
        import pandas as pd  # optional: only where pandas is installed
        return pd.DataFrame(self.results).set_index("time")


def scenario_of(source: Path | str | dict | Scenario, set: Iterable[str] = (), swap: dict | None = None,
                folder: Path | str | None = None) -> Scenario:
    """A scenario from a file, from a dict (its FMU paths relative to ``folder``, default the
    current folder, as in a file there), or as loaded, with ``set`` overrides applied."""
    if isinstance(source, Scenario):
        data = {k: v for k, v in source.data.items()}
        for item in set:
            apply_set(data, item)
        check_schema(data, source.file, source.source)
        return Scenario(data, source.source, source.file, source.workdir)
    if isinstance(source, dict):
        return load_data(source, folder or Path.cwd(), str(source.get("name", "scenario")), set, swap)
    return load(source, set, swap)


def simulate(scenario: Path | str | dict | Scenario, set: Iterable[str] = (), out: Path | str | None = None,
             swap: dict | None = None, isolate: bool = False, plots: str = "none", prepare: Any = None,
             checkpoint_at: Sequence[float] = (), from_checkpoint: Path | str | None = None) -> Result:
    """Run a scenario. ``out``: also write the run folder there; ``swap``: FMU files swapped
    for others; ``isolate``: every FMU alone in a sandbox (orchestration/remote);
    ``prepare``: a hook called with the loaded scenario before it is resolved;
    ``checkpoint_at``: times to write checkpoints at, into ``out``; ``from_checkpoint``: one
    to go on from (orchestration/checkpoint.py). Bad input raises BadInput, with the
    one-line message orchestrate.py prints."""
    if checkpoint_at and out is None:
        raise BadInput("checkpoint_at: the checkpoints are written into the run folder: give out as well")
    loaded = scenario_of(scenario, set, swap)
    with loaded:
        if prepare:
            prepare(loaded)
        structure = resolve(loaded)
        if isolate:
            for c in structure.components.values():
                c.runs_in = "sandbox"
        if out is not None:
            r = run(structure, out, plots=plots, checkpoint_at=checkpoint_at, from_checkpoint=from_checkpoint)
            series, metrics, error, stopped, folder = r.series, r.metrics, r.error, r.stopped, Path(out)
        else:
            start = checkpoint.read(from_checkpoint, structure) if from_checkpoint is not None else None
            series, error, stopped = step_through(structure, start=start)
            metrics = compute(series, structure.metrics, float("nan"), 0.0, max(series.rows - 1, 0))
            folder = None
    t, values = series.recorded()
    results = np.empty(len(t), dtype=[("time", float)] + [(n, float) for n in series.names])
    results["time"] = t
    for i, n in enumerate(series.names):
        results[n] = values[:, i]
    return Result(results, metrics, folder, error, stopped, structure)


@dataclass
class CampaignResult:
    """A campaign file's runs: ``runs`` runs.csv as a structured array (numbers as floats,
    the rest as text), ``folder`` where runs.csv and summary.md are, ``recorded`` and
    ``total`` runs, ``interrupted`` why it stopped early, or None."""
    runs: np.ndarray
    folder: Path
    recorded: int
    total: int
    interrupted: str | None

    def dataframe(self) -> Any:
        import pandas as pd  # optional: only where pandas is installed
        return pd.DataFrame(self.runs)


def campaign(path: Path | str, out: Path | str, workers: int | None = None, scheduler: str | None = None,
             resume: bool = False, overwrite: bool = False, set: Iterable[str] = (), swap: dict | None = None,
             prepare: Any = None) -> CampaignResult:
    """Run a campaign file (docs/campaigns.md) into ``out``: on ``workers`` local processes,
    or a Dask cluster at ``scheduler``. ``prepare``: a hook called with each grid point's
    first scenario before it is resolved (the study's builds its FMUs)."""
    plan = engine.read(path, list(set), swap)
    pool = engine.DaskPool(scheduler) if scheduler else engine.LocalPool(workers)
    report = engine.run_campaign(plan, out, pool, resume, True, ["orchestration.api.campaign", str(path)], prepare,
                                 overwrite)
    return CampaignResult(read_runs(report.out / "runs.csv"), report.out, report.recorded, report.total,
                          report.interrupted)


def read_runs(path: Path) -> np.ndarray:
    """runs.csv as a structured array: a column of numbers as floats, any other as text."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    columns = list(zip(*body)) if body else [()] * len(head)
    kinds: list[tuple[str, type]] = []
    for name, col in zip(head, columns):
        try:
            [float(x) for x in col if x != ""]
            kinds.append((name, float))
        except ValueError:
            kinds.append((name, object))
    out = np.empty(len(body), dtype=kinds)
    for (name, kind), col in zip(kinds, columns):
        out[name] = [float(x) if x != "" else np.nan for x in col] if kind is float else list(col)
    return out


__all__ = ["BadInput", "CampaignResult", "Result", "RunFailure", "Source", "campaign", "read_runs", "scenario_of",
           "simulate"]
