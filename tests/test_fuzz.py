"""Property-based fuzzing of every file a user hands the master (issue 12): valid scenario,
suite, map and SSP files, mutated (keys removed, renamed, retyped, values replaced by
extremes, truncated, random bytes, aliases, deep nesting). Every case must end with exit 0
(the mutation was harmless), 2 (bad input) or 1 (good input on which an FMU failed), one
line on stderr, no traceback, nothing outside the run folder, within a time bound.

The CI profile is derandomized (fixed seed) with a fixed number of examples per kind;
TDC_FUZZ=long runs 20 times as many. docs/reliability.md reports the counts.
"""
import os
import signal
from contextlib import contextmanager
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from study import cli

ROOT = Path(__file__).resolve().parent.parent
BASE = ROOT / "scenarios" / "paper" / "_base.yaml"
EXAMPLES = 40 * (20 if os.environ.get("TDC_FUZZ") == "long" else 1)
FUZZ = settings(max_examples=EXAMPLES, derandomize=True, deadline=None, database=None,
                suppress_health_check=list(HealthCheck))
SECONDS = 60  # per case, far more than any needs: a hang shows as a failure, not a stuck CI

EXTREMES = [None, True, False, 0, -1, 1e308, -1e308, float("nan"), float("inf"), 10 ** 40, "", "x" * 10_000,
            "../../../etc/passwd", "/dev/zero", [], {}, [[[[1]]]], {"a": {"b": {"c": None}}}, "1e-3", 0.1]


@contextmanager
def deadline(seconds):
    def fail(*_):
        raise TimeoutError(f"a fuzz case took more than {seconds} s")
    old = signal.signal(signal.SIGALRM, fail)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def paths(tree, prefix=()):
    """Every (path, value) of a YAML tree."""
    yield prefix, tree
    items = tree.items() if isinstance(tree, dict) else enumerate(tree) if isinstance(tree, list) else ()
    for k, v in items:
        yield from paths(v, prefix + (k,))


def mutate(tree, draw):
    """One structural mutation of the tree (a copy): remove, rename, retype or nest."""
    import copy
    tree = copy.deepcopy(tree)
    targets = [p for p, _ in paths(tree) if p]
    path = draw(st.sampled_from(targets))
    parent = tree
    for k in path[:-1]:
        parent = parent[k]
    key = path[-1]
    how = draw(st.sampled_from(["remove", "rename", "retype", "nest"]))
    if how == "remove":
        del parent[key]
    elif how == "rename" and isinstance(parent, dict):
        parent[draw(st.sampled_from(["", "x", "true", "name ", key + "s", "extends", "output"]))] = parent.pop(key)
    elif how == "nest":
        v = parent[key]
        for _ in range(draw(st.integers(1, 80))):
            v = [v]
        parent[key] = v
    else:
        parent[key] = draw(st.sampled_from(EXTREMES))
    return tree


@st.composite
def scenario_texts(draw):
    """A valid short scenario, then one mutation of its tree, its text or both."""
    tree = {"extends": str(BASE), "stop_time": 0.05, "seed": 3,
            "components": {"controller": {"parameters": {"Kp": [2.0] * 6}}, "plant": {"parameters": {"h": 0.01}}},
            "connections": [{"from": "controller.tau", "to": "plant.tau", "factor": 1.0}]}
    kind = draw(st.sampled_from(["tree", "text", "both", "alias"]))
    if kind in ("tree", "both"):
        tree = mutate(tree, draw)
    text = yaml.safe_dump(tree, sort_keys=False, allow_unicode=True)
    if kind in ("text", "both"):
        at = draw(st.integers(0, len(text)))
        junk = draw(st.sampled_from([b"", b"\xff\xfe", b"\x00", b"{[", b": : :", b"\t", b"&a [*a]", b"!!python/object:os.system"]))
        text = text[:at] + junk.decode("latin-1") + (text[at:] if draw(st.booleans()) else "")
    if kind == "alias":
        n = draw(st.integers(1, 12))
        text += "x0: &x0 [1, 2, 3, 4, 5, 6, 7, 8, 9]\n" + "".join(
            f"x{i}: &x{i} [{', '.join(['*x' + str(i - 1)] * 9)}]\n" for i in range(1, n))
    return text


def _tally(kind, outcome):
    """TDC_FUZZ_LOG=FILE: one line per case (kind, outcome), for docs/reliability.md's counts."""
    if os.environ.get("TDC_FUZZ_LOG"):
        with open(os.environ["TDC_FUZZ_LOG"], "a") as f:
            f.write(f"{kind} {outcome}\n")


def one_run(tmp_path, args, capsys):
    """cli.main on ``args`` in tmp_path: (exit code, stderr); asserts the shared properties."""
    before = {p for p in tmp_path.rglob("*")}
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        with deadline(SECONDS):
            code = cli.main([*args, "--quiet", "--plots", "none", "--set", "limits.max_steps=1000"])
    finally:
        os.chdir(cwd)
    err = capsys.readouterr().err.strip()
    assert code in (0, 1, 2), (code, err)
    assert "Traceback" not in err and (code == 0 or (err.startswith("error: ") and err.count("\n") == 0)), err
    new = {p for p in tmp_path.rglob("*")} - before
    outside = [p for p in new if not p.is_relative_to(tmp_path / "out")]
    assert not outside, outside
    _tally(Path(args[0]).suffix.lstrip("."), f"exit{code}")
    return code, err


@FUZZ
@given(text=scenario_texts())
def test_mutated_scenarios(fmus, tmp_path_factory, capsys, text):
    tmp = tmp_path_factory.mktemp("fuzz")
    (tmp / "s.yaml").write_bytes(text.encode("utf-8", errors="surrogateescape") if isinstance(text, str) else text)
    before = set(tmp.iterdir())
    code, err = one_run(tmp, [str(tmp / "s.yaml"), "--out", str(tmp / "out")], capsys)
    assert set(tmp.iterdir()) - before <= {tmp / "out"}


@st.composite
def ssd_edits(draw):
    """One edit of our SSP export's SystemStructure.ssd: an attribute's value replaced, an
    element dropped, the text cut or spiked with bytes."""
    kind = draw(st.sampled_from(["attribute", "element", "cut", "bytes"]))
    value = draw(st.sampled_from(["", "abc", "nan", "-inf", "1e999", "../../x.fmu", "/etc/passwd", "0", "-1",
                                  "resources/missing.fmu", "&amp;", "\u00e9"]))
    index = draw(st.integers(0, 10_000))
    return kind, value, index


def _edit(text, edit):
    import re
    kind, value, index = edit
    if kind == "attribute":
        spots = list(re.finditer(r'="([^"]*)"', text))
        m = spots[index % len(spots)]
        return text[:m.start(1)] + value + text[m.end(1):]
    if kind == "element":
        spots = list(re.finditer(r"<(ssd|ssc|ssv|osp):(\w+)[^>]*/>", text))
        m = spots[index % len(spots)]
        return text[:m.start()] + text[m.end():]
    if kind == "cut":
        return text[:index % len(text)]
    at = index % len(text)
    return text[:at] + "\x00<![CDATA[" + text[at:]


@pytest.fixture(scope="module")
def exported_ssp(fmus, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("ssp")
    (tmp / "s.yaml").write_text(f"extends: {BASE}\nstop_time: 0.05\n")
    assert cli.main(["export-ssp", str(tmp / "s.yaml"), "-o", str(tmp / "a.ssp")]) == 0
    return tmp / "a.ssp"


@FUZZ
@given(edit=ssd_edits())
def test_mutated_ssp_archives(exported_ssp, tmp_path_factory, capsys, edit):
    import zipfile
    tmp = tmp_path_factory.mktemp("fuzz-ssp")
    with zipfile.ZipFile(exported_ssp) as z, zipfile.ZipFile(tmp / "b.ssp", "w") as out:
        for m in z.infolist():
            data = z.read(m)
            out.writestr(m, _edit(data.decode(), edit).encode("utf-8", "surrogateescape")
                         if m.filename == "SystemStructure.ssd" else data)
    from orchestration.fmi import work_folder
    unpacked = set(work_folder().glob("ssp_*"))
    one_run(tmp, [str(tmp / "b.ssp"), "--out", str(tmp / "out")], capsys)
    assert set(work_folder().glob("ssp_*")) == unpacked


MAP = {"ports": {"eta": {"variable": "y", "factor": [1000, 1000, 1000, 1, 1, 1]}, "eta_dot": "yd", "eta_ddot": "ydd",
                 "eta_ref": {"variable": "r", "factor": [1000, 1000, 1000, 1, 1, 1]}, "eta_ref_dot": "rd",
                 "eta_ref_ddot": "rdd", "tau": {"variable": "F", "factor": 1000}},
       "parameters": {"use_estimate": 1, "dt": 0.01}, "inertia_parameter": "mass"}  # test_validation's vendor map
SUITE = {"description": "d", "defaults": {"timeout_s": 30, "reference_cpu_time_s": 1.0},
         "cases": {"a": {"scenario": str(ROOT / "scenarios" / "validation" / "helix_nominal.yaml"),
                         "set": ["stop_time=1.0"], "criteria": {"final_position_error_m": 1.0}}}}


@st.composite
def map_or_suite(draw):
    kind = draw(st.sampled_from(["map", "suite"]))
    tree = mutate(MAP if kind == "map" else SUITE, draw)
    text = yaml.safe_dump(tree, sort_keys=False)
    if draw(st.booleans()):
        text = text[:draw(st.integers(0, len(text)))]
    return kind, text


@FUZZ
@given(case=map_or_suite())
def test_mutated_maps_and_suites(fmus, third_party, tmp_path_factory, capsys, case):
    """The harness reads a map and a suite before any case runs: each mutation is read
    (then the FMU's static checks follow) or refused as bad input, exit 2, one line."""
    from orchestration.errors import BadInput
    from study.validation.ports import controller_spec
    from study.validation.suite import load_suite
    kind, text = case
    tmp = tmp_path_factory.mktemp("fuzz-validate")
    (tmp / "f.yaml").write_text(text)
    with deadline(SECONDS):
        try:
            if kind == "map":
                controller_spec(third_party["VendorController"], tmp / "f.yaml")
            else:
                load_suite(tmp / "f.yaml")
            _tally(kind, "read")
        except BadInput as e:
            assert str(e).count("\n") == 0 and str(e), str(e)
            _tally(kind, "refused")
