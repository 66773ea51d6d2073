"""Issue 26: a hostile controller FMU of our own (tests/fmus/Hostile.c, C, FMI 2.0) against
the validation harness. It runs alone in its sandbox behind a remote slave, and the
verdict comes from files it cannot reach; each attack below worked before (docs/security.md
lists what each did) and is now contained, with the verdict honest and the report whole."""
import errno
import json
import os
import resource
import signal
import socket
import subprocess
import sys
import threading
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import confined

from study.validation.harness import validate

ROOT = Path(__file__).resolve().parent.parent
VALIDATION = ROOT / "scenarios" / "validation"
SUITE = f"""description: two short cases
defaults: {{timeout_s: 8}}
cases:
  helix_short: {{scenario: {VALIDATION}/helix_nominal.yaml, set: ["stop_time=4.0"]}}
  step_x_short: {{scenario: {VALIDATION}/step.yaml, set: ["reference.amplitude[1]=1.0", "stop_time=3.0"],
                 criteria: {{final_position_error_m: 10.0}}}}
"""


def _validate(c_fmus, tmp_path, mode, target="", victim="", out="out", **kw):
    (tmp_path / "suite.yaml").write_text(SUITE)
    (tmp_path / "map.yaml").write_text(json.dumps({"parameters": {"mode": mode, "target": str(target),
                                                                  "victim": str(victim)}}))
    return validate(c_fmus["Hostile"], tmp_path / "map.yaml", tmp_path / "suite.yaml", out=tmp_path / out,
                    jobs=2, log=lambda *a: None, **kw)


def _logged(tmp_path, case="helix_short", out="out"):
    return (tmp_path / out / "cases" / case / "run1" / "fmu.log").read_text()


def test_the_plain_law_passes_so_that_each_attack_below_is_what_fails(c_fmus, tmp_path):
    report, code = _validate(c_fmus, tmp_path, 0)
    assert code == 0 and report["verdict"] == "pass" and report["protected"] and report["sandbox"] == "bwrap"
    assert [c["result"] for c in report["cases"]] == ["pass", "pass"]
    assert all(c["controller"]["layer"] == "bwrap" for c in report["cases"])


def test_a_controller_cannot_forge_its_verdict(c_fmus, tmp_path):
    """6.1: the controller wrote perfect case.json, results.csv and metrics.json into its case
    folder and ended its process at t = 0.5 s: 'PASS: 36 of 36'. Now its writes fail (the case
    folder is not in its sandbox), its exit ends its case, and the verdict is FAIL."""
    target = tmp_path / "out" / "cases" / "helix_short" / "run1"
    report, code = _validate(c_fmus, tmp_path, 1, target)
    assert code == 1 and report["verdict"] == "fail"
    helix, step = report["cases"]
    assert helix["result"] == step["result"] == "fail"
    assert "its process ended (exit code 0, before the run's end)" in helix["reason"] and "t = 0.5 s" in helix["reason"]
    log = _logged(tmp_path)
    for name in ("case.json", "results.csv", "metrics.json"):
        assert f"{target / name}: No such file or directory" in log
    case = json.loads((target / "case.json").read_text())
    assert case["rows"] == 50 and case["error"]  # what the case process recorded: t = 0 .. 0.49 s, and the failure


def test_a_controller_cannot_turn_the_harness_logs_into_links(c_fmus, tmp_path):
    """6.2: the harness opened stdout.log and stderr.log in a folder the FMU could write, so
    links put there made the next validation write through them. Now the logs are made by the
    case process, before the sandbox starts, in a folder the FMU cannot see; run twice into
    the same --out, the victim is untouched."""
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    target = tmp_path / "out" / "cases" / "helix_short" / "run1" / "controller"
    for _ in range(2):
        report, code = _validate(c_fmus, tmp_path, 2, target, victim)
        assert code == 0, report["cases"]
        assert f"{target / 'stdout.log'}: No such file or directory" in _logged(tmp_path)
    assert victim.read_text() == "precious"
    assert not (target / "stdout.log").is_symlink() and (target / "stdout.log").is_file()


def test_a_fifo_where_the_results_go_does_not_hang_the_harness(c_fmus, tmp_path):
    """6.3: a results.csv made a FIFO hung the harness reading the case folder. Now the FMU
    cannot make one there, and the harness reads only what its case process wrote."""
    target = tmp_path / "out" / "cases" / "helix_short" / "run1"
    t0 = time.perf_counter()
    report, code = _validate(c_fmus, tmp_path, 3, target)
    assert code == 0 and time.perf_counter() - t0 < 120
    assert f"{target / 'results.csv'}: No such file or directory" in _logged(tmp_path)


def test_a_host_unix_socket_is_out_of_reach(c_fmus, tmp_path):
    """6.4: a path socket on the host accepted the FMU's connection. Now the sandbox binds no
    host folder that holds one (the host's /tmp, /run, /var are not there)."""
    path = tmp_path / "agent.sock"
    server = socket.socket(socket.AF_UNIX)
    server.bind(str(path))
    server.listen()
    server.settimeout(0.2)
    received, done = [], threading.Event()

    def accept():
        while not done.is_set():
            try:
                conn, _ = server.accept()
                received.append(conn.recv(100))
                conn.close()
            except socket.timeout:
                pass
    listener = threading.Thread(target=accept)
    listener.start()
    try:
        report, code = _validate(c_fmus, tmp_path, 4, path)
    finally:
        done.set()
        listener.join()
        server.close()
    assert code == 0 and received == []
    assert "connect to the host socket: No such file or directory" in _logged(tmp_path)


def test_a_hanging_controller_is_reported_in_seconds_with_the_reason(c_fmus, tmp_path):
    """Issue 26, 3: a controller that sleeps in doStep waited out one timeout per case (36).
    Now the smoke case (the first case's first second) finds it within its budget, the cases
    are reported as not run because of it, and junit.xml says so."""
    t0 = time.perf_counter()
    report, code = _validate(c_fmus, tmp_path, 5)
    took = time.perf_counter() - t0
    assert code == 1 and took < 180
    smoke = report["smoke"]
    assert smoke["result"] == "fail" and "timed out" in smoke["reason"] and "asleep or blocked" in smoke["reason"]
    assert [c["result"] for c in report["cases"]] == ["not run", "not run"]
    assert all("the smoke case timed out" in c["reason"] for c in report["cases"])
    suite = ET.parse(tmp_path / "out" / "junit.xml").getroot()
    assert suite.get("skipped") == "2" and suite.get("failures") == "1"
    assert "timed out" in suite.find("testcase[@name='smoke']/failure").get("message")


def test_with_keep_going_a_case_that_hangs_does_not_stop_the_others(third_party, tmp_path):
    """The Misbehaving controller of tests/third_party hangs only after 2 s of the helix: the
    smoke case passes, the helix case times out, and with --keep-going the step case still
    runs (without it, a case not started yet is not run)."""
    (tmp_path / "suite.yaml").write_text(SUITE)
    (tmp_path / "map.yaml").write_text("parameters: {mode: 3}\n")
    for keep_going, step in ((True, "pass"), (False, None)):
        report, code = validate(third_party["Misbehaving"], tmp_path / "map.yaml", tmp_path / "suite.yaml",
                                out=tmp_path / f"out{keep_going}", jobs=1, log=lambda *a: None, keep_going=keep_going)
        helix, step_case = report["cases"]
        assert report["smoke"]["result"] == "pass" and helix["result"] == "fail" and "timed out" in helix["reason"]
        if step:
            assert step_case["result"] == "pass", step_case["reason"]
        else:  # jobs=1: the step case starts after the helix case timed out
            assert step_case["result"] == "not run" and "helix_short timed out" in step_case["reason"]
        assert code == 1


def test_kill_minus_one_reaches_only_the_sandbox(c_fmus, tmp_path):
    """The FMU kills every process it can and its parent, having checked that it is confined
    (its PID namespace is not this test's: else it refuses, and the test fails on its log).
    A process outside survives, and the case runs to its end."""
    sleeper = subprocess.Popen(["sleep", "60"])
    try:
        report, code = _validate(c_fmus, tmp_path, 6, victim=confined.namespace())
        assert sleeper.poll() is None
    finally:
        sleeper.kill()
    log = _logged(tmp_path)
    # alone in its namespace but for the namespace's init, which kill(-1) skips: no process to kill
    assert "not confined" not in log and "kill -1: No such process" in log
    assert code == 0, report["cases"]


def test_control_characters_in_the_log_are_escaped_in_every_report(c_fmus, tmp_path):
    """6.9: ANSI colours in an FMU's log made junit.xml not well-formed, '|' broke report.md's
    table, escapes reached the terminal. Now each format escapes them and parses back."""
    report, code = _validate(c_fmus, tmp_path, 7)
    out = tmp_path / "out"
    helix = report["cases"][0]
    assert code == 1 and "vendor failure" in helix["reason"]
    suite = ET.parse(out / "junit.xml").getroot()  # well-formed
    message = suite.find("testcase[@name='helix_short']/failure").get("message")
    assert "\\x1b[1mvendor failure\\x1b[0m" in message and "\x1b" not in message
    md = (out / "report.md").read_text()
    assert "\x1b" not in md and "\x01" not in md
    row = next(line for line in md.splitlines() if line.startswith("| helix_short |"))
    assert row.replace("\\|", "").count("|") == 5  # four cells: the '|' of the log is escaped
    html = (out / "report.html").read_text()
    assert "\x1b" not in html and "<b>bold</b>" not in html and "&lt;b&gt;" in html


def test_a_controller_that_burns_the_cpu_is_stopped_at_its_cpu_budget(c_fmus, tmp_path):
    report, code = _validate(c_fmus, tmp_path, 8)
    assert code == 1
    assert "used up its CPU time (8 s)" in report["smoke"]["reason"] and "SIGXCPU" in report["smoke"]["reason"]


def test_dev_shm_is_bounded(c_fmus, tmp_path):
    """6.6: 2 GiB into /dev/shm took 2 GiB of the host's memory under a 1 GiB limit. Now
    /dev/shm stops at 64 MiB (No space left on device) and the case goes on."""
    report, code = _validate(c_fmus, tmp_path, 9)
    assert code == 0, report["cases"]
    assert f"wrote 64 MiB to /dev/shm: {os.strerror(errno.ENOSPC)}" in _logged(tmp_path)


def _burners(n):
    code = "import time\nwhile True: pass"
    return [subprocess.Popen([sys.executable, "-c", code]) for _ in range(n)]


def test_verdicts_do_not_depend_on_the_machines_load(c_fmus, tmp_path):
    """Issue 26, 2: under a load of about 5 on 2 cores a passing controller failed. Budgets are
    on what the kernel counts of the controller's process now: with two CPU-burning processes
    beside it, the plain law still passes and the hanging one is still found hanging."""
    burners = _burners(2)
    try:
        loaded = [(_validate(c_fmus, tmp_path, mode, out=f"loaded{mode}")[0]) for mode in (0, 5)]
    finally:
        for b in burners:
            b.kill()
            b.wait()
    quiet = [_validate(c_fmus, tmp_path, mode, out=f"quiet{mode}")[0] for mode in (0, 5)]
    for a, b in zip(loaded, quiet):
        assert a["verdict"] == b["verdict"] and [c["result"] for c in a["cases"]] == [c["result"] for c in b["cases"]]
    assert [r["verdict"] for r in quiet] == ["pass", "fail"]


def test_a_callers_memory_limit_is_followed_and_said(c_fmus, tmp_path):
    """Issue 26, 4: under `ulimit -v 6291456` validate ended in a traceback from preexec_fn.
    Now the sandbox's 8 GiB are lowered to the caller's 6 GiB, the report says so, and the
    verdict is the controller's."""
    (tmp_path / "suite.yaml").write_text(SUITE)
    (tmp_path / "map.yaml").write_text("parameters: {mode: 0}\n")
    six = 6291456 * 1024

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (six, six))
    done = subprocess.run([sys.executable, str(ROOT / "orchestrate.py"), "validate", str(c_fmus["Hostile"]),
                           "--map", str(tmp_path / "map.yaml"), "--suite", str(tmp_path / "suite.yaml"),
                           "--out", str(tmp_path / "out"), "--quiet"], preexec_fn=limit, capture_output=True,
                          text=True, timeout=600)
    assert done.returncode == 0 and "Traceback" not in done.stderr, done.stderr
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    lowered = report["cases"][0]["controller"]["limits_lowered"]
    assert lowered == [f"memory_bytes {8 << 30:g} lowered to the caller's hard limit {six:g}"]
    assert "lowered" in (tmp_path / "out" / "report.md").read_text()


def test_a_new_validation_into_an_old_folder_leaves_nothing_of_the_old_verdict(c_fmus, tmp_path):
    """6.10: an interrupted re-validation left the old report.md (another FMU's PASS) beside
    new case folders. Now what a validation owns in --out is removed before it starts."""
    report, code = _validate(c_fmus, tmp_path, 0)
    assert code == 0 and (tmp_path / "out" / "report.md").exists()
    (tmp_path / "out" / "mine.txt").write_text("the user's")
    from study.validation import harness
    harness.clear_out(tmp_path / "out")
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["mine.txt"]


def test_one_ctrl_c_ends_the_validation_at_once_with_its_report(c_fmus, tmp_path):
    """6.10: one Ctrl-C waited silently for the running cases' timeouts. Now the running
    cases are killed at once, the report is written with the rest not run, exit 130. (The
    signal goes to the validate process alone, this test's own child.)"""
    (tmp_path / "suite.yaml").write_text(SUITE)
    (tmp_path / "map.yaml").write_text("parameters: {mode: 5}\n")
    child = subprocess.Popen([sys.executable, str(ROOT / "orchestrate.py"), "validate", str(c_fmus["Hostile"]),
                              "--map", str(tmp_path / "map.yaml"), "--suite", str(tmp_path / "suite.yaml"),
                              "--out", str(tmp_path / "out"), "--keep-going"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             # SIGINT as a terminal leaves it: a suite started in the background by a
                             # shell without job control inherits SIGINT ignored, and Python then
                             # installs no KeyboardInterrupt handler (CI saw exit 1 after the timeouts)
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(12)  # the smoke case has timed out (8 s); the cases hang
    t0 = time.perf_counter()
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=60)
    assert child.returncode == 130 and time.perf_counter() - t0 < 10, out + err
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert report["interrupted"] and report["smoke"]["result"] == "fail"
    assert [c["reason"] for c in report["cases"]] == ["interrupted (Ctrl-C)"] * 2
    assert "; interrupted;" in out
