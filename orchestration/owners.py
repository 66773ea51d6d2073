"""Who owns a per-process thing on ground that processes share (a work folder in the
temporary folder, a pids control group): its name carries the owner's PID namespace and
pid, so that a process judges only owners it can see. A pid alone is not enough: two PID
namespaces over one /tmp (a container's, `unshare --pid` as the mutation run uses it)
reuse the same numbers, and a process of one would take the other's living owners for
gone (seen: a test's unpacked FMU removed under it by a process in another namespace)."""
from __future__ import annotations

import os


def pid_namespace() -> int:
    """This process's PID namespace, by the inode of /proc/self/ns/pid (0 where there is
    no such file: then every tag is of namespace 0)."""
    try:
        return os.stat("/proc/self/ns/pid").st_ino
    except OSError:
        return 0


def tag(pid: int | None = None) -> str:
    """``<namespace>-<pid>`` of this process (or of ``pid``, a process of this namespace)."""
    return f"{pid_namespace()}-{os.getpid() if pid is None else pid}"


def gone(text: str) -> bool:
    """Whether ``text`` is a tag of a process of this namespace that is no longer alive;
    False for anything else (a tag of another namespace cannot be judged from here)."""
    ns, _, pid = text.partition("-")
    return ns.isdigit() and pid.isdigit() and int(ns) == pid_namespace() and not alive(int(pid))


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's
        return True
    return True
