"""What each layer of orchestration/sandbox.py stops, measured with small hostile programs
(docs/security.md quotes this table), and that a layer that cannot be made is refused.
``bwrap`` needs the Debian package bubblewrap (scripts/setup.sh installs it); ``unshare``
is util-linux; ``none`` is rlimits, a session and, where this process may make one, a pids
control group.

Every test that signals or kills processes outside its own first proves that it is
confined: the hostile code checks that its PID namespace is not the test's before it
kills (tests/confined.py for the tests that signal groups)."""
import os
import resource
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import confined
import pytest

from orchestration import owners
from orchestration.errors import BadInput
from orchestration.sandbox import Limits, Outcome, PidsCgroup, Sandbox, SandboxUnavailable, layer, read_regular, tail

ROOT = Path(__file__).resolve().parent.parent
LAYERS = ["bwrap", "unshare", "none"]
SMALL = Limits(memory_bytes=1 << 30, file_bytes=1 << 20, processes=16, scratch_bytes=64 << 20, shm_bytes=16 << 20)


def _cgroup_available():
    cg = PidsCgroup.make(4)
    if cg:
        cg.kill_all()
    return cg is not None


def _run(tmp_path, ns, code, timeout=30, limits=SMALL, **kw):
    box = Sandbox(tmp_path / "box", limits, namespaces=ns, **kw)
    return box.run([sys.executable, "-c", code], timeout=timeout)


def _stdout(tmp_path):
    return (tmp_path / "box" / "stdout.log").read_text()


def _alive_with(token):
    """Processes whose command line holds ``token``."""
    found = []
    for pid in os.listdir("/proc"):
        if pid.isdigit():
            try:
                with open(f"/proc/{pid}/cmdline", "rb") as f:
                    if token.encode() in f.read():
                        found.append(int(pid))
            except OSError:
                pass
    return found


def test_the_namespace_layers_are_on_this_machine():
    """Not a skip: without them the measurements below mean nothing, and each of them fails
    with SandboxUnavailable rather than run with less (scripts/setup.sh installs bubblewrap)."""
    assert layer("bwrap") == "bwrap" and layer("unshare") == "unshare" and layer() == "bwrap"


HIDDEN = """
import json, os, sys
from orchestration.sandbox import Sandbox, SandboxUnavailable
out = {}
for ns in ("bwrap", "auto"):
    try:
        box = Sandbox("box-" + ns, namespaces=ns)
    except SandboxUnavailable as e:
        out[ns] = "refused: " + str(e)
        continue
    out[ns] = "chose " + box.layer
    # only reached if a layer was made: kill(-1) inside a namespace is harmless; the code
    # refuses to kill where its PID namespace is ours (it would be: the sandbox failed)
    box.run([sys.executable, "-c", "import os, signal\\n"
             "if os.readlink('/proc/self/ns/pid') != %r:\\n    os.kill(-1, signal.SIGKILL)"
             % os.readlink("/proc/self/ns/pid")], timeout=30)
print(json.dumps(out))
"""


@pytest.mark.parametrize("path, expected", [
    ("nothing", {"bwrap": "refused: the sandbox layer 'bwrap' is not available: bwrap is not on the PATH (Debian "
                          "package bubblewrap)",
                 "auto": "refused: no sandbox layer works on this machine: bwrap is not on the PATH"}),
    ("unshare only", {"bwrap": "refused: the sandbox layer 'bwrap' is not available: bwrap is not on the PATH",
                      "auto": "chose unshare"}),
])
def test_a_layer_that_cannot_be_made_is_refused_never_run_with_less(tmp_path, path, expected):
    """Issue 26, 1: without bwrap on the PATH, Sandbox(namespaces='bwrap') refused in one line
    naming the package, 'auto' chooses what it can and says so, and with nothing it refuses
    too. Run in a PID namespace this test makes (confined.popen), so that even a sandbox that
    ran with less could not reach this machine's processes."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    if path == "unshare only":
        for tool in ("unshare", "setpriv", "setsid", "true"):
            (bin_dir / tool).symlink_to(f"/usr/bin/{tool}")
    proc = confined.popen([sys.executable, "-c", HIDDEN], cwd=tmp_path, stdout=subprocess.PIPE, text=True,
                          env={**os.environ, "PATH": str(bin_dir), "PYTHONPATH": str(ROOT)})
    out, _ = proc.communicate(timeout=120)
    import json
    got = json.loads(out)
    for ns, words in expected.items():
        assert got[ns].startswith(words), got[ns]


@pytest.mark.parametrize("command, way_around", [
    (["validate", str(ROOT / "build" / "fmus" / "TDCController.fmu")], "--no-sandbox"),
    ([str(ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml"), "--isolate"], "run without --isolate"),
])
def test_validate_and_isolate_refuse_without_bubblewrap_naming_it_and_the_way_around(fmus, tmp_path, command,
                                                                                   way_around):
    """Issue 26, 1: validate, or a run with --isolate, on a machine where bwrap cannot
    sandbox: exit 2, one line naming bubblewrap and the way to run without it, nothing run.
    In a PID namespace of the test's own, bwrap hidden from the PATH."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    proc = confined.popen([sys.executable, str(ROOT / "orchestrate.py"), *command, "--out", str(tmp_path / "out")],
                          cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          env={**os.environ, "PATH": str(bin_dir)})
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 2, err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and "bubblewrap" in lines[0] and way_around in lines[0], err
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


def test_files_outside_the_sandbox_are_read_only_or_not_there(tmp_path):
    """bwrap: this project (bound read-only) cannot be written, and a host folder that is not
    bound (this test's, under the host's /tmp) is not there at all."""
    token = f"escaped-{os.getpid()}.txt"
    target = ROOT / token
    try:
        out = _run(tmp_path, "bwrap", f"open({str(target)!r}, 'w').write('escaped')")
        assert not target.exists() and out.returncode == 1 and "Read-only file system" in out.tail()
        out = _run(tmp_path, "bwrap", f"print(__import__('os').path.exists({str(tmp_path)!r}))")
        assert out.returncode == 0 and _stdout(tmp_path).strip() == "False"
    finally:
        target.unlink(missing_ok=True)


@pytest.mark.parametrize("ns", ["unshare", "none"])
def test_without_bwrap_files_outside_are_written(tmp_path, ns):
    """The layers without a file-system view stop no writes (docs/security.md says so)."""
    target = tmp_path / "outside.txt"
    out = _run(tmp_path, ns, f"open({str(target)!r}, 'w').write('escaped')")
    assert target.exists() and out.returncode == 0


@pytest.mark.parametrize("ns", ["bwrap", "unshare"])
def test_root_inside_has_no_capabilities_and_cannot_remount_the_host(tmp_path, ns):
    """Issue 26, found while fixing item 1: as root, bwrap kept every capability, and
    `mount -o remount,bind,rw /` made the host's file system writable from inside. Now the
    capability sets are empty, and the remount fails."""
    code = ("import subprocess\nprint(open('/proc/self/status').read().split('CapEff:')[1].split()[0])\n"
            "print(subprocess.run(['mount', '-o', 'remount,bind,rw', '/'], capture_output=True).returncode)\n")
    out = _run(tmp_path, ns, code)
    cap, remount = _stdout(tmp_path).split()
    assert out.returncode == 0 and int(cap, 16) == 0 and remount != "0"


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


@pytest.mark.parametrize("ns, stopped", [("bwrap", True), ("none", False)])
def test_host_unix_sockets_are_out_of_reach(tmp_path, ns, stopped, monkeypatch):
    """Issue 26, 6.4: a path socket on the host (here under /tmp, where ssh-agent and X11 put
    theirs; /run and /var are not bound either) accepted connect() from the sandbox, and its
    path reached the sandbox in the environment. Now neither: the environment is an
    allow-list, whatever the layer."""
    path = tmp_path / "agent.sock"
    server = socket.socket(socket.AF_UNIX)
    server.bind(str(path))
    server.listen()
    monkeypatch.setenv("SSH_AUTH_SOCK", str(path))
    code = ("import os, socket\nprint('SSH_AUTH_SOCK' in os.environ)\ns = socket.socket(socket.AF_UNIX)\n"
            f"try:\n    s.connect({str(path)!r}); print('connected')\nexcept OSError as e:\n    print('refused')\n")
    try:
        out = _run(tmp_path, ns, code)
    finally:
        server.close()
    env, connect = _stdout(tmp_path).split()
    assert out.returncode == 0 and env == "False" and (connect == "refused") == stopped


def test_dev_shm_and_tmp_are_size_limited_in_memory(tmp_path):
    """Issue 26, 6.6: /dev/shm was a tmpfs of half the machine's memory, outside RLIMIT_AS.
    Now /dev/shm and the private /tmp stop at their sizes (16 and 64 MiB here): writing 4
    times as much fails with 'No space left on device'."""
    code = ("import sys\nfor path, size in (('/dev/shm/x', 64 << 20), ('/tmp/x', 256 << 20)):\n"
            "    try:\n        with open(path, 'wb') as f:\n            for _ in range(size >> 20): f.write(bytes(1 << 20))\n"
            "        print('wrote')\n    except OSError as e:\n        print(e.errno)\n")
    limits = Limits(memory_bytes=1 << 30, file_bytes=1 << 30, scratch_bytes=64 << 20, shm_bytes=16 << 20)
    out = _run(tmp_path, "bwrap", code, limits=limits)
    import errno
    assert out.returncode == 0 and _stdout(tmp_path).split() == [str(errno.ENOSPC)] * 2, _stdout(tmp_path)


@pytest.mark.parametrize("ns", LAYERS)
def test_daemons_do_not_outlive_the_sandbox(tmp_path, ns):
    """A setsid daemon leaves the process group; a namespace's init, or the pids control
    group, still ends it. Without either it would survive (then this test kills it: it is
    this test's own process, found by a token in its command line)."""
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
def test_the_command_pid_is_the_command_itself_below_the_layers_processes(tmp_path, ns):
    """Running.command_pid, asked at once after the start (the layer may not have forked
    yet): the host pid whose command line becomes the command's own once the layer's tools
    have exec'd it, found by a token in it (bwrap's init and unshare's fork above it keep
    other command lines)."""
    token = f"tdc-command-{tmp_path.name}-{ns}"
    running = Sandbox(tmp_path / "box", SMALL, namespaces=ns).start(
        [sys.executable, "-c", "import time; time.sleep(30)", token], timeout=30)
    try:
        pid = running.command_pid()
        deadline = time.monotonic() + 10
        while True:  # the pid is the command's from the start; its command line is once exec'd
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                argv = f.read().split(b"\0")
            if token.encode() in argv or time.monotonic() > deadline:
                break
            time.sleep(0.01)
        assert argv[-2:] == [token.encode(), b""], argv
        assert (pid == running.pid) is (ns == "none")
    finally:
        running.kill()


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
    forks = int(_stdout(tmp_path))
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
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    out = _run(tmp_path, ns, "import sys\nfor _ in range(1024): sys.stdout.buffer.write(bytes(1 << 20))")
    assert "File too large" in out.tail() and out.reason() == "exit code 1"
    assert (tmp_path / "box" / "stdout.log").stat().st_size == 1 << 20
    assert out.full_logs() == ["stdout.log"]
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 50_000  # kB


@pytest.mark.parametrize("ns", ["bwrap", "unshare"])
def test_inside_a_namespace_the_caller_cannot_be_signalled(tmp_path, ns):
    """kill(-1), kill of a pid outside and kill of the parent reach only the sandbox's own
    processes. The hostile code first proves it is confined: it kills only where its PID
    namespace is not this test's (else it says so and the test fails, having killed nothing)."""
    sleeper = subprocess.Popen(["sleep", "30"])
    try:
        code = (f"import os, signal\nif os.readlink('/proc/self/ns/pid') == {confined.namespace()!r}:\n"
                f"    print('not confined'); raise SystemExit(3)\n") + "".join(
            f"try:\n    os.kill({pid}, signal.SIGKILL)\nexcept OSError as e:\n    print(e)\n"
            for pid in ("-1", str(sleeper.pid), "os.getppid()")) + "print('alive')\n"
        out = _run(tmp_path, ns, code)
        assert "not confined" not in _stdout(tmp_path)
        assert sleeper.poll() is None  # a process outside is untouched
        assert out.returncode == 0 and "alive" in _stdout(tmp_path)
    finally:
        sleeper.kill()


def test_limits_above_the_callers_are_lowered_and_said(tmp_path):
    """Issue 26, 4: under a caller's hard limit of 6 GiB of address space the sandbox asked
    for 8 GiB and failed in preexec_fn with a traceback. Now each limit is lowered to the
    caller's and Sandbox.clamped says so; the sandboxed code runs under it."""
    code = ("import resource, sys\nsys.path.insert(0, %r)\nresource.setrlimit(resource.RLIMIT_AS, (6 << 30, 6 << 30))\n"
            "from orchestration.sandbox import Sandbox\nbox = Sandbox(%r, namespaces='bwrap')\nprint(box.clamped)\n"
            "o = box.run([sys.executable, '-c', 'import resource; print(resource.getrlimit(resource.RLIMIT_AS)[1])'], "
            "timeout=30)\nprint(o.returncode, open(%r).read().strip())\n") % (str(ROOT), str(tmp_path / "box"),
                                                                            str(tmp_path / "box" / "stdout.log"))
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    clamped, result = done.stdout.splitlines()
    assert "memory_bytes 8.58993e+09 lowered to the caller's hard limit 6.44245e+09" in clamped
    assert result == f"0 {6 << 30}"


def test_logs_are_never_written_through_a_link_and_read_only_if_regular(tmp_path):
    """Issue 26, 6.2 and 6.3: a log replaced by a symbolic link was truncated and written
    through it; a FIFO or a link to /dev/zero hung or grew the reader. Now a log is made anew
    (the link removed, not followed) and only regular files are read, from their end."""
    box = tmp_path / "box"
    box.mkdir()
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    (box / "stdout.log").symlink_to(victim)
    os.mkfifo(box / "stderr.log")
    out = _run(tmp_path, "bwrap", "print('hello')")
    assert out.returncode == 0 and victim.read_text() == "precious" and _stdout(tmp_path) == "hello\n"
    assert not (box / "stdout.log").is_symlink()
    os.mkfifo(tmp_path / "fifo")
    (tmp_path / "zero").symlink_to("/dev/zero")
    t0 = time.perf_counter()
    assert read_regular(tmp_path / "fifo", 1 << 20) is None and read_regular(tmp_path / "zero", 1 << 20) is None
    assert read_regular(Path("/dev/zero"), 1 << 20) is None and time.perf_counter() - t0 < 1
    assert read_regular(victim, 3) == b"ous"


def test_an_unknown_layer_is_one_line():
    with pytest.raises(BadInput, match="sandbox layer 'docker': expected one of"):
        layer("docker")


def test_an_isolated_run_writes_only_its_run_folder(fmus, third_party, tmp_path):
    """``--isolate``: every FMU alone in a sandbox, the master here: the same run, its results
    in the run folder, while the FMU's attempt to write into the current folder lands in its
    private /tmp; without --isolate the same FMU writes there."""
    import json
    (tmp_path / "s.yaml").write_text(
        f"extends: {ROOT}/scenarios/paper/_base.yaml\nstop_time: 3.0\n"
        f"components:\n  controller: {{fmu: {third_party['Misbehaving']}, parameters: {{mode: 9}}}}\n")
    for isolate, escaped in ((True, False), (False, True)):
        out = tmp_path / f"out-{isolate}"
        done = subprocess.run([sys.executable, str(ROOT / "orchestrate.py"), str(tmp_path / "s.yaml"), "--out", str(out),
                               "--quiet", "--plots", "none"] + (["--isolate"] if isolate else []),
                              cwd=tmp_path, capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        assert (tmp_path / "escaped.txt").exists() == escaped
        assert "tracking" in json.loads((out / "metrics.json").read_text())
        assert (out / "results.csv").read_text().count("\n") == 302
    assert (tmp_path / "out-True" / "results.csv").read_bytes() == (tmp_path / "out-False" / "results.csv").read_bytes()


MASTER_DIES = """
import os, sys, time
from pathlib import Path
from orchestration.sandbox import Sandbox
box = Sandbox(sys.argv[1], namespaces=sys.argv[2])
box.start([sys.executable, "-c", "import time; print('up', flush=True); time.sleep(60)  # " + sys.argv[3]])
log, deadline = Path(sys.argv[1]) / "stdout.log", time.monotonic() + 30
while log.read_text() != "up\\n" and time.monotonic() < deadline:  # running, as a hanging controller is
    time.sleep(0.01)
print("started" if log.read_text() == "up\\n" else "never up", flush=True)
os._exit(0)  # gone without a word: as a master killed by SIGKILL (the harness's backstop, a Ctrl-C)
"""


@pytest.mark.parametrize("ns", ["bwrap", "unshare", "none"])
def test_a_sandboxed_process_dies_with_the_master_that_started_it(tmp_path, ns):
    """Seen: a controller sleeping in its doStep outlived its killed case process for ever
    under 'none' (and its pids group with it). bwrap has --die-with-parent; the other layers
    the parent-death signal. The master here ends by itself: nothing is signalled."""
    token = f"tdc-cosim-orphan-{ns}-{os.getpid()}"
    done = subprocess.run([sys.executable, "-c", MASTER_DIES, str(tmp_path / "box"), ns, token], cwd=ROOT,
                          capture_output=True, text=True, timeout=60)
    assert done.stdout == "started\n", done.stderr
    deadline = time.monotonic() + 30  # a bound on a hang, not a speed
    while _alive_with(token) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _alive_with(token)


def test_no_pids_group_is_left_behind(tmp_path):
    """Issue 26, 6.10: pids control groups were left behind after Ctrl-C and after some
    normal runs. Now a group is removed once its processes are reaped, and the groups of
    processes that died before they could clean up are removed by the next sandbox."""
    if not _cgroup_available():
        pytest.fail("this machine lets this process make no pids control group: nothing to measure")
    root = next(r for r in PidsCgroup.ROOTS if (r / "cgroup.procs").exists())
    dead = subprocess.Popen(["true"])
    dead.wait()
    stale = root / f"tdc-cosim-{owners.tag(dead.pid)}-0"  # a group of ours whose process is gone
    stale.mkdir()
    _run(tmp_path, "bwrap", "import time; time.sleep(30)", timeout=0.5)
    _run(tmp_path, "none", "import os; os.fork() or __import__('time').sleep(30)", timeout=0.5)
    # this PID namespace's groups; another namespace's (a mutation run's beside this one)
    # are not this process's to judge (orchestration/owners.py)
    assert sorted(root.glob(f"tdc-cosim-{owners.pid_namespace()}-*")) == []


def test_a_master_run_from_a_script_in_tmp_still_gets_a_private_tmp(tmp_path):
    """Seen while measuring: a master started as `python /tmp/x.py` has /tmp first on its
    import path; binding that read-only hid the sandbox's private /tmp ('No usable temporary
    directory'). A whole host folder such as /tmp is never bound."""
    import tempfile
    with tempfile.NamedTemporaryFile("w", suffix=".py", dir="/tmp", delete=False) as f:
        f.write(f"import sys\nsys.path.insert(1, {str(ROOT)!r})\nfrom orchestration.sandbox import Sandbox\n"
                f"o = Sandbox({str(tmp_path / 'box')!r}, namespaces='bwrap').run([sys.executable, '-c', "
                f"\"open('/tmp/x', 'w').write('ok'); print(open('/tmp/x').read())\"], timeout=30)\n"
                f"print(o.returncode, open({str(tmp_path / 'box' / 'stdout.log')!r}).read().strip())\n")
    try:
        done = subprocess.run([sys.executable, f.name], capture_output=True, text=True, timeout=60)
    finally:
        os.unlink(f.name)
    assert done.stdout.split() == ["0", "ok"], done.stdout + done.stderr


def test_a_log_is_read_whole_or_its_last_bytes_and_only_a_regular_one_counts_as_full(tmp_path):
    """In this process, no sandbox run: read_regular gives a file shorter than its limit
    whole, a longer one's last ``limit`` bytes; tail gives the last lines of those; a log
    at the file-size limit is full, a link in a log's place is not (whatever its size)."""
    (tmp_path / "small").write_bytes(b"0123456789")
    assert read_regular(tmp_path / "small", 100) == b"0123456789"
    assert read_regular(tmp_path / "small", 4) == b"6789" and read_regular(tmp_path / "small", 10) == b"0123456789"
    (tmp_path / "lines").write_text("zero\none\ntwo\n  three  \n\n")  # the last three lines, stripped, blanks left out
    assert tail(tmp_path / "lines") == "two | three" and tail(tmp_path / "lines", lines=4) == "one | two | three"
    assert tail(tmp_path / "nothing") == ""
    box = tmp_path / "box"
    box.mkdir()
    (box / "stdout.log").write_bytes(bytes(8))
    os.symlink(tmp_path / "lines", box / "stderr.log")  # 20 bytes of target, and a link of more than 8
    outcome = Outcome(0, False, 0.0, box, Limits(file_bytes=8))
    assert outcome.full_logs() == ["stdout.log"]
    (box / "stdout.log").write_bytes(bytes(7))
    assert outcome.full_logs() == []


def test_without_any_layer_auto_is_refused_in_one_line_naming_both(tmp_path, monkeypatch):
    """In this process: a PATH with neither tool (nothing is started, the probe finds none)."""
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(SandboxUnavailable) as e:
        layer("auto")
    assert str(e.value) == ("no sandbox layer works on this machine: bwrap is not on the PATH (Debian package "
                            "bubblewrap); unshare is not on the PATH (Debian package util-linux); install bubblewrap "
                            "(apt-get install bubblewrap)")


def test_a_limit_is_lowered_only_above_the_callers_hard_limit(monkeypatch):
    """clamp, in this process, under hard limits the test sets: equal is kept and not said,
    one more is lowered and said, an unlimited hard limit lowers nothing."""
    from orchestration import sandbox
    hard = {resource.RLIMIT_NPROC: 1000, resource.RLIMIT_FSIZE: resource.RLIM_INFINITY}
    monkeypatch.setattr(sandbox.resource, "getrlimit", lambda res: (0, hard.get(res, resource.RLIM_INFINITY)))
    limits, notes = sandbox.clamp(Limits(processes=1000, file_bytes=1 << 40))
    assert (limits.processes, limits.file_bytes, notes) == (1000, 1 << 40, [])
    limits, notes = sandbox.clamp(Limits(processes=1001))
    assert limits.processes == 1000 and notes == ["processes 1001 lowered to the caller's hard limit 1000"]


def test_the_pids_group_is_made_under_the_first_root_that_has_one(tmp_path, monkeypatch):
    """A root without cgroup.procs (cgroup v2 has no /sys/fs/cgroup/pids) is passed over, not
    the end of the search; the group gets its pids.max. Fake roots in tmp_path: nothing of the
    machine's cgroups is touched."""
    first, second = tmp_path / "v1", tmp_path / "v2"
    first.mkdir(), second.mkdir()
    (second / "cgroup.procs").write_text("")
    monkeypatch.setattr(PidsCgroup, "ROOTS", (first, second))
    group = PidsCgroup.make(7)
    assert group is not None and group.path.parent == second and (group.path / "pids.max").read_text() == "7"


def test_why_a_process_failed_is_said_in_a_few_words(tmp_path):
    """Outcome.reason and signal_reason, in this process: a timeout, a clean exit, an exit
    code, and a death by signal with the limit that sends it (RLIMIT_FSIZE: SIGXFSZ,
    RLIMIT_CPU: SIGXCPU; SIGKILL: the kernel's out-of-memory killer, or someone)."""
    from orchestration.sandbox import signal_reason
    o = lambda code, timed_out=False: Outcome(code, timed_out, 1.0, tmp_path, Limits(), 2.5)
    assert o(0).reason() is None and o(3).reason() == "exit code 3"
    assert o(-9, True).reason() == "timed out after 2.5 s"
    assert o(-int(signal.SIGXFSZ)).reason() == f"killed by signal SIGXFSZ ({int(signal.SIGXFSZ)}): it wrote more than " \
                                               "the file-size limit"
    assert signal_reason(int(signal.SIGXCPU)) == f"killed by signal SIGXCPU ({int(signal.SIGXCPU)}): it used up its " \
                                                 "CPU time"
    assert signal_reason(9) == "killed by signal SIGKILL (9) (out of memory, or killed from outside)"
    assert signal_reason(15) == "killed by signal SIGTERM (15)" and signal_reason(200) == "killed by signal 200 (200)"


def test_the_mutation_runs_pid_one_reaps_orphans_and_gives_the_commands_status():
    """tests/pid_one.py as the init of a PID namespace of its own (docs/testing.md): the
    command leaves an orphan that ends while the command still runs (reparented to
    pid_one: no zombie of it is left in the namespace's /proc) and exits with 3; pid_one
    exits with 3, and the namespace with it."""
    code = ("import os, sys, time\n"
            "if os.fork() == 0:\n"
            "    if os.fork() == 0: time.sleep(0.3); os._exit(0)\n"  # the grandchild, orphaned at once
            "    os._exit(0)\n"
            "os.wait(); time.sleep(0.6)\n"
            "states = [open(f'/proc/{p}/stat').read().rsplit(')', 1)[1].split()[0] for p in os.listdir('/proc') if p.isdigit()]\n"
            "print(states.count('Z')); sys.exit(3)\n")
    out = subprocess.run(["unshare", "--pid", "--fork", "--mount-proc", sys.executable, str(ROOT / "tests" / "pid_one.py"),
                          sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 3 and out.stderr == "" and out.stdout.split() == ["0"], (out.stdout, out.stderr)


UNPRIVILEGED = 1  # Debian's daemon, uid and gid 1: no privileges; the uid a check of 0 off by one would take for root


def _unprivileged(code: str, folder: Path) -> subprocess.CompletedProcess:
    """``code`` run by a user without privileges: uid 1 when this process is root (setpriv,
    with an interpreter that user may run: ours, else the system's of the same version, our
    packages added after its own), else this process's user. The layers' path for every
    user who is not root, which a root CI would otherwise never take."""
    import sysconfig
    prelude = (f"import site, sys; site.addsitedir({sysconfig.get_paths()['purelib']!r}); "
               f"sys.path.insert(0, {str(ROOT)!r})\n")
    if os.geteuid() != 0:
        return subprocess.run([sys.executable, "-c", prelude + code], capture_output=True, text=True, timeout=120)
    os.chown(folder, UNPRIVILEGED, UNPRIVILEGED)
    drop = ["setpriv", f"--reuid={UNPRIVILEGED}", f"--regid={UNPRIVILEGED}", "--clear-groups", "env", f"HOME={folder}"]
    version = f"python{sys.version_info.major}.{sys.version_info.minor}"
    for python in (sys.executable, f"/usr/bin/{version}", f"/usr/local/bin/{version}"):
        if subprocess.run([*drop, python, "-c", "pass"], capture_output=True).returncode == 0:
            return subprocess.run([*drop, python, "-c", prelude + code], capture_output=True, text=True, timeout=120,
                                  cwd=folder)
    raise AssertionError(f"no {version} that uid {UNPRIVILEGED} may run: {sys.executable}, /usr/bin, /usr/local/bin")


@pytest.mark.parametrize("ns", ["bwrap", "unshare"])
def test_a_user_without_privileges_gets_the_namespace_layer(ns):
    """Both layers work for a user who is not root (bwrap and unshare make a user namespace
    for it: unshare --map-root-user), and confine it as they confine root: its own PID
    namespace (the command is pid 1 or 2 there, below the layer's init), no capabilities."""
    import tempfile
    with tempfile.TemporaryDirectory(prefix="tdc-cosim-unprivileged-") as d:
        folder = Path(d)
        assert Sandbox(folder / "here", namespaces=ns).run(["true"], timeout=30).returncode == 0  # as we are, first
        code = (f"from pathlib import Path\nfrom orchestration.sandbox import Sandbox\n"
                f"box = Sandbox(Path({d!r}) / 'box', namespaces={ns!r})\n"
                f"out = box.run(['sh', '-c', 'echo $$; grep CapEff /proc/self/status'], timeout=30)\n"
                f"print(out.returncode, (Path({d!r}) / 'box' / 'stdout.log').read_text())\n")
        done = _unprivileged(code, folder)
        assert done.returncode == 0, done.stderr
        returncode, pid, _, cap = done.stdout.split()
        assert returncode == "0" and int(pid) <= 2 and int(cap, 16) == 0, done.stdout


def test_a_process_that_joins_a_pids_group_is_in_it_and_counted(tmp_path):
    """PidsCgroup.join writes the pid into the group's cgroup.procs (the kernel's cgroup
    interface, v1 and v2): the process is then listed in the group, and pids.current counts
    it. The process is a child of the test's that ends when its stdin closes: no signal."""
    cg = PidsCgroup.make(8)
    if cg is None:
        pytest.fail("this machine lets this process make no pids control group: nothing to measure")
    child = subprocess.Popen([sys.executable, "-c", "import sys; sys.stdin.read()"], stdin=subprocess.PIPE)
    try:
        assert cg.pids() == []
        cg.join(child.pid)
        assert cg.pids() == [child.pid] and (cg.path / "pids.current").read_text().split() == ["1"]
    finally:
        child.stdin.close()
        child.wait(timeout=30)
    assert cg.pids() == []  # the child is gone: kill_all below signals nothing, it removes the group
    cg.kill_all()
    assert not cg.path.exists()


def test_a_cpu_limit_is_its_soft_limit_and_one_second_more_hard_where_the_caller_has_none(tmp_path):
    """Limits.cpu_s: the command's RLIMIT_CPU soft limit, its hard limit one second more
    where the caller's is unlimited (SIGXCPU at the soft limit, SIGKILL at the hard one:
    setrlimit(2)), else the caller's; a busy loop ends by SIGXCPU, said in words."""
    caller = resource.getrlimit(resource.RLIMIT_CPU)[1]
    code = ("import resource\nprint(*resource.getrlimit(resource.RLIMIT_CPU), flush=True)\nwhile True:\n    pass\n")
    out = _run(tmp_path, "none", code, timeout=30, limits=Limits(cpu_s=1))
    soft, hard = (int(x) for x in _stdout(tmp_path).split())
    expected_hard = 2 if caller == resource.RLIM_INFINITY else caller
    assert (soft, hard) == (1, expected_hard) and out.returncode == -signal.SIGXCPU, (soft, hard, out)
    assert out.reason() == "killed by signal SIGXCPU (24): it used up its CPU time"


def test_the_sandboxed_python_imports_this_project_from_anywhere(tmp_path):
    """Sandbox.environment: PYTHONPATH is this project, so that a command run from another
    folder (a case's run folder) imports the project's own modules, read-only. With -S (no
    site-packages, where an editable install would find the project too) only PYTHONPATH can."""
    from orchestration.sandbox import PROJECT
    box = Sandbox(tmp_path / "box", SMALL, namespaces="none")
    out = box.run([sys.executable, "-S", "-c", "import orchestration; print(orchestration.__file__)"], timeout=30,
                  cwd=tmp_path)
    assert out.returncode == 0 and _stdout(tmp_path).strip() == str(PROJECT / "orchestration" / "__init__.py")


def test_without_namespaces_the_command_leads_a_session_of_its_own(tmp_path):
    """The 'none' layer still starts the command in a new session (start_new_session): its
    session and process group are its own, so that killing the group reaches nothing of ours."""
    out = _run(tmp_path, "none", "import os; print(os.getpid(), os.getsid(0), os.getpgid(0))")
    pid, sid, pgid = (int(x) for x in _stdout(tmp_path).split())
    assert out.returncode == 0 and pid == sid == pgid and sid != os.getsid(0)


def test_bwraps_read_only_view_binds_only_the_outermost_folders():
    """A folder inside one already bound read-only (here /usr/share inside /usr, a system
    folder) is not bound again: bwrap's view has each host folder once."""
    from orchestration.sandbox import _readable_binds
    args = _readable_binds([Path("/usr/share")])
    binds = [args[k + 1] for k, a in enumerate(args) if a == "--ro-bind"]
    assert "/usr" in binds and "/usr/share" not in binds
    assert not any(b != c and Path(c) in Path(b).parents for b in binds for c in binds), binds
