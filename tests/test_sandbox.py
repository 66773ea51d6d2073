"""What each layer of orchestration/sandbox.py stops, measured with small hostile programs
(docs/security.md quotes this table). ``bwrap`` needs the Debian package bubblewrap, which
.ci/run installs; ``unshare`` is util-linux; ``none`` is rlimits, a session and, where this
process may make one, a pids control group."""
import os
import signal
import socket
import subprocess
import sys
import threading
import time

import pytest

from orchestration.sandbox import Limits, PidsCgroup, Sandbox, layer

LAYERS = ["bwrap", "unshare", "none"]
SMALL = Limits(memory_bytes=1 << 30, file_bytes=1 << 20, processes=16)


def _cgroup_available():
    cg = PidsCgroup.make(4)
    if cg:
        cg.kill_all()
    return cg is not None


def _run(tmp_path, ns, code, timeout=30, limits=SMALL):
    box = Sandbox(tmp_path / "box", limits, namespaces=ns)
    return box.run([sys.executable, "-c", code], timeout=timeout)


def _alive_with(token):
    """Processes whose command line holds ``token``."""
    found = []
    for cmdline in os.listdir("/proc"):
        if cmdline.isdigit():
            try:
                with open(f"/proc/{cmdline}/cmdline", "rb") as f:
                    if token.encode() in f.read():
                        found.append(int(cmdline))
            except OSError:
                pass
    return found


def test_the_namespace_layers_are_on_this_machine():
    """Not a skip: without them the measurements below mean nothing (apt-get install bubblewrap)."""
    assert layer("bwrap") == "bwrap" and layer("unshare") == "unshare" and layer() == "bwrap"


@pytest.mark.parametrize("ns, stopped", [("bwrap", True), ("unshare", False), ("none", False)])
def test_files_outside_the_folder(tmp_path, ns, stopped):
    target = tmp_path / "outside.txt"
    out = _run(tmp_path, ns, f"open({str(target)!r}, 'w').write('escaped')")
    assert target.exists() != stopped
    assert (out.returncode != 0) == stopped
    if stopped:
        assert "Read-only file system" in out.tail()


@pytest.mark.parametrize("ns, stopped", [("bwrap", True), ("unshare", True), ("none", False)])
def test_network(tmp_path, ns, stopped):
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen()
    server.settimeout(0.1)
    accepted, done = [], threading.Event()

    def accept():
        while not done.is_set():
            try:
                accepted.append(server.accept())
            except socket.timeout:
                pass
    listener = threading.Thread(target=accept)
    listener.start()
    port = server.getsockname()[1]
    out = _run(tmp_path, ns, f"import socket; socket.create_connection(('127.0.0.1', {port}), timeout=5)")
    time.sleep(0.2)
    done.set()
    listener.join()
    server.close()
    for conn, _ in accepted:
        conn.close()
    assert bool(accepted) != stopped and (out.returncode != 0) == stopped, out.tail()


@pytest.mark.parametrize("ns", LAYERS)
def test_daemons_do_not_outlive_the_sandbox(tmp_path, ns):
    """A setsid daemon leaves the process group; a namespace's init, or the pids control
    group, still ends it. Without either it would survive (then this test kills it)."""
    token = f"tdc-daemon-{tmp_path.name}-{ns}"
    code = ("import subprocess, sys; subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(300)', "
            f"{token!r}], start_new_session=True)")
    out = _run(tmp_path, ns, code)
    time.sleep(0.3)
    survivors = _alive_with(token)
    for pid in survivors:
        os.kill(pid, signal.SIGKILL)
    assert out.returncode == 0
    assert not survivors == (ns != "none" or _cgroup_available())


@pytest.mark.parametrize("ns", LAYERS)
def test_a_timeout_kills_everything_in_the_sandbox(tmp_path, ns):
    token = f"tdc-hang-{tmp_path.name}-{ns}"
    code = ("import os, subprocess, sys, time; subprocess.Popen([sys.executable, '-c', 'import time; "
            f"time.sleep(300)', {token!r}]); time.sleep(300)")
    t0 = time.perf_counter()
    out = _run(tmp_path, ns, code, timeout=1.0)
    assert out.timed_out and out.reason() == "timed out after 1 s" and time.perf_counter() - t0 < 10
    time.sleep(0.3)
    assert not _alive_with(token)


@pytest.mark.parametrize("ns", LAYERS)
def test_a_fork_bomb_is_capped(tmp_path, ns):
    """16 processes at most: by the pids control group (root too), else RLIMIT_NPROC (which
    the kernel does not apply to root)."""
    code = ("import os, time\nn = 0\nwhile n < 1000:\n    try:\n        pid = os.fork()\n"
            "    except OSError:\n        break\n    if pid == 0:\n        time.sleep(30)\n        os._exit(0)\n"
            "    n += 1\nprint(n)\n")
    out = _run(tmp_path, ns, code)
    forks = int((tmp_path / "box" / "stdout.log").read_text())
    capped = _cgroup_available() or os.geteuid() != 0
    assert out.returncode == 0 and (forks < 16 if capped else forks == 1000)


@pytest.mark.parametrize("ns", LAYERS)
def test_memory_is_capped(tmp_path, ns):
    out = _run(tmp_path, ns, "x = bytearray(2 << 30)")
    assert out.returncode == 1 and "MemoryError" in out.tail()


@pytest.mark.parametrize("ns", LAYERS)
def test_an_output_flood_ends_at_the_file_size_limit(tmp_path, ns):
    """1 GiB to stdout: the file stops at 1 MiB, and so does the writer (a C program dies of
    SIGXFSZ; Python ignores that signal and raises OSError 'File too large'); nothing grows
    in this process."""
    import resource
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    out = _run(tmp_path, ns, "import sys\nfor _ in range(1024): sys.stdout.buffer.write(bytes(1 << 20))")
    assert "File too large" in out.tail() and out.reason() == "exit code 1"
    assert (tmp_path / "box" / "stdout.log").stat().st_size == 1 << 20
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 50_000  # kB


@pytest.mark.parametrize("ns", ["bwrap", "unshare"])
def test_inside_a_namespace_the_caller_cannot_be_signalled(tmp_path, ns):
    """kill(-1), kill of a pid outside and kill of the parent reach only the sandbox's own
    processes (its init ignores them)."""
    sleeper = subprocess.Popen(["sleep", "30"])
    try:
        code = "import os, signal\n" + "".join(
            f"try:\n    os.kill({pid}, signal.SIGKILL)\nexcept OSError as e:\n    print(e)\n"
            for pid in ("-1", str(sleeper.pid), "os.getppid()")) + "print('alive')\n"
        out = _run(tmp_path, ns, code)
        assert sleeper.poll() is None  # a process outside is untouched
        assert out.returncode == 0 and "alive" in (tmp_path / "box" / "stdout.log").read_text()
    finally:
        sleeper.kill()


def test_an_isolated_run_writes_only_its_run_folder(fmus, third_party, tmp_path):
    """``--isolate``: the same run, its results in the run folder, while the FMU's attempt to
    write into the current folder fails; without --isolate the same FMU writes there."""
    import json
    from pathlib import Path
    root = Path(__file__).resolve().parent.parent
    (tmp_path / "s.yaml").write_text(
        f"extends: {root}/scenarios/paper/_base.yaml\nstop_time: 3.0\n"
        f"components:\n  controller: {{fmu: {third_party['Misbehaving']}, parameters: {{mode: 9}}}}\n")
    for isolate, escaped in ((True, False), (False, True)):
        out = tmp_path / f"out-{isolate}"
        done = subprocess.run([sys.executable, str(root / "orchestrate.py"), str(tmp_path / "s.yaml"), "--out", str(out),
                               "--quiet", "--plots", "none"] + (["--isolate"] if isolate else []),
                              cwd=tmp_path, capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        assert (tmp_path / "escaped.txt").exists() == escaped
        assert "tracking" in json.loads((out / "metrics.json").read_text())
        assert (out / "results.csv").read_text().count("\n") == 302
