"""Hostile but realistic scenario files (issue 12's findings 1-4, 6 and 7): each ends in one
line, exit code 2, no traceback, in bounded time and memory."""
from pathlib import Path

import pytest

from study import cli

ROOT = Path(__file__).resolve().parent.parent
BASE = ROOT / "scenarios" / "paper" / "_base.yaml"

ALIAS_BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{n}: &{n} [{', '.join(['*' + p] * 9)}]\n" for p, n in zip("abcdefgh", "bcdefghi")) + "step: 0.1\n"


def one_line_error(capsys, args, code=2):
    assert cli.main([*args, "--quiet", "--plots", "none"]) == code
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "Traceback" not in err and err.startswith("error: "), err
    return err


@pytest.mark.parametrize("text, words", [
    (ALIAS_BOMB, "more than 100000 values once YAML aliases are expanded"),
    ("a: " + "[" * 200 + "]" * 200 + "\n", "nested too deeply"),
    ("extends: BASE\nseed: " + "9" * 5000 + "\n", "an integer of 5000 digits"),
    ("extends: BASE\nstop_time: .inf\n", "stop_time = inf: expected a finite number"),
    ("extends: BASE\nstop_time: .nan\n", "stop_time = nan: expected a finite number"),
    ("extends: BASE\ntrue: 1\n", "the key 'true' is not text"),
    ("extends: BASE\ncomponents: [a]\n", "components"),
    ("extends: BASE\nconnections:\n  - {from: plant.eta, to: sensors.eta_true, factor: [a, b, c, d, e, f]}\n",
     "factor"),
    ("extends: BASE\nconnections:\n  - a.b -> c.d -> e.f\n", "connections.0"),
    ("extends: /dev/zero\n", "not a regular file"),
])
def test_hostile_scenario_files_are_one_clear_line(fmus, tmp_path, capsys, text, words):
    p = tmp_path / "s.yaml"
    p.write_text(text.replace("BASE", str(BASE)))
    err = one_line_error(capsys, [str(p), "--out", str(tmp_path / "out")])
    assert words in err, err
    assert not (tmp_path / "out").exists()


def test_a_file_that_is_not_utf8_is_one_clear_line(tmp_path, capsys):
    p = tmp_path / "s.yaml"
    p.write_bytes(b"name: caf\xe9\nstep: 0.1\n")
    assert "not UTF-8 text (byte 9 is 0xe9)" in one_line_error(capsys, [str(p)])


def test_extends_reads_each_file_once(fmus, tmp_path):
    """25 files each extending the next twice: 2^25 reads if each were read every time."""
    for i in range(25):
        (tmp_path / f"f{i}.yaml").write_text(f"extends: [f{i + 1}.yaml, f{i + 1}.yaml]\n")
    (tmp_path / "f25.yaml").write_text(f"extends: {BASE}\nstop_time: 0.1\n")
    from orchestration.scenario import load
    assert load(tmp_path / "f0.yaml").data["stop_time"] == 0.1


def test_yaml_1_2_floats_are_numbers(fmus, tmp_path):
    from orchestration.scenario import load
    p = tmp_path / "s.yaml"
    p.write_text(f"extends: {BASE}\nstop_time: 1e-1\nstep: 1e-2\n")
    data = load(p, ["components.plant.parameters.h=1e-2"]).data
    assert data["stop_time"] == 0.1 and data["step"] == 0.01


@pytest.mark.parametrize("name", ["../..", "a/b", ".."])
def test_a_scenario_name_cannot_point_the_run_folder_elsewhere(fmus, tmp_path, capsys, monkeypatch, name):
    monkeypatch.chdir(tmp_path)
    p = tmp_path / "s.yaml"
    p.write_text(f"extends: {BASE}\nname: '{name}'\nstop_time: 0.1\n")
    assert "name" in one_line_error(capsys, [str(p)])
    assert sorted(x.name for x in tmp_path.iterdir()) == ["s.yaml"]


def test_an_absurd_run_is_refused_before_it_starts_with_its_figures(fmus, tmp_path, capsys):
    p = tmp_path / "s.yaml"
    p.write_text(f"extends: {BASE}\n")
    err = one_line_error(capsys, [str(p), "--set", "step=1.0e-10", "--out", str(tmp_path / "out")])
    assert "320000000000 macro steps, more than limits.max_steps = 10000000" in err
    err = one_line_error(capsys, [str(p), "--set", "step=1.0e-5", "--set", "limits.max_steps=100000000",
                                  "--out", str(tmp_path / "out")])
    assert "recorded values" in err and "GiB" in err and "max_recorded_values" in err


def _ssp(tmp_path, fmus, edit):
    """Our SSP export of a short paper scenario, its SystemStructure.ssd passed through ``edit``."""
    import zipfile
    p = tmp_path / "s.yaml"
    p.write_text(f"extends: {BASE}\nstop_time: 0.1\n")
    assert cli.main(["export-ssp", str(p), "-o", str(tmp_path / "a.ssp")]) == 0
    with zipfile.ZipFile(tmp_path / "a.ssp") as z, zipfile.ZipFile(tmp_path / "b.ssp", "w") as out:
        for m in z.infolist():
            data = z.read(m)
            out.writestr(m, edit(data.decode()) if m.filename == "SystemStructure.ssd" else data)
    return tmp_path / "b.ssp"


@pytest.mark.parametrize("edit, words", [
    (lambda t: t.replace('stopTime="0.1"', 'stopTime="abc"'), "DefaultExperiment stopTime = 'abc': expected a number"),
    (lambda t: t.replace('source="resources/', 'source="/etc/'), "points outside the archive"),
    (lambda t: t.replace('source="resources/', 'source="../../'), "points outside the archive"),
])
def test_a_hostile_ssp_is_one_clear_line_and_leaves_nothing_behind(fmus, tmp_path, capsys, edit, words):
    import glob
    import tempfile
    before = set(glob.glob(f"{tempfile.gettempdir()}/tdc-cosim-*/ssp_*"))
    ssp = _ssp(tmp_path, fmus, edit)
    capsys.readouterr()
    assert words in one_line_error(capsys, [str(ssp), "--out", str(tmp_path / "out")])
    assert set(glob.glob(f"{tempfile.gettempdir()}/tdc-cosim-*/ssp_*")) == before  # the unpacked archive is removed


def test_an_ssp_that_unpacks_too_large_is_refused(fmus, tmp_path, capsys, monkeypatch):
    ssp = _ssp(tmp_path, fmus, lambda t: t)
    monkeypatch.setenv("TDC_COSIM_MAX_UNPACKED_BYTES", "10000")
    capsys.readouterr()
    assert "unpacks to" in one_line_error(capsys, [str(ssp), "--out", str(tmp_path / "out")])


def test_unpacked_fmus_of_a_killed_process_are_removed_by_the_next(fmus, tmp_path):
    """A run killed by SIGKILL cannot clean up: its folder <tmp>/tdc-cosim-<namespace>-<pid> stays
    until a later process, finding that pid gone, removes it."""
    import os
    import signal
    import subprocess
    import sys
    import tempfile
    code = ("import sys, time; from orchestration import fmi; s = fmi.load(sys.argv[1], 'p'); "
            "print(s._dir, flush=True); time.sleep(60)")
    child = subprocess.Popen([sys.executable, "-c", code, str(fmus["HelixTrajectory"])], stdout=subprocess.PIPE,
                             text=True, cwd=ROOT)
    folder = Path(child.stdout.readline().strip())
    assert folder.is_dir() and folder.parent.name == f"tdc-cosim-{os.stat('/proc/self/ns/pid').st_ino}-{child.pid}"
    os.kill(child.pid, signal.SIGKILL)
    child.wait()
    assert folder.is_dir()  # left behind
    out = subprocess.run([sys.executable, "-c", "from orchestration import fmi; print(fmi.work_folder())"],
                         capture_output=True, text=True, cwd=ROOT, check=True)
    assert not folder.parent.exists() and Path(out.stdout.strip()).parent == Path(tempfile.gettempdir())


@pytest.mark.parametrize("named, signame, code", [(True, "SIGINT", 130), (False, "SIGINT", 130), (True, "SIGTERM", 143)])
def test_a_signal_stops_the_run_cleanly(fmus, tmp_path, named, signame, code):
    """Ctrl-C or SIGTERM mid-run: the run ends at the end of the macro step with exit 130 or
    143, not as an FMU error; the partial result, marked interrupted, is written only into
    a folder named with --out; a complete earlier result in the default folder stays."""
    import json
    import signal
    import subprocess
    import sys
    import time
    (tmp_path / "results" / "helix_lambda0.01").mkdir(parents=True)
    earlier = tmp_path / "results" / "helix_lambda0.01" / "metrics.json"
    earlier.write_text('{"complete": true}\n')
    args = [sys.executable, str(ROOT / "orchestrate.py"), str(ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml"),
            "--quiet", "--plots", "none", "--set", "stop_time=600"] + (["--out", str(tmp_path / "out")] if named else [])
    child = subprocess.Popen(args, cwd=tmp_path, stderr=subprocess.PIPE, text=True)
    time.sleep(3.0)
    child.send_signal(getattr(signal, signame))
    _, err = child.communicate(timeout=60)
    assert child.returncode == code, err
    assert "interrupted by " + signame in err and "Traceback" not in err and "fatal" not in err, err
    assert earlier.read_text() == '{"complete": true}\n'
    if named:
        m = json.loads((tmp_path / "out" / "metrics.json").read_text())
        assert "interrupted by " + signame in m["interrupted"] and "error" not in m
        rows = (tmp_path / "out" / "results.csv").read_text().count("\n") - 1
        assert 2 <= rows < 60001
    else:
        assert not (tmp_path / "out").exists()


def test_a_second_run_into_a_folder_in_use_is_refused(fmus, tmp_path):
    """Two runs into one --out at once: the second is refused with a message (exit 2)
    while the first writes its complete result."""
    import subprocess
    import sys
    import time
    scenario = str(ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml")
    args = [sys.executable, str(ROOT / "orchestrate.py"), scenario, "--quiet", "--plots", "none", "--out",
            str(tmp_path / "out")]
    first = subprocess.Popen(args + ["--set", "stop_time=200"], stderr=subprocess.PIPE, text=True)
    time.sleep(2.5)
    second = subprocess.run(args + ["--set", "stop_time=1"], capture_output=True, text=True, timeout=60)
    _, err = first.communicate(timeout=120)
    assert first.returncode == 0, err
    assert second.returncode == 2 and "another run is writing into this folder" in second.stderr, second.stderr
    assert (tmp_path / "out" / "results.csv").read_text().count("\n") == 20002  # the first run's, whole


def test_two_scenarios_named_alike_in_a_campaign_get_their_own_folders(fmus, tmp_path):
    from orchestration.campaign import run_many
    for d in ("a", "b"):
        (tmp_path / d).mkdir()
        (tmp_path / d / "same.yaml").write_text(f"extends: {BASE}\nstop_time: 0.{2 if d == 'a' else 3}\n")
    results = run_many([tmp_path / "a" / "same.yaml", tmp_path / "b" / "same.yaml"], tmp_path / "out", jobs=2,
                       quiet=True)
    assert [Path(r.out_dir).name for r in results] == ["same", "same-2"] and not any(r.error for r in results)
    rows = [(Path(r.out_dir) / "results.csv").read_text().count("\n") for r in results]
    assert rows == [22, 32]


def test_ctrl_c_on_a_campaign_keeps_what_finished_and_marks_the_rest(fmus, tmp_path):
    """SIGINT to the campaign's process group, as a terminal sends it: the workers end their
    runs, the summary is written with every finished run and the rest marked, exit 130."""
    import csv
    import signal
    import subprocess
    import sys
    import time
    out = tmp_path / "c"
    import confined
    child = confined.popen([sys.executable, str(ROOT / "orchestrate.py"), "campaign",
                            str(ROOT / "scenarios" / "robustness"), "--out", str(out), "--jobs", "2", "--quiet"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and len(list(out.glob("*/metrics.json"))) < 3:
        time.sleep(0.2)
    confined.signal_group(child, signal.SIGINT)
    _, err = child.communicate(timeout=120)
    assert child.returncode == 130, err
    assert "Traceback" not in err, err
    rows = list(csv.DictReader(open(out / "campaign.csv")))
    assert len(rows) == 24
    finished = [r for r in rows if not r["error"]]
    rest = [r for r in rows if r["error"]]
    assert len(finished) >= 2 and rest, rows
    assert all(r["error"].startswith(("not run", "interrupted")) for r in rest), rest
    assert all(r["position_error_max_m"] for r in finished)


def test_a_full_disk_is_one_line_and_leaves_the_earlier_result(fmus, tmp_path, capsys, monkeypatch):
    """The disk fills up while metrics.json is written: exit 1, one line, no partial file,
    and the complete earlier result (results.csv and metrics.json) as it was."""
    import errno

    from orchestration import runfolder
    out = tmp_path / "out"
    out.mkdir()
    (out / "results.csv").write_text("the earlier run\n")
    (out / "metrics.json").write_text("{}\n")
    real = runfolder._Staged.text

    def full(self, name, text):
        if name == "metrics.json":
            raise OSError(errno.ENOSPC, "No space left on device")
        real(self, name, text)

    monkeypatch.setattr(runfolder._Staged, "text", full)
    p = tmp_path / "s.yaml"
    p.write_text(f"extends: {BASE}\nstop_time: 0.2\n")
    err = one_line_error(capsys, [str(p), "--out", str(out)], code=1)
    assert "No space left on device" in err and "as it was" in err
    assert sorted(f.name for f in out.iterdir()) == ["metrics.json", "results.csv"]
    assert (out / "results.csv").read_text() == "the earlier run\n" and (out / "metrics.json").read_text() == "{}\n"


def _hostile_fmu(tmp_path, good, name, data=b"x", mode=None):
    """A copy of the FMU ``good`` with one more member ``name`` (a symbolic link when
    ``mode`` says so), as a hostile or broken exporter would write it."""
    import zipfile
    out = tmp_path / "Hostile.fmu"
    with zipfile.ZipFile(good) as src, zipfile.ZipFile(out, "w") as dst:
        for info in src.infolist():
            dst.writestr(info, src.read(info))
        info = zipfile.ZipInfo(name)
        if mode is not None:
            info.external_attr = mode << 16
        dst.writestr(info, data)
    return out


@pytest.mark.parametrize("member, mode, words", [
    ("/tmp/owned.txt", None, "member '/tmp/owned.txt' is an absolute path"),
    ("resources/../../owned.txt", None, "climbing out of the archive"),
    ("resources/etc", 0o120777, "member 'resources/etc' is a symbolic link"),
    ("C:/x.txt", None, "drive letter"),
])
def test_an_fmu_with_a_hostile_member_is_one_clear_line(fmus, tmp_path, capsys, member, mode, words):
    bad = _hostile_fmu(tmp_path, fmus["TDCController"], member, b"/etc", mode)
    (tmp_path / "s.yaml").write_text(f"extends: {BASE}\ncomponents:\n  controller: {{fmu: {bad}}}\n")
    err = one_line_error(capsys, [str(tmp_path / "s.yaml"), "--out", str(tmp_path / "out")])
    assert words in err and "Hostile.fmu" in err and "components.controller.fmu" in err, err
    assert not Path("/tmp/owned.txt").exists()


def test_an_fmu_that_unpacks_too_large_is_refused_before_and_while_unpacking(fmus, tmp_path, monkeypatch):
    """Declared sizes are checked before anything is written; a member whose header lies
    about its size is stopped by the byte budget while unpacking."""
    import zipfile

    from orchestration import archive
    from orchestration.errors import BadInput
    bomb = _hostile_fmu(tmp_path, fmus["TDCController"], "resources/zeros.bin", bytes(3 << 20))
    monkeypatch.setenv("TDC_COSIM_MAX_UNPACKED_BYTES", str(2 << 20))
    with pytest.raises(BadInput, match=r"Hostile.fmu: unpacks to \d+ bytes; an FMU may unpack to at most 2097152"):
        archive.check(bomb, "FMU")
    # the same bytes under a header that claims 10 bytes: only the running count can tell
    liar = tmp_path / "Liar.fmu"
    with zipfile.ZipFile(liar, "w", zipfile.ZIP_STORED) as z:
        z.writestr("big.bin", bytes(3 << 20))
    raw = bytearray(liar.read_bytes())
    size = (3 << 20).to_bytes(4, "little")
    for at in (i for i in range(len(raw) - 3) if raw[i:i + 4] == size):  # local and central headers
        raw[at:at + 4] = (10).to_bytes(4, "little")
    liar.write_bytes(bytes(raw))
    monkeypatch.setenv("TDC_COSIM_MAX_UNPACKED_BYTES", str(1 << 20))
    with pytest.raises(BadInput, match="damaged|more bytes than its headers say"):
        archive.unpack(liar, tmp_path / "into", "FMU")
    monkeypatch.setenv("TDC_COSIM_MAX_MEMBERS", "3")
    with pytest.raises(BadInput, match="files; an FMU may hold at most 3"):
        archive.check(bomb, "FMU")


def test_a_complete_run_exits_0_after_its_fmus_are_unloaded(fmus, tmp_path):
    """pythonfmu's binaries read freed memory in their exit handler (glibc then aborts:
    'corrupted double-linked list', exit 134, seen on every 2 s helix run): the master
    leaves without the C libraries' exit handlers, after its own."""
    import subprocess
    import sys
    for _ in range(3):
        done = subprocess.run([sys.executable, str(ROOT / "orchestrate.py"), str(ROOT / "scenarios" / "paper" /
                               "helix_lambda0.01.yaml"), "--quiet", "--plots", "none", "--set", "stop_time=2",
                               "--out", str(tmp_path / "out")], capture_output=True, text=True, timeout=120)
        assert done.returncode == 0 and not done.stderr, done.stderr
    assert (tmp_path / "out" / "results.csv").read_text().count("\n") == 202  # header and t = 0 .. 2 s


def test_an_ssp_names_outside_files_only_when_the_user_allows_it(fmus, tmp_path, capsys):
    """source="/abs/X.fmu" runs an FMU from outside the archive: refused, unless the user
    says --ssp-outside-sources; then it runs that very file."""
    build = fmus["TDCController"].parent
    ssp = _ssp(tmp_path, fmus, lambda t: t.replace('source="resources/', f'source="{build}/'))
    capsys.readouterr()
    assert "(--ssp-outside-sources allows it)" in one_line_error(capsys, [str(ssp), "--out", str(tmp_path / "a")])
    assert cli.main([str(ssp), "--ssp-outside-sources", "--out", str(tmp_path / "b"), "--quiet", "--plots", "none"]) == 0
    resolved = (tmp_path / "b" / "scenario.resolved.yaml").read_text()
    assert f"{build}/TDCController.fmu" in resolved


# -- issue 26, section 6: names, non-regular files, loops, duplicates, NaN inputs ---------------------

@pytest.mark.parametrize("name", ["ctrl%s", "ctrlé", "a/b", "ctrl'", "1st", "a.b"])
def test_a_component_name_that_is_not_an_identifier_is_one_line(fmus, tmp_path, capsys, name):
    """6.7: a non-ASCII character, '%' or "'" in a component name made pythonfmu segfault
    (it went into a temporary folder's name); '/' was a traceback. Now one line."""
    import json
    s = tmp_path / "s.yaml"
    s.write_text(f"extends: {BASE}\nname: n\nstop_time: 0.1\ncomponents:\n  {json.dumps(name)}:\n"
                 f"    fmu: {ROOT}/build/fmus/PDController.fmu\n")
    err = one_line_error(capsys, [str(s)])
    assert "a component name is ASCII letters, digits and '_'" in err


def _fifo(path):
    import os
    os.mkfifo(path)
    return path


@pytest.mark.parametrize("kind", ["fifo", "zero", "urandom"])
@pytest.mark.parametrize("where", ["fmu", "input_file", "ssp"])
def test_a_named_file_that_is_not_regular_is_one_line_in_bounded_time(fmus, tmp_path, kind, where):
    """6.8: an FMU, an SSP or an input_file that is a FIFO, or a link to /dev/zero or
    /dev/urandom, hung the reader or grew its memory. Now each is refused in one line,
    at once (in a subprocess, so that a hang would fail this test by its timeout)."""
    import subprocess
    import sys
    target = tmp_path / f"target.{'ssp' if where == 'ssp' else 'fmu' if where == 'fmu' else 'csv'}"
    if kind == "fifo":
        _fifo(target)
    else:
        target.symlink_to(f"/dev/{kind}")
    if where == "ssp":
        args = [str(target)]
    else:
        s = tmp_path / "s.yaml"
        comp = f"    fmu: {target}\n" if where == "fmu" else f"    input_file: {target}\n"
        s.write_text(f"extends: {BASE}\nname: n\nstop_time: 0.1\ncomponents:\n  plant:\n{comp}")
        args = [str(s)]
    done = subprocess.run([sys.executable, str(ROOT / "orchestrate.py"), *args, "--quiet", "--out", str(tmp_path / "o")],
                          capture_output=True, text=True, timeout=60)
    err = done.stderr.strip()
    assert done.returncode == 2 and err.count("\n") == 0 and "not a regular file" in err, err


def test_an_extends_loop_of_links_is_one_line(fmus, tmp_path, capsys):
    (tmp_path / "a.yaml").symlink_to(tmp_path / "b.yaml")
    (tmp_path / "b.yaml").symlink_to(tmp_path / "a.yaml")
    s = tmp_path / "s.yaml"
    s.write_text(f"extends: {tmp_path / 'a.yaml'}\n")
    assert "a loop of symbolic links?" in one_line_error(capsys, [str(s)])


def test_a_key_given_twice_is_one_line_naming_both_lines(fmus, tmp_path, capsys):
    """6.10: YAML keeps the last of two equal keys, silently: a typo'd copy won."""
    s = tmp_path / "s.yaml"
    s.write_text(f"extends: {BASE}\nstop_time: 1.0\nstep: 0.01\nstop_time: 2.0\n")
    assert f"{s}:4: the key 'stop_time' is given twice (first at line 2)" in one_line_error(capsys, [str(s)])


@pytest.mark.parametrize("csv_text, words", [
    ("time,tau[1]\n0,1\n0.5,nan\n1,2\n", "row 3, column 'tau[1]': nan: expected a finite number"),
    ("time,tau[1]\n0,1\nnan,2\n", "row 3, column 'time': nan: expected a finite number"),
])
def test_a_nan_in_an_input_file_is_the_files_error_not_the_fmus(fmus, tmp_path, capsys, csv_text, words):
    """6.10: a NaN in an input_file reached the FMU (and poisoned the step before it, by the
    interpolation), and the run's failure was blamed on the FMU; a NaN time was accepted."""
    (tmp_path / "in.csv").write_text(csv_text)
    s = tmp_path / "s.yaml"
    s.write_text(f"extends: {BASE}\nname: n\nstop_time: 1.0\nconnections: []\n"
                 f"components:\n  plant:\n    input_file: in.csv\n")
    assert words in one_line_error(capsys, [str(s)])


SCHEMAS = {  # each configuration format's schema, and the shipped files of that format
    "orchestration/scenario_schema.json": [],  # scenarios are merged over extends first: test_master checks them
    "orchestration/campaign/campaign_schema.json": ["scenarios/campaigns/*.yaml"],
    "study/validation/suite_schema.json": ["scenarios/validation/suite.yaml"],
    "study/validation/map_schema.json": ["docs/validation.md#The map file"],  # no map ships: the doc's
    "fmus/vehicle_schema.json": ["vehicles/*.yaml"],
    "study/report_schema.json": ["scenarios/*/_report.yaml"],
}


@pytest.mark.parametrize("schema", SCHEMAS)
def test_every_format_has_a_valid_schema_that_its_shipped_files_pass(tmp_path, schema):
    """One reader and one checker for every configuration format (orchestration/yamlio.py):
    each schema is a valid JSON Schema (draft 2020-12, jsonschema's own meta-schema check),
    and every shipped file of the format passes it."""
    import json

    import jsonschema

    from orchestration.yamlio import load_checked
    s = json.loads((ROOT / schema).read_text())
    jsonschema.Draft202012Validator.check_schema(s)
    files = []
    for pattern in SCHEMAS[schema]:
        page, _, heading = pattern.partition("#")
        if heading:  # the first YAML block under a heading of a page
            text = (ROOT / page).read_text().split(f"## {heading}\n", 1)[1]
            files.append(tmp_path / "from-the-doc.yaml")
            files[-1].write_text(text.split("```yaml\n", 1)[1].split("```", 1)[0])
        else:
            files += sorted(ROOT.glob(pattern))
    assert files or not SCHEMAS[schema], f"no shipped files for {schema}"
    for f in files:
        load_checked(f, s, "file", text_keys=not f.name == "_report.yaml")


@pytest.mark.parametrize("folder, edit, words", [
    ("paper", lambda s: s["claims"]["noise"].pop("small"), "claims.noise: 'small' is a required property"),
    ("paper", lambda s: s.update(figurs={}), "unknown key 'figurs' (did you mean 'figures'?)"),
    ("robustness", lambda s: s["claims"]["spread"].update(within=0), "claims.spread.within: expected a positive number"),
    ("robustness", lambda s: s.update(plants="x"), "plants: expected a list of {label, short, added_mass_scale}"),
])
def test_a_bad_report_file_is_one_line_naming_the_key(tmp_path, folder, edit, words):
    import yaml

    from orchestration.errors import BadInput
    from study.report import read_spec
    spec = yaml.safe_load((ROOT / "scenarios" / folder / "_report.yaml").read_text())
    edit(spec)
    (tmp_path / "_report.yaml").write_text(yaml.safe_dump(spec))
    with pytest.raises(BadInput) as e:
        read_spec(tmp_path)
    assert words in str(e.value) and str(tmp_path / "_report.yaml") in str(e.value) and "\n" not in str(e.value)
