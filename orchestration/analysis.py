"""Analyses: what a project that uses the master computes from every run, registered with
it, as libcosim's observers plug into an execution. The master knows only what any master
knows (steps, wall time, real-time factor, why a run stopped); an analysis adds its section
of metrics.json, lines under the one-line summary, columns of a campaign's runs.csv, the
run folder's figures and a campaign's default ranking.

    register(MyAnalysis())              # at import of the project's module
    compute(series, roles, wall, sim)   # metrics.json: the master's keys and each analysis's

``roles`` are the scenario's ``metrics:`` signals ({"actual": [(component, variable)], ...}):
what each analysis reads is up to it. A worker process (a campaign's, a Dask worker) imports
``modules()`` before it runs anything, so the same analyses run there.
"""
from __future__ import annotations

import importlib
from typing import Any, Callable

import numpy as np

Roles = dict  # {role: [(component, variable)]}


class Analysis:
    """A project's analysis of runs. ``name``: its key in metrics.json; ``rank_by``: the
    runs.csv column a campaign ranks by, if this analysis gives the default."""
    name = "analysis"
    rank_by: str | None = None
    headline: list[str] = []  # the columns a campaign's summary shows first (their histograms)

    def metrics(self, series: Any, roles: Roles) -> dict | None:
        """Its section of metrics.json (None: nothing to say of this run)."""
        return None

    def summary(self, metrics: dict) -> list[str]:
        """Lines printed under a run's one-line summary."""
        return []

    def column_names(self, roles: Roles) -> list[str]:
        """Its columns of a campaign's runs.csv, known before any run."""
        return []

    def columns(self, metrics: dict) -> dict[str, float]:
        """Its columns' values for one run, from that run's metrics.json."""
        return {}

    def figures(self, t: np.ndarray, signal: Callable[[str], np.ndarray | None], title: str, plots: str,
                folder: Any) -> list[tuple[str, tuple]]:
        """[(orchestration.plots function name, its arguments)] for the run folder's figures;
        ``signal(role)`` is that role's recorded columns (N x n) or None; ``plots``: summary
        or all."""
        return []


_REGISTERED: list[Analysis] = []
_MODULES: list[str] = []


def register(analysis: Analysis) -> Analysis:
    """``analysis`` computed for every run from now on (once, however often its module is
    imported); its module is imported again in worker processes."""
    if not any(type(a) is type(analysis) for a in _REGISTERED):
        _REGISTERED.append(analysis)
        module = type(analysis).__module__
        if module not in _MODULES and module != "__main__":
            _MODULES.append(module)
    return analysis


def registered() -> list[Analysis]:
    return list(_REGISTERED)


def modules() -> list[str]:
    return list(_MODULES)


def load_modules(names: list[str]) -> None:
    """In a worker process: the modules that registered the client's analyses."""
    for name in names:
        importlib.import_module(name)


def compute(series: Any, roles: Roles, wall_time: float, simulated_time: float, steps: int | None = None) -> dict:
    """metrics.json's content for a run: each analysis's section, then the master's own."""
    out: dict = {}
    for a in _REGISTERED:
        section = a.metrics(series, roles)
        if section:
            out.update(section)
    if steps is not None:
        out["steps"] = steps
    out["wall_time_s"] = wall_time
    out["real_time_factor"] = simulated_time / wall_time if wall_time > 0 else float("inf")
    return out


def summary_lines(metrics: dict) -> list[str]:
    return [line for a in _REGISTERED for line in a.summary(metrics)]


def column_names(roles: Roles) -> list[str]:
    return [c for a in _REGISTERED for c in a.column_names(roles)]


def columns(metrics: dict) -> dict[str, float]:
    out: dict = {}
    for a in _REGISTERED:
        out.update(a.columns(metrics))
    return out


def figures(t: np.ndarray, signal: Callable[[str], np.ndarray | None], title: str, plots: str,
            folder: Any) -> list[tuple[str, tuple]]:
    return [job for a in _REGISTERED for job in a.figures(t, signal, title, plots, folder)]


def headline() -> list[str]:
    return [c for a in _REGISTERED for c in a.headline]


def default_rank() -> str:
    """The column a campaign ranks its runs by when its file does not say: the first
    analysis's that names one, else the wall time."""
    return next((a.rank_by for a in _REGISTERED if a.rank_by), "wall_s")
