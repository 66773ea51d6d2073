"""Model exchange's event logic (orchestration/fmi/me.py) in this process, on the strict test
FMU tests/fmus/Events.c, whose events come at times the test chooses and which counts what
the master did: its event iterations (fmi2NewDiscreteStates), its completed integrator
steps, its evaluations of the equations. FMI 2.0.4 section 3.2.3 prescribes the sequence:
the initial event iteration after initialization, then Continuous-Time Mode; at a time,
state or step event, Event Mode, the discrete states updated, Continuous-Time Mode again;
terminateSimulation from the event iteration or fmi2CompletedIntegratorStep ends the run.
Every expected value below follows from x' = 1 and the event times given."""
import json

import numpy as np
import pytest
from test_fmi_world import _rewritten, run

from orchestration import fmi
from orchestration.fmi import me

RECORD = "record: [e.x, e.steps, e.iterations, e.t_event, e.evaluations]\n"


def events(tmp_path, fmu, parameters="{}", solver="", step=0.1, stop=1.0, code=0):
    rows = run(tmp_path, f"step: {step}\nstop_time: {stop}\ncomponents:\n  e: {{fmu: {fmu}, parameters: {parameters}"
                         f"{', solver: ' + solver if solver else ''}}}\n" + RECORD, code=code)
    metrics = tmp_path / "out" / "metrics.json"
    return rows, json.loads(metrics.read_text()) if metrics.exists() else None


def test_without_events_there_is_only_the_initial_event_iteration(c_fmus, tmp_path):
    """One iteration, at t = 0, for the whole run; the integrator's step is completed once per
    integration the master asks of CVode (to each communication point), and x = t."""
    rows, m = events(tmp_path, c_fmus["Events"])
    k = np.arange(11)
    assert list(rows["e.iterations"]) == [1.0] * 11 and list(rows["e.t_event"]) == [0.0] * 11
    assert list(rows["e.steps"]) == list(k.astype(float))
    assert rows["e.x"] == pytest.approx(rows["time"], abs=1e-12) and "stopped" not in m


def test_an_fmu_that_needs_no_completed_step_call_gets_none_and_no_events(c_fmus, tmp_path):
    """completedIntegratorStepNotNeeded="true" (FMI 2.0.4 section 3.3.1: the function need not
    be called): the master does not call it, and so sees no step event either."""
    fmu = _rewritten(c_fmus["Events"], tmp_path / "EventsNotNeeded.fmu", lambda xml: xml.replace(
        b'<ModelExchange modelIdentifier="Events"', b'<ModelExchange modelIdentifier="Events" '
        b'completedIntegratorStepNotNeeded="true"'))
    rows, _ = events(tmp_path, fmu, "{step_event_at: 0.35, step_terminate_at: 0.45}")
    assert list(rows["e.steps"]) == [0.0] * 11 and list(rows["e.iterations"]) == [1.0] * 11
    assert rows["e.x"] == pytest.approx(rows["time"], abs=1e-12)


def test_a_step_event_is_an_event_iteration_at_that_step(c_fmus, tmp_path):
    """step_event_at = 0.35 s: the first completed step at or after it ends at 0.4 s (one step
    per communication interval), where the master iterates once more and integrates on."""
    rows, m = events(tmp_path, c_fmus["Events"], "{step_event_at: 0.35}")
    t = rows["time"]
    assert list(rows["e.iterations"]) == [1.0 if tk < 0.35 else 2.0 for tk in t]
    assert list(rows["e.t_event"]) == [0.0 if tk < 0.35 else 0.4 for tk in t]
    assert rows["e.x"] == pytest.approx(t, abs=1e-12) and len(t) == 11 and "stopped" not in m


def test_a_time_event_that_asks_to_terminate_ends_the_run_at_its_time(c_fmus, tmp_path):
    """terminate_at = 0.45 s announced as nextEventTime: the master integrates to 0.45 s
    exactly, the event iteration there asks to terminate, and the run ends with the macro
    step (0.5 s), the FMU's last time 0.45 s."""
    rows, m = events(tmp_path, c_fmus["Events"], "{terminate_at: 0.45}")
    assert list(rows["time"]) == pytest.approx([0.0, 0.1, 0.2, 0.3, 0.4, 0.5])
    assert rows["e.x"][-1] == pytest.approx(0.45, abs=1e-12) and rows["e.t_event"][-1] == 0.45
    assert list(rows["e.iterations"]) == [1.0] * 5 + [2.0]
    assert m["stopped"] == "component 'e' asked to end the simulation (last successful time 0.45 s); " \
                           "the run ends at t = 0.5 s"


def test_a_completed_step_that_asks_to_terminate_ends_the_run_at_that_step(c_fmus, tmp_path):
    rows, m = events(tmp_path, c_fmus["Events"], "{step_terminate_at: 0.45}")
    assert list(rows["time"]) == pytest.approx([0.0, 0.1, 0.2, 0.3, 0.4, 0.5])
    assert list(rows["e.iterations"]) == [1.0] * 6  # terminated, not an event
    assert m["stopped"] == "component 'e' asked to end the simulation (last successful time 0.5 s); " \
                           "the run ends at t = 0.5 s"


def test_terminate_in_the_initial_event_iteration_is_an_error_before_any_row(c_fmus, tmp_path, capsys):
    fmu = c_fmus["Events"]
    rows, _ = events(tmp_path, fmu, "{terminate_at: 0}", code=1)
    err = capsys.readouterr().err.strip()
    assert err == f"error: component 'e' ({fmu}): the initial event iteration returned error at t = 0 s; the FMU " \
                  "logged: the model asked to terminate in its initial event iteration; nothing was written"
    assert rows is None


def test_max_step_bounds_the_integrators_steps(c_fmus, tmp_path):
    """max_step = 0.01 s over 1 s: at least 100 steps, so at least 100 evaluations of the
    equations; without it (the macro step, 0.5 s) CVode needs far fewer for x' = 1."""
    bounded, _ = events(tmp_path, c_fmus["Events"], solver="{max_step: 0.01}", step=0.5)
    free, _ = events(tmp_path, c_fmus["Events"], step=0.5)
    assert bounded["e.evaluations"][-1] >= 100 > free["e.evaluations"][-1]
    assert bounded["e.x"] == pytest.approx(bounded["time"], abs=1e-12)


@pytest.mark.parametrize("bound, fails", [(4, False), (3, True)])
def test_the_chatter_guard_allows_its_bound_of_events_in_a_step_and_not_one_more(c_fmus, tmp_path, capsys,
                                                                                 monkeypatch, bound, fails):
    """TimeEvent's events every 0.25 s: four in the one macro step [0, 1] (the last at its end)."""
    monkeypatch.setattr(me, "MAX_EVENTS_PER_STEP", bound)
    fmu = c_fmus["TimeEvent"]
    rows = run(tmp_path, f"step: 1.0\nstop_time: 1.0\ncomponents:\n  e: {{fmu: {fmu}}}\n", code=1 if fails else 0)
    err = capsys.readouterr().err.strip()
    if fails:
        assert err == f"error: component 'e' ({fmu}): the event iteration returned error at t = 1 s; the FMU logged: " \
                      f"more than 3 events in the macro step from t = 0 s (the last at t = 1 s): the model chatters, " \
                      f"as at a Zeno point; nothing was written"
    else:
        assert list(rows["e.count"]) == [0.0, 4.0] and err == ""


def test_a_failing_set_time_after_cvode_is_named_with_the_macro_steps_time(c_fmus, tmp_path, capsys):
    """fmi2SetTime refused at exactly 0.30000000000000004 s (0.2 + 0.1, the end of the third
    macro step), where the master sets the time CVode returned; CVode's own calls, inside
    the step, never land on it."""
    fmu = c_fmus["Events"]
    events(tmp_path, fmu, "{fail_set_time_at: 0.30000000000000004}", code=1)
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"error: component 'e' ({fmu}): setTime returned error at t = 0.2 s; the FMU logged: "
                          f"fmi2SetTime(0.30000000000000004) refused, as asked"), err
    assert err.count("\n") == 0


def _edge(H):
    """The master's tolerance of one time for another, at the end H of a step from 0."""
    return 1e-12 * max(1.0, abs(H))


@pytest.mark.parametrize("H, period, at_end", [
    (0.5, 0.5 - 0.5e-12, True), (0.5, 0.5 - 1.5e-12, False),      # eps = 1e-12 up to |t| = 1
    (100.0, 100.0 - 5e-11, True), (100.0, 100.0 - 2e-10, False),  # 1e-12 |t| beyond: 1e-10 at 100 s
    (0.5, 0.5 - _edge(0.5), True), (0.5, 0.5 + _edge(0.5), True),  # its bounds, exactly
    (0.5, 0.5 + 2 * _edge(0.5), False),
])
def test_an_announced_time_within_the_tolerance_of_a_steps_end_is_met_at_the_end(c_fmus, tmp_path, H, period,
                                                                                at_end):
    """TimeEvent announces its first event at `period` (nextEventTime). Within 1e-12 max(1, |t|)
    of the macro step's end it happens at the end, as the FMU sees the time (t_last = H);
    further before, at its own time; further after, not in this step."""
    fmu = c_fmus["TimeEvent"]
    rows = run(tmp_path, f"step: {H!r}\nstop_time: {H!r}\ncomponents:\n  e: {{fmu: {fmu}, "
                         f"parameters: {{period: {period!r}}}}}\n")
    if period < H and not at_end:
        assert (rows["e.count"][-1], rows["e.t_last"][-1]) == (1.0, period)
    else:
        assert (rows["e.count"][-1], rows["e.t_last"][-1]) == ((1.0, H) if at_end else (0.0, -1.0))


def test_an_fmi3_model_exchange_fmus_log_reaches_the_callback_and_a_refused_call_is_named(c_fmus):
    """FMI 3.0 section 3.2: fmi3UpdateDiscreteStates in Event Mode only. Asked in
    Continuous-Time Mode, the strict shell refuses it and logs why; the message reaches
    on_log (FMI 3.0's fmi3LogMessageCallback: status, category, message), and the failure
    names the call."""
    seen = []
    s = fmi.load(c_fmus["InputEvent3"], "e", on_log=lambda slave, *rest: seen.append(rest), interface="model-exchange")
    try:
        s.instantiate()
        s.enter_initialization(0.0, 1.0)
        s.exit_initialization()  # the initial event iteration, then Continuous-Time Mode
        assert seen == []
        with pytest.raises(fmi.FMIError) as raised:
            s._new_discrete_states()
        assert seen == [(3, "logStatusError", "fmi3UpdateDiscreteStates is not allowed in Continuous-Time Mode")]
        assert str(raised.value) == (f"component 'e' ({c_fmus['InputEvent3']}): fmi3UpdateDiscreteStates returned "
                                     f"error at t = 0 s; the FMU logged: fmi3UpdateDiscreteStates is not allowed in "
                                     f"Continuous-Time Mode")
        assert s.errors_logged == 1
    finally:
        s.close()
