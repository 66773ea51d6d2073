"""A run's folder: what one run writes, and the one way to read it back (reports, the
validation harness and campaigns all read runs through here).

    folder = RunFolder(path)
    folder.write(result, resolved, mat=False, plots="summary")
    run = folder.read()            # RunData: time, signals by name, metrics, the scenario as run

Files: ``results.csv`` (the FMI cross-check layout), ``results.mat`` (asked for),
``metrics.json``, ``scenario.resolved.yaml`` (the scenario after extends and --set, with
provenance), ``plots/*.png`` (as asked: none; summary, the tracking errors; all, with the
command and the path). The files are written under temporary names in the folder and
renamed together once all are complete (with SIGINT and SIGTERM held back), so the folder
holds one run's files or, if one cannot be written (a full disk), what it held before. The
figures are drawn apart (plots.Painter), under hidden names; an earlier run's are removed
with the commit and the new ones renamed into place when drawn, so a figure in the folder is
always of the results beside it. The default folder of a run is ``results/<name>`` under the current
directory (``DEFAULT_ROOT``), for every command.
"""
from __future__ import annotations

import fcntl
import hashlib
import json
import os
import platform
import signal
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable

import fmpy
import numpy as np
import yaml

from . import analysis
from . import plots as fig
from .errors import BadInput, RunFailure
from .observer import write_csv, write_mat

DEFAULT_ROOT = Path("results")
PLOTS = ("none", "summary", "all")


def default_folder(name: str) -> Path:
    return DEFAULT_ROOT / name


class _Staged:
    """Files written under temporary names, renamed into place together once all are
    complete; if one cannot be written (a full disk), none is, and the folder is as it was."""

    def __init__(self, folder: Path):
        self.folder, self.files = folder, []

    def write(self, name: str, write: Callable[[Path], Any]) -> None:
        tmp = self.folder / f".{name}.partial"
        self.files.append((tmp, self.folder / name))
        write(tmp)

    def text(self, name: str, text: str) -> None:
        self.write(name, lambda p: p.write_text(text))

    def discard(self) -> None:
        for tmp, _ in self.files:
            tmp.unlink(missing_ok=True)

    def commit(self, stale: Iterable[Path] = ()) -> None:
        """Rename every file into place, and remove ``stale`` ones (an earlier run's figures),
        with SIGINT and SIGTERM held back meanwhile: a signal cannot split one run's files."""
        held = {signal.SIGINT, signal.SIGTERM}
        old = signal.pthread_sigmask(signal.SIG_BLOCK, held)
        try:
            for path in stale:
                path.unlink(missing_ok=True)
            for tmp, final in self.files:
                os.replace(tmp, final)
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)


@dataclass
class RunData:
    """A finished run read back: time, every recorded signal by name, the metrics, and
    the scenario as it ran (``scenario.resolved.yaml``)."""
    folder: Path
    time: np.ndarray
    columns: dict
    metrics: dict
    scenario: dict

    def signal(self, spec: str) -> np.ndarray:
        """'plant.eta' -> N x 6 (its elements [1]..[n]); 'plant.x' -> N."""
        if spec in self.columns:
            return self.columns[spec]
        n = 1
        while f"{spec}[{n}]" in self.columns:
            n += 1
        if n == 1:
            raise KeyError(f"{self.folder}: no signal {spec} in results.csv")
        return np.column_stack([self.columns[f"{spec}[{i}]"] for i in range(1, n)])

    def metric_signal(self, key: str) -> np.ndarray:
        """The signal the scenario names as metrics.<key> (actual, reference, command)."""
        return self.signal(self.scenario["metrics"][key])


def read_csv(path: Path | str) -> tuple[np.ndarray, dict]:
    """(time, {name: column}) of a results.csv."""
    path = Path(path)
    with open(path) as f:
        names = [n.strip().strip('"') for n in f.readline().rstrip("\n").split(",")]
        rows = f.readline().strip() != ""
    # a run stopped before its first row has the header alone (numpy would warn of no data)
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2) if rows else np.zeros((0, len(names)))
    columns = {n: data[:, i] for i, n in enumerate(names)}
    return columns.pop("time"), columns


class RunFolder:
    def __init__(self, path: Path | str):
        self.path = Path(path)
        self._lock: int | None = None

    def lock(self) -> RunFolder:
        """Hold the folder for this run (an advisory lock on the folder itself, released
        when the run ends or its process dies): a second run into it is refused."""
        self._made = not self.path.exists()
        self.path.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDONLY)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            raise BadInput(f"{self.path}: another run is writing into this folder; give another --out, or wait")
        self._lock = fd
        return self

    def unlock(self) -> None:
        if self._lock is not None:
            os.close(self._lock)
            self._lock = None
            if self._made and not any(self.path.iterdir()):  # nothing written: no folder either
                self.path.rmdir()

    def write(self, result: Any, resolved: Any, mat: bool, plots: str, painter: Any = None) -> str | None:
        """Every file of the run; the figures by ``painter`` (plots.Painter) while the
        results are written, if one is given, else after them. Returns None, or why the
        figures are missing."""
        out = self.path
        out.mkdir(parents=True, exist_ok=True)
        stale = list((out / "plots").glob("*.png"))  # an earlier run's, and any a killed run half drew
        jobs = self.figures(result.series, resolved, plots) if plots != "none" and result.series.rows else []
        drawn = [args[-1] for _, args in jobs]  # each figure is drawn to a hidden name, renamed after the commit
        jobs = [(name, args[:-1] + (_hidden(args[-1]),)) for name, args in jobs]
        if jobs:
            (out / "plots").mkdir(exist_ok=True)
        if painter:
            painter.draw(jobs)
        staged = _Staged(out)
        try:
            staged.write("results.csv", lambda p: write_csv(p, result.series))
            if mat:
                staged.write("results.mat", lambda p: write_mat(p, result.series))
            staged.text("metrics.json", json.dumps(result.metrics, indent=2) + "\n")
            staged.text("scenario.resolved.yaml", resolved_yaml(resolved, result.wall_time, result.from_checkpoint))
        except OSError as e:
            staged.discard()
            raise RunFailure(f"{out}: cannot write the run's files: {e.strerror or e}; nothing of this run was "
                             f"written, and what the folder held is as it was")
        except BaseException:  # Ctrl-C, SIGTERM: the folder as it was
            staged.discard()
            raise
        staged.commit(stale)
        if painter:
            error = painter.wait()
        else:
            for name, args in jobs:
                getattr(fig, name)(*args)
            error = None
        for final in drawn:
            if _hidden(final).exists():
                os.replace(_hidden(final), final)
        return error

    def figures(self, series: Any, resolved: Any, plots: str) -> list:
        """[(plots function, args)] for the figures ``plots`` asks for (summary, all): the
        registered analyses' (analysis.py), drawn from the scenario's signal roles."""
        roles = resolved.metrics

        def signal(role: str) -> np.ndarray | None:
            if role not in roles:
                return None
            return np.column_stack([series.column(f"{c}.{v}") for c, v in roles[role]])
        return analysis.figures(series.time[:series.rows], signal, resolved.name, plots, self.path / "plots")

    def read(self) -> RunData:
        t, columns = read_csv(self.path / "results.csv")
        metrics = json.loads((self.path / "metrics.json").read_text())
        scenario = yaml.safe_load((self.path / "scenario.resolved.yaml").read_text())
        return RunData(self.path, t, columns, metrics, scenario)


def _hidden(path: Path) -> Path:
    return path.with_name(f".{path.stem}.partial{path.suffix}")  # the suffix tells matplotlib the format


def sha256(path: Path | str) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def resolved_yaml(resolved: Any, wall_time: float, from_checkpoint: Path | None = None) -> str:
    """The scenario after extends and --set, with provenance (and the checkpoint the run
    went on from)."""
    data = dict(resolved.data)
    versions = {"python": platform.python_version(), "fmpy": fmpy.__version__, "numpy": np.__version__}
    data["provenance"] = {
        "scenario_file": resolved.file,
        "fmus": {c.name: {"path": str(c.fmu), "sha256": sha256(c.fmu), "guid": c.model_description.guid,
                          "generation_tool": c.model_description.generationTool,
                          **({"compiled_here": str(c.compiled)} if c.compiled else {})}
                 for c in resolved.components.values()},
        "versions": versions,
        "seed": resolved.seed,
        "wall_time_s": wall_time,
        "platform": platform.platform(),
        "command": " ".join(sys.argv),
    }
    if from_checkpoint is not None:
        data["provenance"]["from_checkpoint"] = {"path": str(from_checkpoint), "sha256": sha256(from_checkpoint)}
    return yaml.safe_dump(data, sort_keys=False)
