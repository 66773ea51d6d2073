"""The run folder (orchestration/runfolder.py) in this process, against what its docstring
promises: the files of one run or, if one cannot be written or a Ctrl-C comes while they
are, what the folder held before, byte for byte, with nothing half-written left; an
earlier run's figures gone with its results; one run at a time in a folder; a run read
back as it was written. Faults are injected at each file the folder writes (a full disk,
OSError ENOSPC; a Ctrl-C, KeyboardInterrupt), in this process, where the mutation run
sees them (tests/test_faults.py does the same end to end, on a real full file system)."""
import errno
import hashlib
import json
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

import study.tracking  # noqa: F401  registers the tracking analysis, whose figures a run draws
from orchestration import runfolder
from orchestration.errors import BadInput, RunFailure
from orchestration.resolve import resolve
from orchestration.run import run
from orchestration.runfolder import RunFolder
from orchestration.scenario import load

ROOT = Path(__file__).resolve().parent.parent
HELIX = ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml"
FILES = ["results.csv", "results.mat", "metrics.json", "scenario.resolved.yaml"]


def _files(folder):
    """{relative path: bytes} of everything in ``folder``, hidden files included."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def runs(fmus, tmp_path_factory):
    """Two runs of the helix (0.3 s with its figures, 0.2 s): (folder of the first, what it
    holds, the second's result and structure)."""
    base = tmp_path_factory.mktemp("runs")
    first = resolve(load(HELIX, ["stop_time=0.3"]))
    run(first, base / "first", mat=True, plots="summary", core="python")
    second = resolve(load(HELIX, ["stop_time=0.2"]))
    result = run(second, base / "second", plots="none", core="python")
    held = _files(base / "first")
    assert {"results.csv", "results.mat", "metrics.json", "scenario.resolved.yaml"} <= set(held)
    assert any(name.startswith("plots/") and name.endswith(".png") for name in held)
    return base / "first", held, result, second


def _copy(runs, tmp_path):
    folder, held, result, second = runs
    out = tmp_path / "out"
    shutil.copytree(folder, out)
    return out, held, result, second


def _fail_at(monkeypatch, name, fault):
    """``fault`` raised where the folder writes ``name`` (its staged file, .<name>.partial)."""
    def failing(write):
        def call(path, *args, **kwargs):
            if Path(path).name == f".{name}.partial":
                Path(path).write_bytes(b"half")  # what a full disk leaves: part of the file
                raise fault
            return write(path, *args, **kwargs)
        return call
    monkeypatch.setattr(runfolder, "write_csv", failing(runfolder.write_csv))
    monkeypatch.setattr(runfolder, "write_mat", failing(runfolder.write_mat))
    monkeypatch.setattr(Path, "write_text", failing(Path.write_text))


@pytest.mark.parametrize("fault", ["full disk", "ctrl-c"])
@pytest.mark.parametrize("name", FILES)
def test_a_fault_at_any_file_leaves_the_folder_as_it_was(runs, tmp_path, monkeypatch, name, fault):
    out, held, result, second = _copy(runs, tmp_path)
    error = OSError(errno.ENOSPC, "No space left on device") if fault == "full disk" else KeyboardInterrupt()
    _fail_at(monkeypatch, name, error)
    with pytest.raises(RunFailure if fault == "full disk" else KeyboardInterrupt) as e:
        RunFolder(out).write(result, second, mat=True, plots="summary")
    monkeypatch.undo()
    if fault == "full disk":
        assert str(e.value) == (f"{out}: cannot write the run's files: No space left on device; nothing of this "
                                "run was written, and what the folder held is as it was")
    assert _files(out) == held  # byte for byte, and no staged file left


def test_a_run_written_over_another_replaces_its_files_and_figures(runs, tmp_path):
    out, held, result, second = _copy(runs, tmp_path)
    assert RunFolder(out).write(result, second, plots="summary") is None
    now = _files(out)
    figures = sorted(n for n in held if n.startswith("plots/"))
    assert sorted(n for n in now if n.startswith("plots/")) == figures  # the same figures, none hidden
    assert all(now[n] != held[n] for n in figures)  # drawn anew, of the new results
    assert not [n for n in now if Path(n).name.startswith(".")]
    t, _ = runfolder.read_csv(out / "results.csv")
    assert len(t) == 21 and t[-1] == pytest.approx(0.2, abs=1e-12)  # 0.2 s at 0.01 s, both ends
    assert json.loads(now["metrics.json"]) == json.loads(json.dumps(result.metrics))
    assert now["results.mat"] == held["results.mat"]  # not asked for: the earlier one stays


def test_a_run_without_figures_removes_the_earlier_runs(runs, tmp_path):
    """A figure in the folder is always of the results beside it."""
    out, held, result, second = _copy(runs, tmp_path)
    RunFolder(out).write(result, second, plots="none")
    assert not list((out / "plots").glob("*.png")) and not list((out / "plots").glob(".*"))


def test_one_run_at_a_time_in_a_folder(tmp_path):
    folder = RunFolder(tmp_path / "out").lock()
    with pytest.raises(BadInput) as e:
        RunFolder(tmp_path / "out").lock()
    assert str(e.value) == f"{tmp_path / 'out'}: another run is writing into this folder; give another --out, or wait"
    folder.unlock()
    again = RunFolder(tmp_path / "out").lock()  # released: the next run may
    again.unlock()


def test_unlocking_removes_only_an_empty_folder_the_run_made(tmp_path):
    made = RunFolder(tmp_path / "made").lock()
    made.unlock()
    assert not (tmp_path / "made").exists()  # nothing written: no folder either
    (tmp_path / "there").mkdir()
    there = RunFolder(tmp_path / "there").lock()
    there.unlock()
    assert (tmp_path / "there").is_dir()  # the user's folder stays
    written = RunFolder(tmp_path / "written").lock()
    (tmp_path / "written" / "results.csv").write_text("time\n")
    written.unlock()
    written.unlock()  # a second unlock does nothing
    assert (tmp_path / "written" / "results.csv").exists()


def test_a_run_reads_back_as_it_was_written(runs):
    folder, held, _, _ = runs
    data = RunFolder(folder).read()
    header = held["results.csv"].decode().split("\n", 1)[0].split(",")
    values = np.array([[float(x) for x in line.split(",")] for line in held["results.csv"].decode().split("\n")[1:]
                       if line])
    assert np.array_equal(data.time, values[:, 0]) and len(data.time) == 31
    eta = data.signal("plant.eta")
    columns = [header.index(f'"plant.eta[{k}]"') for k in range(1, 7)]
    assert eta.shape == (31, 6) and np.array_equal(eta, values[:, columns])
    assert np.array_equal(data.signal("plant.eta[2]"), values[:, columns[1]])
    assert np.array_equal(data.metric_signal("actual"), eta)  # the scenario's metrics.actual is plant.eta
    assert data.metrics == json.loads(held["metrics.json"])
    assert data.scenario == yaml.safe_load(held["scenario.resolved.yaml"])
    with pytest.raises(KeyError) as e:
        data.signal("plant.zeta")
    assert e.value.args[0] == f"{folder}: no signal plant.zeta in results.csv"


def test_a_results_csv_without_rows_reads_as_empty_columns(tmp_path):
    (tmp_path / "results.csv").write_text('"time","a[1]","b"\n')
    t, columns = runfolder.read_csv(tmp_path / "results.csv")
    assert t.shape == (0,) and sorted(columns) == ["a[1]", "b"] and columns["b"].shape == (0,)


def test_the_resolved_scenario_says_where_the_run_came_from(runs, tmp_path):
    _, _, result, second = runs
    checkpoint = tmp_path / "at-0.1.ckpt"
    checkpoint.write_bytes(b"a checkpoint")
    data = yaml.safe_load(runfolder.resolved_yaml(second, 1.25, checkpoint))
    prov = data.pop("provenance")
    assert data == dict(second.data)  # the scenario itself, unchanged
    for c in second.components.values():
        fmu = prov["fmus"][c.name]
        assert fmu["sha256"] == hashlib.sha256(Path(c.fmu).read_bytes()).hexdigest()
        assert fmu["path"] == str(c.fmu) and fmu["guid"] == c.model_description.guid
    assert prov["wall_time_s"] == 1.25 and prov["seed"] == second.seed and prov["command"] == " ".join(sys.argv)
    assert prov["from_checkpoint"] == {"path": str(checkpoint), "sha256": hashlib.sha256(b"a checkpoint").hexdigest()}
    assert "from_checkpoint" not in yaml.safe_load(runfolder.resolved_yaml(second, 1.25))["provenance"]
