"""A campaign's results folder (orchestration/campaign/store.py) in this process, against
what its docstring promises and values by hand: runs.csv's cells, rows appended one
write(2) each and made durable before the next, a torn last line cut off on resume, the
columns of another campaign refused, a folder or a file replaced whole or not at all,
resume refused when the plan or an FMU changed (one line naming the file and the hashes).
A run log is written by hand here, not by a campaign."""
import hashlib
import importlib.metadata as im
import os
import platform
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import fmpy
import numpy as np
import pytest
import yaml

from orchestration.campaign import store
from orchestration.campaign.store import RunsTable, StoreError

COLUMNS = ["run", "status", "pass", "reason", "wall_s", "gain"]
ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("value, text", [
    (True, "true"), (False, "false"), (0.1, "0.1"), (1 / 3, "0.3333333333333333"), (1e-300, "1e-300"),
    (3, "3"), (None, ""), ("a,b", "a,b"), ([1.5, 2], "[1.5, 2]"), ((0.1, "x"), '[0.1, "x"]'),
    (float("inf"), "inf"), ([np.float64(0.1), np.float64(1 / 3)], "[0.1, 0.3333333333333333]"),
])
def test_a_cell_is_the_value_as_runs_csv_shows_it(value, text):
    """Floats as repr, which float() reads back exactly; lists as JSON; None empty."""
    assert store.cell(value) == text
    if isinstance(value, float):
        assert float(store.cell(value)) == value


def _table(tmp_path, text=None):
    path = tmp_path / "runs.csv"
    if text is not None:
        path.write_bytes(text)
    return RunsTable(path, COLUMNS), path


def test_rows_appended_are_the_finished_runs(tmp_path):
    table, path = _table(tmp_path)
    assert table.finished() == {}  # no file yet
    table.start()
    table.start()  # a second start (a resume) writes no second header
    table.append({"run": "r0", "status": "ok", "pass": True, "wall_s": 0.25, "gain": [1.0, 2.5]})
    table.append({"run": "r1", "status": "failed", "reason": 'says "no", twice', "gain": None})
    assert path.read_text() == ("run,status,pass,reason,wall_s,gain\n"
                                'r0,ok,true,,0.25,"[1.0, 2.5]"\n'
                                'r1,failed,,"says ""no"", twice",,\n')
    done = table.finished()
    assert list(done) == ["r0", "r1"]
    assert done["r0"] == {"run": "r0", "status": "ok", "pass": "true", "reason": "", "wall_s": "0.25",
                          "gain": "[1.0, 2.5]"}
    assert done["r1"]["reason"] == 'says "no", twice'


def test_a_row_torn_by_a_kill_is_cut_off_on_disk_and_is_not_a_run(tmp_path):
    header = b"run,status,pass,reason,wall_s,gain\n"
    whole = b"r0,ok,true,,0.25,1\n"
    table, path = _table(tmp_path, header + whole + b"r1,ok,tr")
    assert list(table.finished()) == ["r0"]
    assert path.read_bytes() == header + whole  # truncated, so that the next append starts a line
    table.append({"run": "r1", "status": "ok"})
    assert list(table.finished()) == ["r0", "r1"]


def test_rows_of_another_length_are_not_runs(tmp_path):
    table, _ = _table(tmp_path, b"run,status,pass,reason,wall_s,gain\nr0,ok\nr1,ok,true,,1.0,2\nr2,1,2,3,4,5,6\n")
    assert list(table.finished()) == ["r1"]


def test_an_empty_runs_csv_has_no_runs_and_gets_its_header(tmp_path):
    """A campaign killed before its header was written: the file is there, empty."""
    table, path = _table(tmp_path, b"")
    assert table.finished() == {}
    table.start()
    assert path.read_text() == "run,status,pass,reason,wall_s,gain\n"


def test_a_runs_csv_of_other_columns_is_refused_in_one_line(tmp_path):
    table, path = _table(tmp_path, b"run,status,pass,reason,wall_s,other\nr0,ok,true,,1.0,2\n")
    with pytest.raises(StoreError) as e:
        table.finished()
    assert str(e.value) == (f"{path}: its columns are not this campaign's (another campaign's results?): "
                            "start anew in another --out")


def test_each_row_is_one_write_made_durable_before_the_next(tmp_path, monkeypatch):
    """One write(2) of the whole line to a file opened O_APPEND, then fsync, then close: a
    kill leaves whole rows and at most a torn last one."""
    table, path = _table(tmp_path)
    calls = []
    real = {name: getattr(os, name) for name in ("open", "write", "fsync", "close")}

    def recorded(name):
        def call(*args):
            if name == "open":
                calls.append(("open", args[1] & (os.O_APPEND | os.O_WRONLY | os.O_CREAT)))
            elif name == "write":
                calls.append(("write", bytes(args[1])))
            else:
                calls.append((name,))
            return real[name](*args)
        return call
    for name in real:
        monkeypatch.setattr(store.os, name, recorded(name))
    table.append({"run": "r7", "status": "ok", "wall_s": 1.5})
    monkeypatch.undo()
    flags = os.O_APPEND | os.O_WRONLY | os.O_CREAT
    assert calls == [("open", flags), ("write", b"r7,ok,,,1.5,\n"), ("fsync",), ("close",)]
    assert (path.stat().st_mode & 0o777) == 0o644 & ~_umask()


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


@pytest.mark.parametrize("data", ["text\n", b"\x00bytes"])
def test_a_file_is_replaced_whole(tmp_path, data):
    path = tmp_path / "summary.md"
    path.write_text("the old one\n")
    store.write_atomically(path, data)
    assert (path.read_bytes() if isinstance(data, bytes) else path.read_text()) == data
    assert sorted(p.name for p in tmp_path.iterdir()) == ["summary.md"]  # no .partial left


def test_a_file_that_cannot_be_written_leaves_the_old_one(tmp_path, monkeypatch):
    path = tmp_path / "summary.md"
    path.write_text("the old one\n")

    def full(self, *args, **kwargs):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(Path, "write_text", full)
    with pytest.raises(OSError):
        store.write_atomically(path, "new")
    monkeypatch.undo()
    assert path.read_text() == "the old one\n"


@pytest.mark.parametrize("left", [".r3.partial", ".r3.old"])
def test_a_runs_folder_goes_in_place_over_what_a_killed_write_left(tmp_path, left):
    """A write killed between its steps leaves its stage (.r3.partial) or the folder it was
    replacing (.r3.old): the next write of the run goes through, and leaves neither."""
    folder = tmp_path / "runs" / "r3"
    store.write_folder(folder, {"results.csv": b"first"})
    (folder.parent / left).mkdir()
    (folder.parent / left / "junk").write_bytes(b"junk")
    store.write_folder(folder, {"results.csv": b"second"})
    assert _tree(folder.parent) == {"r3/results.csv": b"second"}


def _tree(folder):
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_a_runs_folder_is_put_in_place_whole(tmp_path):
    """The worker's files replace what the folder held: an old file not sent is gone; a
    name with folders in it is written by its last part, inside the folder."""
    folder = tmp_path / "runs" / "grid" / "r3"  # folders made as needed
    store.write_folder(folder, {"results.csv": b"old", "stale.png": b"x"})
    store.write_folder(folder, {"results.csv": b"time\n0.0\n", "../../escape.txt": b"inside"})
    assert sorted(p.name for p in folder.iterdir()) == ["escape.txt", "results.csv"]
    assert (folder / "results.csv").read_bytes() == b"time\n0.0\n"
    assert (folder / "escape.txt").read_bytes() == b"inside"
    assert sorted(p.name for p in folder.parent.iterdir()) == ["r3"]  # no .partial, no .old
    assert not (tmp_path / "escape.txt").exists()


def _campaign(tmp_path):
    (tmp_path / "c.yaml").write_text("runs: 6\n")
    (tmp_path / "base.yaml").write_text("name: base\n")
    return SimpleNamespace(file=tmp_path / "c.yaml", base_file=tmp_path / "base.yaml", data={"samples": 3},
                           runs=[f"r{i}" for i in range(6)], samples=3, plan_hash=lambda: "ab" * 32)


def _git(*args):
    return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True).stdout.strip()


def test_provenance_names_the_files_by_their_sha256_and_the_software_and_machine(tmp_path):
    c = _campaign(tmp_path)
    prov = store.provenance(c, {"plant.fmu": "cd" * 32}, ["orchestrate.py", "campaign", "c.yaml"])
    commit = _git("rev-parse", "HEAD") or None
    assert prov == {
        "campaign": str(c.file), "campaign_sha256": hashlib.sha256(b"runs: 6\n").hexdigest(),
        "base": str(c.base_file), "base_sha256": hashlib.sha256(b"name: base\n").hexdigest(),
        "definition": {"samples": 3}, "runs": 6, "grid_points": 2, "samples_per_point": 3,
        "plan_sha256": "ab" * 32, "files": {"plant.fmu": "cd" * 32}, "command": "orchestrate.py campaign c.yaml",
        "software": {"tdc-cosim": im.version("tdc-cosim"), "commit": commit,
                     "uncommitted_changes": bool(_git("status", "--porcelain")) if commit else None,
                     "python": platform.python_version(), "numpy": np.__version__, "fmpy": fmpy.__version__,
                     "pythonfmu": im.version("pythonfmu")},
        "machine": {"system": platform.platform(), "cpus": os.cpu_count(), "executable": sys.executable}}


@pytest.mark.parametrize("status, dirty", [(" M orchestration/run.py\n", True), ("", False)])
def test_provenance_asks_git_of_this_checkout(tmp_path, monkeypatch, status, dirty):
    """git -C <the checkout> rev-parse HEAD, then status --porcelain: changes not committed
    are said (a campaign run from edited code is not the commit it names)."""
    asked = []

    def git(args, **kwargs):
        asked.append((args, kwargs))
        out = "0123abcd\n" if args[3] == "rev-parse" else status
        return subprocess.CompletedProcess(args, 0, stdout=out, stderr="")
    monkeypatch.setattr(store.subprocess, "run", git)
    prov = store.provenance(_campaign(tmp_path), {}, [])
    monkeypatch.undo()
    assert [a for a, _ in asked] == [["git", "-C", str(ROOT), "rev-parse", "HEAD"],
                                     ["git", "-C", str(ROOT), "status", "--porcelain"]]
    assert all(k == {"capture_output": True, "text": True, "timeout": 10} for _, k in asked)
    assert (prov["software"]["commit"], prov["software"]["uncommitted_changes"]) == ("0123abcd", dirty)
    assert type(prov["grid_points"]) is int  # a count, not 2.0


def test_provenance_without_git_or_a_package_says_none(tmp_path, monkeypatch):
    """Not in a git checkout (git missing, or failing), a package not installed: None."""
    def no_git(*args, **kwargs):
        raise FileNotFoundError(2, "No such file or directory: 'git'")
    real = store.im.version

    def version(pkg):
        if pkg == "pythonfmu":
            raise store.im.PackageNotFoundError(pkg)
        return real(pkg)
    monkeypatch.setattr(store.subprocess, "run", no_git)
    monkeypatch.setattr(store.im, "version", version)
    prov = store.provenance(_campaign(tmp_path), {}, [])
    soft = prov["software"]
    assert (soft["commit"], soft["uncommitted_changes"], soft["pythonfmu"]) == (None, None, None)
    assert soft["fmpy"] == fmpy.__version__ and prov["command"] == ""


def _resumable(tmp_path, old):
    (tmp_path / "campaign.resolved.yaml").write_text(yaml.safe_dump(old))
    return {"plan_sha256": "ab" * 32, "files": {"plant.fmu": "cd" * 32, "new.fmu": "ef" * 32}}


def test_resume_goes_on_when_the_plan_and_the_fmus_are_the_same(tmp_path):
    """An FMU the old campaign did not name (the file's first use) does not stop it."""
    prov = _resumable(tmp_path, {"plan_sha256": "ab" * 32, "files": {"plant.fmu": "cd" * 32}})
    store.check_resumable(tmp_path, prov)


def test_resume_without_a_campaign_is_refused(tmp_path):
    with pytest.raises(StoreError) as e:
        store.check_resumable(tmp_path, {"plan_sha256": "x", "files": {}})
    assert str(e.value) == f"{tmp_path}: no campaign.resolved.yaml, so nothing to resume; run without --resume"


def test_resume_of_another_plan_is_refused_with_both_hashes(tmp_path):
    prov = _resumable(tmp_path, {"plan_sha256": "12" * 32, "files": {}})
    with pytest.raises(StoreError) as e:
        store.check_resumable(tmp_path, prov)
    assert str(e.value) == (f"{tmp_path / 'campaign.resolved.yaml'}: its runs are not this campaign's (plan_sha256 "
                            f"{'12' * 6} against {'ab' * 6}: the campaign file, its base or the seed changed); "
                            "start anew in another --out")


def test_resume_after_an_fmu_changed_is_refused_with_both_hashes(tmp_path):
    prov = _resumable(tmp_path, {"plan_sha256": "ab" * 32, "files": {"plant.fmu": "99" * 32}})
    with pytest.raises(StoreError) as e:
        store.check_resumable(tmp_path, prov)
    assert str(e.value) == (f"{tmp_path / 'campaign.resolved.yaml'}: plant.fmu changed since the campaign started "
                            f"(sha256 {'cd' * 6}, was {'99' * 6}); results would mix two versions of it: start anew "
                            "in another --out")
