"""Run a resolved scenario: slaves loaded, execution built, stepped, results written.

    result = run(resolved, out_dir)     # -> RunResult (error is None on success)
    series, error = simulate(resolved)  # the same without writing anything
    series, error, stopped = step_through(resolved, loader=fmi.Reuse().load)  # and why it ended early
"""
from __future__ import annotations

import math
import signal
import threading
import time
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any, Callable, Sequence

from . import checkpoint, fmi, remote
from . import core as stepcore
from .algorithm import ALGORITHMS
from .analysis import compute
from .errors import BadInput
from .execution import Execution
from .loops import LoopError
from .observer import TimeSeries
from .plots import Painter
from .realtime import Pacer, chained
from .remote import wine
from .runfolder import RunFolder
from .structure import SystemStructure

CORES = ("auto", "c", "python")  # the step loops a run may ask for (step_through's ``core``)


def check_core(core: str) -> None:
    """An API caller's ``core`` that is none of CORES: one line, before anything runs."""
    if core not in CORES:
        raise BadInput(f"core = {core!r}: expected one of {', '.join(CORES)}")


@dataclass
class RunResult:
    series: TimeSeries
    metrics: dict
    out_dir: Path
    error: str | None = None
    wall_time: float = 0.0
    figures_error: str | None = None  # why the figures asked for are missing
    stopped: str | None = None        # which FMU asked to end the run, or which signal, and when
    interrupted: str | None = None    # the signal that ended the run early (SIGINT, SIGTERM), if one did
    checkpoints: list[Path] | None = None  # the checkpoints written (--checkpoint-at)
    from_checkpoint: Path | None = None    # the checkpoint the run went on from (--from-checkpoint)


def hosts_for(hosts: dict | None = None) -> dict:
    """Where components that do not run in the master run (orchestration/remote): by
    ``runs_in``, a sandbox (bwrap, refused where it cannot be made) or a plain process."""
    return {"sandbox": remote.Host(namespaces="bwrap"), "process": remote.Host(namespaces="none"), **(hosts or {})}


def build_execution(structure: SystemStructure, on_log: Callable | None = None, loader: Callable | None = None,
                    hosts: dict | None = None) -> Execution:
    """``loader``: fmi.load's signature, for the components that run in the master's process
    (fmi.Reuse().load keeps the FMUs loaded between runs); ``hosts``: remote.Host by
    ``runs_in`` for the others (hosts_for)."""
    loaders: dict = {("master", False): loader or fmi.load}
    algorithm = ALGORITHMS[structure.algorithm](structure.order, structure.loops, structure.loop_settings)
    ex = Execution(structure.start_time, structure.step, structure.n_steps, algorithm)
    try:
        for c in structure.components.values():
            # a Windows binary cannot load here: its own process, under wine, wherever it was to run
            key = ("process" if c.runs_in == "master" and c.way == "wine" else c.runs_in, c.way == "wine")
            if key not in loaders:
                hosts = hosts_for(hosts)
                loaders[key] = (wine.loader if key[1] else remote.loader)(hosts[key[0]])
            slave = loaders[key](c.runnable, c.name, on_log, c.interface, c.solver, c.shapes, c.model_description)
            ex.add_component(c.name, slave, c.step_multiple, c.sampled, bool(c.feedthrough), c.values)
    except Exception:
        ex.close()
        raise
    for conn in structure.connections:
        ex.connect(conn.src, conn.src_var, conn.dst, conn.dst_var, conn.factor, conn.offset)
    for c in structure.components.values():
        if c.input_table is not None:
            ex.components[c.name].take_inputs_from(*c.input_table)
    for cname, var in structure.record:  # observed outputs join the components' read buffers
        comp = ex.components[cname]
        if var not in comp.input_names:
            comp.need_output(var)
    return ex


def simulate(resolved: SystemStructure, progress: Callable | None = None, on_log: Callable | None = None,
             loader: Callable | None = None, hosts: dict | None = None) -> tuple[TimeSeries, str | None]:
    """(series, error message or None): on an FMU failure, what was recorded until then."""
    series, error, _ = step_through(resolved, progress, on_log, loader=loader, hosts=hosts)
    return series, error


class Interrupt:
    """While a run steps, SIGINT (Ctrl-C) and SIGTERM end it at the end of the macro step
    instead of raising inside an FMU's code (where pythonfmu would turn it into fmi2Fatal).
    A second signal acts as usual. ``signal`` names the first one, or is None."""

    def __init__(self) -> None:
        self.signal: str | None = None
        self.stops: list | None = None
        self._old: dict = {}

    def __enter__(self) -> Interrupt:
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._old[sig] = signal.signal(sig, self._caught)
        return self

    def _caught(self, signum: int, frame: Any) -> None:
        self.signal = signal.Signals(signum).name
        signal.signal(signum, self._old.get(signum, signal.SIG_DFL))
        if self.stops is not None:
            self.stops.append((None, None))

    def __exit__(self, *exc: Any) -> None:
        for sig, old in self._old.items():
            signal.signal(sig, old)


def step_through(resolved: SystemStructure, progress: Callable | None = None, on_log: Callable | None = None,
                 interrupt: Interrupt | None = None, loader: Callable | None = None,
                 hosts: dict | None = None, pacer: Pacer | None = None, saver: checkpoint.Saver | None = None,
                 start: checkpoint.Checkpoint | None = None, report: dict | None = None,
                 until: int | None = None, core: str = "auto") -> tuple[TimeSeries, str | None, str | None]:
    """(series, error or None, why the run stopped early or None). A scenario with
    ``real_time`` is paced (by ``pacer``, if given, to read its figures after); ``saver``
    writes checkpoints (checkpoint.Saver, its series this run's); ``start``: the checkpoint
    to go on from; ``report``, if given, gets the algebraic loops' figures (``loops``);
    ``until``: the tick to stop at (a campaign's shared prefix), else the stop time;
    ``core``: auto (the compiled step core where it can step the run, else Python), c (the
    core or BadInput saying why not) or python; ``report["core"]`` says which ran and why."""
    check_core(core)
    if saver or start:
        checkpoint.check_savable(resolved, "--checkpoint-at" if saver else "--from-checkpoint")
    ex = build_execution(resolved, on_log, loader, hosts)
    series = saver.series if saver else TimeSeries(resolved.record)
    ex.add_observer(series)
    if saver:
        ex.add_observer(saver)
    if resolved.real_time is not None:
        pacer = pacer or Pacer(resolved.real_time)
        ex.add_observer(pacer)
        progress = chained(pacer, progress)
    if interrupt:
        interrupt.stops = ex.stops
    error = stopped = None
    try:
        ex.initialize()
        first = start.restore(ex, series) if start else 0
        why = "asked for (--core python)" if core == "python" else stepcore.unsuited(ex)
        if core == "c" and why:
            raise BadInput(f"--core c: this run cannot step in the compiled core: {why}")
        if report is not None:
            report["core"] = {"path": "python", "why": why} if why else {"path": "c"}
        last = (ex.run if why else partial(stepcore.run, ex))(progress, first, until)
        signal_after_the_end = ex.stops and ex.stops[0][0] is None and last == (until or ex.n_steps)
        if ex.stops and not signal_after_the_end:  # a signal once every step is done ends nothing
            name, when = ex.stops[0]
            stopped = (f"interrupted by {interrupt.signal if interrupt else 'a signal'}" if name is None else
                       f"component '{name}' asked to end the simulation"
                       + (f" (last successful time {when:g} s)" if when is not None else ""))
            stopped += f"; the run ends at t = {ex.time(last):g} s"
    except fmi.FMIError as e:
        error = str(e) + _non_finite_outputs(ex)
    except LoopError as e:
        error = str(e)
    finally:
        if report is not None and hasattr(ex.algorithm, "loops"):  # attached: the run began
            report["loops"] = ex.algorithm.report()
        closing = ex.close()
    if closing and error is None:  # the first error is the one to report
        error = str(closing[0])
    return series, error, stopped


def _non_finite_outputs(ex: Execution) -> str:
    """What the other components last output that is NaN or inf: often the cause of a failure."""
    bad = []
    for c in ex.components.values():
        for port in (c.outputs.ports if hasattr(c, "outputs") else []):
            if port.values.dtype.kind == "f":
                bad += [f"{c.name}.{n}" for n, v in zip(port.names, port.values) if not math.isfinite(v)]
    return f"; NaN or inf in the outputs {', '.join(bad[:6])}{' ...' if len(bad) > 6 else ''}" if bad else ""


def run(resolved: SystemStructure, out_dir: Path | str, mat: bool = False, plots: str = "summary",
        progress: Callable | None = None, on_log: Callable | None = None, keep_interrupted: bool = True,
        loader: Callable | None = None, hosts: dict | None = None, checkpoint_at: Sequence[float] = (),
        from_checkpoint: Path | str | None = None, core: str = "auto") -> RunResult:
    """Run and write the run folder. An interrupted run (Ctrl-C, SIGTERM) is written, marked
    ``interrupted`` in metrics.json, only if ``keep_interrupted`` (the user named the folder);
    else the folder, and any complete earlier result in it, is left as it was. A checkpoint
    is written into the folder at each time of ``checkpoint_at``; the run goes on from
    ``from_checkpoint`` if given (checkpoint.py)."""
    saver = start = None
    if checkpoint_at:  # a bad time refused before anything runs
        ticks = {checkpoint.tick_at(resolved, t) for t in checkpoint_at}
        saver = checkpoint.Saver({k: Path(out_dir) / checkpoint.file_name(resolved, k) for k in ticks}, resolved,
                                 TimeSeries(resolved.record))
    if from_checkpoint is not None:
        start = checkpoint.read(from_checkpoint, resolved)
    folder = RunFolder(out_dir).lock()
    painter = Painter() if plots != "none" else None  # matplotlib loads while the run steps
    try:
        t0 = time.perf_counter()
        pacer = Pacer(resolved.real_time) if resolved.real_time is not None else None
        report: dict = {}
        with Interrupt() as interrupt:
            series, error, stopped = step_through(resolved, progress, on_log, interrupt, loader, hosts, pacer,
                                                  saver, start, report, core=core)
        wall = time.perf_counter() - t0
        began = resolved.time(start.tick) if start else resolved.start_time  # what this run stepped
        simulated = series.time[series.rows - 1] - began if series.rows else 0.0
        metrics = compute(series, resolved.metrics, wall, simulated, series.rows - 1 if series.rows else 0)
        if pacer:
            metrics["real_time"] = pacer.metrics()
        if report.get("loops"):
            metrics["loops"] = report["loops"]
        if "core" in report:
            metrics["core"] = report["core"]
        if error:
            metrics["error"] = error
        early = interrupt.signal if stopped else None  # a signal that came once the run was done ended nothing
        if stopped:
            metrics["interrupted" if early else "stopped"] = stopped
        result = RunResult(series, metrics, Path(out_dir), error, wall, stopped=stopped, interrupted=early,
                           checkpoints=saver.written if saver else None,
                           from_checkpoint=Path(from_checkpoint) if from_checkpoint is not None else None)
        if (error and not series.rows) or (early and not keep_interrupted):
            return result  # nothing, or nothing asked for, to write: an earlier result stays intact
        result.figures_error = folder.write(result, resolved, mat=mat, plots=plots, painter=painter)
        painter = None  # done with
        return result
    finally:
        if painter:
            painter.cancel()
        folder.unlock()
