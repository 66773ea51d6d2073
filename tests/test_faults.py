"""Fault injection (issue 12): SIGINT and SIGTERM at random points of a run and of a
campaign, a full disk (a real 1 MiB tmpfs, mounted in a private mount namespace), two runs
into one folder. Whatever the instant, the run folder holds one run's files, complete or
marked interrupted, or what it held before; nothing complete is lost. Points are drawn
from a seeded generator (same points every CI run); TDC_FUZZ=long draws 5 times as many."""
import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import confined
import pytest

ROOT = Path(__file__).resolve().parent.parent
HELIX = ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml"
POINTS = 6 * (5 if os.environ.get("TDC_FUZZ") == "long" else 1)


def orchestrate(*args, **kw):
    return [sys.executable, str(ROOT / "orchestrate.py"), *map(str, args)], kw


def consistent(folder):
    """The folder's run, judged from its own files: 'complete', 'interrupted' or 'empty';
    asserts that its files belong together."""
    files = {p.name for p in folder.iterdir()} if folder.exists() else set()
    assert not [f for f in files if f.startswith(".")], files  # no staged file left behind
    if not files & {"results.csv", "metrics.json", "scenario.resolved.yaml"}:
        return "empty"
    assert {"results.csv", "metrics.json", "scenario.resolved.yaml"} <= files, files
    metrics = json.loads((folder / "metrics.json").read_text())
    scenario = (folder / "scenario.resolved.yaml").read_text()
    stop = float(next(l.split(":")[1] for l in scenario.splitlines() if l.startswith("stop_time:")))
    rows = (folder / "results.csv").read_text().count("\n") - 1
    if "interrupted" in metrics:
        assert 1 <= rows <= round(stop / 0.01) + 1
        return "interrupted"
    assert rows == round(stop / 0.01) + 1, (rows, stop)  # a complete run has every row
    return "complete"


def test_signals_at_random_points_of_a_run_never_split_its_folder(fmus, tmp_path):
    rng = random.Random(20261213)
    seen = []
    out = tmp_path / "out"
    cmd, _ = orchestrate(HELIX, "--out", out, "--quiet", "--plots", "summary", "--set", "stop_time=20")
    assert subprocess.run(cmd, capture_output=True, timeout=300).returncode == 0  # a complete earlier result
    earlier = (out / "results.csv").read_bytes()
    for _ in range(POINTS):
        sig = rng.choice([signal.SIGINT, signal.SIGTERM])
        delay = rng.uniform(0.05, 4.5)  # loading, stepping, writing, drawing: all are hit
        child = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
        time.sleep(delay)
        child.send_signal(sig)
        _, err = child.communicate(timeout=120)
        assert "Traceback" not in err, err
        assert child.returncode in (0, 128 + sig), (child.returncode, err)
        state = consistent(out)
        seen.append((sig.name, round(delay, 2), child.returncode, state))
        assert state in ("complete", "interrupted")
        if state == "complete" and child.returncode != 0:  # the signal came before the run wrote anything,
            assert (out / "results.csv").read_bytes() == earlier or child.returncode == 128 + sig
        if state == "interrupted":
            assert child.returncode == 128 + sig
        if (out / "plots" / "errors.png").exists():  # a figure is of the results beside it: drawn after them
            assert (out / "plots" / "errors.png").stat().st_mtime >= (out / "results.csv").stat().st_mtime
    print(seen)


def test_sigint_at_random_points_of_a_campaign_keeps_what_finished(fmus, tmp_path):
    """Ctrl-C (SIGINT to the process group, as a terminal sends it) at a random instant: exit
    130 or 0, campaign.csv lists every run, and each run's folder agrees with its row."""
    import csv
    rng = random.Random(7)
    folder = tmp_path / "scenarios"
    folder.mkdir()
    for i in range(4):
        (folder / f"s{i}.yaml").write_text(f"extends: {HELIX}\nname: s{i}\nstop_time: {2 + 2 * i}\n")
    for k in range(max(2, POINTS // 3)):
        out = tmp_path / f"campaign{k}"
        child = confined.popen(orchestrate("campaign", folder, "--out", out, "--jobs", "2", "--quiet")[0],
                               stderr=subprocess.PIPE, text=True)
        time.sleep(rng.uniform(1.0, 6.0))
        confined.signal_group(child, signal.SIGINT)
        _, err = child.communicate(timeout=180)
        assert "Traceback" not in err and child.returncode in (0, 130), (child.returncode, err)
        rows = list(csv.DictReader(open(out / "campaign.csv")))
        assert sorted(r["name"] for r in rows) == ["s0", "s1", "s2", "s3"]
        for r in rows:
            state = consistent(out / r["name"])
            expected = {"": {"complete"}, "interrupted": {"interrupted"}, "not run": {"empty"}}
            assert state in expected[r["error"].split(":")[0]], (r, state)


def test_ctrl_c_before_a_campaigns_first_run_still_lists_every_run(tmp_path, monkeypatch, capsys):
    """Ctrl-C while the campaign prepares its FMUs, or while it reads the runs' names: exit
    130, and campaign.csv lists each scenario as not run (the random points above may miss
    this window; CI once hit it)."""
    import csv

    from orchestration.campaign import lists
    from orchestration.cli import Cli
    folder = tmp_path / "scenarios"
    folder.mkdir()
    for i in range(3):
        (folder / f"s{i}.yaml").write_text(f"extends: {HELIX}\nname: s{i}\n")

    def interrupt(*args):
        raise KeyboardInterrupt

    for stage in ("prepare", "names"):
        out = tmp_path / stage
        cli = Cli(prepare=interrupt if stage == "prepare" else None)
        with monkeypatch.context() as m:
            if stage == "names":
                m.setattr(lists, "unique_folders", interrupt)
            assert cli.main(["campaign", str(folder), "--out", str(out), "--quiet"]) == 130
        rows = list(csv.DictReader(open(out / "campaign.csv")))
        assert [(r["name"], r["error"]) for r in rows] == [(f"s{i}", lists.NOT_RUN) for i in range(3)]
        assert sorted(p.name for p in out.iterdir()) == ["campaign.csv", "campaign.json"]  # no run began


@pytest.mark.parametrize("at, complete", [(None, True), ("last", True), ("middle", False)])
def test_a_signal_after_the_last_step_leaves_the_run_complete(fmus, tmp_path, at, complete):
    """SIGINT sent from the progress callback after the last macro step (CI hit this window
    in a campaign: the run was whole, but called interrupted): the run is complete, its
    folder too; sent half way, the run ends there, marked interrupted."""
    from orchestration.resolve import resolve
    from orchestration.run import run
    from orchestration.scenario import load
    resolved = resolve(load(HELIX, ["stop_time=0.5"]))
    n = 50

    def progress(k):
        if (at == "last" and k == n) or (at == "middle" and k == n // 2):
            os.kill(os.getpid(), signal.SIGINT)

    # the Python loop: it tells progress of every macro step (the compiled core, of each block)
    result = run(resolved, tmp_path / "out", plots="none", progress=progress, core="python")
    assert consistent(tmp_path / "out") == ("complete" if complete else "interrupted")
    assert (result.interrupted is None) is complete and (result.stopped is None) is complete
    if not complete:
        assert result.interrupted == "SIGINT" and result.stopped.endswith("the run ends at t = 0.25 s")


def _in_mount_namespace(script):
    """``script`` (sh) in a private mount namespace: a tmpfs mounted there is seen by it
    alone and vanishes with it."""
    user = [] if os.geteuid() == 0 else ["--map-root-user"]
    return subprocess.run(["unshare", *user, "--mount", "sh", "-ec", script], capture_output=True, text=True,
                          timeout=300)


def test_a_full_disk_is_one_line_and_keeps_the_earlier_result(fmus, tmp_path):
    """A real 1 MiB file system: a 3 s run fits, a 32 s run's results.csv does not. The
    second run ends with one line, exit 1, and the folder holds the first run, byte for byte."""
    disk, copy = tmp_path / "disk", tmp_path / "after"
    disk.mkdir()
    run = " ".join(map(str, orchestrate(HELIX, "--out", disk / "out", "--quiet", "--plots", "none")[0]))
    done = _in_mount_namespace(f"""
        mount -t tmpfs -o size=1m tmpfs {disk}
        {run} --set stop_time=3
        cp -r {disk}/out {copy}-first
        set +e
        {run} --set stop_time=32 2> {disk}/err
        echo "exit=$?" >> {disk}/err
        cp -r {disk}/out {copy}
        cp {disk}/err {tmp_path}/err
    """)
    assert done.returncode == 0, done.stderr
    err = (tmp_path / "err").read_text().strip().splitlines()
    assert err[-1] == "exit=1" and len(err) == 2 and "No space left on device" in err[0] and \
        "what the folder held is as it was" in err[0], err
    for name in ("results.csv", "metrics.json", "scenario.resolved.yaml"):
        assert (copy / name).read_bytes() == (Path(f"{copy}-first") / name).read_bytes()
    assert consistent(copy) == "complete"


def test_two_runs_into_one_folder_never_mix(fmus, tmp_path):
    """Started together, again and again: one runs, the other is refused (exit 2) or runs
    after it; the folder always holds one complete run."""
    out = tmp_path / "out"
    for stop in (1, 2, 3):
        cmd = orchestrate(HELIX, "--out", out, "--quiet", "--plots", "none", "--set", f"stop_time={stop}")[0]
        a, b = (subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True) for _ in range(2))
        codes = sorted(p.wait(timeout=300) for p in (a, b))
        errs = a.stderr.read() + b.stderr.read()
        assert codes in ([0, 0], [0, 2]), (codes, errs)
        if codes == [0, 2]:
            assert "another run is writing into this folder" in errs
        assert consistent(out) == "complete"
