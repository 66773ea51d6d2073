"""A real Dask cluster on the loopback address, for the campaign tests.

    with LocalCluster(folder, workers=2) as cluster:   # cluster.address: tcp://127.0.0.1:PORT
        ...
    LocalCluster(folder, wrap=["bwrap", ...])          # the workers inside a sandbox command

The scheduler and the worker processes (one thread each) are started as subprocesses and
stopped when it closes; ``kill_scheduler()`` takes the scheduler away mid-campaign. It
waits for readiness (the scheduler's address file, then every worker registered), not for
a fixed time; a process that dies first, or a cluster not ready within READY_S (a busy
machine starts slowly: the deadline is generous), fails with what it waited for and the
end of the process's log.
"""
import json
import subprocess
import sys
import time

READY_S = 300.0


class ClusterNotReady(AssertionError):
    pass


class LocalCluster:
    def __init__(self, folder, workers=2, wrap=(), cwd=None):
        self.folder = folder
        sched_file = folder / "scheduler.json"
        self.scheduler = self._start("scheduler", [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host",
                                                   "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file",
                                                   str(sched_file)], folder)
        self.workers = None
        try:
            self._wait("the scheduler to write its address to scheduler.json", self.scheduler,
                       lambda: sched_file.exists() and sched_file.stat().st_size > 0)
            self.address = json.loads(sched_file.read_text())["address"]
            assert self.address.startswith("tcp://127.0.0.1:")
            self.workers = self._start("workers", [*wrap, sys.executable, "-m", "distributed.cli.dask_worker",
                                                   self.address, "--nworkers", str(workers), "--nthreads", "1",
                                                   "--host", "127.0.0.1", "--no-dashboard"], cwd or folder)
            from distributed import Client
            with Client(self.address, timeout=f"{READY_S:g}s") as c:
                self._wait(f"{workers} workers to register with the scheduler", self.workers,
                           lambda: len(c.scheduler_info()["workers"]) >= workers)
        except BaseException:
            self.close()
            raise

    def _start(self, name, argv, cwd):
        log = open(self.folder / f"{name}.log", "wb")
        try:
            return subprocess.Popen(argv, cwd=cwd, stdout=log, stderr=log)
        finally:
            log.close()

    def _wait(self, what, proc, ready):
        t0 = time.monotonic()
        while not ready():
            if proc.poll() is not None:
                raise ClusterNotReady(f"waiting for {what}: the process ended (exit code {proc.returncode}); "
                                      f"{self._tail(proc)}")
            if time.monotonic() - t0 > READY_S:
                raise ClusterNotReady(f"waiting for {what}: not ready after {READY_S:g} s; {self._tail(proc)}")
            time.sleep(0.05)

    def _tail(self, proc):
        name = "scheduler" if proc is self.scheduler else "workers"
        lines = (self.folder / f"{name}.log").read_text(errors="replace").splitlines()[-3:]
        return f"the end of {name}.log: " + " | ".join(lines)

    def kill_scheduler(self):
        self.scheduler.kill()  # this process's own child: no group, no namespace to prove

    def close(self):
        procs = [p for p in (self.workers, self.scheduler) if p is not None]
        for p in procs:
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
