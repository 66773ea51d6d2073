"""The run folder (orchestration/runfolder.py) in this process, against what its docstring
promises: the files of one run or, if one cannot be written or a Ctrl-C comes while they
are, what the folder held before, byte for byte, with nothing half-written left; an
earlier run's figures gone with its results; one run at a time in a folder; a run read
back as it was written. Faults are injected at each file the folder writes (a full disk,
OSError ENOSPC; a Ctrl-C, KeyboardInterrupt), in this process, where the mutation run
sees them (tests/test_faults.py does the same end to end, on a real full file system)."""
import dataclasses
import errno
import hashlib
import json
import platform
import shutil
import sys
from pathlib import Path
from types import SimpleNamespace

import fmpy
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


def _fail_at(monkeypatch, name, fault, half=True):
    """``fault`` raised where the folder writes ``name`` (its staged file, .<name>.partial),
    after part of it is written (``half``: a full disk), or before it exists."""
    def failing(write):
        def call(path, *args, **kwargs):
            if Path(path).name == f".{name}.partial":
                if half:
                    Path(path).write_bytes(b"half")
                raise fault
            return write(path, *args, **kwargs)
        return call
    monkeypatch.setattr(runfolder, "write_csv", failing(runfolder.write_csv))
    monkeypatch.setattr(runfolder, "write_mat", failing(runfolder.write_mat))
    monkeypatch.setattr(Path, "write_text", failing(Path.write_text))


@pytest.mark.parametrize("fault", ["full disk", "read-only", "ctrl-c"])
@pytest.mark.parametrize("name", FILES)
def test_a_fault_at_any_file_leaves_the_folder_as_it_was(runs, tmp_path, monkeypatch, name, fault):
    out, held, result, second = _copy(runs, tmp_path)
    error = {"full disk": OSError(errno.ENOSPC, "No space left on device"),
             "read-only": OSError(errno.EROFS, "Read-only file system"), "ctrl-c": KeyboardInterrupt()}[fault]
    _fail_at(monkeypatch, name, error, half=fault != "read-only")  # read-only: the staged file never made
    with pytest.raises(KeyboardInterrupt if fault == "ctrl-c" else RunFailure) as e:
        RunFolder(out).write(result, second, mat=True, plots="summary")
    monkeypatch.undo()
    if fault != "ctrl-c":
        assert str(e.value) == (f"{out}: cannot write the run's files: {error.strerror}; nothing of this "
                                "run was written, and what the folder held is as it was")
    assert _files(out) == held  # byte for byte, and no staged file left


def test_a_figure_removed_while_the_files_are_written_is_no_error(runs, tmp_path, monkeypatch):
    """The earlier run's figures are listed first and removed with the commit: one gone
    meanwhile (the user, another tool) does not fail the run."""
    out, held, result, second = _copy(runs, tmp_path)
    figure = next(out / n for n in held if n.startswith("plots/"))
    write_csv = runfolder.write_csv

    def meanwhile(path, series):
        figure.unlink()
        write_csv(path, series)
    monkeypatch.setattr(runfolder, "write_csv", meanwhile)
    assert RunFolder(out).write(result, second, mat=False, plots="none") is None
    assert not list((out / "plots").iterdir())


def test_a_figure_a_killed_run_half_drew_goes_with_the_next_commit(runs, tmp_path):
    out, held, result, second = _copy(runs, tmp_path)
    (out / "plots" / ".errors.partial.png").write_bytes(b"half a figure")
    RunFolder(out).write(result, second, mat=False, plots="summary")
    assert not [p.name for p in (out / "plots").iterdir() if p.name.startswith(".")]


def test_a_run_into_a_folder_of_new_folders_makes_them(runs, tmp_path):
    _, _, result, second = runs
    deep = tmp_path / "a" / "b" / "c"
    folder = RunFolder(deep).lock()
    folder.write(result, second, mat=False, plots="none")
    folder.unlock()
    assert sorted(p.name for p in deep.iterdir()) == ["metrics.json", "results.csv", "scenario.resolved.yaml"]
    RunFolder(tmp_path / "d" / "e").write(result, second, mat=False, plots="none")  # without a lock too
    assert (tmp_path / "d" / "e" / "results.csv").exists()


def test_all_the_figures_are_more_than_the_summary_and_carry_the_runs_name(runs, tmp_path):
    """plots: summary draws the tracking errors; all adds the path and the command
    (study/tracking.py); each titled with the scenario's name."""
    _, _, result, second = runs
    folder = RunFolder(tmp_path / "out")
    summary = folder.figures(result.series, second, "summary")
    every = folder.figures(result.series, second, "all")
    assert [name for name, _ in summary] == ["errors_figure"]
    assert [name for name, _ in every] == ["errors_figure", "path_figure", "control_figure"]
    for _, args in every:
        assert any(isinstance(a, str) and a.startswith(f"{second.name}: ") for a in args), args
        assert args[-1].parent == tmp_path / "out" / "plots"


def test_a_run_written_over_another_replaces_its_files_and_figures(runs, tmp_path):
    out, held, result, second = _copy(runs, tmp_path)
    assert RunFolder(out).write(result, second, mat=False, plots="summary") is None
    now = _files(out)
    figures = sorted(n for n in held if n.startswith("plots/"))
    assert sorted(n for n in now if n.startswith("plots/")) == figures  # the same figures, none hidden
    assert all(now[n] != held[n] for n in figures)  # drawn anew, of the new results
    assert not [n for n in now if Path(n).name.startswith(".")]
    t, _ = runfolder.read_csv(out / "results.csv")
    assert len(t) == 21 and t[-1] == pytest.approx(0.2, abs=1e-12)  # 0.2 s at 0.01 s, both ends
    assert json.loads(now["metrics.json"]) == json.loads(json.dumps(result.metrics))
    assert now["results.mat"] == held["results.mat"]  # not asked for: the earlier one stays


def test_a_run_from_a_checkpoint_says_so_in_its_folder(runs, tmp_path):
    """The resolved scenario of the folder names the wall time and the checkpoint."""
    out, held, result, second = _copy(runs, tmp_path)
    checkpoint = tmp_path / "at.ckpt"
    checkpoint.write_bytes(b"state")
    RunFolder(out).write(dataclasses.replace(result, from_checkpoint=checkpoint), second, mat=False, plots="none")
    prov = yaml.safe_load((out / "scenario.resolved.yaml").read_text())["provenance"]
    assert prov["wall_time_s"] == result.wall_time and prov["from_checkpoint"]["path"] == str(checkpoint)


def test_a_run_with_all_its_figures_draws_them_all(runs, tmp_path):
    out, held, result, second = _copy(runs, tmp_path)
    RunFolder(out).write(result, second, mat=False, plots="all")
    assert sorted(p.name for p in (out / "plots").iterdir()) == ["control.png", "errors.png", "path.png"]


def test_the_default_folder_is_under_results():
    assert runfolder.default_folder("helix") == Path("results") / "helix"


def test_a_run_without_figures_removes_the_earlier_runs(runs, tmp_path):
    """A figure in the folder is always of the results beside it."""
    out, held, result, second = _copy(runs, tmp_path)
    RunFolder(out).write(result, second, mat=False, plots="none")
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
    RunFolder(tmp_path / "never").unlock()  # nor one without a lock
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


@pytest.mark.parametrize("header", ['"time","aX","X"', "time,aX,X", ' "time" , "aX" ,X'])
def test_a_results_csv_of_one_row_reads_as_columns_of_one(tmp_path, header):
    """Names quoted (ours) or not (the cross-check's CSV files, FMI cross-check rules), with
    the letters a careless strip would eat."""
    (tmp_path / "results.csv").write_text(f"{header}\n0.5,1.25,-2.0\n")
    t, columns = runfolder.read_csv(tmp_path / "results.csv")
    assert t.tolist() == [0.5] and columns == {"aX": pytest.approx([1.25]), "X": pytest.approx([-2.0])}


def test_a_signal_is_its_elements_one_to_n_in_order(tmp_path):
    """plant.x[1] alone, y[1]..y[3]: an N x 1 and an N x 3 (an odd count of elements too)."""
    t = np.arange(4.0)
    cols = {"x[1]": t + 1, "y[1]": t + 2, "y[2]": t + 3, "y[3]": t + 4, "z": t}
    data = runfolder.RunData(tmp_path, t, cols, {}, {"metrics": {"actual": "y"}})
    assert np.array_equal(data.signal("x"), (t + 1)[:, None])
    assert np.array_equal(data.signal("y"), np.column_stack([t + 2, t + 3, t + 4]))
    assert np.array_equal(data.signal("z"), t) and np.array_equal(data.metric_signal("actual"), data.signal("y"))


def test_the_provenance_is_every_fmu_the_software_and_the_machine(tmp_path):
    """resolved_yaml of a structure made here: the scenario's keys first, in its order, then
    the provenance, exactly; a component compiled from its sources says where."""
    plant, ctrl = tmp_path / "plant.fmu", tmp_path / "ctrl.fmu"
    plant.write_bytes(b"plant bytes")
    ctrl.write_bytes(b"controller bytes")

    def component(name, fmu, compiled):
        return SimpleNamespace(name=name, fmu=fmu, compiled=compiled,
                               model_description=SimpleNamespace(guid=f"{{{name}}}", generationTool=f"{name} tool"))
    resolved = SimpleNamespace(
        data={"stop_time": 1.0, "name": "s", "components": {}}, file=str(tmp_path / "s.yaml"), seed=7,
        components={"plant": component("plant", plant, None), "ctrl": component("ctrl", ctrl, tmp_path / "ctrl.so")})
    text = runfolder.resolved_yaml(resolved, 0.5)
    data = yaml.safe_load(text)
    assert list(data) == ["stop_time", "name", "components", "provenance"]  # not sorted
    assert data["provenance"] == {
        "scenario_file": str(tmp_path / "s.yaml"),
        "fmus": {"plant": {"path": str(plant), "sha256": hashlib.sha256(b"plant bytes").hexdigest(),
                           "guid": "{plant}", "generation_tool": "plant tool"},
                 "ctrl": {"path": str(ctrl), "sha256": hashlib.sha256(b"controller bytes").hexdigest(),
                          "guid": "{ctrl}", "generation_tool": "ctrl tool", "compiled_here": str(tmp_path / "ctrl.so")}},
        "versions": {"python": platform.python_version(), "fmpy": fmpy.__version__, "numpy": np.__version__},
        "seed": 7, "wall_time_s": 0.5, "platform": platform.platform(), "command": " ".join(sys.argv)}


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
