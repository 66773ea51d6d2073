"""A process that runs third-party code (an FMU is executable code) in a sandbox:

    box = Sandbox(folder)                      # the one folder it may write
    outcome = box.run([python, "-m", ...], timeout=60)
    outcome.returncode, outcome.timed_out, outcome.reason()

Layers, each where the machine has it (``layer()`` says which one this machine gives):
- always: its own session and process group; limits on address space, CPU time, file size
  and processes (``Limits``); stdout and stderr into files in the folder (bounded by the
  file-size limit), never into this process's memory; on timeout, and when it ends, its
  whole process group is killed.
- a pids control group, where this process may make one (root, or a delegated cgroup): the
  process limit holds for root too, and every process it started is killed at the end.
- ``bwrap`` (Debian package bubblewrap): new user, PID, network, IPC and UTS namespaces, a
  read-only view of the whole system with only ``folder`` writable, a private /dev and
  /proc, no network, and the sandbox's own init: when the main process ends, or this
  process kills the sandbox, every process in it dies, daemons (setsid) included.
- ``unshare`` (util-linux), when bwrap is missing: PID and network namespaces (daemons die,
  no network), no read-only view of the files.
docs/security.md says what each layer stops, measured.
"""
import itertools
import os
import shutil
import signal
import subprocess
import time
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path


@dataclass
class Limits:
    memory_bytes: int = 8 << 30      # address space of each process
    file_bytes: int = 256 << 20      # any one file it writes (its logs included)
    processes: int = 128             # more than the user has now (RLIMIT_NPROC counts per user)
    cpu_s: float = None              # CPU seconds of each process; None: the timeout + 10 s


@dataclass
class Outcome:
    returncode: int
    timed_out: bool
    wall_time_s: float
    folder: Path
    limits: Limits
    timeout: float = None

    def reason(self):
        """Why the process failed, in a few words, or None if it exited 0 in time."""
        if self.timed_out:
            return f"timed out after {self.timeout:g} s"
        if self.returncode == 0:
            return None
        if self.returncode < 0:
            sig = -self.returncode
            name = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else str(sig)
            why = {"SIGXFSZ": ": it wrote more than the file-size limit", "SIGXCPU": ": it used up its CPU time",
                   "SIGKILL": " (out of memory, or killed from outside)"}.get(name, "")
            return f"killed by signal {name} ({sig}){why}"
        return f"exit code {self.returncode}"

    def full_logs(self):
        """Its files that reached the file-size limit (an output flood was cut there)."""
        return sorted(p.name for p in self.folder.glob("*.log") if p.stat().st_size >= self.limits.file_bytes)

    def tail(self, name="stderr.log", lines=3, size=4096):
        """The last lines of one of its logs (read from the end only: a log may be huge)."""
        path = self.folder / name
        if not path.exists():
            return ""
        with open(path, "rb") as f:
            f.seek(max(0, path.stat().st_size - size))
            text = f.read().decode(errors="replace")
        return " | ".join(l.strip() for l in text.splitlines()[-lines:] if l.strip())


class PidsCgroup:
    """A control group of the pids controller (cgroup v1 or v2, where this process may make
    one): it caps the number of processes in it, whatever their user (root's RLIMIT_NPROC is
    not enforced), and knows every process in it, daemons included, to kill them."""

    ROOTS = (Path("/sys/fs/cgroup/pids"), Path("/sys/fs/cgroup/unified"), Path("/sys/fs/cgroup"))
    _made = itertools.count()

    def __init__(self, path):
        self.path = path

    @classmethod
    def make(cls, limit):
        for root in cls.ROOTS:
            if not (root / "cgroup.procs").exists():
                continue
            path = root / f"tdc-cosim-{os.getpid()}-{next(cls._made)}"
            try:
                path.mkdir()
            except OSError:
                continue
            try:
                (path / "pids.max").write_text(str(limit))
                return cls(path)
            except OSError:  # no pids controller here
                path.rmdir()
        return None

    def join(self):  # in the child, before exec: it and all it starts belong to the group
        with open(self.path / "cgroup.procs", "w") as f:
            f.write(str(os.getpid()))

    def pids(self):
        try:
            return [int(p) for p in (self.path / "cgroup.procs").read_text().split()]
        except OSError:
            return []

    def kill_all(self):
        for _ in range(100):  # a process may fork while we kill: until the group is empty
            pids = self.pids()
            if not pids:
                break
            for pid in pids:
                try:
                    os.kill(pid, signal.SIGKILL)
                except (ProcessLookupError, PermissionError):
                    pass
            time.sleep(0.01)
        try:
            self.path.rmdir()
        except OSError:
            pass


def _limit(limits, timeout, cgroup):
    import resource
    cpu = limits.cpu_s if limits.cpu_s is not None else (timeout + 10 if timeout else None)

    def apply():  # in the child, before exec
        if cgroup:
            cgroup.join()
        resource.setrlimit(resource.RLIMIT_AS, (limits.memory_bytes, limits.memory_bytes))
        resource.setrlimit(resource.RLIMIT_FSIZE, (limits.file_bytes, limits.file_bytes))
        resource.setrlimit(resource.RLIMIT_NPROC, (limits.processes, limits.processes))  # not for root
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        if cpu:
            resource.setrlimit(resource.RLIMIT_CPU, (int(cpu), int(cpu) + 1))
    return apply


def _bwrap(writable, cwd):
    binds = [a for w in writable for a in ("--bind", str(w), str(w))]
    return ["bwrap", "--unshare-all", "--die-with-parent", "--new-session", "--ro-bind", "/", "/",
            "--dev", "/dev", "--proc", "/proc", *binds, "--chdir", str(cwd), "--"]


def _unshare(writable, cwd):
    user = [] if os.geteuid() == 0 else ["--map-root-user"]
    return ["unshare", *user, "--pid", "--fork", "--kill-child", "--net", "--mount-proc", "--", "setsid"]


PREFIXES = {"bwrap": _bwrap, "unshare": _unshare}


@lru_cache(maxsize=None)
def layer(wanted="auto"):
    """The namespace layer this machine gives: 'bwrap', 'unshare' or 'none' (tried once)."""
    names = ["bwrap", "unshare"] if wanted == "auto" else [wanted] if wanted != "none" else []
    probe = Path("/")
    for name in names:
        if shutil.which(name) is None:
            continue
        try:
            ok = subprocess.run(PREFIXES[name]([probe], probe) + ["true"], capture_output=True, timeout=30).returncode == 0
        except (OSError, subprocess.SubprocessError):
            ok = False
        if ok:
            return name
    return "none"


class Sandbox:
    """``folder``: its logs, its temporary folder, and what it may write; ``writable``: more
    folders it may write; ``namespaces``: 'auto', 'bwrap', 'unshare' or 'none'."""

    def __init__(self, folder, limits=None, namespaces="auto", writable=()):
        self.folder = Path(folder).resolve()
        self.limits = limits or Limits()
        self.namespaces = namespaces
        self.writable = [self.folder] + [Path(w).resolve() for w in writable]

    def run(self, argv, timeout=None, cwd=None, env=None):
        """Run ``argv`` in the sandbox until it ends or ``timeout`` s pass; its stdout and
        stderr go to stdout.log and stderr.log in the folder."""
        self.folder.mkdir(parents=True, exist_ok=True)
        tmp = self.folder / "tmp"  # its private temporary folder
        tmp.mkdir(exist_ok=True)
        env = dict(os.environ if env is None else env, TMPDIR=str(tmp))
        cwd = Path(cwd or self.folder).resolve()
        name = layer(self.namespaces)
        prefix = PREFIXES[name](self.writable, cwd) if name != "none" else []
        cgroup = PidsCgroup.make(self.limits.processes)
        t0 = time.perf_counter()
        try:
            with open(self.folder / "stdout.log", "wb") as out, open(self.folder / "stderr.log", "wb") as err:
                proc = subprocess.Popen(prefix + list(argv), stdin=subprocess.DEVNULL, stdout=out, stderr=err,
                                        cwd=str(cwd), env=env, start_new_session=True,
                                        preexec_fn=_limit(self.limits, timeout, cgroup))
            timed_out = False
            try:
                proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                timed_out = True
            finally:  # also on Ctrl-C here: the sandbox goes with us
                _kill_group(proc.pid)  # what it left in its group (without namespaces, its forked children)
                proc.wait()
        finally:
            if cgroup:
                cgroup.kill_all()  # what it left anywhere (setsid daemons too)
            shutil.rmtree(tmp, ignore_errors=True)
        code = proc.returncode
        if name == "bwrap" and code > 128:  # bwrap exits 128 + N when its command died of signal N
            code = -(code - 128)
        return Outcome(code, timed_out, time.perf_counter() - t0, self.folder, self.limits, timeout)


def _kill_group(pgid):
    try:
        os.killpg(pgid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
