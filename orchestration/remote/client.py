"""The master's side of a remote slave: the interface of orchestration/fmi's slaves, for
an FMU that runs alone in another process (server.py), in a sandbox.

    host = Host(namespaces="bwrap", budget=Budget(cpu_s=60, blocked_s=30))
    slave = RemoteSlave(path, "controller", md, on_log, host=host)   # then as any slave

One message per macro step (the inputs, doStep, the outputs: wire.STEP); a feedthrough
read between steps is one more. The values cross as the bytes the FMI functions take, so a
remote run is the in-process run bit for bit.

What the FMU's process does is measured by the kernel, not told by it: its CPU time is
capped (RLIMIT_CPU), and the time it spends in calls neither running nor waiting for a CPU
(asleep, blocked: a hang) is summed from /proc (schedstat) and capped by
``Budget.blocked_s``. Neither depends on how busy the machine is.
"""
from __future__ import annotations

import math
import os
import shutil
import socket
import struct
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from .. import fmi
from ..errors import RunFailure
from ..sandbox import Limits, Running, Sandbox
from . import wire


@dataclass
class Budget:
    """What the FMU's process may use, whatever the machine's load: ``cpu_s`` CPU seconds
    (the kernel ends it past that); ``blocked_s`` seconds in calls asleep or blocked (it
    hangs); ``start_s`` wall seconds to start and say it is ready (this project's server)."""
    cpu_s: float | None = None
    blocked_s: float | None = None
    start_s: float = 120.0


@dataclass
class Host:
    """Where remote slaves' servers run: a sandbox layer ('none': a process of its own,
    not sandboxed), its limits and budget, and a folder for their logs (default: a
    temporary one each, removed when the slave closes). ``stats`` collects what each
    remote slave measured, by component name, when it closes; ``server``: the command that
    serves one FMU on the socket whose descriptor it is given last (wire.py), and ``readable``
    more files it needs to read there (the FMU file always is), ``env`` more variables it
    gets, and ``stdio``: it speaks on its standard input and output instead (fmi2server.c)."""
    namespaces: str = "bwrap"
    limits: Limits = field(default_factory=Limits)
    budget: Budget = field(default_factory=Budget)
    folder: Path | None = None
    stats: dict = field(default_factory=dict)
    server: list = field(default_factory=lambda: [sys.executable, "-m", "orchestration.remote.server"])
    readable: list = field(default_factory=list)
    env: dict = field(default_factory=dict)
    stdio: bool = False


class RemoteFailure(fmi.FMIError):
    """The FMU's process failed in a way no FMI status says: it died, hung, used up its
    CPU time or broke the protocol. ``timed_out``: it hung or used up its time."""

    def __init__(self, slave: RemoteSlave, call: str, what: str, timed_out: bool = False):
        self.slave, self.call, self.status, self.time, self.timed_out = slave, call, 4, slave.time, timed_out
        where = f" at t = {slave.time:.6g} s" if slave.time is not None else ""
        lines = [m for _, m in slave.log if m.strip()]
        logged = ("; the FMU logged: " + " | ".join(" ".join(l.split()) for l in lines[-5:])) if lines else ""
        RunFailure.__init__(self, f"component '{slave.name}' ({slave.path}): {call}{where}: {what}{logged}")


class Watch:
    """The FMU process's time in the master's calls, from the kernel: the part of it that was
    neither on a CPU nor waiting for one (``blocked``) is summed interval by interval, from
    the process's and this thread's /proc schedstat."""

    def __init__(self, pid: int, budget: Budget):
        self.pid, self.budget = pid, budget
        self.in_calls = self.blocked = 0.0
        self.t0 = 0.0
        self.cpu_s = 0.0
        self._mark = (0.0, *self._sample())

    def _sample(self) -> tuple[float, float]:
        """(seconds the FMU's threads ran or waited to run, seconds this thread waited to run)."""
        theirs = 0.0
        try:
            for tid in os.listdir(f"/proc/{self.pid}/task"):
                with open(f"/proc/{self.pid}/task/{tid}/schedstat") as f:
                    run, wait = f.read().split()[:2]
                theirs += (int(run) + int(wait)) * 1e-9
        except (OSError, ValueError):
            return self._mark[1], self._mark[2]  # it is gone: nothing more to count
        with open("/proc/thread-self/schedstat") as f:
            mine = int(f.read().split()[1]) * 1e-9
        return theirs, mine

    def begin(self) -> None:
        self.t0 = time.perf_counter()

    def end(self) -> None:
        self.in_calls += time.perf_counter() - self.t0
        if self.in_calls - self._mark[0] >= 1.0:
            self.check()

    def check(self, ongoing: float = 0.0) -> None:
        """Raises TimeoutError when the blocked time exceeds the budget."""
        in_calls = self.in_calls + ongoing
        theirs, mine = self._sample()
        self.blocked += max(0.0, (in_calls - self._mark[0]) - (theirs - self._mark[1]) - (mine - self._mark[2]))
        self._mark = (in_calls, theirs, mine)
        if self.budget.blocked_s is not None and self.blocked > self.budget.blocked_s:
            raise TimeoutError(f"it spent {self.blocked:.1f} s in calls without running (asleep or blocked: it "
                               f"hangs?), more than the {self.budget.blocked_s:g} s allowed")

    def waiting(self) -> None:  # while a call has not returned (Channel.receive's wait)
        self.check(time.perf_counter() - self.t0)

    def cpu_time(self) -> float | None:
        """The FMU process's CPU time so far (its children's that ended included)."""
        try:
            fields = Path(f"/proc/{self.pid}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            return None
        return sum(int(x) for x in fields[11:15]) / os.sysconf("SC_CLK_TCK")


class RemotePort(fmi.Port):
    """A port of a remote slave: the same layout and buffer as an in-process port, its
    reads and writes carried by the slave's messages."""

    def __init__(self, slave: RemoteSlave, names: list[str], kind: fmi.Kind):
        self.lay_out(slave, names, kind)
        self.id = len(slave.remote_ports)
        self.raw = memoryview(b"") if kind.text else memoryview(self._buf).cast("B")
        self.fresh = -1       # the slave's generation its values belong to
        self.wanted = False   # read after each step (an output)
        slave.remote_ports.append(self)
        given = slave.call("define", self.id, kind.name, list(names))
        if given != self.names:
            raise slave.broken("define", f"the server laid out {given!r} for {self.names!r}")

    def read(self) -> None:
        self.wanted = True
        if self.fresh != self.slave.generation:
            self.slave.fetch()

    def write(self) -> None:
        self.wanted = False  # an input: not read back after each step
        self.slave.pending[self.id] = (wire.pack_texts(self.values) if self.kind.text else bytes(self.raw))
        self.slave.generation += 1
        self.slave.before_inputs()

    def take(self, data: memoryview, at: int) -> int:
        if self.kind.text:
            self.values[:], at = wire.unpack_texts(data, at, self.n)
        else:
            size = len(self.raw)
            if at + size > len(data):
                raise wire.WireError(f"the values of {self.names[0]}... cut short")
            self.raw[:] = data[at:at + size]
            at += size
        self.fresh = self.slave.generation
        return at


class RemoteSlave(fmi.Slave):
    """An FMU in a server process of its own (``host``): what orchestration/fmi's slaves
    offer the execution, each call a message."""

    port_class = RemotePort

    def __init__(self, path: Path | str, name: str, md: Any, on_log: Callable | None = None,
                 interface: str = "co-simulation", solver: dict | None = None, shapes: dict | None = None,
                 host: Host | None = None):
        cls = fmi.slave_class(md, interface, path)
        self.KINDS, self.SAME_FUNCTIONS, self.vr_type = cls.KINDS, cls.SAME_FUNCTIONS, cls.vr_type
        self.describe(path, name, md, shapes if md.fmiVersion.startswith("3.") else None, on_log)
        self.host = host or Host()
        self.remote_ports: list[RemotePort] = []
        self.pending: dict[int, bytes] = {}
        self.generation = 0
        self.calls = 0
        self.running: Running | None = None
        self._own_folder = self.host.folder is None
        self.folder = Path(self.host.folder or tempfile.mkdtemp(prefix="remote_", dir=fmi.work_folder()))
        try:
            self._start()
            self.call("load", str(self.path.resolve()), name, interface, solver,
                      {k: list(v) for k, v in (shapes or {}).items()})
        except BaseException:
            self._stop()
            raise

    # -- the process -------------------------------------------------------------------
    def _start(self) -> None:
        h = self.host
        limits = Limits(**{**h.limits.__dict__, "cpu_s": h.budget.cpu_s if h.budget.cpu_s else h.limits.cpu_s})
        box = Sandbox(self.folder, limits, h.namespaces, readable=[self.path.resolve(), *h.readable], env=h.env)
        self.layer, self.clamped = box.layer, box.clamped
        mine, theirs = socket.socketpair(socket.AF_UNIX, socket.SOCK_STREAM)
        try:
            if h.stdio:
                self.running = box.start(h.server, stdio=theirs.fileno())
            else:
                self.running = box.start([*h.server, str(theirs.fileno())], pass_fds=[theirs.fileno()])
        finally:
            theirs.close()
        self.channel = wire.Channel(mine, slice_s=0.5)
        self.watch = Watch(self.running.command_pid(), h.budget)
        deadline = time.perf_counter() + h.budget.start_s

        def starting() -> None:
            if time.perf_counter() > deadline:
                raise TimeoutError(f"its process did not start within {h.budget.start_s:g} s")
        self._exchange("starting its process", b"", expect=wire.READY, wait=starting)
        self.watch = Watch(self.watch.pid, h.budget)  # this project's start-up is not the FMU's time

    def _stop(self) -> None:
        """The server gone, whatever it was doing; what it measured kept in host.stats."""
        if self.running is None:
            return
        w = getattr(self, "watch", None)
        cpu = w.cpu_time() if w else None
        try:
            self.channel.sock.close()
        except OSError:
            pass
        self.running.kill()
        outcome = self.running.outcome()
        self.running = None
        self.host.stats[self.name] = {
            "layer": self.layer, "cpu_s": cpu if cpu is not None else (w.cpu_s if w else None),
            "blocked_s": w.blocked if w else None, "in_calls_s": w.in_calls if w else None, "calls": self.calls,
            "limits_lowered": self.clamped, "stderr": outcome.tail(lines=5),
            "log_flood": outcome.full_logs()}
        if self._own_folder:
            shutil.rmtree(self.folder, ignore_errors=True)

    def broken(self, call: str, what: str, timed_out: bool = False) -> RemoteFailure:
        """The server stopped, and the error that says why."""
        self.worst = 4
        cpu = self.watch.cpu_time() if self.running else None
        if cpu is not None:
            self.watch.cpu_s = cpu
        running = self.running
        if running is not None and running.proc.poll() is None and not timed_out:
            try:  # it may be dying already: a moment to collect its status
                running.proc.wait(timeout=2)
            except Exception:
                pass
        reason = None
        if running is not None and running.proc.poll() is not None:
            reason = running.outcome().reason() or "exit code 0, before the run's end"
        self._stop()
        if reason and "SIGXCPU" in reason:
            what, timed_out = f"it used up its CPU time ({self.host.budget.cpu_s:g} s), {reason}", True
        elif reason and not timed_out:
            what = f"{what}: its process ended ({reason})"
        stats = self.host.stats[self.name]
        stats.update(timed_out=timed_out, failure=what)
        err = stats["stderr"]
        return RemoteFailure(self, call, what + (f"; its stderr: {err}" if err else ""), timed_out)

    # -- messages ----------------------------------------------------------------------
    def _exchange(self, call: str, message: bytes, expect: int = wire.DONE, wait=None) -> memoryview:
        if self.running is None:
            raise RemoteFailure(self, call, "its process has ended")
        self.calls += 1
        self.watch.begin()
        try:
            if message:
                self.channel.send(message)
            while True:
                op, body = self.channel.receive(wait or self.watch.waiting)
                if op == wire.LOG:
                    self._logged(body)
                    continue
                break
            self.watch.end()
        except TimeoutError as e:
            raise self.broken(call, str(e), timed_out=True) from None
        except (EOFError, wire.WireError) as e:
            raise self.broken(call, f"the connection to its process broke ({e})" if isinstance(e, EOFError)
                              else f"its process sent a malformed message ({e})") from None
        if op == wire.FAILED:
            self._failed(call, body)
        if op != expect:
            raise self.broken(call, f"its process answered with message {op}, not {expect}")
        return body

    def _failed(self, call: str, body: memoryview) -> None:
        try:
            info = wire.loads(body)
            if "message" in info:
                raise RemoteFailure(self, call, str(info["message"])[:2000])
            status = int(info["status"])
            t = info.get("time")
            t = float(t) if isinstance(t, (int, float)) and math.isfinite(t) else self.time
            call = str(info.get("call", call))[:200]
        except (KeyError, TypeError, ValueError, wire.WireError) as e:
            raise self.broken(call, f"its process sent a malformed failure ({e})") from None
        self.check(call, max(status, 3), t)

    def _logged(self, body: memoryview) -> None:
        try:
            category, message = wire.loads(body[1:])
            status = body[0]
        except (ValueError, wire.WireError, IndexError):
            category, message, status = "", "(a malformed log message)", 1
        message = str(message)[:4096]
        self.log.append((status, message))
        if status >= 3:
            self.errors_logged += 1
        if self.on_log:
            self.on_log(self, status, str(category)[:256], message)

    def call(self, method: str, *args: Any) -> Any:
        if method == "define":
            pid, kind, names = args
            message = wire.frame(wire.DEFINE, wire.U16.pack(pid) + wire.dumps({"kind": kind, "names": names}))
        else:
            message = wire.frame(wire.CALL, wire.dumps({"method": method, "args": list(args)}))
        return wire.loads(self._exchange(method, message))

    def _writes(self) -> bytes:
        parts = [wire.U16.pack(len(self.pending))]
        for pid, data in self.pending.items():
            parts += [wire.U16.pack(pid), data]
        self.pending.clear()
        return b"".join(parts)

    def _read_back(self, call: str, body: memoryview, ports: list[RemotePort]) -> memoryview:
        try:
            at = wire.STEPPED_HEAD.size
            for p in ports:
                at = p.take(body, at)
            if at != len(body):
                raise wire.WireError(f"{len(body) - at} bytes more than the values asked for")
        except (wire.WireError, ValueError, struct.error) as e:
            raise self.broken(call, f"its process sent malformed values ({e})") from None
        return body

    def fetch(self) -> None:
        """The pending writes set, and every output that is not fresh read (one message)."""
        ports = [p for p in self.remote_ports if p.wanted and p.fresh != self.generation]
        message = wire.frame(wire.SET_GET, self._writes() + wire.U16.pack(len(ports))
                             + b"".join(wire.U16.pack(p.id) for p in ports))
        self._read_back("get", self._exchange("get", message, expect=wire.STEPPED), ports)

    # -- the slave interface -------------------------------------------------------------
    def instantiate(self) -> None:
        self.call("instantiate")
        self.state = "instantiated"

    def configure(self, values: dict) -> None:
        self.call("configure", values)

    def enter_initialization(self, start_time: float, stop_time: float | None = None) -> None:
        self.time = start_time
        self.call("enter_initialization", start_time, stop_time)
        self.state = "initialization"

    def set_values(self, values: dict) -> None:
        self.call("set_values", values)
        self.generation += 1

    def exit_initialization(self) -> None:
        self.call("exit_initialization")
        self.state = "initialized"
        self.generation += 1

    def do_step(self, t: float, H: float) -> str | None:
        self.time = t
        self.generation += 1
        ports = [p for p in self.remote_ports if p.wanted]
        message = wire.frame(wire.STEP, wire.STEP_HEAD.pack(t, H) + self._writes() + wire.U16.pack(len(ports))
                             + b"".join(wire.U16.pack(p.id) for p in ports))
        body = self._read_back("doStep", self._exchange("doStep", message, expect=wire.STEPPED), ports)
        stopped, when = wire.STEPPED_HEAD.unpack_from(body, 0)
        if stopped:
            self.stop_time = when if math.isfinite(when) else None
            return fmi.STOP
        return None

    def close(self) -> None:
        """Terminated and freed in its process as its state allows, then the process ended."""
        try:
            if self.running is not None and self.worst < 4:
                self.call("close")
                self.watch.cpu_s = self.watch.cpu_time() or self.watch.cpu_s  # while it is still there
                self.channel.send(wire.frame(wire.BYE))
                try:
                    self.running.proc.wait(timeout=5)
                except Exception:
                    pass
        finally:
            self._stop()
        self.state = "none"

    def measured(self) -> dict:
        return self.host.stats.get(self.name, {})

