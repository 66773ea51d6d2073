"""This project's master from Python (docs/api.md): orchestration.api with our FMUs built
before a scenario that names them is resolved, as orchestrate.py does, the tracking
analysis registered, and the validation harness.

    from study import api
    r = api.simulate("scenarios/paper/helix_lambda0.01.yaml", set=["stop_time=5"])
    v = api.validate("build/fmus/TDCController.fmu", vehicles=["spheroid"])
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable

from orchestration import api as master
from orchestration.api import CampaignResult, Result, read_runs  # noqa: F401  (the results' types)

from . import tracking  # noqa: F401  (registers the tracking analysis)
from .cli import native_swap, prepare
from .validation.harness import default_folder
from .validation.harness import validate as run_validation


def simulate(scenario: Any, set: Iterable[str] = (), out: Path | str | None = None, native: bool = False,
             isolate: bool = False, plots: str = "none") -> Result:
    """orchestration.api.simulate with our FMUs built first; ``native``: their C twins."""
    return master.simulate(scenario, set, out, native_swap() if native else None, isolate, plots, prepare)


def campaign(path: Path | str, out: Path | str, workers: int | None = None, scheduler: str | None = None,
             resume: bool = False, overwrite: bool = False, set: Iterable[str] = (), native: bool = False
             ) -> CampaignResult:
    """orchestration.api.campaign with our FMUs built first; ``native``: their C twins."""
    return master.campaign(path, out, workers, scheduler, resume, overwrite, set,
                           native_swap() if native else None, prepare)


@dataclass
class Validation:
    """A validation's ``report`` (report.json's content), its ``verdict`` (pass, fail, not
    judged, not run), ``exit_code`` (as orchestrate.py validate's) and ``folder``."""
    report: dict
    verdict: str
    exit_code: int
    folder: Path


def validate(fmu: Path | str, map: Path | str | None = None, vehicles: list[str] | None = None,
             out: Path | str | None = None, suite: Path | str | None = None, sample_period: float | None = None,
             jobs: int | None = None, sandbox: str = "bwrap", keep_going: bool = False,
             native: bool = False) -> Validation:
    """A controller FMU against the reference plants (docs/validation.md), quietly."""
    report, code = run_validation(fmu, map, suite, sample_period, out, jobs, lambda *a: None, vehicles, sandbox,
                                  keep_going,
                       native_swap() if native else None)
    return Validation(report, report["verdict"], code, Path(out or default_folder(fmu)).resolve())
