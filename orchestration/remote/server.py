"""The FMU's side of a remote slave: one FMU, loaded by this project's own slave
(orchestration/fmi: FMI 2.0 and 3.0, co-simulation or model exchange integrated here),
driven by the master's messages (wire.py) over the socket it was given.

    python -m orchestration.remote.server FD     (started by client.py, in a sandbox)

Nothing here is trusted by the master: this process runs the FMU's code, which can change
anything in it. It only saves the master from running that code in its own process.
"""
from __future__ import annotations

import signal
import socket
import sys
from typing import Any

from .. import fmi
from . import wire


class Server:
    def __init__(self, channel: wire.Channel):
        self.channel = channel
        self.slave: Any = None
        self.ports: dict[int, fmi.Port] = {}

    def log(self, slave: Any, status: int, category: str, message: str) -> None:
        self.channel.send(wire.frame(wire.LOG, bytes((min(max(int(status), 0), 255),))
                                     + wire.dumps([category[:256], message[:4096]])))

    # -- what the master calls -------------------------------------------------------
    def load(self, path: str, name: str, interface: str, solver: dict | None, shapes: dict | None) -> None:
        shapes = {k: tuple(v) for k, v in (shapes or {}).items()}
        self.slave = fmi.load(path, name, self.log, interface, solver, shapes)

    def call(self, method: str, args: list) -> Any:
        if method == "load":
            return self.load(*args)
        if method not in ("instantiate", "configure", "enter_initialization", "set_values", "exit_initialization",
                          "close"):
            raise ValueError(f"no such call {method!r}")
        return getattr(self.slave, method)(*args)

    def define(self, body: memoryview) -> list[str]:
        (pid,) = wire.U16.unpack_from(body, 0)
        spec = wire.loads(body[2:])
        port = fmi.Port(self.slave, spec["names"], self.slave.KINDS[spec["kind"]])
        self.ports[pid] = port
        return port.names

    def write(self, body: memoryview, at: int) -> int:
        """The writes at ``at`` set (each port with one FMI call); where they end."""
        (n,) = wire.U16.unpack_from(body, at)
        at += 2
        for _ in range(n):
            (pid,) = wire.U16.unpack_from(body, at)
            port = self.ports[pid]
            at += 2
            if port.kind.text:
                port.values[:], at = wire.unpack_texts(body, at, port.n)
            else:
                raw = memoryview(port._buf).cast("B")
                raw[:] = body[at:at + len(raw)]
                at += len(raw)
            port.write()
        return at

    def read(self, body: memoryview, at: int) -> bytes:
        """The values of the ports listed at ``at``, each got with one FMI call."""
        (n,) = wire.U16.unpack_from(body, at)
        out = []
        for i in range(n):
            (pid,) = wire.U16.unpack_from(body, at + 2 + 2 * i)
            port = self.ports[pid]
            port.read()
            out.append(wire.pack_texts(port.values) if port.kind.text else bytes(port._buf))
        return b"".join(out)

    def step(self, body: memoryview) -> bytes:
        t, H = wire.STEP_HEAD.unpack_from(body, 0)
        at = self.write(body, wire.STEP_HEAD.size)
        stopped = self.slave.do_step(t, H) is fmi.STOP
        when = self.slave.stop_time if stopped and self.slave.stop_time is not None else float("nan")
        return wire.STEPPED_HEAD.pack(int(stopped), when) + self.read(body, at)

    def set_get(self, body: memoryview) -> bytes:
        at = self.write(body, 0)
        return wire.STEPPED_HEAD.pack(0, float("nan")) + self.read(body, at)

    def serve(self) -> None:
        ch = self.channel
        ch.send(wire.frame(wire.READY, wire.dumps({"protocol": wire.PROTOCOL})))
        while True:
            op, body = ch.receive()
            try:
                if op == wire.STEP:
                    ch.send(wire.frame(wire.STEPPED, self.step(body)))
                elif op == wire.SET_GET:
                    ch.send(wire.frame(wire.STEPPED, self.set_get(body)))
                elif op == wire.CALL:
                    msg = wire.loads(body)
                    ch.send(wire.frame(wire.DONE, wire.dumps(self.call(msg["method"], msg["args"]))))
                elif op == wire.DEFINE:
                    ch.send(wire.frame(wire.DONE, wire.dumps(self.define(body))))
                elif op == wire.BYE:
                    return
                else:
                    raise ValueError(f"unknown message {op}")
            except fmi.FMIError as e:
                ch.send(wire.frame(wire.FAILED, wire.dumps({"call": e.call, "status": e.status, "time": e.time})))
            except Exception as e:  # the master reports it; this process goes on until told
                ch.send(wire.frame(wire.FAILED, wire.dumps({"message": f"{type(e).__name__}: {e}"})))


def main(argv: list[str]) -> int:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the master decides when a run ends
    sock = socket.socket(fileno=int(argv[0]))
    try:
        Server(wire.Channel(sock)).serve()
    except EOFError:  # the master is gone
        return 1
    return 0


if __name__ == "__main__":
    fmi.exit_process(main(sys.argv[1:]))
