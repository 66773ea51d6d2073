"""A process that runs third-party code (an FMU is executable code) in a sandbox:

    box = Sandbox(folder)                        # its logs go to folder/stdout.log, stderr.log
    outcome = box.run([python, "-m", ...], timeout=60)
    outcome.returncode, outcome.timed_out, outcome.reason()
    running = box.start(argv, pass_fds=[fd])     # the same, not waited for (a remote slave's server)

A layer that was asked for and cannot be made is refused (``SandboxUnavailable``, one
line naming what is missing), never replaced by less: ``layer("bwrap")`` is bwrap or an
error; ``layer("auto")`` is bwrap, else unshare, else an error, and ``Sandbox.layer`` says
which it chose; only ``"none"`` runs without namespaces, and only when asked for by name.

Layers:
- always: its own session and process group; limits on address space, CPU time, file size
  and processes (``Limits``, each clamped to the caller's own hard limit, and the clamping
  said in ``Sandbox.clamped``); an environment of a few allow-listed variables, not the
  caller's (no SSH_AUTH_SOCK, DBUS_SESSION_BUS_ADDRESS, tokens); stdout and stderr into
  files in the folder, created by this process before the sandbox starts and never
  followed through a symbolic link; on timeout, and when it ends, its whole process group
  is killed; when the thread that started it dies (its master killed, a Ctrl-C's kill of
  the harness's case process), it is killed too (the parent-death signal: without it, a
  controller hanging in a call outlived its master for ever under 'none' and 'unshare').
- a pids control group, where this process may make one (root, or a delegated cgroup): the
  process limit holds for root too, and every process it started is killed at the end.
- ``bwrap`` (Debian package bubblewrap): new user, PID, network, IPC and UTS namespaces with
  every capability dropped (as root too: with them, root inside could remount the host's
  file system writable); the system folders, the Python installation and this project
  read-only, nothing else of the host (no /home, /root, /run, /var, /tmp: no host Unix
  sockets, no other users' files); a private, size-limited /tmp as its only writable place
  (plus ``writable``), a private /dev with a size-limited /dev/shm, its own /proc, no
  network, and the sandbox's own init: when the main process ends, or this process kills
  the sandbox, every process in it dies, daemons (setsid) included.
- ``unshare`` (util-linux): PID and network namespaces (daemons die, no network), the
  capability bounding set emptied (setpriv); no read-only view of the files.
docs/security.md says what each layer stops, measured.
"""
from __future__ import annotations

import ctypes
import itertools
import os
import resource
import shutil
import signal
import stat
import subprocess
import sys
import time
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Callable, Iterable, Sequence

from . import owners
from .errors import BadInput

PROJECT = Path(__file__).resolve().parents[1]  # the folder that holds this package: bound read-only


class SandboxUnavailable(BadInput):
    """The layer asked for cannot be made on this machine (exit code 2: nothing ran)."""


@dataclass
class Limits:
    memory_bytes: int = 8 << 30      # address space of each process
    file_bytes: int = 256 << 20      # any one file it writes (its logs included)
    processes: int = 128             # more than the user has now (RLIMIT_NPROC counts per user)
    cpu_s: float | None = None       # CPU seconds of each process; None: the timeout + 10 s, or none
    scratch_bytes: int = 1 << 30     # its private /tmp (bwrap: a tmpfs in memory)
    shm_bytes: int = 64 << 20        # its /dev/shm (bwrap)


@dataclass
class Outcome:
    returncode: int
    timed_out: bool
    wall_time_s: float
    folder: Path
    limits: Limits
    timeout: float | None = None
    layer: str = "none"

    def reason(self) -> str | None:
        """Why the process failed, in a few words, or None if it exited 0 in time."""
        if self.timed_out:
            return f"timed out after {self.timeout:g} s"
        if self.returncode == 0:
            return None
        if self.returncode < 0:
            return signal_reason(-self.returncode)
        return f"exit code {self.returncode}"

    def full_logs(self) -> list[str]:
        """Its logs that reached the file-size limit (an output flood was cut there)."""
        return sorted(name for name in ("stdout.log", "stderr.log")
                      if _regular_size(self.folder / name) >= self.limits.file_bytes)

    def tail(self, name: str = "stderr.log", lines: int = 3, size: int = 4096) -> str:
        """The last lines of one of its logs (read from the end only: a log may be huge)."""
        return tail(self.folder / name, lines, size)


def signal_reason(sig: int) -> str:
    name = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else str(sig)
    why = {"SIGXFSZ": ": it wrote more than the file-size limit", "SIGXCPU": ": it used up its CPU time",
           "SIGKILL": " (out of memory, or killed from outside)"}.get(name, "")
    return f"killed by signal {name} ({sig}){why}"


def read_regular(path: Path, limit: int) -> bytes | None:
    """At most the last ``limit`` bytes of ``path`` if it is a regular file (a FIFO, a device
    or a symbolic link that code in a sandbox could have put there is not opened); None if
    it is not there or not regular."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
    except OSError:
        return None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            return None
        os.lseek(fd, max(0, st.st_size - limit), os.SEEK_SET)
        chunks, left = [], limit
        while left > 0:
            chunk = os.read(fd, min(left, 1 << 20))
            if not chunk:
                break
            chunks.append(chunk)
            left -= len(chunk)
        return b"".join(chunks)
    finally:
        os.close(fd)


def tail(path: Path, lines: int = 3, size: int = 4096) -> str:
    data = read_regular(path, size)
    if not data:
        return ""
    return " | ".join(l.strip() for l in data.decode(errors="replace").splitlines()[-lines:] if l.strip())


def _regular_size(path: Path) -> int:
    try:
        st = os.lstat(path)
    except OSError:
        return 0
    return st.st_size if stat.S_ISREG(st.st_mode) else 0


def create_log(path: Path) -> int:
    """A new, empty log file for writing, never through a link: an earlier file (or a link
    left in its place) is removed first, then the file is created exclusively."""
    try:
        os.unlink(path)
    except FileNotFoundError:
        pass
    return os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o644)


class PidsCgroup:
    """A control group of the pids controller (cgroup v1 or v2, where this process may make
    one): it caps the number of processes in it, whatever their user (root's RLIMIT_NPROC is
    not enforced), and knows every process in it, daemons included, to kill them."""

    ROOTS = (Path("/sys/fs/cgroup/pids"), Path("/sys/fs/cgroup/unified"), Path("/sys/fs/cgroup"))
    _made = itertools.count()

    def __init__(self, path: Path):
        self.path = path

    @classmethod
    def make(cls, limit: int) -> PidsCgroup | None:
        for root in cls.ROOTS:
            if not (root / "cgroup.procs").exists():
                continue
            path = root / f"tdc-cosim-{owners.tag()}-{next(cls._made)}"  # shared by every PID namespace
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

    def join(self, pid: int) -> None:
        """Process ``pid`` into the group: it and all it starts from then on belong to it.
        The sandbox's child joins before exec."""
        with open(self.path / "cgroup.procs", "w") as f:
            f.write(str(pid))

    def pids(self) -> list[int]:
        try:
            return [int(p) for p in (self.path / "cgroup.procs").read_text().split()]
        except OSError:
            return []

    def kill_all(self) -> None:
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
        for _ in range(50):  # the kernel frees the group once its last process is reaped
            try:
                self.path.rmdir()
                return
            except OSError:
                time.sleep(0.01)

    @classmethod
    def remove_stale(cls) -> None:
        """Groups of earlier processes of ours that are gone (killed before they cleaned up)."""
        for root in cls.ROOTS:
            for old in root.glob("tdc-cosim-*-*-*") if root.is_dir() else ():
                if owners.gone(old.name.removeprefix("tdc-cosim-").rsplit("-", 1)[0]):
                    try:
                        old.rmdir()
                    except OSError:
                        pass


RLIMITS = {"memory_bytes": resource.RLIMIT_AS, "file_bytes": resource.RLIMIT_FSIZE,
           "processes": resource.RLIMIT_NPROC, "cpu_s": resource.RLIMIT_CPU}


def clamp(limits: Limits) -> tuple[Limits, list[str]]:
    """``limits`` lowered to what the caller's own hard limits allow (a process cannot raise
    its hard limit: asking for more is an error in the child, after fork), and a note per
    limit that was lowered."""
    values, notes = dict(limits.__dict__), []
    for key, res in RLIMITS.items():
        want = values[key]
        hard = resource.getrlimit(res)[1]
        if want is None or hard == resource.RLIM_INFINITY or want <= hard:
            continue
        values[key] = type(want)(hard)
        notes.append(f"{key} {want:g} lowered to the caller's hard limit {hard:g}")
    return Limits(**values), notes


PR_SET_PDEATHSIG = 1  # prctl(2); kept across exec but for set-user-ID programs (bwrap has --die-with-parent)
_LIBC = ctypes.CDLL(None)  # loaded here: in the child between fork and exec, only calls


def _limit(limits: Limits, cpu: float | None, cgroup: PidsCgroup | None) -> Callable[[], None]:
    parent = os.getpid()

    def apply() -> None:  # in the child, before exec: only values already within the hard limits
        if _LIBC.prctl(PR_SET_PDEATHSIG, signal.SIGKILL) != 0 or os.getppid() != parent:  # its one argument: the signal
            os._exit(127)  # no signal to count on, or the parent is already gone: not started
        if cgroup:
            cgroup.join(os.getpid())
        resource.setrlimit(resource.RLIMIT_AS, (limits.memory_bytes, limits.memory_bytes))
        resource.setrlimit(resource.RLIMIT_FSIZE, (limits.file_bytes, limits.file_bytes))
        resource.setrlimit(resource.RLIMIT_NPROC, (limits.processes, limits.processes))  # not for root
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        if cpu:
            hard = resource.getrlimit(resource.RLIMIT_CPU)[1]
            soft = int(cpu) if hard == resource.RLIM_INFINITY else min(int(cpu), hard)
            resource.setrlimit(resource.RLIMIT_CPU, (soft, soft + 1 if hard == resource.RLIM_INFINITY else hard))
    return apply


NEVER_WHOLE = ("/", "/tmp", "/var", "/var/tmp", "/run", "/home", "/root", "/mnt", "/media", "/srv")


def _python_paths() -> list[Path]:
    """What a Python process of this installation reads: its prefixes and its import path,
    but never a whole host folder of other files (a script run from /tmp puts /tmp first on
    the import path: bound, it would hide the private /tmp and show the host's)."""
    paths = [sys.prefix, sys.base_prefix, sys.exec_prefix, sys.base_exec_prefix,
             os.path.dirname(sys.executable), os.path.dirname(os.path.realpath(sys.executable)),
             *[p for p in sys.path if p and os.path.isabs(p)], str(PROJECT)]
    return [Path(p) for p in dict.fromkeys(paths)
            if os.path.isdir(p) and os.path.realpath(p) not in NEVER_WHOLE]


SYSTEM = ("/usr", "/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32", "/etc", "/opt")


def _readable_binds(extra: Iterable[Path]) -> list[str]:
    """bwrap arguments for the read-only view: the system folders (their symbolic links as
    links), the Python installation, this project and ``extra``; outermost folders only."""
    args, bound = [], []
    for p in SYSTEM:
        if os.path.islink(p):
            args += ["--symlink", os.readlink(p), p]
        elif os.path.isdir(p):
            args += ["--ro-bind", p, p]
            bound.append(Path(p))
    for q in sorted({Path(os.path.realpath(x)) for x in [*_python_paths(), *extra]}, key=lambda x: len(x.parts)):
        if not any(q == b or b in q.parents for b in bound) and q.exists():
            args += ["--ro-bind", str(q), str(q)]
            bound.append(q)
    return args


def _bwrap(box: Sandbox, cwd: Path) -> list[str]:
    writable = [a for w in box.writable for a in ("--bind", str(w), str(w))]
    # the private /tmp first: what is bound later may lie under the host's /tmp (a virtual environment, an FMU)
    return ["bwrap", "--unshare-all", "--unshare-user", "--cap-drop", "ALL", "--die-with-parent", "--new-session",
            "--size", str(box.limits.scratch_bytes), "--tmpfs", "/tmp", *_readable_binds(box.readable),
            "--dev", "/dev", "--size", str(box.limits.shm_bytes), "--tmpfs", "/dev/shm", "--proc", "/proc",
            *writable, "--chdir", str(cwd), "--"]


def _unshare(box: Sandbox, cwd: Path) -> list[str]:
    user = [] if os.geteuid() == 0 else ["--map-root-user"]
    return ["unshare", *user, "--pid", "--fork", "--kill-child", "--net", "--mount-proc", "--",
            "setpriv", "--bounding-set", "-all", "--inh-caps", "-all", "--no-new-privs", "--", "setsid"]


PREFIXES = {"bwrap": _bwrap, "unshare": _unshare}
PACKAGES = {"bwrap": "bubblewrap", "unshare": "util-linux", "setpriv": "util-linux", "setsid": "util-linux"}
LAYERS = ("auto", "bwrap", "unshare", "none")


@lru_cache(maxsize=None)
def _probe(name: str, path: str) -> str | None:
    """None if layer ``name`` works here, else why not (``path``: the PATH it was looked up on)."""
    needed = ["bwrap"] if name == "bwrap" else ["unshare", "setpriv", "setsid"]
    for tool in needed:
        if shutil.which(tool, path=path) is None:
            return f"{tool} is not on the PATH (Debian package {PACKAGES[tool]})"
    box = Sandbox(Path("/"), namespaces="none")
    try:
        done = subprocess.run(PREFIXES[name](box, Path("/")) + ["true"], capture_output=True, timeout=30,
                              env={"PATH": path})
    except (OSError, subprocess.SubprocessError) as e:
        return f"{needed[0]} could not be started: {e}"
    if done.returncode != 0:
        first = (done.stderr.decode(errors="replace").strip().splitlines() or [f"exit code {done.returncode}"])[0]
        return f"{needed[0]} is installed but fails here: {first}"
    return None


def layer(wanted: str = "auto") -> str:
    """The namespace layer to use: ``wanted`` itself if this machine gives it ('auto': bwrap,
    else unshare), 'none' only if asked for; else SandboxUnavailable naming what is missing."""
    if wanted not in LAYERS:
        raise BadInput(f"sandbox layer {wanted!r}: expected one of {', '.join(LAYERS)}")
    if wanted == "none":
        return "none"
    path = os.environ.get("PATH", os.defpath)
    why = {name: _probe(name, path) for name in (["bwrap", "unshare"] if wanted == "auto" else [wanted])}
    for name, problem in why.items():
        if problem is None:
            return name
    if wanted == "auto":
        raise SandboxUnavailable(f"no sandbox layer works on this machine: {why['bwrap']}; {why['unshare']}; "
                                 f"install bubblewrap (apt-get install bubblewrap)")
    raise SandboxUnavailable(f"the sandbox layer '{wanted}' is not available: {why[wanted]}")


ENVIRONMENT = ("LANG", "LC_ALL", "LC_CTYPE", "TZ", "PYTHONHASHSEED")  # passed on where set


class Sandbox:
    """``folder``: where its logs go (this process writes them; the sandboxed code does not
    get the folder); ``namespaces``: 'auto', 'bwrap', 'unshare' or 'none'; ``writable``:
    host folders it may write (bwrap; by default none but its private /tmp); ``readable``:
    more files or folders it may read (bwrap); ``env``: variables to set, beside the few
    allow-listed ones. The layer is decided here, once: a layer it cannot make is an error."""

    def __init__(self, folder: Path | str, limits: Limits | None = None, namespaces: str = "auto",
                 writable: Sequence[Path | str] = (), readable: Sequence[Path | str] = (),
                 env: dict[str, str] | None = None):
        self.folder = Path(folder).resolve()
        self.limits, self.clamped = clamp(limits or Limits())
        self.namespaces = namespaces
        self.layer = layer(namespaces)
        self.writable = [Path(w).resolve() for w in writable]
        self.readable = [Path(r).resolve() for r in readable]
        self.env = dict(env or {})

    def environment(self, tmp: Path) -> dict[str, str]:
        env = {k: os.environ[k] for k in ENVIRONMENT if k in os.environ}
        env.update(PATH=f"{os.path.dirname(sys.executable)}:/usr/local/bin:/usr/bin:/bin", HOME=str(tmp),
                   TMPDIR=str(tmp), PYTHONPATH=str(PROJECT), PYTHONDONTWRITEBYTECODE="1")
        env.update(self.env)
        return env

    def start(self, argv: Sequence[str], timeout: float | None = None, cwd: Path | str | None = None,
              pass_fds: Sequence[int] = (), stdio: int | None = None) -> Running:
        """Start ``argv`` in the sandbox; its stdout and stderr go to stdout.log and
        stderr.log in the folder (``stdio``: a descriptor that is its stdin and stdout instead,
        a server's connection). ``timeout`` sets the CPU limit when Limits.cpu_s is None."""
        self.folder.mkdir(parents=True, exist_ok=True)
        if self.layer == "bwrap":
            tmp = Path("/tmp")  # its private tmpfs
        else:  # no private mount: a fresh folder beside its logs, removed at the end
            tmp = self.folder / "tmp"
            shutil.rmtree(tmp, ignore_errors=True)
            tmp.mkdir()
        cwd = Path(cwd).resolve() if cwd else tmp
        prefix = PREFIXES[self.layer](self, cwd) if self.layer != "none" else []
        cpu = self.limits.cpu_s if self.limits.cpu_s is not None else (timeout + 10 if timeout else None)
        PidsCgroup.remove_stale()
        cgroup = PidsCgroup.make(self.limits.processes)
        out = err = -1
        try:
            out, err = create_log(self.folder / "stdout.log"), create_log(self.folder / "stderr.log")
            proc = subprocess.Popen(prefix + list(argv), stdin=subprocess.DEVNULL if stdio is None else stdio,
                                    stdout=out if stdio is None else stdio, stderr=err,
                                    cwd=str(cwd) if self.layer != "bwrap" else "/", env=self.environment(tmp),
                                    start_new_session=True, pass_fds=tuple(pass_fds),
                                    preexec_fn=_limit(self.limits, cpu, cgroup))
        except BaseException:
            if cgroup:
                cgroup.kill_all()
            raise
        finally:
            for fd in (out, err):
                if fd >= 0:
                    os.close(fd)
        return Running(self, proc, cgroup, tmp if self.layer != "bwrap" else None, timeout)

    def run(self, argv: Sequence[str], timeout: float | None = None, cwd: Path | str | None = None) -> Outcome:
        """Run ``argv`` in the sandbox until it ends or ``timeout`` s pass."""
        running = self.start(argv, timeout, cwd)
        try:
            return running.wait(timeout)
        finally:
            running.kill()


class Running:
    """A sandboxed process that was started: ``wait``, ``kill`` (everything it started),
    ``outcome``; ``pid`` is the host pid of the outermost process (bwrap, unshare, or the
    command itself without namespaces)."""

    def __init__(self, box: Sandbox, proc: subprocess.Popen, cgroup: PidsCgroup | None, tmp: Path | None,
                 timeout: float | None):
        self.box, self.proc, self.cgroup, self.tmp, self.timeout = box, proc, cgroup, tmp, timeout
        self.pid = proc.pid
        self.t0 = time.perf_counter()
        self.timed_out = False
        self.killed = False

    def command_pid(self) -> int:
        """The host pid of the command itself: the innermost of the chain of only children
        that the namespace layer starts above it (bwrap's init, unshare's fork, setsid)."""
        pid, depth = self.pid, {"bwrap": 2, "unshare": 1, "none": 0}[self.box.layer]
        for _ in range(depth):
            deadline = time.perf_counter() + 10
            while True:
                kids = _children(pid)
                if kids or time.perf_counter() > deadline:
                    break
                time.sleep(0.001)
            if not kids:
                break
            pid = kids[0]
        return pid

    def wait(self, timeout: float | None = None) -> Outcome:
        try:
            self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.timed_out = True
        return self.outcome()

    def kill(self) -> None:
        """Everything it started, gone (also on Ctrl-C here: the sandbox goes with us)."""
        if self.killed:
            return
        self.killed = True
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)  # its group: without namespaces, its forked children
        except (ProcessLookupError, PermissionError):
            pass
        self.proc.wait()
        if self.cgroup:
            self.cgroup.kill_all()  # what it left anywhere (setsid daemons too)
        if self.tmp:
            shutil.rmtree(self.tmp, ignore_errors=True)

    def outcome(self) -> Outcome:
        code = self.proc.returncode if self.proc.returncode is not None else 0
        if self.box.layer == "bwrap" and code > 128:  # bwrap exits 128 + N when its command died of signal N
            code = -(code - 128)
        return Outcome(code, self.timed_out, time.perf_counter() - self.t0, self.box.folder, self.box.limits,
                       self.timeout, self.box.layer)


def _children(pid: int) -> list[int]:
    try:
        return [int(p) for p in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]
    except OSError:
        return []
