"""FMUs as other tools export them (tests/fmus/, written in C and built by gcc): the master
against fmpy.simulate_fmu on the same FMU, and against hand-written loops of FMI calls."""
import shutil
import tempfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.util import read_csv

from study import cli


def scenario(tmp_path, text, name="s.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def run(tmp_path, text, *args, code=0):
    out = tmp_path / "out"
    assert cli.main([str(scenario(tmp_path, text)), "--out", str(out), "--quiet", "--plots", "none", *args]) == code
    return read_csv(str(out / "results.csv")) if (out / "results.csv").exists() else None


class Slave:
    """An FMI 2.0 co-simulation instance driven by hand through fmpy's wrappers."""

    def __init__(self, path, name):
        self.dir = tempfile.mkdtemp()
        md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path), unzipdir=self.dir),
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def get(self, name):
        return self.fmu.getReal([self.vr[name]])[0]

    def set(self, name, value):
        self.fmu.setReal([self.vr[name]], [value])

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def test_a_single_fmu_records_what_fmpy_records(c_fmus, tmp_path):
    rows = run(tmp_path, f"step: 0.1\nstop_time: 2.0\ncomponents:\n  d: {{fmu: {c_fmus['Dahlquist']}}}\n")
    ref = simulate_fmu(str(c_fmus["Dahlquist"]), stop_time=2.0, output_interval=0.1)
    # to round-off: fmpy steps by differences of its output times, the master by H itself
    assert np.array_equal(rows["time"], ref["time"]) and rows["d.x"] == pytest.approx(ref["x"], rel=1e-13)
    assert rows["d.x"][1] == 0.9 and rows["d.x"][-1] == pytest.approx(0.9 ** 20, rel=1e-13)  # forward Euler by hand


CHAIN = """step: 0.1
stop_time: 1.0
components:
{first}
{second}
connections:
  - d.x -> ft.real_in
record: [d.x, ft.real_out]
"""


@pytest.mark.parametrize("listed", [("d", "ft"), ("ft", "d")])
def test_a_feedthrough_chain_does_not_depend_on_the_listing_order(c_fmus, tmp_path, listed):
    """Dahlquist -> Feedthrough (whose real_out depends on real_in, as its ModelStructure says):
    at every t_k the feedthrough's output is x(t_k), as a hand-written loop of FMI calls gives."""
    entries = {"d": f"  d: {{fmu: {c_fmus['Dahlquist']}}}", "ft": f"  ft: {{fmu: {c_fmus['Feedthrough']}}}"}
    rows = run(tmp_path, CHAIN.format(first=entries[listed[0]], second=entries[listed[1]]))
    d, ft = Slave(c_fmus["Dahlquist"], "d"), Slave(c_fmus["Feedthrough"], "ft")
    expected = []
    for k in range(11):
        x = d.get("x")
        ft.set("real_in", x)
        expected.append((0.1 * k, x, ft.get("real_out")))
        d.fmu.doStep(0.1 * k, 0.1)
        ft.fmu.doStep(0.1 * k, 0.1)
    d.close(), ft.close()
    assert [tuple(map(float, r)) for r in rows] == expected  # bit for bit: the same calls
    assert tuple(rows[0])[1:] == (1.0, 1.0) and tuple(rows[1])[1:] == (0.9, 0.9)


def test_an_algebraic_loop_refused_is_one_line_with_its_connections_and_the_three_ways_to_run_it(c_fmus, tmp_path,
                                                                                                capsys):
    text = f"""step: 0.1
stop_time: 1.0
loops: {{solver: refuse}}
components:
  a: {{fmu: {c_fmus['Feedthrough']}}}
  b: {{fmu: {c_fmus['Feedthrough']}}}
connections:
  - a.real_out -> b.real_in
  - b.real_out -> a.real_in
"""
    assert run(tmp_path, text, code=2) is None
    err = capsys.readouterr().err.strip()
    assert "a.real_out -> b.real_in" in err and "b.real_out -> a.real_in" in err and "algebraic loop" in err
    assert "loops: {solver: newton}" in err and "algorithm: jacobi" in err and "order:" in err
    assert err.count("\n") == 0 and "s.yaml:" in err


def test_a_failure_in_initialization_is_reported_as_itself(c_fmus, tmp_path, capsys):
    """FailInit fails in exitInitializationMode while Dahlquist is initialized: FMI forbids
    fmi2Terminate on an instance still in initialization; the first real error is the message."""
    text = f"""step: 0.1
stop_time: 1.0
components:
  d: {{fmu: {c_fmus['Dahlquist']}}}
  pump: {{fmu: {c_fmus['FailInit']}}}
"""
    run(tmp_path, text, code=1)
    err = capsys.readouterr().err.strip()
    assert "component 'pump'" in err and "fmi2ExitInitializationMode returned error" in err, err
    assert "p0 = -1 bar must be positive" in err and "Traceback" not in err and err.count("\n") == 0, err


def test_a_controller_that_fails_in_initialization_is_reported_with_its_log(fmus, tmp_path):
    from study.validation.harness import validate
    m = tmp_path / "map.yaml"
    m.write_text("parameters: {delay_samples: 0}\n")
    report, code = validate(fmus["TDCController"], m, out=tmp_path / "out", jobs=2, log=lambda *a: None,
                            vehicles=["spheroid"])
    assert code == 1
    for case in report["cases"]:
        assert "delay_samples = 0 must be from 1 to 100000" in case["reason"], case["reason"]
        assert "AttributeError" not in case["reason"]
    log = (tmp_path / "out" / "cases" / "helix_nominal" / "run1" / "fmu.log").read_text()
    assert "delay_samples = 0 must be from 1 to 100000" in log


FEEDTHROUGH_VALUES = {"real_param": 1.5, "int_param": 3, "bool_param": True, "string_param": "hello",
                      "real_in": 2.5, "int_in": -7, "enum_in": 3, "bool_in": True, "string_in": "abc"}


def test_every_fmi2_type_is_set_and_recorded_as_fmpy_does(c_fmus, tmp_path):
    params = "".join(f"      {k}: {v!r}\n".replace("True", "true") for k, v in FEEDTHROUGH_VALUES.items())
    rows = run(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  ft:\n    fmu: {c_fmus['Feedthrough']}\n"
                         f"    parameters:\n{params}")
    ref = simulate_fmu(str(c_fmus["Feedthrough"]), stop_time=0.5, output_interval=0.1, start_values=FEEDTHROUGH_VALUES)
    assert rows.dtype.names == ("time", "ft.real_out", "ft.int_out", "ft.enum_out", "ft.bool_out")  # no strings
    for name in ("real_out", "int_out", "enum_out", "bool_out"):
        assert list(rows[f"ft.{name}"]) == [float(v) for v in ref[name]], name
    assert list(rows["ft.int_out"]) == [-7.0] * 6 and list(rows["ft.bool_out"]) == [1.0] * 6


def test_integers_into_reals_and_strings_along_connections(c_fmus, tmp_path):
    """Counter.counter (Integer) into a Real input, converted by value; into an Integer input
    as it is; a String output into a String input."""
    from orchestration.resolve import resolve
    from orchestration.run import build_execution
    from orchestration.scenario import load
    text = f"""step: 0.5
stop_time: 3.0
components:
  n: {{fmu: {c_fmus['Counter']}}}
  a: {{fmu: {c_fmus['Feedthrough']}, parameters: {{string_in: "from a"}}}}
  b: {{fmu: {c_fmus['Feedthrough']}}}
connections:
  - n.counter -> a.real_in
  - n.counter -> a.int_in
  - a.string_out -> b.string_in
record: [n.counter, a.real_out, a.int_out]
"""
    rows = run(tmp_path, text)
    assert list(rows["a.real_out"]) == list(rows["n.counter"]) == list(rows["a.int_out"])
    assert list(rows["n.counter"]) == [0, 0, 1, 1, 2, 2, 3]
    r = resolve(load(scenario(tmp_path, text)))
    ex = build_execution(r)
    try:
        ex.initialize()
        ex.run()
        port, j = ex.components["b"].inputs.where["string_in"]
        assert port.values[j] == "from a"  # set on b through fmi2SetString, read back from a's output
    finally:
        ex.close()


def test_an_fmu_that_asks_to_stop_ends_the_run_cleanly(c_fmus, tmp_path, capsys):
    """Counter asks to stop when it reaches 9 (fmi2Discard, fmi2Terminated true): the run ends
    at t = 9 s with exit 0, as fmpy's does, its metrics say so."""
    import json
    rows = run(tmp_path, f"step: 0.2\nstop_time: 20.0\ncomponents:\n  n: {{fmu: {c_fmus['Counter']}}}\n")
    ref = simulate_fmu(str(c_fmus["Counter"]), stop_time=20.0, output_interval=0.2)
    assert rows["time"][-1] == pytest.approx(9.0) and ref["time"][-1] == pytest.approx(9.0)
    assert np.allclose(rows["time"], ref["time"], rtol=0, atol=1e-12)
    assert list(rows["n.counter"]) == list(map(float, ref["counter"]))
    m = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert "asked to end the simulation" in m["stopped"] and "t = 9 s" in m["stopped"] and "error" not in m


FMI3_VALUES = {"float32_in": 1.5, "float64_in": -2.25, "int8_in": -5, "uint8_in": 250, "int16_in": -30000,
               "uint16_in": 60000, "int32_in": -2 ** 31, "uint32_in": 2 ** 32 - 1, "int64_in": -2 ** 40,
               "uint64_in": 2 ** 40, "boolean_in": True, "enum_in": 3, "string_in": "text",
               "binary_in": "0a1b", "stop_at": 0.3}


def test_every_fmi3_type_float32_included_and_terminate_simulation(c_fmus, tmp_path, capsys):
    """Feedthrough3 (FMI 3.0): every type set from YAML, recorded as fmpy records it (Float32
    through fmi3GetFloat32, Binary from hex digits), and its terminateSimulation at 0.3 s ends
    the run there with exit 0."""
    params = "".join(f"      {k}: {v!r}\n".replace("True", "true") for k, v in FMI3_VALUES.items())
    rows = run(tmp_path, f"step: 0.1\nstop_time: 1.0\ncomponents:\n  ft:\n    fmu: {c_fmus['Feedthrough3']}\n"
                         f"    parameters:\n{params}")
    ref = simulate_fmu(str(c_fmus["Feedthrough3"]), stop_time=1.0, output_interval=0.1, start_values=FMI3_VALUES)
    assert list(rows["time"]) == pytest.approx([0.0, 0.1, 0.2, 0.3]) and len(ref) == 4
    for name in ref.dtype.names[1:]:
        assert list(rows[f"ft.{name}"]) == [float(v) for v in ref[name]], name
    assert rows["ft.float32_out"][0] == 1.5 and rows["ft.uint8_out"][0] == 250.0


def test_a_float32_output_drives_a_float64_input_and_not_the_other_way(c_fmus, tmp_path, capsys):
    text = f"""step: 0.1
stop_time: 0.5
components:
  a: {{fmu: {c_fmus['Feedthrough3']}, parameters: {{float32_in: 0.1}}}}
  b: {{fmu: {c_fmus['Feedthrough3']}}}
connections:
  - a.float32_out -> b.float64_in
  - a.int8_out -> b.float64_in
record: [a.float32_out, b.float64_out]
"""
    run(tmp_path, text, code=2)  # b.float64_in driven twice
    assert "already driven" in capsys.readouterr().err
    rows = run(tmp_path, text.replace("  - a.int8_out -> b.float64_in\n", ""))
    assert list(rows["b.float64_out"]) == [float(np.float32(0.1))] * 6  # the Float32's value, widened
    run(tmp_path, text.replace("a.float32_out -> b.float64_in", "a.float64_out -> b.float32_in")
        .replace("  - a.int8_out -> b.float64_in\n", ""), code=2)
    assert "a.float64_out (Float64) -> b.float32_in (Float32): only the same type" in capsys.readouterr().err


INPUT_CSV = '''"time","real_in","int_in","bool_in"
0.0,0.0,0,0
0.5,1.0,1,1
0.5,1.0,4,0
1.0,-1.0,2,1
'''


def test_inputs_from_a_file_interpolated_or_held(c_fmus, tmp_path):
    """The FMI cross-check rules, checked by hand: real_in (continuous) linear between the
    rows, int_in and bool_in held from the last row at or before t (at 0.5 s, given twice,
    the later row), held after the last row."""
    (tmp_path / "in.csv").write_text(INPUT_CSV)
    rows = run(tmp_path, f"step: 0.1\nstop_time: 1.3\ncomponents:\n  ft:\n    fmu: {c_fmus['Feedthrough']}\n"
                         f"    input_file: in.csv\nrecord: [ft.real_out, ft.int_out, ft.bool_out]\n")
    t = rows["time"]
    assert rows["ft.real_out"] == pytest.approx(np.interp(t, [0.0, 0.5, 1.0], [0.0, 1.0, -1.0]), abs=1e-15)
    assert list(rows["ft.int_out"]) == [0] * 5 + [4] * 5 + [2] * 4
    assert list(rows["ft.bool_out"]) == [0] * 5 + [0] * 5 + [1] * 4


def test_inputs_from_a_file_against_fmpy(c_fmus, tmp_path):
    """fmpy.simulate_fmu records right after doStep, before it applies the inputs of that
    time: its direct-feedthrough outputs show the previous input. The master records each
    communication point with its inputs set, so the two differ by exactly that one step."""
    (tmp_path / "in.csv").write_text(INPUT_CSV.replace("0.5,1.0,1,1\n", ""))
    rows = run(tmp_path, f"step: 0.1\nstop_time: 1.0\ncomponents:\n  ft:\n    fmu: {c_fmus['Feedthrough']}\n"
                         f"    input_file: in.csv\nrecord: [ft.real_out, ft.int_out]\n")
    ref = simulate_fmu(str(c_fmus["Feedthrough"]), stop_time=1.0, output_interval=0.1,
                       input=read_csv(str(tmp_path / "in.csv")), output=["real_out", "int_out"])
    assert np.allclose(rows["time"], ref["time"], rtol=0, atol=1e-12)
    assert rows["ft.real_out"][:-1] == pytest.approx(ref["real_out"][1:], abs=1e-12)
    assert list(rows["ft.int_out"][:-1]) == list(map(float, ref["int_out"][1:]))


@pytest.mark.parametrize("csv_text, words", [
    ('"time","reel_in"\n0,1\n', "column 'reel_in' names no input of 'ft' (did you mean 'real_in'"),
    ('"time","real_in"\n0,1\n1,2\n0.5,3\n', "the time decreases at row 4 (0.5 after 1.0)"),
    ('"time","real_in"\n0,abc\n', "expected numbers under the header"),
    ('"t","real_in"\n0,1\n', "expected a header 'time'"),
    (None, "cannot read"),
])
def test_a_bad_input_file_is_one_clear_line(c_fmus, tmp_path, capsys, csv_text, words):
    if csv_text is not None:
        (tmp_path / "in.csv").write_text(csv_text)
    run(tmp_path, f"step: 0.1\nstop_time: 1.0\ncomponents:\n  ft:\n    fmu: {c_fmus['Feedthrough']}\n"
                  f"    input_file: in.csv\n", code=2)
    err = capsys.readouterr().err.strip()
    assert words in err and "components.ft.input_file" in err and "s.yaml:6" in err and err.count("\n") == 0, err


def bouncing_ball(t, h0=1.0, g=9.81, e=0.7):
    """The analytic height: free fall between impacts, the speed times e at each."""
    out = []
    for ti in t:
        tau, v0, h = ti, 0.0, h0
        while True:  # flights: from height h with upward speed v0
            flight = (v0 + np.sqrt(v0 * v0 + 2 * g * h)) / g
            if tau < flight:
                out.append(h + v0 * tau - 0.5 * g * tau * tau)
                break
            tau -= flight
            v0, h = e * (g * flight - v0), 0.0
    return np.array(out)


@pytest.mark.parametrize("ball", ["BouncingBall", "BouncingBall3"])
def test_model_exchange_bouncing_ball_against_the_analytic_impacts(c_fmus, tmp_path, ball):
    """FMI 2.0 and FMI 3.0 model exchange; the FMI 3.0 ball's array output hv = [h, v]
    (FMI 3.0 section 2.4.7.2: an array variable, its elements hv[1], hv[2]) is read whole."""
    rows = run(tmp_path, f"step: 0.01\nstop_time: 2.0\ncomponents:\n  ball:\n    fmu: {c_fmus[ball]}\n"
                         f"    solver: {{tolerance: 1.0e-10}}\n")
    assert rows["ball.h"] == pytest.approx(bouncing_ball(rows["time"]), abs=1e-7)
    if ball == "BouncingBall3":
        assert list(rows["ball.hv[1]"]) == list(rows["ball.h"]) and list(rows["ball.hv[2]"]) == list(rows["ball.v"])
    flips = rows["time"][1:][np.diff(np.sign(rows["ball.v"])) > 0]  # the first grid point after each impact
    t1 = np.sqrt(2 / 9.81)
    for impact, seen in zip([t1, t1 + 1.4 * np.sqrt(2 * 9.81) / 9.81], flips):
        assert 0 < seen - impact <= 0.01


def test_model_exchange_van_der_pol_against_scipy_and_fmpy(c_fmus, tmp_path):
    from scipy.integrate import solve_ivp
    rows = run(tmp_path, f"step: 0.1\nstop_time: 10.0\ncomponents:\n  vdp:\n    fmu: {c_fmus['VanDerPol']}\n"
                         f"    solver: {{tolerance: 1.0e-9}}\n")
    t = rows["time"]
    ref = solve_ivp(lambda _, x: [x[1], (1 - x[0] ** 2) * x[1] - x[0]], (0, 10), [2.0, 0.0], method="DOP853",
                    t_eval=t, rtol=1e-12, atol=1e-12)
    assert rows["vdp.x0"] == pytest.approx(ref.y[0], abs=1e-6) and rows["vdp.x1"] == pytest.approx(ref.y[1], abs=1e-6)
    theirs = simulate_fmu(str(c_fmus["VanDerPol"]), stop_time=10.0, output_interval=0.1, relative_tolerance=1e-9)
    assert rows["vdp.x0"] == pytest.approx(theirs["x0"], abs=1e-6)


def test_an_fmu_with_both_interfaces_runs_as_model_exchange_when_asked(c_fmus, tmp_path):
    rows = run(tmp_path, f"step: 0.1\nstop_time: 2.0\ncomponents:\n  d:\n    fmu: {c_fmus['Dahlquist']}\n"
                         f"    interface: model-exchange\n    solver: {{tolerance: 1.0e-10, max_step: 0.05}}\n")
    assert rows["d.x"] == pytest.approx(np.exp(-rows["time"]), abs=1e-8)  # not forward Euler's 0.9 ** k


@pytest.mark.parametrize("entry, words", [
    ("    fmu: FEEDTHROUGH\n    interface: model-exchange\n", "has no model-exchange interface"),
    ("    fmu: FEEDTHROUGH\n    solver: {tolerance: 1.0e-6}\n", "only a model-exchange component has a solver"),
    ("    fmu: BALL\n    solver: {tolerance: -1}\n", "solver.tolerance = -1: expected a positive number"),
    ("    fmu: BALL\n    interface: hybrid\n", "interface: 'hybrid' is not one of"),
])
def test_bad_interface_settings_are_one_line(c_fmus, tmp_path, capsys, entry, words):
    entry = entry.replace("FEEDTHROUGH", str(c_fmus["Feedthrough"])).replace("BALL", str(c_fmus["BouncingBall"]))
    run(tmp_path, f"step: 0.1\nstop_time: 1.0\ncomponents:\n  c:\n{entry}", code=2)
    err = capsys.readouterr().err.strip()
    assert words in err and err.count("\n") == 0, err


A3 = [[-1.0, 0.5, 0.0], [0.0, -2.0, 0.25], [0.1, 0.0, -0.5]]


def euler(A, B, x0, u, h, steps):
    """x_{k+1} = x_k + h (A x_k + B u): what StateSpace3 computes, by hand."""
    x, out = np.array(x0, float), []
    for _ in range(steps + 1):
        out.append(x.copy())
        x = x + h * (np.array(A) @ x + np.array(B) @ np.array(u))
    return np.array(out)


def test_fmi3_arrays_set_from_nested_lists_and_recorded_element_by_element(c_fmus, tmp_path):
    rows = run(tmp_path, f"""step: 0.1
stop_time: 0.5
components:
  ss:
    fmu: {c_fmus['StateSpace3']}
    parameters:
      A: {A3}
      x0: [1.0, 2.0, 3.0]
      u: [0.5, 0.0, -1.0]
""")
    ref = simulate_fmu(str(c_fmus["StateSpace3"]), stop_time=0.5, output_interval=0.1,
                       start_values={"A": sum(A3, []), "x0": [1.0, 2.0, 3.0], "u": [0.5, 0.0, -1.0]})
    ours = np.column_stack([rows[f"ss.y[{i}]"] for i in (1, 2, 3)])
    assert np.allclose(ours, ref["y"], rtol=1e-13, atol=0)
    assert np.allclose(ours, euler(A3, np.eye(3), [1.0, 2.0, 3.0], [0.5, 0.0, -1.0], 0.1, 5), rtol=1e-13, atol=0)


def test_a_structural_parameter_sizes_the_arrays_and_connections_take_arrays_or_elements(c_fmus, tmp_path):
    """n = 2 before initialization (configuration mode): a.y drives b.u whole; a.y[2] drives
    c.u[1] alone, c.u[2] keeping its parameter value."""
    A2, I2 = [[-1.0, 0.0], [0.0, -1.0]], [[1.0, 0.0], [0.0, 1.0]]  # an array resized has no defined start
    rows = run(tmp_path, f"""step: 0.1
stop_time: 0.5
components:
  a: {{fmu: {c_fmus['StateSpace3']}, parameters: {{n: 2, A: {A2}, B: {I2}, x0: [1.0, 2.0]}}}}
  b: {{fmu: {c_fmus['StateSpace3']}, parameters: {{n: 2, A: {A2}, B: {I2}, x0: [0.0, 0.0]}}}}
  c: {{fmu: {c_fmus['StateSpace3']}, parameters: {{n: 2, A: {A2}, B: {I2}, x0: [0.0, 0.0], u: [9.0, 4.0]}}}}
connections:
  - a.y -> b.u
  - a.y[2] -> c.u[1]
""")
    a = euler(-np.eye(2), np.eye(2), [1.0, 2.0], [0.0, 0.0], 0.1, 5)
    b, c = np.zeros(2), np.zeros(2)
    expected_b, expected_c = [], []
    for k in range(6):  # the plants step with each other's values of t_k
        expected_b.append(b.copy()), expected_c.append(c.copy())
        b = b + 0.1 * (-b + a[k])
        c = c + 0.1 * (-c + np.array([a[k][1], 4.0]))
    assert np.allclose(np.column_stack([rows["a.y[1]"], rows["a.y[2]"]]), a, rtol=1e-13, atol=0)
    assert np.allclose(np.column_stack([rows["b.y[1]"], rows["b.y[2]"]]), expected_b, rtol=1e-13, atol=1e-15)
    assert np.allclose(np.column_stack([rows["c.y[1]"], rows["c.y[2]"]]), expected_c, rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("entry, words", [
    ("parameters: {A: [[1.0, 2.0], [3.0, 4.0]]}", "a nested list needs a 2-D array variable of that shape"),
    ("parameters: {x0: [1.0, 2.0]}", "2 values for x0[1..3]"),
    ("parameters: {n: 2}\nconnections:\n  - ss.y -> other.u", "2 outputs to 3 inputs"),
])
def test_array_shapes_are_checked(c_fmus, tmp_path, capsys, entry, words):
    head, _, rest = entry.partition("\n")
    text = (f"step: 0.1\nstop_time: 0.5\ncomponents:\n  ss: {{fmu: {c_fmus['StateSpace3']}, {head}}}\n"
            f"  other: {{fmu: {c_fmus['StateSpace3']}}}\n{rest}\n")
    run(tmp_path, text, code=2)
    err = capsys.readouterr().err.strip()
    assert words in err and err.count("\n") == 0, err


SANITIZED_RUNS = """
import sys
from fmpy import simulate_fmu
from study import cli
folder = sys.argv[1]
runs = {"Dahlquist": {}, "Feedthrough": {"start_values": {"string_in": "abc", "int_in": 3}}, "Counter": {},
        "BouncingBall": {}, "VanDerPol": {}, "Feedthrough3": {"start_values": {"binary_in": "0a1b", "stop_at": 0.3}},
        "StateSpace3": {}, "BouncingBall3": {}, "Dahlquist1": {}, "BouncingBall1": {}, "TimeEvent": {},
        "Events": {"start_values": {"step_event_at": 0.35, "terminate_at": 0.75}},
        "Feedthrough1": {"start_values": {"string_in": "abc", "int_in": 3, "bool_in": True}}}
for name, kw in runs.items():
    simulate_fmu(f"{folder}/{name}.fmu", stop_time=1.0, output_interval=0.1, **kw)
    assert cli.main([f"{folder}/{name}.yaml", "--out", f"{folder}/out-{name}", "--quiet", "--plots", "none"]) == 0
print("ran", len(runs))
"""


def test_the_test_fmus_are_clean_under_address_and_undefined_behaviour_sanitizers(c_fmu_builder, tmp_path):
    """Each C test FMU built with -fsanitize=address,undefined (any finding aborts), run by
    fmpy and by the master in a process with the sanitizers' runtimes preloaded."""
    import os
    import subprocess
    import sys
    from pathlib import Path
    for name in c_fmu_builder.models():
        c_fmu_builder.build(name, tmp_path, extra_flags=["-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-g"])
        (tmp_path / f"{name}.yaml").write_text(f"step: 0.1\nstop_time: 1.0\ncomponents:\n  c: {{fmu: {name}.fmu}}\n")
    runtimes = [subprocess.run(["gcc", f"-print-file-name={lib}"], capture_output=True, text=True).stdout.strip()
                for lib in ("libasan.so", "libubsan.so")]
    env = {**os.environ, "LD_PRELOAD": " ".join(runtimes), "ASAN_OPTIONS": "detect_leaks=0"}
    out = subprocess.run([sys.executable, "-c", SANITIZED_RUNS, str(tmp_path)], capture_output=True, text=True,
                         env=env, cwd=Path(__file__).parent.parent, timeout=300)
    assert out.returncode == 0 and "ran 13" in out.stdout, out.stderr[-3000:]
    assert "AddressSanitizer" not in out.stderr and "runtime error" not in out.stderr, out.stderr[-3000:]


KINDS = ["dependent", "constant", "fixed", "tunable", "discrete"]


def _rewritten(path, out, change):
    """A copy of the FMU at ``path`` whose model description is ``change(xml bytes)``."""
    import zipfile
    with zipfile.ZipFile(path) as src, zipfile.ZipFile(out, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            dst.writestr(item, change(data) if item.filename == "modelDescription.xml" else data)
    return out


def _with_kind(path, kind, folder):
    """A copy of a test FMU whose every output dependency is of ``kind``."""
    def change(xml):
        assert b'dependenciesKind="dependent"' in xml
        return xml.replace(b'dependenciesKind="dependent"', f'dependenciesKind="{kind}"'.encode())
    return _rewritten(path, folder / f"{path.stem}_{kind}.fmu", change)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("model, inp, outp", [("Feedthrough", "real_in", "real_out"),
                                              ("Feedthrough3", "float64_in", "float64_out")])
def test_every_dependencies_kind_is_direct_feedthrough(c_fmus, tmp_path, kind, model, inp, outp):
    """Issue 23: an output dependency of kind 'constant' or 'fixed' was read as "on start
    values only", and such an output was recorded one step behind its input (1.0, the
    Dahlquist state of t = 0, at t = 0.1). FMI 2.0.4 section 2.2.8: every listed dependency is
    direct, its kind says only how. Under every kind, in both listing orders, the
    feedthrough's output at t_k is the Dahlquist state x(t_k) = 0.9^k (forward Euler, k = 1,
    h = 0.1: exact binary products, as the FMU computes them)."""
    fmu = _with_kind(c_fmus[model], kind, tmp_path)
    expected = [1.0]
    for _ in range(10):
        expected.append(expected[-1] + 0.1 * (-1.0 * expected[-1]))
    for order in ("d, ft", "ft, d"):
        comps = {"d": f"  d: {{fmu: {c_fmus['Dahlquist']}}}", "ft": f"  ft: {{fmu: {fmu}}}"}
        listed = "\n".join(comps[c.strip()] for c in order.split(","))
        rows = run(tmp_path, f"step: 0.1\nstop_time: 1.0\ncomponents:\n{listed}\n"
                             f"connections: [d.x -> ft.{inp}]\nrecord: [d.x, ft.{outp}]\n")
        assert list(rows[f"ft.{outp}"]) == expected == list(rows["d.x"]), (kind, order)


@pytest.mark.parametrize("kind", ["constant", "fixed"])
def test_a_feedthrough_of_any_kind_follows_its_input_file_at_each_tick(c_fmus, tmp_path, kind):
    """Issue 23: fed from an input file with a slope of 2, a 'constant' feedthrough lagged the
    interpolated input by one step (0.2). Now its output at each tick is the input there."""
    fmu = _with_kind(c_fmus["Feedthrough"], kind, tmp_path)
    (tmp_path / "in.csv").write_text("time,real_in\n0,0\n1,2\n")
    rows = run(tmp_path, f"step: 0.1\nstop_time: 1.0\ncomponents:\n  ft: {{fmu: {fmu}, input_file: in.csv}}\n"
                         f"record: [ft.real_out]\n")
    assert np.allclose(rows["ft.real_out"], 2 * rows["time"], rtol=0, atol=1e-12)


def test_model_exchange_time_events_are_met_at_the_announced_time(c_fmus, tmp_path):
    """TimeEvent announces its next event by nextEventTime (FMI 2.0.4 section 3.2.3): every
    0.25 s, two of them on communication points (0.5, 1.0). The master integrates up to each
    announced time, so the event happens there exactly (t_last, binary fractions), and a
    communication point that is an event time shows the value after the event."""
    rows = run(tmp_path, f"step: 0.1\nstop_time: 1.2\ncomponents:\n  e: {{fmu: {c_fmus['TimeEvent']}}}\n")
    t = rows["time"]
    count = np.floor(t / 0.25 + 1e-9)
    assert list(rows["e.count"]) == list(count)
    assert list(rows["e.t_last"]) == [0.25 * c if c else -1.0 for c in count]
    assert rows["e.x"] == pytest.approx(t, abs=1e-12)


@pytest.mark.parametrize("model", ["InputEvent", "InputEvent3"])
def test_model_exchange_sets_a_discrete_input_in_event_mode(c_fmus, tmp_path, model):
    """InputEvent's Integer input n (InputEvent3's Int32) may be set only in Event Mode once
    initialized (FMI 2.0.4 section 3.2.3 and FMI 3.0 section 3.2.1: in Continuous-Time Mode
    only continuous Real inputs), and its strict shell refuses it elsewhere; FMI 3.0's shell
    also refuses fmi3EnterEventMode in Event Mode (section 3.2: from Continuous-Time Mode
    only), so the master enters it once per step. Set from a table at each communication
    point and held over the step: x(t_k) = sum over j < k of n_j h, n = 1 from 0 s, 3 from
    0.3 s, -2 from 0.6 s."""
    (tmp_path / "n.csv").write_text("time,n\n0,1\n0.3,3\n0.6,-2\n")
    rows = run(tmp_path, f"step: 0.1\nstop_time: 1.0\ncomponents:\n  e: {{fmu: {c_fmus[model]}, "
                         f"input_file: n.csv}}\n")
    n = [1, 1, 1, 3, 3, 3, -2, -2, -2, -2]
    x = np.concatenate([[0.0], np.cumsum(np.array(n) * 0.1)])
    assert rows["e.x"] == pytest.approx(x, abs=1e-9), rows["e.x"]


@pytest.mark.parametrize("declared", ["none", "missing"])
def test_an_output_without_a_dependencies_attribute_depends_on_every_input(c_fmus, tmp_path, declared):
    """FMI 2.0.4 section 2.2.8: "If not present, it must be assumed that the Unknown depends
    on all Knowns". An output declared with dependencies="" does not follow its input
    (recorded as the step left it: the input of the tick before); without the attribute it
    follows at the same tick, like a listed dependency."""
    import re
    attribute = b'dependencies=""' if declared == "none" else b""
    fmu = _rewritten(c_fmus["Feedthrough"], tmp_path / f"Feedthrough_{declared}.fmu", lambda xml: re.sub(
        rb"<Outputs>.*?</Outputs>", lambda m: re.sub(rb'dependencies="[0-9 ]*"( dependenciesKind="\w+")?', attribute,
                                                       m.group(0)), xml, flags=re.S))
    (tmp_path / "in.csv").write_text("time,real_in\n0,0\n1,2\n")
    rows = run(tmp_path, f"step: 0.1\nstop_time: 1.0\ncomponents:\n  ft: {{fmu: {fmu}, input_file: in.csv}}\n"
                         f"record: [ft.real_out]\n")
    t = rows["time"]
    expected = 2 * t if declared == "missing" else np.concatenate([[0.0], 2 * t[:-1]])
    assert np.allclose(rows["ft.real_out"], expected, rtol=0, atol=1e-12)
