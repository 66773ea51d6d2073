"""The compiled step core: the macro steps of an execution without algebraic loops in C
(stepcore.c), under Gauss-Seidel or Jacobi, with step multiples, feedthrough components and
input tables (input files, ``changes``), the same calls in the same order as the Python
step loop, so the same bits.

    why = unsuited(execution)          # None, or why this execution steps in Python
    last = run(execution, progress, start, end)   # as Execution.run

Python keeps all that is not a macro step: the scenario, loading and instantiating the
FMUs, initialization, the end of the run, observers other than the recording, and every
failed call (the core hands a call that did not return OK or warning back, with its
status, and FMI's rules for it are applied here). The core is compiled at first use with
the host's C compiler, cached by the source's digest, and loaded with ctypes (already the
master's way to call FMUs). It holds no global state: each execution builds its own plan.
"""
from __future__ import annotations

import ctypes
import hashlib
import os
import subprocess
import tempfile
from ctypes import POINTER, Structure, c_double, c_int, c_long, c_size_t, c_void_p
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ..fmi import BaseSlave
from ..fmi.binaries import cache_folder, compiler
from ..fmi.me import ModelExchange
from ..observer import TimeSeries

SOURCE = Path(__file__).with_name("stepcore.c")
FLAGS = ["-std=c99", "-O2", "-ffp-contract=off", "-fPIC", "-shared", "-Wall", "-Wextra", "-Werror"]
BLOCK = 256  # macro steps per call: Python sees progress, Ctrl-C and stop requests between blocks


# how the core reads a buffer: its numpy dtype as stepcore.c's T_* codes
TYPES = {np.dtype(t): code for code, t in enumerate(
    ("float64", "float32", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64", "bool"))}


class _Port(Structure):
    _fields_ = [("get", c_void_p), ("set", c_void_p), ("vr", c_void_p), ("nvr", c_size_t),
                ("values", c_void_p), ("type", c_int), ("n", c_size_t), ("at", c_size_t)]


class _Link(Structure):
    _fields_ = [("src", c_void_p), ("dst", c_void_p), ("st", c_int), ("dt", c_int), ("si", c_void_p),
                ("di", c_void_p), ("f", c_void_p), ("o", c_void_p), ("n", c_size_t)]


class _TableLink(Structure):
    _fields_ = [("dst", c_void_p), ("dt", c_int), ("di", c_void_p), ("col", c_void_p), ("n", c_size_t)]


class _Component(Structure):
    _fields_ = [("instance", c_void_p), ("do_step", c_void_p), ("multiple", c_long), ("fmi3", c_int),
                ("sampled", c_int), ("feedthrough", c_int), ("row_is_buffer", c_int), ("outputs", POINTER(_Port)),
                ("inputs", POINTER(_Port)),
                ("n_outputs", c_size_t), ("n_inputs", c_size_t), ("links", POINTER(_Link)),
                ("n_links", c_size_t), ("table", c_void_p), ("table_columns", c_size_t),
                ("table_links", POINTER(_TableLink)), ("n_table_links", c_size_t), ("row", c_void_p)]


class _Record(Structure):
    _fields_ = [("src", c_void_p), ("type", c_int), ("idx", c_void_p), ("col", c_void_p), ("n", c_size_t)]


class _Plan(Structure):
    _fields_ = [("start", c_double), ("step", c_double), ("first", POINTER(_Component)), ("n_first", c_size_t),
                ("then", POINTER(POINTER(_Component))), ("n_then", c_size_t), ("record", POINTER(_Record)),
                ("n_record", c_size_t), ("time", c_void_p), ("data", c_void_p), ("n_columns", c_size_t),
                ("failed_component", c_long), ("failed_call", c_int), ("failed_status", c_int),
                ("terminate", c_int), ("last_time", c_double)]


class CoreUnavailable(Exception):
    """No C compiler, or the core did not compile: the Python path runs (and says why)."""


@lru_cache(maxsize=None)
def library() -> Any:
    """The compiled core, built once per source, compiler and flags (cached under build/);
    TDC_COSIM_CORE_CFLAGS adds flags (the tests' sanitizers)."""
    cc = compiler()
    if cc is None:
        raise CoreUnavailable("no C compiler here (gcc, or $CC)")
    flags = FLAGS + os.environ.get("TDC_COSIM_CORE_CFLAGS", "").split()
    source = SOURCE.read_bytes()
    key = hashlib.sha256(source + " ".join([cc, *flags]).encode()).hexdigest()[:20]
    name = f"stepcore-{key}.so"
    for folder in (cache_folder() / "stepcore", Path(tempfile.gettempdir()) / "tdc-cosim-stepcore"):
        target = folder / name  # the project's build folder, or a temporary one where that is read-only
        if target.is_file():
            break
        try:
            folder.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=folder, suffix=".so")
        except OSError:
            continue
        os.close(fd)
        r = subprocess.run([cc, *flags, "-o", tmp, str(SOURCE)], capture_output=True, text=True)
        if r.returncode:
            os.unlink(tmp)
            raise CoreUnavailable(f"the step core did not compile: {(r.stderr or r.stdout).strip()[:300]}")
        os.replace(tmp, target)  # whole or not at all, when two processes build it at once
        break
    else:
        raise CoreUnavailable("no folder to build the step core in (the build folder and the temporary one are "
                              "read-only)")
    lib = ctypes.CDLL(str(target))
    lib.core_run.restype = c_long
    lib.core_run.argtypes = [POINTER(_Plan), c_long, c_long]
    return lib


def unsuited(ex: Any) -> str | None:
    """Why ``ex`` cannot step in the core (None: it can): what the core does not do."""
    alg = ex.algorithm
    if alg.name == "gauss-seidel":
        if alg.plain is None:
            alg.plain = alg._plain_plan()
        if not alg.plain:
            return "an algebraic loop"
    elif alg.name != "jacobi":
        return f"the {alg.name} algorithm"
    for c in ex.components.values():
        if not isinstance(c.slave, BaseSlave) or isinstance(c.slave, ModelExchange):
            return f"component '{c.name}' (a remote slave or model exchange)"
        if any(p.kind.text or p.values.dtype not in TYPES for p in (*c.outputs.ports, *c.inputs.ports)):
            return f"component '{c.name}' exchanges strings, binaries or FMI 1.0 Booleans"
    if any(not isinstance(o, TimeSeries) for o in ex.observers):
        return "an observer of every macro step (real time, checkpoints)"
    try:
        library()
    except CoreUnavailable as e:
        return str(e)
    return None


def _address(a: np.ndarray) -> int:
    return a.ctypes.data


def _indices(ix: Any, n: int | None = None) -> np.ndarray:
    """A slice or an index array as a C long array."""
    if isinstance(ix, slice):
        ix = np.arange(ix.start or 0, ix.stop if ix.stop is not None else n)
    return np.ascontiguousarray(ix, dtype=np.int_)


class _Core:
    """One execution's plan: the C structures and every array they point into (kept alive)."""

    def __init__(self, ex: Any, series: TimeSeries):
        self.ex, self.series, self.keep = ex, series, []
        alg = ex.algorithm
        order = alg.order
        jacobi = alg.name == "jacobi"  # all take their inputs, then all step (none stepped in the first pass)
        after = order if jacobi else alg.after
        comps = (_Component * len(order))()
        for i, c in enumerate(order):  # under Jacobi none steps or reads in the first pass
            comps[i] = self._component(c, sampled=c.sampled and not jacobi, feedthrough=c.feedthrough and not jacobi)
        index = {c.name: i for i, c in enumerate(order)}
        then = (POINTER(_Component) * max(1, len(after)))()
        for j, c in enumerate(after):
            then[j] = ctypes.pointer(comps[index[c.name]])
        records = (_Record * max(1, len(series._plan)))()
        for j, (array, idx, cols) in enumerate(series._plan):
            idx, cols = self._keep(_indices(idx, len(array))), self._keep(_indices(cols, len(series.signals)))
            records[j] = _Record(_address(array), TYPES[array.dtype], _address(idx), _address(cols), len(idx))
        self.plan = _Plan(ex.start_time, ex.step, comps, len(order), then, len(after), records,
                          len(series._plan), _address(series.time), _address(series.data), len(series.signals))
        self.keep += [comps, then, records]

    def _keep(self, a: Any) -> Any:
        self.keep.append(a)
        return a

    def _ports(self, ports: Any) -> Any:
        """Numeric ports only: each one's place in the row follows the one before (Ports.numeric)."""
        out = (_Port * max(1, len(ports.ports)))()
        at = 0
        for i, p in enumerate(ports.ports):
            out[i] = _Port(ctypes.cast(p._get, c_void_p).value, ctypes.cast(p._set, c_void_p).value,
                           ctypes.cast(p._vr, c_void_p).value, p.nvr, _address(p.values), TYPES[p.values.dtype], p.n,
                           at)
            at += p.n
        return self._keep(out)

    def _component(self, c: Any, sampled: bool, feedthrough: bool) -> _Component:
        s = c.slave
        links = (_Link * max(1, len(c.links)))()
        for i, (src, si, dst, di, transform) in enumerate(c.links):
            si, di = self._keep(_indices(si, len(src))), self._keep(_indices(di, len(dst)))
            f = o = None
            if transform is not None:
                f, o = (self._keep(np.ascontiguousarray(x, dtype=float)) for x in transform)
            links[i] = _Link(_address(src), _address(dst), TYPES[src.dtype], TYPES[dst.dtype], _address(si),
                             _address(di),
                             _address(f) if f is not None else None, _address(o) if o is not None else None,
                             len(si))
        self._keep(links)
        table, columns, tables = None, 0, (_TableLink * max(1, len(c.table_links)))()
        if c.table_links:
            table = self._keep(np.ascontiguousarray(c.table[0], dtype=float))
            columns = table.shape[1]
            for i, (values, di, cols) in enumerate(c.table_links):
                di, cols = self._keep(_indices(di)), self._keep(_indices(cols))
                tables[i] = _TableLink(_address(values), TYPES[values.dtype], _address(di), _address(cols), len(di))
        self._keep(tables)
        fmi3 = s.version == "3.0"
        step = s.fmu.dll.fmi3DoStep if fmi3 else s._do_step
        return _Component(s.fmu.component, ctypes.cast(step, c_void_p).value, c.step_multiple, int(fmi3),
                          int(sampled), int(feedthrough), int(c.row_is_buffer), self._ports(c.outputs),
                          self._ports(c.inputs),
                          len(c.outputs.ports), len(c.inputs.ports), links, len(c.links),
                          _address(table) if table is not None else None, columns, tables, len(c.table_links),
                          _address(c.row))


def run(ex: Any, progress: Callable[[int], None] | None = None, start: int = 0, end: int | None = None) -> int:
    """Execution.run's loop in the core: blocks of macro steps, recorded by the core into the
    execution's TimeSeries, the rest of Execution.run here. Returns the last tick."""
    series = next(o for o in ex.observers if isinstance(o, TimeSeries))
    core, lib = _Core(ex, series), library()
    last = ex.n_steps if end is None else end
    k = start
    while k < last:
        upto = min(k + BLOCK, last)
        logged = {c.name: c.slave.errors_logged for c in ex.components.values()}
        done = lib.core_run(ctypes.byref(core.plan), k, upto)
        if done < 0:  # macro step -done - 1 ended at a call that did not return OK
            k = -done - 1
            _times(ex, k)
            series.rows = k
            _failed(core, k, logged)  # raises, or the FMU asked to stop: the step finished here
            for c in ex.components.values():  # as Execution.run: between its steps a component holds its outputs
                if not c.due(k):
                    c.to_row()
            series.step_complete(k, ex.time(k))
            if progress:
                progress(k + 1)
            last = k + 1
            break
        series.rows = k = upto
        _times(ex, k - 1)
        if progress:
            progress(k)
        if ex.stops:  # a signal (Interrupt) during the block
            last = k
            break
    ex.algorithm.finish(last)
    for c in ex.components.values():
        c.to_row()
    for o in ex.observers:
        o.step_complete(last, ex.time(last))
    return last


def _times(ex: Any, k: int) -> None:
    """Each slave's time as its do_step would have left it after macro step k: the start of
    its last step."""
    for c in ex.components.values():
        c.slave.time = ex.time(k - k % c.step_multiple)


def _failed(core: _Core, k: int, logged: dict) -> None:
    """What the Python step loop does with the call that failed in macro step k: raise, or
    (a doStep that asks to stop, FMI 2.0 fmi2Terminated, FMI 3.0 terminateSimulation) note
    the stop and do the rest of the step. The fmi2Terminated rule compares the errors
    logged since the start of the core's block, not of the step."""
    p, ex = core.plan, core.ex
    c = ex.algorithm.order[p.failed_component]
    s, t = c.slave, ex.time(k)
    if p.failed_call != 3:
        kind = (c.outputs if p.failed_call == 1 else c.inputs).ports[0].kind
        s.check(kind.get if p.failed_call == 1 else kind.set, p.failed_status, t)
    if s.version == "3.0":
        if p.terminate in (1, 3):
            s.stop_time = p.last_time if p.terminate == 3 else t + c.step_multiple * ex.step
        elif p.terminate == 2:
            s.log.append((3, f"fmi3DoStep returned early at t = {p.last_time:g} s, which the master did not allow"))
            s.check("fmi3DoStep", 3, t)
        else:
            s.check("fmi3DoStep", p.failed_status, t)
    elif not (p.failed_status == 2 and s.errors_logged == logged[c.name] and s._asks_to_stop()):
        s.check("fmiDoStep" if s.version == "1.0" else "fmi2DoStep", p.failed_status, t)
    c.stops.append((c.name, s.stop_time))
    ex.algorithm.resume(k, c)  # the rest of the step, as the Python loop does it
