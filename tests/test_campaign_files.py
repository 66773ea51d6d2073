"""Campaign files (docs/campaigns.md): a grid and Monte Carlo draws over one scenario, run
on local workers or on a Dask cluster the test starts on the loopback address with no
disk shared with the client; resumable; a failing run is a row, not the end.

Independent references: the draws are computed here from the documented definition
(numpy's SeedSequence([seed, sample]), the draws in file order); the noise-free runs'
metrics come from tests/reference_loop.py's closed loop, written from the paper and
Fossen's textbook with nothing imported from the code under test."""
import csv
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import confined
import numpy as np
import pytest

from orchestration import campaign
from orchestration.campaign import expressions, plan, store
from orchestration.campaign.pool import LocalPool
from study import cli

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "scenarios" / "paper"
METRICS = ["position_error_max_m", "position_error_rms_m", "attitude_error_max_rad", "attitude_error_rms_rad"]

TWENTY = """\
description: 20 runs, 2 s each
base: {base}
set: [stop_time=2.0]
seed: 11
grid:
  step: [0.01, 0.1]
monte_carlo:
  samples: 10
  draws:
    a: {{uniform: [0.5, 1.5]}}
    d: {{uniform: [0.5, 1.5]}}
    V: {{uniform: [0.0, 1.0]}}
    beta: {{uniform: [-pi, pi]}}
derive:
  plant.added_mass: a * nominal('plant.added_mass')
  plant.D_lin: d * nominal('plant.D_lin')
  plant.D_quad: d * nominal('plant.D_quad')
  plant.current: [V * cos(beta), V * sin(beta), 0]
pass:
  position_error_max_m: 0.01
"""


def write_twenty(folder, base=PAPER / "helix_lambda0.01.yaml"):
    f = Path(folder) / "twenty.yaml"
    f.write_text(TWENTY.format(base=base))
    return f


def rows_of(out):
    return list(csv.DictReader(open(Path(out) / "runs.csv")))


def without_wall(rows):
    return sorted(({k: v for k, v in r.items() if k != "wall_s"} for r in rows), key=lambda r: r["run"])


@pytest.fixture(scope="module")
def twenty(fmus, tmp_path_factory):
    d = tmp_path_factory.mktemp("twenty")
    out = d / "out"
    assert cli.main(["campaign", str(write_twenty(d)), "--out", str(out), "--workers", "2", "--quiet"]) == 0
    return d, out


def test_the_draws_are_the_documented_ones(twenty):
    """Run g*N + j has grid point g and sample j's draws: uniform(low, high) from
    default_rng(SeedSequence([seed, j])) in file order, computed here, not by the plan."""
    _, out = twenty
    rows = rows_of(out)
    assert sorted(r["run"] for r in rows) == [f"run{i:02d}" for i in range(20)]
    by_id = {r["run"]: r for r in rows}
    for i in range(20):
        g, j = divmod(i, 10)
        rng = np.random.default_rng(np.random.SeedSequence([11, j]))
        a, d, V, beta = rng.uniform(0.5, 1.5), rng.uniform(0.5, 1.5), rng.uniform(0.0, 1.0), rng.uniform(-math.pi, math.pi)
        r = by_id[f"run{i:02d}"]
        assert float(r["step"]) == (0.01, 0.1)[g]
        assert [float(r[k]) for k in ("a", "d", "V", "beta")] == [a, d, V, beta]
        assert json.loads(r["plant.current"]) == pytest.approx([V * math.cos(beta), V * math.sin(beta), 0.0],
                                                               abs=1e-15)


def test_each_run_equals_the_independent_loop_with_its_draws(twenty):
    """Four runs (two per lambda), the plant's hydrodynamics scaled and the current set as
    drawn, against tests/reference_loop.py: within 0.1 %. The pass column says whether
    position_error_max_m <= 0.01, as the file asks."""
    from fmpy import read_model_description
    from reference_loop import reference_metrics
    from test_reference_loop import vehicle_parameters
    _, out = twenty
    nominal = vehicle_parameters(read_model_description(str(ROOT / "build" / "fmus" / "UnderwaterVehicle.fmu")))
    by_id = {r["run"]: r for r in rows_of(out)}
    for rid in ("run00", "run07", "run13", "run19"):
        r = by_id[rid]
        assert r["status"] == "ok", r["reason"]
        a, d = float(r["a"]), float(r["d"])
        params = {**nominal, "added_mass": [a * x for x in nominal["added_mass"]],
                  "D_lin": [d * x for x in nominal["D_lin"]], "D_quad": [d * x for x in nominal["D_quad"]]}
        ref = reference_metrics(params, float(r["step"]), json.loads(r["plant.current"]), stop=2.0)
        for k in METRICS:
            assert float(r[k]) == pytest.approx(ref[k], rel=1e-3), (rid, k)
        assert r["pass"] == ("true" if ref["position_error_max_m"] <= 0.01 else "false")


def test_the_summary_has_percentiles_worst_runs_and_figures(twenty):
    _, out = twenty
    text = (out / "summary.md").read_text()
    rows = rows_of(out)
    v = np.array([float(r["position_error_max_m"]) for r in rows])
    line = next(l for l in text.splitlines() if l.startswith("| position_error_max_m |"))
    assert [float(x) for x in line.strip("|").split("|")[1:6]] == pytest.approx(
        list(np.percentile(v, [0, 5, 50, 95, 100])), rel=1e-3)
    worst = max(rows, key=lambda r: float(r["position_error_max_m"]))["run"]
    assert f"| {worst} |" in text.split("## The worst runs")[1]
    assert f"**Pass rate: {sum(r['pass'] == 'true' for r in rows)} of 20**" in text
    for name in ("errors_histogram.png", "errors_vs_a.png", "errors_vs_step.png"):
        assert (out / "figures" / name).stat().st_size > 1000
    prov = __import__("yaml").safe_load((out / "campaign.resolved.yaml").read_text())
    assert prov["runs"] == 20 and prov["samples_per_point"] == 10 and len(prov["plan_sha256"]) == 64
    assert all(len(sha) == 64 for sha in prov["files"].values()) and len(prov["files"]) == 4


def test_runs_parquet_holds_the_rows_of_runs_csv(twenty):
    import pyarrow.parquet
    _, out = twenty
    table = pyarrow.parquet.read_table(out / "runs.parquet").to_pylist()
    rows = rows_of(out)
    assert [t["run"] for t in table] == [r["run"] for r in rows]
    assert [t["position_error_max_m"] for t in table] == [float(r["position_error_max_m"]) for r in rows]


def test_a_short_campaign_is_the_same_on_one_worker(twenty, tmp_path):
    """One worker (its FMUs loaded once and reset between runs) gives the same rows as two
    workers each starting fresh: runs do not depend on where or after what they ran."""
    d, out = twenty
    assert cli.main(["campaign", str(d / "twenty.yaml"), "--out", str(tmp_path), "--workers", "1", "--quiet"]) == 0
    assert without_wall(rows_of(tmp_path)) == without_wall(rows_of(out))


# -- Dask, no shared disk -------------------------------------------------------------

@pytest.fixture(scope="module")
def isolated_dask(tmp_path_factory):
    """(address, client folder): a Dask scheduler and two single-thread worker processes on
    127.0.0.1, the workers in a bubblewrap that mounts an empty tmpfs over the client
    folder, so they cannot read what the client puts there."""
    from dask_cluster import LocalCluster
    if not shutil.which("bwrap"):
        pytest.fail("bubblewrap is needed (.ci/run installs it: apt-get install bubblewrap)")
    d, client = tmp_path_factory.mktemp("dask"), tmp_path_factory.mktemp("client")
    wrap = ["bwrap", "--dev-bind", "/", "/", "--tmpfs", str(client), "--chdir", str(d), "--die-with-parent"]
    with LocalCluster(d, wrap=wrap) as cluster:
        from distributed import Client
        (client / "probe").write_text("the workers must not see this")
        with Client(cluster.address, timeout="60s") as c:
            seen = c.run(lambda: os.path.exists(str(client / "probe")))
        assert seen and not any(seen.values())
        yield cluster.address, client


def test_the_campaign_on_dask_without_a_shared_disk_gives_identical_rows(twenty, isolated_dask):
    """The campaign, its base scenario and its FMUs copied into a folder the workers do not
    see: the client sends the FMUs; the rows (all but the wall time) equal the local
    pool's, bit for bit."""
    src, out = twenty
    address, tmp_path = isolated_dask
    fmu_dir = tmp_path / "fmus"
    fmu_dir.mkdir()
    scen = tmp_path / "scenario.yaml"
    text = (PAPER / "_base.yaml").read_text().replace("../../build/fmus/", "fmus/")
    for f in ("HelixTrajectory", "NavigationSensors", "TDCController", "UnderwaterVehicle"):
        shutil.copy(ROOT / "build" / "fmus" / f"{f}.fmu", fmu_dir)
    scen.write_text(text)
    c = write_twenty(tmp_path, base=scen)
    remote = tmp_path / "out"
    assert cli.main(["campaign", str(c), "--out", str(remote), "--scheduler", address, "--quiet"]) == 0
    assert without_wall(rows_of(remote)) == without_wall(rows_of(out))


def test_an_unreachable_scheduler_is_one_clear_line(twenty, tmp_path, capsys):
    import socket
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    assert cli.main(["campaign", str(twenty[0] / "twenty.yaml"), "--out", str(tmp_path),
                     "--scheduler", f"tcp://127.0.0.1:{port}", "--quiet"]) == 1
    assert f"cannot reach the Dask scheduler at tcp://127.0.0.1:{port}" in capsys.readouterr().err


# -- interruption and resume ----------------------------------------------------------

def test_an_interrupted_campaign_resumed_has_every_row_once(twenty, tmp_path):
    """Ctrl-C (SIGINT to the process group, as a terminal sends it) once 5 rows are written:
    exit 130, the rows kept; --resume runs the rest: 20 rows, no duplicate, equal to the
    uninterrupted campaign's."""
    d, out = twenty
    target = tmp_path / "out"
    cmd = [sys.executable, str(ROOT / "orchestrate.py"), "campaign", str(d / "twenty.yaml"), "--out", str(target),
           "--workers", "2", "--quiet"]
    child = confined.popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    runs = target / "runs.csv"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not (runs.exists() and len(runs.read_text().splitlines()) > 5):
        time.sleep(0.02)
    confined.signal_group(child, signal.SIGINT)
    _, err = child.communicate(timeout=60)
    assert child.returncode == 130, err
    assert "--resume" in err
    first = rows_of(target)
    assert 5 <= len(first) < 20
    r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    rows = rows_of(target)
    assert len(rows) == 20 and len({x["run"] for x in rows}) == 20
    assert without_wall(rows) == without_wall(rows_of(out))
    assert f"{20 - len(first)} new" in r.stdout


def test_resume_refuses_a_changed_campaign_and_a_second_start(twenty, tmp_path, capsys):
    d, out = twenty
    target = tmp_path / "out"
    shutil.copytree(out, target)
    assert cli.main(["campaign", str(d / "twenty.yaml"), "--out", str(target), "--quiet"]) == 2
    assert "runs.csv exists: --resume completes that campaign" in capsys.readouterr().err
    changed = tmp_path / "changed.yaml"
    changed.write_text((d / "twenty.yaml").read_text().replace("seed: 11", "seed: 12"))
    assert cli.main(["campaign", str(changed), "--out", str(target), "--resume", "--quiet"]) == 2
    assert "its runs are not this campaign's" in capsys.readouterr().err
    assert cli.main(["campaign", str(d / "twenty.yaml"), "--out", str(target), "--resume", "--quiet"]) == 0
    assert "0 new" in capsys.readouterr().out


def test_a_row_torn_by_a_kill_is_cut_off_and_run_again(tmp_path):
    """A process killed inside write(2) leaves a last line without its newline: finished()
    drops it and truncates the file there, so the run is missing and resumes."""
    t = store.RunsTable(tmp_path / "runs.csv", ["run", "status", "x"])
    t.start()
    t.append({"run": "run0", "status": "ok", "x": 1.5})
    with open(t.path, "a") as f:
        f.write("run1,ok,2.")
    assert t.finished() == {"run0": {"run": "run0", "status": "ok", "x": "1.5"}}
    assert t.path.read_text() == "run,status,x\nrun0,ok,1.5\n"


# -- failing runs ---------------------------------------------------------------------

def test_failing_runs_are_reported_while_the_others_complete(fmus, third_party, tmp_path):
    """The Misbehaving controller (tests/third_party) past 0.5 m of depth: mode 1 raises,
    2 aborts its process, 3 hangs inside doStep, 4 outputs NaN; mode 0 is a plain P law.
    The pool reports each with its reason, replaces the dead and the hung worker, and the
    runs of mode 0 after them complete."""
    base = tmp_path / "base.yaml"
    base.write_text(f"extends: {PAPER / '_base.yaml'}\nstop_time: 8.0\n"
                    f"components:\n  controller:\n    fmu: {third_party['Misbehaving']}\n")
    f = tmp_path / "faults.yaml"
    f.write_text(f"base: {base}\ngrid:\n  controller.mode: [1, 2, 3, 4, 0, 0]\ntimeout: 4\n")
    c = plan.read(f)
    report = campaign.run_campaign(c, tmp_path / "out", LocalPool(2, grace=1.0), quiet=True)
    rows = {r["controller.mode"] + r["run"]: r for r in rows_of(tmp_path / "out")}
    assert report.recorded == 6 and len(rows) == 6
    status = {k[0]: (r["status"], r["reason"]) for k, r in sorted(rows.items())}
    assert status["1"][0] == "failed" and "vendor code failed" in status["1"][1]
    assert status["2"][0] == "failed" and "worker process died (killed by signal 6)" in status["2"][1]
    assert status["3"][0] == "timeout" and "stuck inside an FMU call" in status["3"][1]
    assert status["4"][0] in ("failed", "diverged") and ("NaN" in status["4"][1] or "nan" in status["4"][1])
    assert [r["status"] for k, r in rows.items() if k[0] == "0"] == ["ok", "ok"]


# -- the campaign file: hand-computed values and one-line errors ----------------------

def test_expressions_compute_and_refuse_code():
    nominal = {"plant.D_lin": [1.0, 2.0]}.__getitem__
    assert expressions.value("V * cos(beta)", {"V": 2.0, "beta": 0.0}) == 2.0
    assert expressions.value("a * nominal('plant.D_lin')", {"a": 3.0}, nominal) == [3.0, 6.0]
    assert expressions.value("2 * w * [1, 1]", {"w": 1.5}) == [3.0, 3.0]
    assert expressions.value("n + 1", {"n": 41}) == 42 and isinstance(expressions.value("n + 1", {"n": 41}), int)
    assert expressions.value("-pi", {}) == -math.pi
    for bad, says in [("__import__('os').system('true')", "not allowed"), ("open('x')", "no function 'open'"),
                      ("x.real", "not allowed"), ("1 / 0", "divide"), ("q + 1", "no variable 'q'"), ("1 +", "not an expression")]:
        with pytest.raises(expressions.ExpressionError, match=says):
            expressions.value(bad, {"x": 1.0})


def test_a_draw_does_not_depend_on_the_number_of_runs(fmus, tmp_path):
    """Sample j's draws are the same in a campaign of 3 samples and one of 30."""
    f = tmp_path / "c.yaml"
    body = f"base: {PAPER / 'helix_lambda0.01.yaml'}\nseed: 5\nmonte_carlo:\n  samples: {{n}}\n  draws:\n" \
           "    seed: {{integers: [1, 100]}}\n    stop_time: {{uniform: [1.0, 2.0]}}\n"
    f.write_text(body.format(n=3))
    few = [r.values for r in plan.read(f).runs]
    f.write_text(body.format(n=30))
    many = [r.values for r in plan.read(f).runs]
    assert many[:3] == few and len(many) == 30
    assert all(isinstance(v["seed"], int) and 1 <= v["seed"] <= 100 for v in many)


@pytest.mark.parametrize("text, says", [
    ("grid: {step: 0.1}", "grid.step: expected a non-empty list of values"),
    ("grid: {stepp: [0.1]}", "grid.stepp: is neither a scenario key"),
    ("monte_carlo: {samples: 0, draws: {}}", "monte_carlo.samples: expected an integer >= 1"),
    ("monte_carlo: {samples: 2, draws: {a: {gauss: [0, 1]}}}", "monte_carlo.draws.a: expected one of"),
    ("monte_carlo: {samples: 2, draws: {a: {uniform: [2, 1]}}}", "may not be below the first"),
    ("derive: {plant.tau_max: 'b * 2'}", "reads b, which is neither a grid axis nor a draw"),
    ("derive: {plant: '1'}", "derive.plant: expected a scenario key"),
    ("sed: 1", "unknown key 'sed' (did you mean 'seed'?)"),
    ("seed: -1", "seed: expected an integer >= 0, not -1"),
    ("seed: true", "seed: expected an integer >= 0, not True"),
    ("set: plant.m=1", "set: expected a list of KEY=VALUE strings, as --set takes, not 'plant.m=1'"),
    ("keep_runs: 'yes'", "keep_runs: expected true or false, not 'yes'"),
    ("timeout: 0", "timeout: expected seconds > 0, not 0"),
    ("timeout: .inf", "timeout: expected finite seconds > 0, not inf"),
    ("monte_carlo: {draws: {a: {uniform: [0, 1]}}}", "monte_carlo: 'samples' is a required property"),
    ("monte_carlo: {samples: 2, draws: {a: {integers: [0, 1.5]}}}", "monte_carlo.draws.a.integers.1: 1.5 is not of type 'integer'"),
    ("pass: {position_error_max_m: .nan}", "pass.position_error_max_m: expected a finite number, not nan"),
    ("grid: {plant.no_such_parameter: [1.0]}", "run run0"),
])
def test_a_bad_campaign_file_is_one_line_naming_file_line_and_key(fmus, tmp_path, capsys, text, says):
    f = tmp_path / "bad.yaml"
    f.write_text(f"base: {PAPER / 'helix_lambda0.01.yaml'}\n{text}\n")
    assert cli.main(["campaign", str(f), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and says in err and str(f) in err, err
    assert not (tmp_path / "out" / "runs.csv").exists()


@pytest.mark.parametrize("axes, values, runs", [(16, 16, "1.84e+19"), (19, 10, "1e+19")])
def test_a_grid_too_large_to_count_in_64_bits_is_refused(fmus, tmp_path, capsys, axes, values, runs):
    """Issue 26, 6.5: 16 axes of 16 values (2**64 points) wrapped numpy's product to 0 and
    19 of 10 to a negative number, so the limit passed and itertools.product filled 3.8 GB.
    Counted with Python integers, both are refused in one line, at once."""
    keys = [f"plant.eta0[{i}]" for i in range(1, 7)] + [f"controller.Kp[{i}]" for i in range(1, 7)] + \
        [f"controller.Kd[{i}]" for i in range(1, 7)] + ["plant.current[1]"]
    grid = "".join(f"  {k}: {list(range(values))}\n" for k in keys[:axes])
    f = tmp_path / "huge.yaml"
    f.write_text(f"base: {PAPER / 'helix_lambda0.01.yaml'}\ngrid:\n{grid}")
    t0 = time.perf_counter()
    assert cli.main(["campaign", str(f), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and f"grid: {runs} runs (at most 1000000)" in err, err
    assert time.perf_counter() - t0 < 30


def test_nominal_is_the_bases_value_else_the_fmus_start(fmus, tmp_path):
    """nominal('plant.eta0[1]') is element 1 of the base's eta0 list (10 m, _base.yaml);
    nominal('plant.D_lin') the FMU's declared start values, read here from its model
    description."""
    from fmpy import read_model_description
    md = read_model_description(str(ROOT / "build" / "fmus" / "UnderwaterVehicle.fmu"))
    start = {v.name: float(v.start) for v in md.modelVariables if v.start is not None}
    f = tmp_path / "c.yaml"
    f.write_text(f"base: {PAPER / 'helix_lambda0.01.yaml'}\nmonte_carlo:\n  samples: 1\n  draws:\n"
                 "    dx: {uniform: [1.0, 1.0]}\n"
                 "derive:\n  plant.eta0[1]: nominal('plant.eta0[1]') + dx\n  plant.D_lin: 2 * nominal('plant.D_lin')\n")
    run, = plan.read(f).runs
    assert run.values["plant.eta0[1]"] == 11.0
    assert run.values["plant.D_lin"] == [2 * start[f"D_lin[{i}]"] for i in range(1, 7)]
    assert run.scenario().data["components"]["plant"]["parameters"]["eta0[1]"] == 11.0


def test_a_lost_scheduler_keeps_the_finished_rows_and_resume_completes(twenty, tmp_path):
    """The scheduler killed once 5 rows are in: exit 130 naming the lost cluster, no row for
    the runs in flight (none 'failed'); --resume on local workers completes the 20, equal to
    the local campaign's rows."""
    from dask_cluster import LocalCluster
    d, out = twenty
    target = tmp_path / "out"
    cmd = [sys.executable, str(ROOT / "orchestrate.py"), "campaign", str(d / "twenty.yaml"), "--out", str(target),
           "--quiet"]
    with LocalCluster(tmp_path, workers=1) as cluster:
        address = cluster.address
        child = subprocess.Popen(cmd + ["--scheduler", address], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                 text=True)
        runs = target / "runs.csv"
        deadline = time.monotonic() + 180
        while time.monotonic() < deadline and not (runs.exists() and len(runs.read_text().splitlines()) > 5):
            time.sleep(0.02)
        cluster.kill_scheduler()
        _, err = child.communicate(timeout=120)
    assert child.returncode == 130, err
    assert f"the Dask cluster at {address} was lost" in err
    first = rows_of(target)
    assert 5 <= len(first) < 20 and all(r["status"] == "ok" for r in first)
    r = subprocess.run(cmd + ["--resume", "--workers", "2"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert without_wall(rows_of(target)) == without_wall(rows_of(out))


def test_keep_runs_writes_each_runs_folder_through_the_client(fmus, tmp_path):
    """keep_runs: the worker returns its run's files and the client writes OUT/runs/<id>/;
    each metrics.json agrees with its row, and results.csv has a row per macro step."""
    f = tmp_path / "keep.yaml"
    f.write_text(f"base: {PAPER / 'helix_lambda0.01.yaml'}\nset: [stop_time=0.5]\nkeep_runs: true\n"
                 "grid:\n  step: [0.05, 0.1]\n")
    assert cli.main(["campaign", str(f), "--out", str(tmp_path / "out"), "--workers", "2", "--quiet"]) == 0
    for row in rows_of(tmp_path / "out"):
        folder = tmp_path / "out" / "runs" / row["run"]
        m = json.loads((folder / "metrics.json").read_text())
        assert m["tracking"]["position_error_max_m"] == float(row["position_error_max_m"])
        assert len((folder / "results.csv").read_text().splitlines()) == 1 + round(0.5 / float(row["step"])) + 1


def test_a_full_disk_while_recording_is_one_line_and_keeps_the_recorded_rows(fmus, tmp_path, capsys, monkeypatch):
    """Issue 26, 6.10: ENOSPC in runs.csv's append was a traceback, exit 1, no summary. Now:
    one line naming runs.csv and the run, exit 1, the rows written before kept and
    summarized, and --resume (with room again) completes the campaign."""
    import errno

    from orchestration.campaign import store
    real, calls = store.RunsTable._write, []

    def full_after_four(self, fields):
        calls.append(fields)
        if len(calls) > 5:  # the header and four rows
            raise OSError(errno.ENOSPC, "No space left on device")
        real(self, fields)
    monkeypatch.setattr(store.RunsTable, "_write", full_after_four)
    f, out = write_twenty(tmp_path), tmp_path / "out"
    assert cli.main(["campaign", str(f), "--out", str(out), "--workers", "2", "--quiet"]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "runs.csv: No space left on device while recording run" in err, err
    assert "the campaign stopped with 4 of 20 runs recorded; --resume" in err
    assert len(rows_of(out)) == 4 and "4" in (out / "summary.md").read_text()
    monkeypatch.setattr(store.RunsTable, "_write", real)
    assert cli.main(["campaign", str(f), "--out", str(out), "--workers", "2", "--quiet", "--resume"]) == 0
    assert sorted(r["run"] for r in rows_of(out)) == [f"run{i:02d}" for i in range(20)]


# -- runs from a shared prefix (from_time) ----------------------------------------------

PREFIXED = """\
description: the current sets in at 2 s, in 4 runs
base: {base}
set: [stop_time=3.0]
seed: 5
from_time: 2.0
shared_prefix: {shared}
keep_runs: true
monte_carlo:
  samples: 4
  draws:
    V: {{uniform: [0.2, 1.0]}}
    beta: {{uniform: [-pi, pi]}}
derive:
  plant.current: [V * cos(beta), V * sin(beta), 0]
"""


def _prefixed(folder, shared, base=PAPER / "helix_lambda0.01.yaml"):
    f = Path(folder) / f"prefixed_{shared}.yaml"
    f.write_text(PREFIXED.format(base=base, shared=str(shared).lower()))
    return f


@pytest.fixture(scope="module")
def prefixed(fmus, tmp_path_factory):
    """The campaign each run in full, then from its shared prefix's checkpoint."""
    d = tmp_path_factory.mktemp("prefixed")
    outs = {}
    for shared in (False, True):
        outs[shared] = d / f"out_{shared}"
        assert cli.main(["campaign", str(_prefixed(d, shared)), "--out", str(outs[shared]), "--workers", "2",
                         "--quiet"]) == 0
    return d, outs


def test_runs_from_a_shared_prefix_are_the_runs_in_full(prefixed):
    """Same rows bit for bit but the wall time; the runs differ (the current after 2 s), and
    the one prefix's checkpoint is in OUT/prefix/."""
    d, outs = prefixed
    full, shared = without_wall(rows_of(outs[False])), without_wall(rows_of(outs[True]))
    assert full == shared and len(full) == 4 and all(r["status"] == "ok" for r in full)
    assert len({r["position_error_max_m"] for r in full}) == 4
    assert [p.name for p in (outs[True] / "prefix").iterdir()] == ["checkpoint-2.bin"]
    assert not (outs[False] / "prefix").exists()
    for shared in (True, False):  # each run went on from the checkpoint, or ran in full
        for run in (outs[shared] / "runs").iterdir():
            said = (run / "scenario.resolved.yaml").read_text()
            assert ("checkpoint-2.bin" in said) == shared, run


def test_the_current_is_the_base_one_before_from_time_and_the_runs_after(prefixed, tmp_path):
    """Run 0's values as a scenario of its own: its current from 2 s on (scenario changes),
    the base's before; the row equals a plain run of it (independent of the campaign code)."""
    d, outs = prefixed
    row = sorted(rows_of(outs[True]), key=lambda r: r["run"])[0]
    current = json.loads(row["plant.current"])
    s = d / "run0.yaml"
    s.write_text(f"extends: {PAPER / 'helix_lambda0.01.yaml'}\nname: run0\nstop_time: 3.0\n"
                 f"changes: [{{at: 2.0, set: {{plant.current: {current}}}}}]\n")
    assert cli.main([str(s), "--out", str(d / "plain"), "--quiet", "--plots", "none"]) == 0
    metrics = json.loads((d / "plain" / "metrics.json").read_text())
    assert float(row["position_error_max_m"]) == metrics["tracking"]["position_error_max_m"]


def test_a_shared_prefix_on_dask_without_a_shared_disk_ships_its_checkpoint(prefixed, isolated_dask):
    d, outs = prefixed
    address, tmp_path = isolated_dask
    fmu_dir = tmp_path / "fmus"
    fmu_dir.mkdir(exist_ok=True)
    scen = tmp_path / "scenario.yaml"
    scen.write_text((PAPER / "_base.yaml").read_text().replace("../../build/fmus/", "fmus/"))
    for f in ("HelixTrajectory", "NavigationSensors", "TDCController", "UnderwaterVehicle"):
        shutil.copy(ROOT / "build" / "fmus" / f"{f}.fmu", fmu_dir)
    remote = tmp_path / "out_prefixed"
    assert cli.main(["campaign", str(_prefixed(tmp_path, True, base=scen)), "--out", str(remote),
                     "--scheduler", address, "--quiet"]) == 0
    assert without_wall(rows_of(remote)) == without_wall(rows_of(outs[False]))


CURRENT = "  plant.current: [V * cos(beta), V * sin(beta), 0]\n"


@pytest.mark.parametrize("old, new, says", [
    ("from_time: 2.0\n", "from_time: 2.0\ngrid:\n  step: [0.01, 0.02]\n",
     "from_time: the runs may differ only in inputs set from from_time on; step is a top-level key"),
    ("from_time: 2.0\n", "from_time: 2.005\n", "from_time: --checkpoint-at 2.005: expected a communication point"),
    (CURRENT, CURRENT + "  plant.added_mass: V * nominal('plant.added_mass')\n", "plant.added_mass[1] is a parameter"),
])
def test_a_bad_from_time_campaign_is_one_line(fmus, tmp_path, capsys, old, new, says):
    text = PREFIXED.format(base=PAPER / "helix_lambda0.01.yaml", shared="true").replace(old, new)
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    assert cli.main(["campaign", str(f), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and err.count("\n") == 0, err
