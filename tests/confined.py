"""Processes that a test may signal without any risk to the machine: each is started in a
PID namespace of its own (util-linux unshare), and every signal a test sends to a process
group or beyond first proves that each process it would reach is in a namespace the test
made, else the test fails with a clear message and nothing is sent.

    proc = confined.popen([sys.executable, "orchestrate.py", ...], stdout=PIPE)
    confined.signal_group(proc, signal.SIGINT)    # the command and what it started, only

Inside, the command runs under a small init that ignores the signals a test sends (so that
the command receives each once, from the group signal, as from a terminal) and exits with
the command's exit code (128 + N if it died of signal N).

Signalling one's own unreaped child by its pid (``proc.kill()``) needs no proof: that pid
cannot have been given to another process. Everything else goes through here.
"""
from __future__ import annotations

import os
import shutil
import signal as signals
import subprocess
import sys
from pathlib import Path

INIT = """import signal, subprocess, sys
for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT):
    signal.signal(s, lambda *a: None)
code = subprocess.call(sys.argv[1:])
sys.exit(128 - code if code < 0 else code)
"""


def namespace(pid: int | str = "self") -> str:
    return os.readlink(f"/proc/{pid}/ns/pid")


def popen(argv: list[str], **kwargs) -> subprocess.Popen:
    """``argv`` in a new PID namespace and session; a Popen whose group holds the namespace's
    processes and the unshare process (this process's child) above them."""
    user = [] if os.geteuid() == 0 else ["--map-root-user"]
    unshare = shutil.which("unshare")  # found here: the command's own PATH may be made to lack tools
    assert unshare, "util-linux's unshare is not on the PATH: a test cannot confine what it signals"
    return subprocess.Popen([unshare, *user, "--pid", "--fork", "--kill-child", "--mount-proc", "--",
                             sys.executable, "-c", INIT, *argv], start_new_session=True, **kwargs)


def _group(pgid: int) -> list[int]:
    members = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                fields = Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[2]) == pgid:
                members.append(int(entry))
    return members


def prove(proc: subprocess.Popen) -> list[int]:
    """The processes a signal to ``proc``'s group reaches, each proven to be ``proc`` itself
    (this process's child) or inside a PID namespace other than this process's; an
    AssertionError naming the others otherwise."""
    if proc.poll() is not None:
        return []  # it has ended: there is nothing left to signal
    assert os.getpgid(proc.pid) == proc.pid, f"process {proc.pid} does not lead its own group: not started by popen()"
    ours = namespace()
    members = _group(proc.pid)
    outside = []
    for pid in members:
        try:
            inside = namespace(pid) != ours
        except OSError:
            continue  # gone
        if pid != proc.pid and not inside:
            outside.append(pid)
    assert not outside, (f"refusing to signal group {proc.pid}: processes {outside} are in this test's own PID "
                         f"namespace, not in one the test made")
    return members


def signal_group(proc: subprocess.Popen, sig: int = signals.SIGINT) -> None:
    """``sig`` to the group of ``proc`` (made by popen()), once proven confined; nothing if it has ended."""
    if prove(proc):
        os.killpg(proc.pid, sig)
