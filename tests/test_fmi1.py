"""FMI 1.0, co-simulation and model exchange (orchestration/fmi/fmi1.py), against FMUs of our
own as an archived Dymola, Simulink or OpenModelica export would be: tests/fmus/*1.c over
fmi1_shell.c, which checks the FMI 1.0 state machine on entry to every function. Compared
with fmpy.simulate_fmu, with hand-computed values and with the analytic bouncing ball."""
import json

import numpy as np
import pytest
from fmpy import simulate_fmu
from test_fmi_world import FEEDTHROUGH_VALUES, INPUT_CSV, bouncing_ball, run

from orchestration import fmi
from orchestration.api import load, resolve, step_through


def test_a_co_simulation_fmu_records_what_fmpy_records_by_either_step_loop(c_fmus, tmp_path):
    path = c_fmus["Dahlquist1"]
    rows = run(tmp_path, f"step: 0.1\nstop_time: 2.0\ncomponents:\n  d: {{fmu: {path}}}\n")
    ref = simulate_fmu(str(path), stop_time=2.0, output_interval=0.1)
    assert np.array_equal(rows["time"], ref["time"]) and rows["d.x"] == pytest.approx(ref["x"], rel=1e-13)
    assert rows["d.x"][1] == 0.9 and rows["d.x"][-1] == pytest.approx(0.9 ** 20, rel=1e-13)  # forward Euler by hand
    series = {}
    for which in ("c", "python"):
        report: dict = {}
        series[which], error, _ = step_through(resolve(load(tmp_path / "s.yaml")), report=report, core=which)
        assert error is None and report["core"]["path"] == which
        assert which == "python" or report["core"] == {"path": "c"}
    c, py = series["c"], series["python"]
    assert c.rows == py.rows == 21 and c.data[:c.rows].tobytes() == py.data[:py.rows].tobytes()


def test_every_fmi1_type_is_set_and_recorded_as_fmpy_does(c_fmus, tmp_path):
    """fmiBoolean is a char: true in, 1.0 recorded; enumerations are integers."""
    path = c_fmus["Feedthrough1"]
    params = "".join(f"      {k}: {v!r}\n".replace("True", "true") for k, v in FEEDTHROUGH_VALUES.items())
    rows = run(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  ft:\n    fmu: {path}\n    parameters:\n{params}")
    ref = simulate_fmu(str(path), stop_time=0.5, output_interval=0.1, start_values=FEEDTHROUGH_VALUES)
    assert rows.dtype.names == ("time", "ft.real_out", "ft.int_out", "ft.enum_out", "ft.bool_out")  # no strings
    for name in ("real_out", "int_out", "enum_out", "bool_out"):
        assert list(rows[f"ft.{name}"]) == [float(v) for v in ref[name]], name
    assert list(rows["ft.int_out"]) == [-7.0] * 6 and list(rows["ft.bool_out"]) == [1.0] * 6


@pytest.mark.parametrize("listed", [("d", "ft"), ("ft", "d")])
def test_an_output_without_direct_dependency_follows_every_input_at_the_same_tick(c_fmus, tmp_path, listed):
    """FMI 1.0 fmiScalarVariable.xsd: an output without <DirectDependency> "depends on all
    inputs". real_out of Feedthrough1 declares none: at every t_k it is the Dahlquist
    state x(t_k) = 0.9^k, in both listing orders."""
    comps = {"d": f"  d: {{fmu: {c_fmus['Dahlquist1']}}}", "ft": f"  ft: {{fmu: {c_fmus['Feedthrough1']}}}"}
    rows = run(tmp_path, "step: 0.1\nstop_time: 1.0\ncomponents:\n" + "\n".join(comps[c] for c in listed) +
               "\nconnections: [d.x -> ft.real_in]\nrecord: [d.x, ft.real_out]\n")
    expected = [1.0]
    for _ in range(10):
        expected.append(expected[-1] + 0.1 * (-1.0 * expected[-1]))
    assert list(rows["ft.real_out"]) == expected == list(rows["d.x"])


def test_each_way_of_declaring_direct_dependencies_is_read(c_fmus, tmp_path, capsys):
    """From an input file (INPUT_CSV: real_in linear, int_in and bool_in held): real_out (no
    <DirectDependency>: on all inputs) and int_out (listing int_in) are the input at each
    tick. Fed back into their inputs with loops refused, they make a loop; bool_out (an
    empty <DirectDependency>: on no input) does not."""
    (tmp_path / "in.csv").write_text(INPUT_CSV)
    rows = run(tmp_path, f"step: 0.1\nstop_time: 1.3\ncomponents:\n  ft:\n    fmu: {c_fmus['Feedthrough1']}\n"
                         f"    input_file: in.csv\nrecord: [ft.real_out, ft.int_out, ft.bool_out]\n")
    t = rows["time"]
    assert rows["ft.real_out"] == pytest.approx(np.interp(t, [0.0, 0.5, 1.0], [0.0, 1.0, -1.0]), abs=1e-15)
    assert list(rows["ft.int_out"]) == [0] * 5 + [4] * 5 + [2] * 4
    for typ, code in (("real", 2), ("int", 2), ("bool", 0)):
        run(tmp_path, f"step: 0.1\nstop_time: 0.3\nloops: {{solver: refuse}}\ncomponents:\n"
                      f"  ft: {{fmu: {c_fmus['Feedthrough1']}}}\nconnections: [ft.{typ}_out -> ft.{typ}_in]\n", code=code)
        err = capsys.readouterr().err
        assert (f"ft.{typ}_out -> ft.{typ}_in form a loop" in err) == (code == 2), (typ, err)
    fresh = tmp_path / "Feedthrough1.fmu"  # a file of its own: read anew, whatever the process read before
    fresh.write_bytes(c_fmus["Feedthrough1"].read_bytes())
    md = fmi.model_description(fresh)
    deps = {u.variable.name: None if u.dependencies is None else [d.name for d in u.dependencies] for u in md.outputs}
    assert deps == {"real_out": None, "int_out": ["int_in"], "enum_out": ["enum_in"], "bool_out": [],
                    "string_out": ["string_in"]}


def test_model_exchange_bouncing_ball_against_the_analytic_impacts(c_fmus, tmp_path):
    """FMI 1.0 model exchange: the state event at h = 0 through fmiEventUpdate."""
    rows = run(tmp_path, f"step: 0.01\nstop_time: 2.0\ncomponents:\n  ball:\n    fmu: {c_fmus['BouncingBall1']}\n"
                         f"    solver: {{tolerance: 1.0e-10}}\n")
    assert rows["ball.h"] == pytest.approx(bouncing_ball(rows["time"]), abs=1e-7)
    flips = rows["time"][1:][np.diff(np.sign(rows["ball.v"])) > 0]  # the first grid point after each impact
    t1 = np.sqrt(2 / 9.81)
    assert len(flips) >= 2
    for impact, seen in zip([t1, t1 + 1.4 * np.sqrt(2 * 9.81) / 9.81], flips):
        assert 0 < seen - impact <= 0.01


@pytest.mark.parametrize("core", ["c", "python"])
@pytest.mark.parametrize("parameter, logged", [("fail_at", "fail_at = 0.25 s reached"),
                                               ("stop_at", "the model asks to terminate at t = 0.3 s")])
def test_a_failed_or_discarded_step_ends_the_run_with_the_fmus_words_and_keeps_the_rows(c_fmus, tmp_path, capsys,
                                                                                       parameter, logged, core):
    """FMI 1.0 co-simulation has no way to ask to end the simulation (FMI 2.0 added
    fmi2Terminated): a discarded step is a failure, as fmpy has it. Either way the rows
    recorded before the failing macro step (the one from t = 0.2 s) are kept, as for FMI 2.0;
    the compiled step core and the Python step loop say it in the same words."""
    rows = run(tmp_path, f"step: 0.1\nstop_time: 1.0\ncomponents:\n  d:\n    fmu: {c_fmus['Dahlquist1']}\n"
                         f"    parameters: {{{parameter}: 0.25}}\n", "--core", core, code=1)
    err = capsys.readouterr().err
    status = "error" if parameter == "fail_at" else "discard"
    assert err.startswith(f"error: component 'd' ({c_fmus['Dahlquist1']}): fmiDoStep returned {status} at t = 0.2 s; "
                          f"the FMU logged: {logged}"), err
    assert list(rows["time"]) == pytest.approx([0.0, 0.1]) and list(rows["d.x"]) == [1.0, 0.9]
    m = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert "fmiDoStep" in m["error"]


def test_a_kept_slave_is_reset_with_fmiResetSlave_and_runs_again_the_same(c_fmus):
    """Reuse (a campaign's worker): the second run resets the instance and gives the same bits."""
    keep = fmi.Reuse()
    try:
        runs = []
        for _ in range(2):
            s = keep.load(c_fmus["Dahlquist1"], "d")
            s.instantiate()
            s.enter_initialization(0.0, 1.0)
            s.set_values({"k": 2.0})
            s.exit_initialization()
            ports = s.ports(["x"])
            xs = []
            for k in range(5):
                s.do_step(0.1 * k, 0.1)
                ports.read()
                xs.append(float(ports.ports[0].values[0]))
            runs.append(xs)
            s.close()
        assert runs[0] == runs[1] and runs[0][0] == 0.8 and runs[0][1] == pytest.approx(0.64, rel=1e-15)
        assert len(keep.idle) == 1  # one slave, loaded once
    finally:
        keep.close()


def test_a_checkpoint_of_an_fmi1_component_is_refused_saying_why(c_fmus, tmp_path, capsys):
    run(tmp_path, f"step: 0.1\nstop_time: 1.0\ncomponents:\n  d: {{fmu: {c_fmus['Dahlquist1']}}}\n",
        "--checkpoint-at", "0.5", code=2)
    err = capsys.readouterr().err.strip()
    assert "d (FMI 1.0 has no FMU state)" in err and err.count("\n") == 0, err


def test_the_strict_shell_refuses_what_fmi1_forbids(c_fmus, tmp_path):
    """The test FMUs are strict, so the tests above mean something: a step before
    initialization, a parameter set after it and a get before it are refused and logged."""
    s = fmi.load(c_fmus["Dahlquist1"], "d")
    try:
        s.instantiate()
        with pytest.raises(fmi.FMIError, match="fmiDoStep is not allowed in state instantiated"):
            s.do_step(0.0, 0.1)
        s.enter_initialization(0.0, 1.0)
        s.exit_initialization()
        with pytest.raises(fmi.FMIError, match="value reference 2 .R. is not an input"):
            s.set_values({"k": 2.0})
    finally:
        s.worst = 0
        s.close()


@pytest.mark.parametrize("ball", ["BouncingBall1", "BouncingBall"])
def test_a_model_that_chatters_at_a_zeno_point_fails_in_one_line_not_forever(c_fmus, tmp_path, capsys, ball):
    """The ball's impacts accumulate at t = t1 (1 + 2 e / (1 - e)) = 2.558 s (t1 = sqrt(2 h0 / g),
    e = 0.7): past it an integration would find ever more events. The master gives up after
    me.MAX_EVENTS_PER_STEP events in one macro step, at the Zeno point, FMI 1.0 and 2.0 alike."""
    from orchestration.fmi import me
    rows = run(tmp_path, f"step: 0.01\nstop_time: 3.0\ncomponents:\n  ball: {{fmu: {c_fmus[ball]}}}\n", code=1)
    err = capsys.readouterr().err.strip()
    zeno = np.sqrt(2 / 9.81) * (1 + 2 * 0.7 / 0.3)
    assert f"more than {me.MAX_EVENTS_PER_STEP} events in the macro step" in err and err.count("\n") == 0, err
    assert zeno - 0.02 < rows["time"][-1] < zeno


@pytest.mark.parametrize("model, number, named, at, logged", [
    ("BouncingBall", 1, "enterEventMode", 0.45, "fmi2EnterEventMode"),
    ("BouncingBall", 2, "fmi2NewDiscreteStates", 0, "fmi2NewDiscreteStates"),
    ("BouncingBall", 3, "enterContinuousTimeMode", 0, "fmi2EnterContinuousTimeMode"),
    ("BouncingBall", 4, "completedIntegratorStep", 0, "fmi2CompletedIntegratorStep"),
    ("BouncingBall", 5, "CVode", 0, "fmi2SetTime"),  # CVode sets the time first, in its right-hand side
    ("BouncingBall", 6, "CVode", 0, "fmi2GetDerivatives"),
    ("BouncingBall1", 1, "fmiInitialize", 0, "fmiInitialize"),
    ("BouncingBall1", 2, "fmiEventUpdate", 0.45, "fmiEventUpdate"),
    ("BouncingBall1", 3, "fmiCompletedIntegratorStep", 0, "fmiCompletedIntegratorStep"),
    ("BouncingBall1", 4, "CVode", 0, "fmiSetTime"),
    ("BouncingBall1", 5, "CVode", 0, "fmiGetDerivatives"),
    ("Dahlquist1", 1, "fmiInitializeSlave", 0, "fmiInitializeSlave"),
])
def test_each_calls_failure_is_named_with_the_fmus_words(c_fmus, tmp_path, capsys, model, number, named, at, logged):
    """The shells fail the call numbered fail_call on demand (tests/fmus/hooks.h): the run
    ends with exit 1 and one line naming the component, the call that failed, the time (of
    initialization, or the start of the macro step it failed in) and what the FMU logged,
    FMI 1.0 and 2.0, model exchange and co-simulation, in initialization and in a step (the
    ball's first impact, at 0.45 s, is its first event). CVode's failure names CVode's own
    words after the FMU's."""
    run(tmp_path, f"step: 0.01\nstop_time: 1.0\ncomponents:\n  c:\n    fmu: {c_fmus[model]}\n"
                  f"    parameters: {{fail_call: {number}}}\n", code=1)
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"error: component 'c' ({c_fmus[model]}): {named} returned error at t = {at:g} s; the FMU "
                          f"logged: injected failure in {logged}"), err
    assert err.count("\n") == 0, err
    if named == "CVode":
        assert " | CVode error (code " in err, err


def _initialized(path, values=(), on_log=None, **solver):
    s = fmi.load(path, "s", on_log=on_log, **({"interface": "model-exchange", "solver": solver} if solver else {}))
    s.instantiate()
    s.enter_initialization(0.0, 1.0)
    s.set_values(dict(values))
    s.exit_initialization()
    return s


@pytest.mark.parametrize("value", [True, False])
def test_a_boolean_is_fmi_true_or_fmi_false_and_a_string_utf8(c_fmus, value):
    """fmiBoolean is fmiTrue (1) or fmiFalse (0), nothing else (the strict shell refuses other
    chars); fmiString is a C string: UTF-8 in, read back as set."""
    s = _initialized(c_fmus["Feedthrough1"], {"bool_in": value, "string_in": "Hélène ∂"})
    try:
        ports = s.ports(["bool_out", "string_out"])
        ports.read()
        values = {name: ports.where[name][0].values[ports.where[name][1]] for name in ("bool_out", "string_out")}
        assert values == {"bool_out": int(value), "string_out": "Hélène ∂"}
    finally:
        s.close()


def test_the_fmus_log_reaches_the_callback_with_its_status_and_category(c_fmus):
    """fmiCallbackLogger(c, instanceName, status, category, message): each message reaches
    on_log as (slave, status, category, message), and the errors are counted; co-simulation
    and model exchange."""
    seen = []
    s = _initialized(c_fmus["Dahlquist1"], {"fail_at": 0.15}, on_log=lambda slave, *rest: seen.append(rest))
    try:
        s.do_step(0.0, 0.1)
        with pytest.raises(fmi.FMIError):
            s.do_step(0.1, 0.1)
        assert seen == [(3, "log", "fail_at = 0.15 s reached")] and s.errors_logged == 1
    finally:
        s.close()
    seen.clear()
    s = _initialized(c_fmus["BouncingBall1"], {"fail_call": 3}, on_log=lambda slave, *rest: seen.append(rest),
                     tolerance=1e-6)
    try:
        with pytest.raises(fmi.FMIError):
            s.do_step(0.0, 0.01)
        assert seen == [(3, "log", "injected failure in fmiCompletedIntegratorStep")] and s.errors_logged == 1
    finally:
        s.close()


def test_a_refused_time_at_initialization_names_fmi_set_time(c_fmus, tmp_path, capsys):
    """The test FMUs refuse a time before 0 (fmi1_shell.c): a model-exchange run from -0.5 s
    fails at its first call that takes the time, fmiSetTime, before initialization."""
    fmu = c_fmus["BouncingBall1"]
    run(tmp_path, f"step: 0.1\nstart_time: -0.5\nstop_time: 0.5\ncomponents:\n  b: {{fmu: {fmu}}}\n", code=1)
    assert capsys.readouterr().err.strip() == (f"error: component 'b' ({fmu}): fmiSetTime returned error at t = -0.5 s; "
                                               f"the FMU logged: fmiSetTime: a time before 0; nothing was written")


@pytest.mark.parametrize("steps", [0, 2])
def test_a_refused_set_names_the_call_and_the_time(c_fmus, steps):
    """The time the instance is at when the set comes: the end of the last step (0.2 s after
    two steps of 0.1 s from 0), where the next step will start."""
    s = _initialized(c_fmus["Dahlquist1"])
    try:
        for k in range(steps):
            s.do_step(0.1 * k, 0.1)
        with pytest.raises(fmi.FMIError) as e:
            s.set_values({"k": 2.0})
        at = 0.1 * steps
        assert str(e.value) == (f"component 's' ({c_fmus['Dahlquist1']}): fmiSetReal returned error at t = {at:g} s; "
                                "the FMU logged: value reference 2 (R) is not an input: it may be set only before "
                                "initialization")
    finally:
        s.worst = 3
        s.close()


def test_the_solver_settings_reach_the_model_exchange_slave(c_fmus):
    s = _initialized(c_fmus["BouncingBall1"], tolerance=1e-9, max_step=0.002)
    try:
        assert (s.tolerance, s.max_step) == (1e-9, 0.002)
    finally:
        s.close()


def test_a_model_exchange_instance_that_is_not_made_is_one_line(c_fmus, tmp_path):
    """fmiInstantiateModel gives NULL for another GUID (fmpy 0.3.32 returns quietly): one
    line, not a crash in the next call."""
    from test_fmi_world import _rewritten
    fmu = _rewritten(c_fmus["BouncingBall1"], tmp_path / "Other.fmu",
                     lambda xml: xml.replace(b'guid="', b'guid="another-', 1))
    s = fmi.load(fmu, "s", interface="model-exchange")
    try:
        with pytest.raises(fmi.FMIError) as e:
            s.instantiate()
        assert str(e.value) == (f"component 's' ({fmu}): fmiInstantiateModel returned error; the FMU logged: the GUID "
                                f"is not this FMU's")
    finally:
        s.close()
