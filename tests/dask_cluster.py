"""A real Dask cluster on the loopback address, for the campaign tests.

    with LocalCluster(folder, workers=2) as cluster:   # cluster.address: tcp://127.0.0.1:PORT
        ...
    LocalCluster(folder, wrap=["bwrap", ...])          # the workers inside a sandbox command

The scheduler and the worker processes (one thread each) are started as subprocesses and
stopped when it closes; ``kill_scheduler()`` takes the scheduler away mid-campaign.
"""
import json
import subprocess
import sys
import time


class LocalCluster:
    def __init__(self, folder, workers=2, wrap=(), cwd=None):
        sched_file = folder / "scheduler.json"
        quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
        self.scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host",
                                           "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file",
                                           str(sched_file)], cwd=folder, **quiet)
        for _ in range(300):
            if sched_file.exists() and sched_file.stat().st_size:
                break
            time.sleep(0.1)
        self.address = json.loads(sched_file.read_text())["address"]
        assert self.address.startswith("tcp://127.0.0.1:")
        self.workers = subprocess.Popen([*wrap, sys.executable, "-m", "distributed.cli.dask_worker", self.address,
                                         "--nworkers", str(workers), "--nthreads", "1", "--host", "127.0.0.1",
                                         "--no-dashboard"], cwd=cwd or folder, **quiet)
        from distributed import Client
        with Client(self.address, timeout="60s") as c:
            c.wait_for_workers(workers, timeout=120)

    def kill_scheduler(self):
        self.scheduler.kill()

    def close(self):
        for p in (self.workers, self.scheduler):
            p.terminate()
        for p in (self.workers, self.scheduler):
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
