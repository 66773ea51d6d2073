"""Thin slave wrappers over fmpy, one per FMI version, with one interface:

    slave = load(path, name)            # FMI 1.0, 2.0 or 3.0 co-simulation
    slave.instantiate(); slave.enter_initialization(start, stop)
    slave.set_values({"Kp[1]": 2.0, ...}); slave.exit_initialization()
    ports = slave.ports(["eta[1]", "mode", ...])   # preallocated buffers, one FMI call per type
    ports.read(); ports.where["eta[1]"] -> (port, i): port.values[i]  /  port.values[:] = ...; ports.write()
    slave.do_step(t, H)    # STOP when the FMU asks to end the simulation (slave.stop_time: when)
    slave.close()           # terminate and free as the instance's state allows

A failed call raises ``FMIError`` naming the component, its FMU file, the time and
the lines the FMU logged. The wrappers know nothing about scenarios or vehicles.
"""
from __future__ import annotations

import atexit
import collections
import ctypes
import os
import shutil
import signal
import sys
import tempfile
import threading
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable, NoReturn

import fmpy
import numpy as np
from fmpy import read_model_description

from .. import archive, owners
from ..errors import BadInput, RunFailure
from . import arrays

STATUS = {0: "ok", 1: "warning", 2: "discard", 3: "error", 4: "fatal", 5: "pending"}
# what do_step returns when the FMU asks to end the simulation (FMI 2 fmi2Terminated, FMI 3 terminateSimulation)
STOP = "stop"


class FMIError(RunFailure):
    def __init__(self, slave: Any, call: str, status: int, time: float | None = None):
        self.slave, self.call, self.status, self.time = slave, call, status, time
        where = f" at t = {time:.6g} s" if time is not None else ""
        lines = [m for _, m in slave.log if m.strip()]
        logged = ("; the FMU logged: " + " | ".join(" ".join(l.split()) for l in lines[-5:])) if lines else \
            "; the FMU logged nothing"
        super().__init__(f"component '{slave.name}' ({slave.path}): {call} returned "
                         f"{STATUS.get(status, status)}{where}{logged}")


class Kind:
    """How one FMI type is got and set: the ctypes element type and the functions' names;
    ``sized``: FMI 3.0 passes the number of values as well; ``text``: strings."""

    def __init__(self, name: str, ctype: Any, get: str, set: str, sized: bool = False, text: bool = False):
        self.name, self.ctype, self.get, self.set, self.sized, self.text = name, ctype, get, set, sized, text


def raw(fn: Any) -> Any:
    """A ctypes function of the FMU's library as a prototype without argtypes: called with
    ctypes objects only (never plain ints or floats, which it would pass as C ints), it
    skips the per-argument conversion, half the cost of a call (benchmarks/native.py)."""
    return ctypes.CFUNCTYPE(fn.restype or ctypes.c_int)(ctypes.cast(fn, ctypes.c_void_p).value or 0)


class Port:
    """Variables of one FMI type read or written with one FMI call into a preallocated
    buffer; ``values`` is a numpy view onto it (for strings, an object array of str). The
    calls are the version's C functions on the FMU's library, called with arguments built
    once, without fmpy's per-call wrapper (the step loop's hot path)."""

    def __init__(self, slave: Any, names: list[str], kind: Kind):
        variables = self.lay_out(slave, names, kind)
        n = self.n
        self._vr = (slave.vr_type * self.nvr)(*[v.valueReference for v in variables])
        self._get, self._set = raw(slave.c_function(kind.get)), raw(slave.c_function(kind.set))
        extra = (ctypes.c_size_t(n),) if kind.sized else ()  # FMI 3.0: the number of elements
        self._args = (ctypes.c_void_p(slave.fmu.component), self._vr, ctypes.c_size_t(self.nvr), self._buf, *extra)

    def lay_out(self, slave: Any, names: list[str], kind: Kind) -> list:
        """Its variables (an array is got whole), element names and value buffer; the
        variables. A remote slave's ports (orchestration/remote) are laid out alike."""
        self.slave, self.kind = slave, kind
        variables = list(dict.fromkeys(slave.elements[n][0] for n in names))
        self.names = [e for v in variables for e in (arrays.element_names(v.name, slave.shape_of[v.name])
                                                      if v.name in slave.shape_of else [v.name])]
        self.n = len(self.names)  # elements
        self.nvr = len(variables)
        self._buf = (kind.ctype * self.n)()
        self.values = np.empty(self.n, dtype=object) if kind.text else np.ctypeslib.as_array(self._buf)
        if kind.text:
            self.values[:] = ""
        return variables

    def read(self) -> None:
        status = self._get(*self._args)
        if status:
            self.slave.check(self.kind.get, status, self.slave.time)
        if self.kind.text:
            self.values[:] = [(b or b"").decode("utf-8", errors="replace") for b in self._buf]

    def write(self) -> None:
        self.slave.before_inputs()
        if self.kind.text:
            self._buf[:] = [str(s).encode("utf-8") for s in self.values]
        status = self._set(*self._args)
        if status:
            self.slave.check(self.kind.set, status, self.slave.time)


class Ports:
    """A component's chosen variables, of any types: one Port per FMI type, each read or
    written with one call. ``where[name]`` = (port, index); the numeric ones (all but
    strings) also have a place in a float row (``row_index``) for recording."""

    def __init__(self, slave: Any, names: list[str]):
        groups = {}
        for name in names:
            groups.setdefault(slave.kind_of(name), []).append(name)
        self.ports = [slave.port_class(slave, ns, kind) for kind, ns in groups.items()]
        # ports holding array elements nobody asked for: read them before a first write
        self.partial = [p for p, ns in zip(self.ports, groups.values()) if p.n > len(ns)]
        self.where = {n: (p, i) for p in self.ports for i, n in enumerate(p.names)}
        self.numeric, self.row_index, at = [], {}, 0
        for p in self.ports:
            if not p.kind.text:
                self.numeric.append((p.values, slice(at, at + p.n)))
                self.row_index.update({n: at + i for i, n in enumerate(p.names)})
                at += p.n
        self.row_size = at
        if len(self.ports) == 1:  # the usual case: one call, no loop (the step loop's hot path)
            self.read, self.write = self.ports[0].read, self.ports[0].write  # type: ignore[method-assign]

    def read(self) -> None:
        for p in self.ports:
            p.read()

    def write(self) -> None:
        for p in self.ports:
            p.write()

    def to_row(self, row: np.ndarray) -> None:
        """The numeric values into a float row (Boolean as 0/1, Enumeration as its integer)."""
        for values, place in self.numeric:
            row[place] = values


class Slave:
    """What every slave has, in this process or remote (orchestration/remote): its model
    description's variables and elements, the ports laid out from them, its log and the
    rule for a failed status; and the interface the execution drives. A version's slave
    gives ``KINDS`` (FMI type -> Kind), ``vr_type`` and the calls."""

    KINDS: dict[str, Kind] = {}
    SAME_FUNCTIONS: dict[str, str] = {}
    port_class: type = Port
    vr_type: Any = None

    def describe(self, path: Path | str, name: str, md: Any, shapes: dict | None = None,
                 on_log: Callable | None = None) -> None:
        self.path, self.name, self.md, self.on_log = Path(path), name, md, on_log
        self.variables = {v.name: v for v in md.modelVariables}
        self.shape_of = dict(shapes or {})  # FMI 3.0 arrays: name -> shape
        self.elements = arrays.elements(md, self.shape_of)  # name -> (variable, flat index, size)
        self.log: collections.deque = collections.deque(maxlen=200)
        self._fresh()

    def _fresh(self) -> None:
        """What one instance's life sets: cleared for the next instance of a reused slave."""
        self.log.clear()
        self.time: float | None = None
        self.stop_time: float | None = None  # set when the FMU asks to stop: its last successful time
        self.errors_logged = 0  # messages of status error or fatal the FMU logged
        self.inputs_changed = False
        self.state = "none"    # none, instantiated, initialization, initialized
        self.worst = 0  # worst status seen: after error only freeing is allowed, after fatal nothing

    def kind_of(self, name: str) -> Kind:
        """The Kind by which variable (or array element) ``name`` is got and set."""
        t = self.elements[name][0].type
        kind = self.KINDS.get(self.SAME_FUNCTIONS.get(t, t))
        if kind is None:
            raise BadInput(f"component '{self.name}': {name} is {t}, which the master does not exchange")
        return kind

    def ports(self, names: list[str]) -> Ports:
        return Ports(self, names)

    def before_inputs(self) -> None:
        """Inputs are about to be set (a model-exchange slave takes them as an event)."""
        self.inputs_changed = True

    def check(self, call: str, status: int, time: float | None = None) -> int:
        if status > 1:
            self.worst = max(self.worst, status)
            raise FMIError(self, call, status, time)
        return status

    def configure(self, values: dict) -> None:
        """Structural parameters, set before initialization (FMI 3.0 configuration mode)."""

    def instantiate(self) -> None:
        raise NotImplementedError

    def enter_initialization(self, start_time: float, stop_time: float | None = None) -> None:
        raise NotImplementedError

    def set_values(self, values: dict) -> None:
        raise NotImplementedError

    def exit_initialization(self) -> None:
        raise NotImplementedError

    def do_step(self, t: float, H: float) -> str | None:
        """None, or STOP when the FMU asks to end the simulation."""
        raise NotImplementedError

    def close(self) -> None:
        raise NotImplementedError


class BaseSlave(Slave):
    """A slave in this process: the FMU unpacked, its library loaded by fmpy, the rules for
    shutting an instance down and for keeping it loaded between runs (Reuse)."""

    fmu: Any  # fmpy's FMU1Slave, FMU2Slave, FMU3Slave or a Model of theirs, set by the version's slave
    keeper: Callable | None

    def __init__(self, path: Path | str, name: str, model_description: Any = None,
                 on_log: Callable | None = None, shapes: dict | None = None):
        self.describe(path, name, model_description or read_model_description(str(path)), shapes, on_log)
        safe = "".join(ch if ch.isascii() and (ch.isalnum() or ch in "_-") else "_" for ch in name)[:40]
        self._dir = tempfile.mkdtemp(prefix=f"fmu_{safe}_", dir=work_folder())  # no user text in paths as is
        try:
            self.unzipdir = str(archive.unpack(path, self._dir, "FMU", _needed_here))
        except BaseException:
            shutil.rmtree(self._dir, ignore_errors=True)
            raise
        self.keeper = None  # Reuse: where close() gives the slave back, its library loaded
        self.kept_instance = False  # an instance terminated, not freed: reset for the next run

    def c_function(self, name: str) -> Any:
        """The FMI function ``name`` of the FMU's library (ctypes)."""
        return getattr(self.fmu.dll, name)

    def _logged(self, status: int, category_bytes: bytes | None, message_bytes: bytes | None) -> None:
        category = (category_bytes or b"").decode(errors="replace")
        message = (message_bytes or b"").decode(errors="replace")
        self.log.append((status, message))
        if status >= 3:
            self.errors_logged += 1
        if self.on_log:
            self.on_log(self, status, category, message)

    def note(self, message: str) -> None:
        """A line of the master's own about this instance, logged as the FMU's are: a remote
        slave's client sees it too."""
        self._logged(3, b"master", message.encode())

    def _call(self, what: str, fn: Callable, *args: Any) -> Any:
        """One of fmpy's wrapped calls; fmpy raises on a failed status, we say which."""
        try:
            return fn(*args)
        except Exception as e:
            status = getattr(e, "status", 3)
            self.check(what, status if status > 1 else 3, self.time)

    def terminate_and_free(self) -> None:
        """By the state the instance is in, as FMI allows: after a fatal status no call (the
        library stays loaded); after an error, or before initialization is complete (FMI
        forbids Terminate there), only freeing; else terminate, then free."""
        state, self.state = self.state, "none"
        if state == "none" or self.worst >= 4:
            return
        try:
            if self.worst < 3 and state == "initialized":
                self.fmu.terminate()
        finally:
            self.fmu.freeInstance()

    def close(self) -> None:
        if self.keeper and self.worst < 3:  # kept for the next run, its instance reset then (Reuse)
            self._keep()
            return
        try:
            self.terminate_and_free()
        finally:
            shutil.rmtree(self._dir, ignore_errors=True)

    def _keep(self) -> None:
        """Terminate, but do not free: pythonfmu's library does not survive the freeing of its
        last instance and a new instantiation (seen: a segfault in fmi2Instantiate), while
        fmi2Reset / fmi3Reset gives a fresh instance, as FMI defines it."""
        try:
            if self.state == "initialized":
                self.fmu.terminate()
            self.kept_instance = self.state != "none"
        except Exception:
            self.worst = 3
            self.keeper = None
            self.close()
            return
        self.state = "none"
        if self.keeper:
            self.keeper(self)

    # fmpy's names of the FMU state calls, by version: get, set, free, serialize, deserialize
    STATE_CALLS: tuple[str, ...] = ()

    def save_state(self) -> bytes:
        """The instance's whole state, serialized (FMI 2.0.4 section 2.1.8, FMI 3.0 section 2.2.7.4: get,
        serialize, free); for an FMU that declares canSerializeFMUstate."""
        get, _, free, serialize, _ = (getattr(self.fmu, n) for n in self.STATE_CALLS)
        state = self._call("GetFMUstate", get)
        try:
            return bytes(self._call("SerializeFMUstate", serialize, state))
        finally:
            self._call("FreeFMUstate", free, state)

    def restore_state(self, data: bytes) -> None:
        """The instance put into a state save_state gave (deserialize, set, free)."""
        _, set_, free, _, deserialize = (getattr(self.fmu, n) for n in self.STATE_CALLS)
        state = self._call("DeSerializeFMUstate", deserialize, data)
        try:
            self._call("SetFMUstate", set_, state)
        finally:
            self._call("FreeFMUstate", free, state)

    def reset_or_instantiate(self, instantiate: Callable[[], Any]) -> None:
        """``instantiate()`` for a new slave; fmi2Reset / fmi3Reset for one kept by Reuse."""
        if self.kept_instance:
            self.kept_instance = False
            self._call("Reset", self.fmu.reset)
        else:
            instantiate()


_DESCRIPTIONS: dict = {}  # (path, size, mtime) -> fmpy's ModelDescription, read-only once read


def model_description(path: Path | str) -> Any:
    """fmpy's read_model_description of an FMU file, read once per version of the file in a
    process (a campaign's worker and the harness resolve the same FMUs for every run: 7 ms
    each). The result is shared: nothing may change it."""
    p = Path(path)
    st = p.stat()
    key = (str(p.resolve()), st.st_size, st.st_mtime_ns)
    md = _DESCRIPTIONS.get(key)
    if md is None:
        if len(_DESCRIPTIONS) >= 256:
            _DESCRIPTIONS.clear()
        md = read_model_description(str(p))
        if md.fmiVersion == "1.0":
            from . import fmi1  # here: fmi1 imports this module
            fmi1.read_structure(md, p)
        _DESCRIPTIONS[key] = md
    return md


class Reuse:
    """Co-simulation slaves kept loaded between runs in one process (a campaign's worker):
    ``load`` takes an idle slave of the same FMU and component name if there is one, and
    its next run resets its instance (FMI's Reset: the state after instantiation), without
    unpacking the FMU, loading its library or instantiating again. A slave whose instance
    failed is not kept. Model exchange loads each time."""

    def __init__(self) -> None:
        self.idle: dict = {}

    def load(self, path: Path | str, name: str, on_log: Callable | None = None, interface: str = "co-simulation",
             *args: Any) -> Any:
        st = os.stat(path)
        shapes = args[1] if len(args) > 1 else None  # FMI 3.0 array sizes: part of what was loaded
        key = (str(Path(path).resolve()), st.st_size, st.st_mtime_ns, name, repr(shapes))
        if interface != "co-simulation":
            return load(path, name, on_log, interface, *args)
        if self.idle.get(key):
            slave = self.idle[key].pop()
            slave._fresh()
            slave.on_log = on_log
            return slave
        slave = load(path, name, on_log, interface, *args)
        slave.keeper = self.idle.setdefault(key, []).append
        return slave

    def close(self) -> None:
        for slaves in self.idle.values():
            for s in slaves:
                s.keeper = None
                s.state = "instantiated" if s.kept_instance else "none"
                s.close()
        self.idle.clear()


def _needed_here(member: str) -> bool:
    """What a slave on this machine reads of an FMU: not the binaries of other platforms, not
    the sources or the documentation."""
    top = member.split("/", 1)[0]
    if top == "binaries":
        return member.startswith((f"binaries/{fmpy.platform}/", f"binaries/{fmpy.platform_tuple}/"))
    return top not in ("sources", "documentation")


def work_folder() -> Path:
    """This process's folder for unpacked FMUs and archives, <tmp>/tdc-cosim-<tag>
    (owners.tag: its PID namespace and pid). The folders of processes of this namespace
    that are gone (killed before they could clean up) are removed when a process makes its
    own; its own is removed when it exits."""
    with _MAKING:
        mine = _made(tempfile.gettempdir(), owners.tag())
        mine.mkdir(exist_ok=True)  # again, if something removed it since
    return mine


_MAKING = threading.Lock()  # a Dask worker's threads ask at once: one makes it


@lru_cache(maxsize=None)
def _made(base: str, tag: str) -> Path:
    """Once per process (a forked child has another tag) and temporary folder."""
    for old in Path(base).glob("tdc-cosim-*"):
        if owners.gone(old.name.removeprefix("tdc-cosim-")):
            shutil.rmtree(old, ignore_errors=True)
    mine = Path(base) / f"tdc-cosim-{tag}"
    shutil.rmtree(mine, ignore_errors=True)  # an earlier process's of this pid, gone without cleaning up
    mine.mkdir()
    atexit.register(shutil.rmtree, mine, True)
    return mine


def exit_process(code: int = 0) -> NoReturn:
    """End the process as sys.exit would, but without the C libraries' exit handlers.
    pythonfmu's binaries finalize at exit reading memory the C++ runtime has already freed
    (seen: 'corrupted double-linked list', exit 134, after a complete run with the paper's
    FMUs loaded; valgrind names finalizePythonInterpreter). Python's atexit handlers run and
    the streams are flushed first, so nothing of ours is skipped. From here a SIGINT or
    SIGTERM has nothing left to stop: ignored, so that it cannot raise inside an exit handler
    (seen: SystemExit in the work folder's removal, a traceback on stderr after exit 0)."""
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, signal.SIG_IGN)
    atexit._run_exitfuncs()
    leave_now(code)


def leave_now(code: int | str | None = 0) -> NoReturn:
    """The end of exit_process, without the atexit handlers: a campaign worker registers it
    when it starts, so that the handlers registered later (its work folder's removal) run
    first and the C libraries' do not run at all."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(0 if code is None else code if isinstance(code, int) else 1)  # as sys.exit counts them


def slave_class(md: Any, interface: str = "co-simulation", path: Path | str = "") -> type[BaseSlave]:
    """The slave class for an FMU's FMI version and interface, or BadInput saying why none."""
    if interface == "model-exchange":
        if md.modelExchange is None:
            raise BadInput(f"{path}: no <ModelExchange> interface")
    elif md.coSimulation is None:
        raise BadInput(f"{path}: not a co-simulation FMU (no <CoSimulation> element)")
    if md.fmiVersion == "1.0":
        from . import fmi1  # here: fmi1 imports this module
        return fmi1.Fmi1ModelExchangeSlave if interface == "model-exchange" else fmi1.Fmi1Slave
    if md.fmiVersion.startswith("2."):
        from . import fmi2  # here: fmi2 imports this module
        return fmi2.Fmi2ModelExchangeSlave if interface == "model-exchange" else fmi2.Fmi2Slave
    if md.fmiVersion.startswith("3."):
        from . import fmi3  # here: fmi3 imports this module
        return fmi3.Fmi3ModelExchangeSlave if interface == "model-exchange" else fmi3.Fmi3Slave
    raise BadInput(f"{path}: FMI version {md.fmiVersion} is not supported (1.0, 2.0 and 3.0 are)")


def load(path: Path | str, name: str, on_log: Callable | None = None, interface: str = "co-simulation",
         solver: dict | None = None, shapes: dict | None = None, model_description: Any = None) -> Any:
    """A slave for the FMU at ``path``: its co-simulation interface, or its model-exchange
    one integrated by the master (``solver``: tolerance, max_step); ``shapes``: the sizes
    of FMI 3.0 arrays (fmi/arrays.py); ``model_description``: fmpy's, if already read."""
    md = model_description or read_model_description(str(path))
    cls = slave_class(md, interface, path)
    args = (shapes,) if md.fmiVersion.startswith("3.") else ()
    options = (solver or {}) if interface == "model-exchange" else {}
    return cls(path, name, md, on_log, *args, **options)
