"""Remote slaves: an FMU alone in a process of its own, behind a small FMI proxy, while
the master, its recording and whoever judges the run stay in the trusted process (the
design of libcosim's proxyfmu and fmpy's remoting).

  wire     the messages, one round trip per macro step
  server   the FMU's side: ``python -m orchestration.remote.server FD``, in a sandbox
  client   the master's side: ``RemoteSlave``, the slave interface of orchestration/fmi;
           ``Host`` (where servers run: the sandbox layer, limits) and ``Budget`` (CPU
           seconds, blocked seconds: measured by the kernel, not by the FMU)

    slave = load(path, name, on_log, interface, solver, shapes, md, host=Host())
"""
from __future__ import annotations

from typing import Any, Callable

from fmpy import read_model_description

from .client import Budget, Host, RemoteFailure, RemoteSlave

__all__ = ["Budget", "Host", "RemoteFailure", "RemoteSlave", "loader"]


def loader(host: Host) -> Callable[..., RemoteSlave]:
    """fmi.load's signature, each FMU loaded as a remote slave on ``host``."""
    def load(path: Any, name: str, on_log: Callable | None = None, interface: str = "co-simulation",
             solver: dict | None = None, shapes: dict | None = None, model_description: Any = None) -> RemoteSlave:
        md = model_description or read_model_description(str(path))
        return RemoteSlave(path, name, md, on_log, interface, solver, shapes, host)
    return load
