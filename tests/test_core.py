"""The compiled step core (orchestration/core): the same bits as the Python step loop, which
is the reference: every paper scenario with the native FMUs (FMI 2.0), with their FMI 3.0
variants and with the pythonfmu FMUs; C test FMUs of other tools' kind (FMI 2.0 and 3.0
arrays in one run, linear transformations, a sampled component); an FMU that asks to stop
(FMI 2.0 fmi2Terminated, FMI 3.0 terminateSimulation) and one that fails, each ending the
run as the Python loop does; what the core does not step is said, and --core c refuses
it in one line; no C compiler: the Python path, saying so; the core under ASan and UBSan."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from fmus.native import build as native
from orchestration import core
from orchestration.errors import BadInput
from orchestration.resolve import resolve
from orchestration.run import step_through
from orchestration.scenario import load

ROOT = Path(__file__).resolve().parent.parent
PAPER = sorted(p for p in (ROOT / "scenarios" / "paper").glob("*.yaml") if not p.name.startswith("_"))
NATIVE = ["UnderwaterVehicle", "TDCController", "ComputedTorqueController", "PDController", "HelixTrajectory",
          "StepTrajectory", "NavigationSensors"]


def both(path, overrides=(), swap=None):
    """(python, c): (series, error, stopped, report) of each path."""
    out = []
    for which in ("python", "c"):
        report = {}
        series, error, stopped = step_through(resolve(load(path, list(overrides), swap)), report=report, core=which)
        out.append((series, error, stopped, report))
    return out


def same(python, c):
    (ps, pe, pst, _), (cs, ce, cst, report) = python, c
    assert report["core"] == {"path": "c"}, report
    assert cs.rows == ps.rows and (pe, pst) == (ce, cst)
    assert cs.time[:cs.rows].tobytes() == ps.time[:ps.rows].tobytes()
    assert cs.data[:cs.rows].tobytes() == ps.data[:ps.rows].tobytes()  # every signal, every row, bit for bit


@pytest.fixture(scope="module")
def swaps(fmus):
    native.build(NATIVE)
    return {fmi: {str(fmus[n].resolve()): str(native.fmu_path(n, fmi=fmi)) for n in NATIVE} for fmi in (2, 3)}


@pytest.mark.parametrize("scenario", PAPER, ids=lambda p: p.stem)
def test_every_paper_scenario_native_steps_in_c_to_the_same_bits(swaps, scenario):
    python, c = both(scenario, swap=swaps[2])
    assert python[1] is None
    same(python, c)


def test_the_fmi3_variants_and_the_pythonfmu_fmus_step_in_c_to_the_same_bits(swaps, fmus):
    same(*both(PAPER[0], ["stop_time=8"], swaps[3]))
    same(*both(PAPER[0], ["stop_time=2"]))  # pythonfmu's C library calls Python back: still the same calls


@pytest.mark.parametrize("fmi", [2, 3])
def test_the_paper_loop_under_jacobi_steps_in_c_to_the_same_bits(swaps, fmi):
    same(*both(PAPER[0], ["algorithm=jacobi", "controller.delay_samples=3"], swaps[fmi]))


def _scenario(tmp_path, c_fmus, d=None, ss=None, ss2=None, **top):
    data = {"step": 0.1, "stop_time": 3.0,
            "components": {"d": {"fmu": str(c_fmus["Dahlquist"]), "parameters": {"k": 0.7, **(d or {})}},
                           "ss2": {"fmu": str(c_fmus["StateSpace3"]), "parameters": {"n": 2, **(ss2 or {})},
                                   "sampled": True},  # listed before ss: ss takes its inputs after ss2 steps
                           "ss": {"fmu": str(c_fmus["StateSpace3"]), "parameters": {"n": 2, **(ss or {})}}},
            "connections": [{"from": "d.x", "to": "ss.u[1]", "factor": 2.5, "offset": -0.25}, "d.x -> ss.u[2]",
                            "ss.y -> ss2.u"], **top}
    path = tmp_path / f"s{len(list(tmp_path.glob('s*.yaml')))}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_c_test_fmus_of_both_versions_with_transformations_and_a_sampled_one(c_fmus, tmp_path, algorithm):
    python, c = both(_scenario(tmp_path, c_fmus, algorithm=algorithm))
    same(python, c)
    assert python[0].rows == 31


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
@pytest.mark.parametrize("d, ss, ss2, says", [
    ({"stop_at": 1.25}, {}, {}, "component 'd' asked to end the simulation"),
    ({}, {"stop_at": 0.65}, {}, "component 'ss' asked to end the simulation"),
    ({}, {}, {"stop_at": 0.45}, "component 'ss2' asked to end the simulation"),  # sampled: in the first pass
    ({"fail_at": 1.05}, {}, {}, None)])
def test_a_stop_or_a_failure_ends_the_run_as_the_python_loop_does(c_fmus, tmp_path, d, ss, ss2, says, algorithm):
    """A stop: the step is finished and recorded, the run ends there (FMI 2.0 through
    fmi2Terminated after a discard, FMI 3.0 terminateSimulation). A failure: the rows before,
    the same error line (the FMU's log in it)."""
    python, c = both(_scenario(tmp_path, c_fmus, d, ss, ss2, stop_time=300.0, algorithm=algorithm))
    same(python, c)
    series, error, stopped, _ = c
    if says:
        assert error is None and says in stopped and series.rows < 3001
    else:
        assert "fmi2DoStep returned error" in error and "fail_at = 1.05 s reached" in error and series.rows == 10  # rows 0 .. 9: t = 1 s failed


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_inputs_from_a_file_and_changes_step_in_c_to_the_same_bits(c_fmus, tmp_path, algorithm):
    """A third component's inputs from a CSV (interpolated between its rows) and from
    ``changes`` (held from their communication point on): the core copies the input
    table's row of each tick, as Component.pull does."""
    (tmp_path / "u.csv").write_text('"time","u[1]"\n0.0,1.0\n0.45,3.0\n2.0,-1.5\n')
    path = _scenario(tmp_path, c_fmus, algorithm=algorithm)
    data = yaml.safe_load(path.read_text())
    data["components"]["src"] = {"fmu": str(c_fmus["StateSpace3"]), "input_file": str(tmp_path / "u.csv"),
                                 "parameters": {"n": 2, "A": [[0.0, 0.0], [0.0, 0.0]], "B": [[1.0, 0.0], [0.0, 1.0]],
                                                "x0": [0.0, 0.0]}}
    data["changes"] = [{"at": 1.25, "set": {"src.u[2]": 0.75}}, {"at": 2.0, "set": {"src.u[2]": -2.0}}]
    data["record"] = ["src.y", "ss.y", "ss2.y", "d.x"]
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    python, c = both(path)
    same(python, c)
    series = c[0]
    y = series.data[:series.rows, series.names.index("src.y[2]")]
    u = [0.0 if k < 13 else 0.75 if k < 20 else -2.0 for k in range(30)]  # held from t_13 = 1.3 s, t_20 = 2 s
    assert np.allclose(y, np.concatenate([[0.0], np.cumsum(np.array(u) * 0.1)]), rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_step_multiples_and_a_feedthrough_component_step_in_c_to_the_same_bits(c_fmus, tmp_path, algorithm):
    """d steps every 3 macro steps, ss2 (sampled) every 2; a Feedthrough FMU passes ss.y[1]
    on within the step under Gauss-Seidel (its output read again once its input is set):
    its recorded output is its input's source at every communication point."""
    path = _scenario(tmp_path, c_fmus, algorithm=algorithm, stop_time=3.0)
    data = yaml.safe_load(path.read_text())
    data["components"]["d"]["step_multiple"] = 3
    data["components"]["ss2"]["step_multiple"] = 2
    data["components"]["ft"] = {"fmu": str(c_fmus["Feedthrough"])}
    data["connections"].append("ss.y[1] -> ft.real_in")
    data["record"] = ["d.x", "ss.y", "ss2.y", "ft.real_out"]
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    python, c = both(path)
    same(python, c)
    series = c[0]
    column = lambda name: series.data[:series.rows, series.names.index(name)]
    # Dahlquist x' = -0.7 x by forward Euler at 3 H = 0.3 s; between its steps the row holds
    # what its last step gave (Execution.run)
    x = column("d.x")
    assert np.allclose(x, 0.79 ** np.ceil(np.arange(series.rows) / 3), rtol=1e-12)
    if algorithm == "gauss-seidel":
        assert np.array_equal(column("ft.real_out"), column("ss.y[1]"))


@pytest.mark.parametrize("who", ["d", "ss2"])
def test_a_stop_between_a_lagging_components_steps_ends_the_run_as_the_python_loop_does(c_fmus, tmp_path, who):
    """A stop request of d (every 3 macro steps) or of ss2 (sampled, every 2), with the other
    lagging: the step finished by Python, the lagging one's row held, the same rows."""
    stop = {"d": ({"stop_at": 1.25}, {}), "ss2": ({}, {"stop_at": 0.45})}[who]
    path = _scenario(tmp_path, c_fmus, stop[0], {}, stop[1], stop_time=300.0)
    data = yaml.safe_load(path.read_text())
    data["components"]["d"]["step_multiple"] = 3
    data["components"]["ss2"]["step_multiple"] = 2
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    python, c = both(path)
    same(python, c)
    assert c[1] is None and f"component '{who}' asked to end the simulation" in c[2]


def _types_scenario(c_fmus, tmp_path, algorithm):
    data = {"step": 0.1, "stop_time": 1.0, "algorithm": algorithm,
            "components": {"a": {"fmu": str(c_fmus["Feedthrough"])}, "b": {"fmu": str(c_fmus["Feedthrough3"])}},
            "connections": ["a.int_out -> b.int32_in", "a.bool_out -> b.boolean_in",
                            {"from": "a.int_out", "to": "b.float64_in", "factor": 0.5, "offset": 0.25}],
            "changes": [{"at": 0.2, "set": {"a.int_in": -7, "a.bool_in": True, "a.real_in": 2.5}},
                        {"at": 0.5, "set": {"a.int_in": 2 ** 31 - 1, "a.bool_in": False}},
                        {"at": 0.3, "set": {"b.float32_in": 0.1, "b.int8_in": -128, "b.uint8_in": 255,
                                            "b.int16_in": -32768, "b.uint16_in": 65535, "b.uint32_in": 2 ** 32 - 1,
                                            "b.int64_in": -2 ** 53, "b.uint64_in": 2 ** 53, "b.enum_in": 3}}],
            "record": ["a.int_out", "a.bool_out", "a.real_out", "b.float64_out", "b.float32_out", "b.int8_out",
                       "b.uint8_out", "b.int16_out", "b.uint16_out", "b.int32_out", "b.uint32_out", "b.int64_out",
                       "b.uint64_out", "b.boolean_out", "b.enum_out"]}
    path = tmp_path / f"types-{algorithm}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_every_numeric_type_steps_in_c_to_the_same_bits(c_fmus, tmp_path, algorithm):
    """FMI 2.0 Integer and Boolean into FMI 3.0 Int32 and Boolean, an Integer into a Float64
    through a factor and an offset, and changes of every other FMI 3.0 numeric input
    (Float32, the signed and unsigned integers of 8 to 64 bits, an Enumeration): recorded as
    the Python path records them (numpy's conversions), the same bits."""
    python, c = both(_types_scenario(c_fmus, tmp_path, algorithm))
    same(python, c)
    series = c[0]
    last = {n: series.data[series.rows - 1, i] for i, n in enumerate(series.names)}
    # under Jacobi a row holds the outputs before the step (those of the inputs of the tick
    # before), and b takes a's outputs of the tick before: two steps from a.bool_in to the row
    lag = 2 if algorithm == "jacobi" else 0
    assert last["b.int32_out"] == 2 ** 31 - 1 and last["b.float64_out"] == (2 ** 31 - 1) * 0.5 + 0.25
    assert last["b.uint64_out"] == 2.0 ** 53 and last["b.int64_out"] == -2.0 ** 53 and last["b.int8_out"] == -128.0
    assert last["b.float32_out"] == float(np.float32(0.1)) and last["b.enum_out"] == 3.0
    k = series.names.index("b.boolean_out")
    assert series.data[:series.rows, k].tolist() == [float(2 + lag <= j < 5 + lag) for j in range(series.rows)], \
        series.data[:series.rows, k].tolist()


def test_what_the_core_does_not_step_is_said_and_core_c_refuses_it(c_fmus, tmp_path):
    path = _scenario(tmp_path, c_fmus)
    for overrides, why in ((["components.d.interface=model-exchange"], "component 'd' (a remote slave or model "
                                                                        "exchange)"),
                           (["real_time=1000"], "an observer of every macro step")):
        report = {}
        series, error, _ = step_through(resolve(load(path, overrides)), report=report)
        assert error is None and report["core"]["path"] == "python" and why in report["core"]["why"]
        with pytest.raises(BadInput) as e:
            step_through(resolve(load(path, overrides)), core="c")
        assert str(e.value).startswith("--core c: this run cannot step in the compiled core: ") and why in str(e.value)


def test_without_a_c_compiler_the_python_path_runs_and_says_so(c_fmus, tmp_path, monkeypatch):
    monkeypatch.setenv("CC", "no-such-compiler-here")
    core.library.cache_clear()
    try:
        report = {}
        series, error, _ = step_through(resolve(load(_scenario(tmp_path, c_fmus))), report=report)
        assert error is None and series.rows == 31
        assert report["core"] == {"path": "python", "why": "no C compiler here (gcc, or $CC)"}
    finally:
        core.library.cache_clear()


def test_the_core_is_clean_under_address_and_undefined_behaviour_sanitizers(swaps, c_fmus, tmp_path):
    """The native paper loop with a change of current at 1 s (an input table), and every
    numeric type between C test FMUs, the core built with -fsanitize=address,undefined
    (errors fatal), loaded into a Python that preloads ASan: exit 0 and the Python path's
    results.csv."""
    libasan = subprocess.run(["gcc", "-print-file-name=libasan.so"], capture_output=True, text=True).stdout.strip()
    env = dict(os.environ, TDC_COSIM_CORE_CFLAGS="-g -fsanitize=address,undefined -fno-sanitize-recover=all",
               LD_PRELOAD=libasan, ASAN_OPTIONS="detect_leaks=0")
    runs = {"paper": [str(PAPER[0]), "--native", "--set", "stop_time=4",
                      "--set", "changes=[{at: 1.0, set: {plant.current: [0.3, 0, 0]}}]"],
            "types": [str(_types_scenario(c_fmus, tmp_path, "gauss-seidel"))]}
    for name, args in runs.items():
        outs = {}
        for which, environment in (("python", os.environ), ("c", env)):
            outs[which] = tmp_path / name / which
            r = subprocess.run([sys.executable, str(ROOT / "orchestrate.py"), *args, "--core", which,
                                "--out", str(outs[which]), "--plots", "none", "--quiet"],
                               capture_output=True, text=True, env=environment, timeout=300)
            assert r.returncode == 0, r.stderr[-2000:]
        assert json.loads((outs["c"] / "metrics.json").read_text())["core"] == {"path": "c"}
        assert (outs["c"] / "results.csv").read_bytes() == (outs["python"] / "results.csv").read_bytes()


def test_ctrl_c_ends_a_run_in_the_core_at_the_end_of_a_block(swaps, tmp_path):
    """The core returns to Python after each block: a SIGINT there ends the run, marked
    interrupted, at that block's last macro step (the rows before it complete)."""
    import signal

    from orchestration.run import run

    def progress(k):
        if k == core.BLOCK:
            os.kill(os.getpid(), signal.SIGINT)
    result = run(resolve(load(PAPER[0], ["stop_time=8"], swaps[2])), tmp_path / "out", plots="none",
                 progress=progress, core="c")
    assert result.interrupted == "SIGINT" and result.metrics["core"] == {"path": "c"}
    assert result.stopped.endswith(f"the run ends at t = {core.BLOCK * 0.01:g} s")
    assert result.series.rows == core.BLOCK + 1


def test_a_campaigns_runs_take_the_step_loop_asked_for_with_the_same_rows(swaps, tmp_path):
    """``campaign --core``: each run's metrics.json says the path it took (kept runs), and
    runs.csv is the same under both but for the wall times."""
    import csv

    (tmp_path / "c.yaml").write_text(f"base: {PAPER[0]}\nset: [stop_time=1]\nseed: 3\nkeep_runs: true\n"
                                     "monte_carlo:\n  samples: 3\n  draws:\n    k: {uniform: [0.5, 1.5]}\n"
                                     "derive:\n  plant.added_mass: k * nominal('plant.added_mass')\n")
    (tmp_path / "map.yaml").write_text(yaml.safe_dump(swaps[2]))
    tables = {}
    for which in ("python", "c"):
        out = tmp_path / which
        done = subprocess.run([sys.executable, str(ROOT / "orchestrate.py"), "campaign", str(tmp_path / "c.yaml"),
                               "--out", str(out), "--core", which, "--fmu-map", str(tmp_path / "map.yaml"),
                               "--jobs", "1", "--quiet"], capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stderr
        paths = {json.loads(m.read_text())["core"]["path"] for m in out.glob("runs/*/metrics.json")}
        assert paths == {which}
        with open(out / "runs.csv") as f:
            tables[which] = [{k: v for k, v in row.items() if "wall" not in k} for row in csv.DictReader(f)]
    assert len(tables["c"]) == 3 and tables["c"] == tables["python"]
