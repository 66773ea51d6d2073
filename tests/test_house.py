"""The layout's promises: the generic master loads nothing of the study, lambda is stated
once, a run's folder is written whole and read back as written, and an observer plugs in
through step_complete alone."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from orchestration.resolve import resolve
from orchestration.run import build_execution, run
from orchestration.runfolder import RunFolder
from orchestration.scenario import load
from study import cli

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "scenarios" / "paper"


def test_the_generic_master_imports_nothing_of_the_study_or_the_maths():
    code = ("import sys, orchestration, orchestration.cli, orchestration.run, orchestration.ssp, "
            "orchestration.campaign, orchestration.runfolder, orchestration.plots, orchestration.libcosim, "
            "orchestration.describe; print([m for m in sys.modules if m.split('.')[0] in ('study', 'fmus')])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True)
    assert out.stdout.strip() == "[]"


def test_the_step_sets_the_sample_period(fmus):
    """lambda once: --set step=0.1 on the lambda = 0.01 s scenario reaches the controller."""
    r = resolve(load(PAPER / "helix_lambda0.01.yaml", ["step=0.1", "stop_time=1.0"]))
    assert r.components["controller"].values["sample_period"] == 0.1 and "sample_period" not in r.components["plant"].values
    r = resolve(load(PAPER / "helix_lambda0.01.yaml", ["stop_time=1.0", "reference.step_multiple=10"]))
    assert r.components["reference"].values.get("sample_period") is None  # the helix has no period parameter
    assert r.components["controller"].values["sample_period"] == 0.01


def test_a_step_change_runs_as_the_larger_lambda(fmus, tmp_path):
    """The lambda = 0.01 s scenario with --set step=0.1 is the lambda = 0.1 s scenario, bit for bit."""
    a = run(resolve(load(PAPER / "helix_lambda0.01.yaml", ["step=0.1", "stop_time=2.0"])), tmp_path / "a", plots="none")
    b = run(resolve(load(PAPER / "helix_lambda0.1.yaml", ["stop_time=2.0"])), tmp_path / "b", plots="none")
    assert a.error is None and b.error is None
    assert (tmp_path / "a" / "results.csv").read_bytes() == (tmp_path / "b" / "results.csv").read_bytes()


def test_no_period_parameter_leaves_the_fmu_default(fmus, tmp_path, capsys):
    """sample_period_parameter: false, so the controller keeps its 0.01 s and refuses doStep(0.1)."""
    p = tmp_path / "s.yaml"
    p.write_text(f"extends: {PAPER / 'helix_lambda0.1.yaml'}\nstop_time: 1.0\n"
                 "components:\n  controller:\n    sample_period_parameter: false\n")
    assert cli.main([str(p), "--quiet", "--out", str(tmp_path / "out")]) == 1
    assert "sample_period = 0.01 s" in capsys.readouterr().err


def test_the_run_folder_reads_back_what_the_run_recorded(fmus, tmp_path):
    resolved = resolve(load(PAPER / "helix_lambda0.1_current_noise.yaml", ["stop_time=3.0"]))
    result = run(resolved, tmp_path, plots="none")
    data = RunFolder(tmp_path).read()
    t, values = result.series.recorded()
    assert np.array_equal(data.time, t) and data.time[-1] == 3.0
    for i, name in enumerate(result.series.names):
        assert np.array_equal(data.columns[name], values[:, i]), name
    assert data.signal("plant.eta").shape == (31, 6)
    assert np.array_equal(data.metric_signal("actual"), data.signal("plant.eta"))
    assert data.metrics["tracking"] == result.metrics["tracking"]
    assert data.scenario["step"] == 0.1 and data.scenario["provenance"]["seed"] == 1
    assert sorted(f.name for f in tmp_path.iterdir()) == ["metrics.json", "results.csv", "scenario.resolved.yaml"]


class LastValue:
    """An observer written against the two-call interface only."""

    def __init__(self, signal):
        self.component, self.variable = signal
        self.calls = []

    def started(self, execution):
        c = execution.components[self.component]
        self.row, self.index = (lambda: c.row), c.outputs.row_index[self.variable]

    def step_complete(self, k, t):
        self.calls.append((k, t, float(self.row()[self.index])))


def test_an_observer_plugs_in_through_step_complete(fmus):
    resolved = resolve(load(PAPER / "helix_lambda0.1.yaml", ["stop_time=1.0"]))
    ex = build_execution(resolved)
    obs = LastValue(("plant", "eta[1]"))
    ex.add_observer(obs)
    try:
        ex.initialize()
        ex.run()
    finally:
        ex.close()
    ks, ts, xs = zip(*obs.calls)
    assert list(ks) == list(range(11)) and ts == pytest.approx([0.1 * k for k in range(11)])
    assert xs[0] == 10.0  # eta0: the plant's state at t_0, recorded before its first step


# -- the house's rules, read from the source (docs/architecture.md) --------------------------

def _imports(path):
    """Every module a file imports, at its top or inside a function, absolute names."""
    import ast
    tree = ast.parse(path.read_text())
    package = ".".join(path.relative_to(ROOT).with_suffix("").parts[:-1])
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - node.level + 1]
                out.append(".".join(base + ([node.module] if node.module else [])))
            else:
                out.append(node.module)
    return out


def _python_files(folder):
    return sorted((ROOT / folder).rglob("*.py"))


def test_no_module_of_the_master_imports_the_study_or_the_fmus_not_even_lazily():
    offenders = [(str(f.relative_to(ROOT)), m) for f in _python_files("orchestration") for m in _imports(f)
                 if m.split(".")[0] in ("study", "fmus")]
    assert offenders == []


def test_the_fmus_import_nothing_of_the_master_but_its_leaf():
    leaf = {"orchestration.errors", "orchestration.yamlio"}
    offenders = [(str(f.relative_to(ROOT)), m) for f in _python_files("fmus") for m in _imports(f)
                 if m.split(".")[0] in ("orchestration", "study") and m not in leaf]
    assert offenders == []


def test_no_process_pool_outside_the_run_engine():
    engine = ROOT / "orchestration" / "campaign" / "pool.py"
    users = [str(f.relative_to(ROOT)) for folder in ("orchestration", "study", "fmus", "benchmarks")
             for f in _python_files(folder) if "ProcessPoolExecutor" in f.read_text() and f != engine]
    assert users == []


def _layout():
    """{first cell: description} of the README's layout table."""
    import re
    text = (ROOT / "README.md").read_text().split("## Layout", 1)[1]
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("| `") and len(cells) >= 2:
            rows[cells[0]] = "|".join(cells[1:])
    names = {first: re.findall(r"`([^`]+)`", first) for first in rows}
    return rows, names


def test_the_readme_layout_names_every_folder_and_module_of_the_tree():
    """Every path the table names exists; every package module, native C file, test FMU,
    doc page and top-level folder is named in its folder's row."""
    import subprocess
    rows, names = _layout()
    for first, paths in names.items():
        for p in paths:
            assert (ROOT / p).exists(), f"README layout: {p} does not exist"

    def row_of(folder):
        for first, paths in names.items():
            if any(p.rstrip("/") == folder for p in paths):
                return rows[first]
        raise AssertionError(f"README layout: no row for {folder}/")
    missing = []
    for folder in ("orchestration", "study", "fmus/common"):
        row = row_of(folder)
        for f in _python_files(folder):
            if f.name != "__init__.py" and f"`{f.stem}`" not in row and f"`{f.name}`" not in row:
                missing.append(str(f.relative_to(ROOT)))
    for folder, pattern in (("fmus/native", "*.[ch]"), ("tests/fmus", "*.c"), ("tests/third_party", "*.py"),
                            ("tests/c_host", "*.c"), ("docs", "*.md")):
        row = row_of(folder)
        for f in sorted((ROOT / folder).glob(pattern)):
            if f"`{f.stem}`" not in row and f"`{f.name}`" not in row:
                missing.append(str(f.relative_to(ROOT)))
    tracked = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    tops = sorted({t.split("/")[0] for t in tracked if "/" in t and not t.startswith(".")})
    named = " ".join(p for paths in names.values() for p in paths)
    missing += [f"{top}/" for top in tops if f"{top}/" not in named and not any(p.startswith(top) for p in named.split())]
    assert missing == [], f"README layout does not name: {missing}"
