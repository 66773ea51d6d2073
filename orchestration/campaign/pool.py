"""Where a campaign's runs execute: local worker processes (default) or a Dask cluster.
Both take tasks and call ``done(outcome)`` in this process as each run finishes.

    LocalPool(workers=2).run(tasks, done)
    DaskPool("tcp://10.0.0.5:8786").run(tasks, done, blobs)

The local pool watches its workers: a worker that dies (a segfault in an FMU, the OOM
killer) costs only its run, reported as failed, and a new worker takes its place; a run
that hangs inside an FMU, past its timeout and a grace period, has its worker killed.
"""
from __future__ import annotations

import atexit
import multiprocessing
import os
import signal
import time
from multiprocessing.connection import wait
from typing import Any, Callable

from ..errors import RunFailure
from ..fmi import leave_now
from .worker import FAILED, TIMEOUT, Outcome, Task, execute

GRACE_S = 10.0  # past a run's timeout: its worker did not stop between two steps, so it hangs in an FMU


class PoolError(RunFailure):
    """The pool could not run anything (no Dask, a scheduler out of reach): exit code 1,
    as any run that failed; the campaign's files were fine."""


class Lost(Exception):
    """The cluster went away during the campaign (the scheduler stopped, the network): the
    runs in flight are not results, and are left to --resume."""


def _serve(conn: Any) -> None:
    """A worker process: runs tasks until told to stop. Ctrl-C is the parent's to handle
    (the worker is in the terminal's process group); it leaves as fmi.exit_process does."""

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    atexit.register(leave_now, 0)
    while True:
        try:
            task = conn.recv()
        except EOFError:
            break
        if task is None:
            break
        conn.send(execute(task))


class _Worker:
    def __init__(self, ctx: Any):
        self.conn, child = ctx.Pipe()
        self.process = ctx.Process(target=_serve, args=(child,), daemon=True)
        self.process.start()
        child.close()
        self.task: Task | None = None
        self.started = 0.0

    def give(self, task: Task) -> None:
        self.task, self.started = task, time.monotonic()
        self.conn.send(task)

    def stop(self, kill: bool = False) -> None:
        if self.process.is_alive():
            if kill:
                self.process.kill()
            else:
                try:
                    self.conn.send(None)
                except OSError:
                    pass
        self.process.join(timeout=5)
        if self.process.is_alive():
            self.process.kill()
            self.process.join()
        self.conn.close()


class LocalPool:
    def __init__(self, workers: int | None = None, grace: float = GRACE_S):
        self.workers = max(1, workers or os.cpu_count() or 1)
        self.grace = grace

    def run(self, tasks: list[Task], done: Callable[[Outcome], None], blobs: dict | None = None) -> None:
        pending = list(reversed(tasks))
        if not pending:
            return
        ctx = multiprocessing.get_context("spawn")  # a fresh interpreter: no FMU state inherited
        pool = [_Worker(ctx) for _ in range(min(self.workers, len(pending)))]
        try:
            while pending or any(w.task for w in pool):
                for w in pool:
                    if w.task is None and pending:
                        w.give(pending.pop())
                busy = [w for w in pool if w.task]
                wait([w.conn for w in busy] + [w.process.sentinel for w in busy], timeout=1.0)
                for i, w in enumerate(pool):
                    if w.task is None:
                        continue
                    outcome = self._check(w)
                    if outcome is None:
                        continue
                    if not isinstance(outcome, Outcome):  # the worker is gone: a new one in its place
                        outcome, replace = outcome
                        w.stop(kill=True)
                        pool[i] = _Worker(ctx)
                    w.task = None
                    done(outcome)
        finally:
            for w in pool:
                w.stop(kill=w.task is not None)

    def _check(self, w: _Worker) -> Any:
        """The worker's outcome if its run ended; (outcome, 'replace') if the worker died or
        hangs; None while it runs."""
        t = w.task
        assert t is not None  # only busy workers are checked
        if w.conn.poll():
            try:
                return w.conn.recv()
            except (EOFError, OSError):
                pass
        elif w.process.is_alive():
            if time.monotonic() - w.started <= t.timeout + self.grace:
                return None
            return Outcome(t.index, t.id, TIMEOUT, f"longer than timeout = {t.timeout:g} s, and stuck inside an "
                           f"FMU call (its worker was killed {self.grace:g} s later)",
                           wall_s=time.monotonic() - w.started), "replace"
        w.process.join(timeout=5)
        code = w.process.exitcode
        why = f"killed by signal {-code}" if code is not None and code < 0 else f"exit code {code}"
        return Outcome(t.index, t.id, FAILED, f"its worker process died ({why}) during this run",
                       wall_s=time.monotonic() - w.started), "replace"


class DaskPool:
    """The runs on an existing Dask cluster. The client sends each worker the files the
    runs read (FMUs, input tables) once, as bytes, so the workers need this project
    installed but no disk shared with the client."""

    def __init__(self, scheduler: str):
        self.scheduler = scheduler

    def run(self, tasks: list[Task], done: Callable[[Outcome], None], blobs: dict | None = None) -> None:
        try:
            from distributed import Client, KilledWorker, as_completed  # optional: .[dask]
        except ImportError:
            raise PoolError("--scheduler needs Dask: pip install -e '.[dask]'")
        try:
            client = Client(self.scheduler, timeout="10s")  # distributed retries a refused connection until then
        except (OSError, TimeoutError) as e:
            raise PoolError(f"cannot reach the Dask scheduler at {self.scheduler}: {e}")
        with client:
            sent = client.scatter(blobs or {}, broadcast=True) if blobs else {}
            futures = {client.submit(execute, t, sent, pure=False, key=f"tdc-cosim-{t.id}-{os.getpid()}-{id(t)}"): t
                       for t in tasks}
            try:
                for f in as_completed(futures):
                    t = futures[f]
                    try:
                        outcome = f.result()  # execute() returns every failure of a run as an Outcome
                    except KilledWorker as e:  # the run took down each worker that tried it
                        outcome = Outcome(t.index, t.id, FAILED, f"it killed the Dask workers that ran it ({e})")
                    except Exception as e:
                        raise Lost(f"the Dask cluster at {self.scheduler} was lost ({type(e).__name__}: "
                                   f"{' '.join(str(e).split())[:200]})") from None
                    done(outcome)
            except KeyboardInterrupt:
                client.cancel(list(futures))
                raise
