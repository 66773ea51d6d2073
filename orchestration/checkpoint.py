"""Checkpoints of a run: ``--checkpoint-at T`` saves, at communication point T, all that
the run needs to go on from there; ``--from-checkpoint FILE`` goes on from it, and the run
continued equals the uninterrupted one bit for bit (docs/scenarios.md).

A checkpoint holds every FMU's serialized state (FMI 2.0.4 section 2.1.8, FMI 3.0 section
2.2.6), the tick it was taken at, the master's buffers (each component's ports and row: what
the next macro step reads), the rows recorded before T, and what it belongs to: the scenario
as resolved, but for its stop time, its pacing and the input values after T, with each
FMU file's digest (identity()): runs that differ only after T share a checkpoint at T.

    saver = Saver({tick: path}, structure, series)   # an observer of the run
    start = read(path, structure)          # refused unless it belongs to this scenario
    k = start.restore(execution, series)   # after initialize(); then execution.run(start=k)

The file: MAGIC, a JSON line (the header: tick, identity, the blobs' layout), the blobs.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from .errors import BadInput, RunFailure
from .runfolder import sha256
from .structure import SystemStructure

MAGIC = b"tdc-cosim checkpoint, format 1\n"


def tick_at(structure: SystemStructure, t: float) -> int:
    """The tick of communication point ``t``, which must be one of the run, after its start."""
    k = round((t - structure.start_time) / structure.step) if math.isfinite(t) else -1
    if not 0 < k <= structure.n_steps or \
            abs(structure.time(k) - t) > 1e-9 * max(1.0, abs(t)):
        raise BadInput(f"--checkpoint-at {t:g}: expected a communication point after the start and up to the stop "
                       f"time (steps of {structure.step:g} s from {structure.start_time:g} s to "
                       f"{structure.stop_time:g} s)")
    return k


def file_name(structure: SystemStructure, k: int) -> str:
    return f"checkpoint-{structure.time(k):.12g}.bin"


def unsavable(structure: SystemStructure) -> list[str]:
    """The components whose state a checkpoint cannot hold, each with why."""
    why = []
    for c in structure.components.values():
        element = c.interface_element
        if c.interface != "co-simulation":
            why.append(f"{c.name} (model exchange: its solver's state is the master's, not the FMU's)")
        elif c.runs_in != "master" or c.way == "wine":
            why.append(f"{c.name} (runs in a process of its own, whose proxy does not carry FMU state)")
        elif c.model_description.fmiVersion == "1.0":
            why.append(f"{c.name} (FMI 1.0 has no FMU state)")
        elif not (element.canGetAndSetFMUstate and element.canSerializeFMUstate):
            why.append(f"{c.name} (its FMU declares canGetAndSetFMUstate or canSerializeFMUstate false)")
    return why


def check_savable(structure: SystemStructure, option: str) -> None:
    why = unsavable(structure)
    if why:
        raise BadInput(f"{option}: a checkpoint needs every FMU's serialized state, and these cannot give it: "
                       f"{'; '.join(why)}")


def _plain(value: Any) -> Any:
    """A value as JSON keeps it exactly (floats by repr; numpy scalars as Python's)."""
    return value.item() if isinstance(value, np.generic) else value


def identity(structure: SystemStructure, tick: int) -> dict:
    """What a checkpoint at ``tick`` belongs to: everything that decides the run's rows up to
    it, which the stop time, the pacing and the input values from the tick on do not."""
    comps = {}
    for c in structure.components.values():
        table = None
        if c.input_table is not None:  # the rows the steps before the tick used
            names, rows = c.input_table
            used = np.ascontiguousarray(np.asarray(rows, float)[:tick])
            table = [list(names), hashlib.sha256(used.tobytes()).hexdigest()]
        comps[c.name] = {"fmu_sha256": sha256(c.fmu), "interface": c.interface, "step_multiple": c.step_multiple,
                         "sampled": c.sampled, "values": {k: _plain(v) for k, v in c.values.items()},
                         "input_table": table}
    return {"start_time": structure.start_time, "step": structure.step, "algorithm": structure.algorithm,
            "order": structure.order, "components": comps,
            "connections": [[x.src, x.src_var, x.dst, x.dst_var, x.factor, x.offset] for x in structure.connections],
            "record": [list(r) for r in structure.record]}


def _differences(theirs: dict, ours: dict) -> str:
    """What differs between a checkpoint's identity and this scenario's, in words."""
    values = []
    for name in sorted(set(theirs["components"]) & set(ours["components"])):
        a, b = theirs["components"][name]["values"], ours["components"][name]["values"]
        values += [f"{name}.{v} = {b.get(v, 'unset')!r} here, {a.get(v, 'unset')!r} in the checkpoint"
                   for v in sorted(set(a) | set(b)) if a.get(v) != b.get(v)]
    if values:
        return (f"values differ: {'; '.join(values[:4])}{' ...' if len(values) > 4 else ''} (the FMU state a "
                f"checkpoint restores holds the values it was taken with and would override these: a --set of a "
                f"parameter or start value cannot apply to a run from a checkpoint)")
    parts = [what for what, key in (("the start time", "start_time"), ("the step", "step"),
                                    ("the algorithm", "algorithm"), ("the order", "order"),
                                    ("the connections", "connections"), ("the recorded signals", "record"))
             if theirs[key] != ours[key]]
    if set(theirs["components"]) != set(ours["components"]):
        parts.append("the components")
    else:
        parts += [f"component {n}'s {k.replace('_', ' ')}" for n in sorted(ours["components"])
                  for k in ("fmu_sha256", "interface", "step_multiple", "sampled", "input_table")
                  if theirs["components"][n][k] != ours["components"][n][k]]
    return "it is of another scenario: " + ", ".join(parts or ["its description"]) + " differ"


class Checkpoint:
    """A checkpoint read back: ``tick``, ``states`` {component: bytes}, ``buffers``
    {component: [arrays]} (Execution.buffers' layout), ``time`` and ``data``: the rows
    recorded before the tick."""

    def __init__(self, tick: int, states: dict, buffers: dict, time: np.ndarray, data: np.ndarray,
                 loops: list | None = None, path: Path | None = None):
        self.tick, self.states, self.buffers, self.time, self.data, self.path = tick, states, buffers, time, data, path
        self.loops = loops or []  # each algebraic loop's iterations and largest residual so far

    def restore(self, execution: Any, series: Any) -> int:
        """Into an initialized execution: every FMU's state, the master's buffers, the rows
        recorded; the tick to run from."""
        for name, state in self.states.items():
            execution.components[name].slave.restore_state(state)
        for name, arrays in execution.buffers().items():
            saved = self.buffers[name]
            if len(saved) != len(arrays) or any(a.shape != s.shape for a, s in zip(arrays, saved)):
                raise RunFailure(f"{self.path}: the buffers of component '{name}' do not fit this run's")
            for a, s in zip(arrays, saved):
                a[...] = s
        series.time[:self.tick], series.data[:self.tick] = self.time, self.data
        series.rows = self.tick
        for loop, figures in zip(getattr(execution.algorithm, "loops", []), self.loops):
            loop.iterations, loop.residual_max = list(figures["iterations"]), figures["residual_max"]
        return self.tick


def take(execution: Any, series: Any, tick: int) -> Checkpoint:
    """The execution between macro steps, at ``tick``."""
    states = {name: c.slave.save_state() for name, c in execution.components.items()}
    buffers = {name: [a.copy() for a in arrays] for name, arrays in execution.buffers().items()}
    loops = [{"iterations": list(loop.iterations), "residual_max": loop.residual_max}
             for loop in getattr(execution.algorithm, "loops", [])]
    return Checkpoint(tick, states, buffers, series.time[:tick].copy(), series.data[:tick].copy(), loops)


def write(path: Path, point: Checkpoint, ident: dict) -> None:
    """The file, under a temporary name renamed into place: there or not, never half."""
    blobs: list[bytes] = []
    layout: dict = {"states": {}, "buffers": {}}

    def blob(data: bytes) -> int:
        blobs.append(data)
        return len(data)

    for name, state in point.states.items():
        layout["states"][name] = blob(state)
    for name, arrays in point.buffers.items():
        layout["buffers"][name] = [["text", a.tolist()] if a.dtype == object else
                                   [a.dtype.str, list(a.shape), blob(a.tobytes())] for a in arrays]
    layout["series"] = [list(point.data.shape), blob(point.time.astype("<f8").tobytes()),
                        blob(point.data.astype("<f8").tobytes())]
    header = {"tick": point.tick, "identity": ident, "layout": layout, "loops": point.loops}
    tmp = path.with_name(f".{path.name}.partial")
    try:
        with open(tmp, "wb") as f:
            f.write(MAGIC + json.dumps(header, separators=(",", ":")).encode() + b"\n")
            f.writelines(blobs)
        os.replace(tmp, path)
    except OSError as e:
        tmp.unlink(missing_ok=True)
        raise RunFailure(f"{path}: cannot write the checkpoint: {e.strerror or e}") from None


def read(path: Path | str, structure: SystemStructure) -> Checkpoint:
    """A checkpoint of this scenario (else BadInput, one line: what differs), whose tick is
    before this run's stop time."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as e:
        raise BadInput(f"--from-checkpoint {path}: cannot read it: {e.strerror or e}") from None
    if not data.startswith(MAGIC):
        raise BadInput(f"--from-checkpoint {path}: not a checkpoint of this tool, format 1")
    end = data.find(b"\n", len(MAGIC))
    try:
        header = json.loads(data[len(MAGIC):end])
        at = end + 1

        def blob(n: int) -> bytes:
            nonlocal at
            if at + n > len(data):
                raise ValueError("cut short")
            at += n
            return data[at - n:at]

        layout = header["layout"]
        states = {name: blob(n) for name, n in layout["states"].items()}
        buffers = {name: [np.array(a[1], dtype=object) if a[0] == "text" else
                          np.frombuffer(blob(a[2]), dtype=a[0]).reshape(a[1]) for a in arrays]
                   for name, arrays in layout["buffers"].items()}
        shape = tuple(layout["series"][0])
        time = np.frombuffer(blob(layout["series"][1]), "<f8")
        rows = np.frombuffer(blob(layout["series"][2]), "<f8").reshape(shape)
        tick = int(header["tick"])
        loops = list(header.get("loops", []))
    except (ValueError, KeyError, TypeError, IndexError) as e:
        raise BadInput(f"--from-checkpoint {path}: a damaged checkpoint ({e})") from None
    if tick >= structure.n_steps:
        raise BadInput(f"--from-checkpoint {path}: taken at {structure.time(tick):g} s, not before this run's stop "
                       f"time {structure.stop_time:g} s")
    ours = identity(structure, tick)
    if header["identity"] != json.loads(json.dumps(ours)):
        raise BadInput(f"--from-checkpoint {path}: {_differences(header['identity'], ours)}")
    return Checkpoint(tick, states, buffers, time, rows, loops, path)


class Saver:
    """An observer (after the TimeSeries it saves) writing a checkpoint once macro step
    k - 1 has brought the run to each tick k of ``at`` ({tick: path}). ``written``: the files."""

    def __init__(self, at: dict[int, Path], structure: SystemStructure, series: Any):
        self.at, self.structure, self.series = at, structure, series
        self.written: list[Path] = []

    def started(self, execution: Any) -> None:
        self.execution = execution

    def step_complete(self, k: int, t: float) -> None:
        path = self.at.get(k + 1)
        if path is not None and not self.execution.stops and path not in self.written:
            write(path, take(self.execution, self.series, k + 1), identity(self.structure, k + 1))
            self.written.append(path)

