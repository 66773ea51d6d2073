"""Scenario resolution (orchestration/resolve.py) in this process, on the C test FMUs: the
clock, the input tables (the FMI cross-check layout: continuous Real inputs interpolated,
the rest held, a time given twice taking its later row), changes, sampled periods, step
multiples, connections' factors, the recorded signals, the limits, the loop settings and
the order, each at its boundary, against values worked out by hand from the scenario text.
Every refusal is one line naming the key and what was expected (docs/scenarios.md)."""
import pytest

from orchestration.errors import ScenarioError
from orchestration.loops import DEFAULTS as LOOP_DEFAULTS
from orchestration.resolve import resolve
from orchestration.scenario import load


def resolved(tmp_path, text):
    path = tmp_path / "s.yaml"
    path.write_text(text)
    return resolve(load(path))


def refused(tmp_path, text, *words):
    with pytest.raises(ScenarioError) as raised:
        resolved(tmp_path, text)
    message = str(raised.value)
    assert "\n" not in message and message.startswith(str(tmp_path / "s.yaml")), message
    for w in words:
        assert w in message, message
    return message


def ft(c_fmus, entry="", clock="step: 0.1\nstop_time: 0.7\n", rest=""):
    """A scenario of one Feedthrough component ``ft`` (entry: more of its keys, indented)."""
    return f"{clock}components:\n  ft:\n    fmu: {c_fmus['Feedthrough']}\n{entry}{rest}"


# -- the clock ------------------------------------------------------------------------

def test_the_clock_is_start_step_and_a_whole_number_of_steps(c_fmus, tmp_path):
    s = resolved(tmp_path, ft(c_fmus, clock="step: 0.1\nstart_time: 0.5\nstop_time: 1.5\n"))
    assert (s.start_time, s.step, s.n_steps) == (0.5, 0.1, 10)
    # within 1e-9 of a step of a whole number of steps: the rounding of decimal times
    assert resolved(tmp_path, ft(c_fmus, clock="step: 0.1\nstop_time: 1.00000000005\n")).n_steps == 10


@pytest.mark.parametrize("clock, words", [
    ("step: 0.1\nstop_time: 1.0000000002\n", "stop_time = 1.0000000002: expected start_time + a whole number (>= 1) "
                                             "of steps of 0.1 s"),
    ("step: 0.1\nstart_time: 1.0\nstop_time: 1.0\n", "expected start_time + a whole number (>= 1)"),
    ("step: 0.1\nstart_time: 1.0\nstop_time: 0.9\n", "expected start_time + a whole number (>= 1)"),
    ("step: 0.0\nstop_time: 1.0\n", "step = 0.0: the macro step must be positive"),
    ("step: -0.1\nstop_time: 1.0\n", "step = -0.1: the macro step must be positive"),
    ("step: 0.1\nstop_time: .inf\n", "stop_time = inf: expected a finite number of seconds"),
    ("step: 0.1\nstart_time: .nan\nstop_time: 1.0\n", "start_time = nan: expected a finite number of seconds"),
])
def test_a_clock_that_is_not_a_whole_number_of_positive_steps_is_refused(c_fmus, tmp_path, clock, words):
    refused(tmp_path, ft(c_fmus, clock=clock), words)


@pytest.mark.parametrize("limits, ok", [("{max_steps: 7}", True), ("{max_steps: 6}", False),
                                        ("{max_recorded_values: 16}", True), ("{max_recorded_values: 15}", False)])
def test_the_limits_hold_at_their_values_and_not_one_more(c_fmus, tmp_path, limits, ok):
    """7 steps (8 rows) of one recorded signal: 8 x (1 + time) = 16 values."""
    text = ft(c_fmus, rest=f"record: [ft.real_out]\nlimits: {limits}\n")
    if ok:
        assert resolved(tmp_path, text).n_steps == 7
    elif "max_steps" in limits:
        refused(tmp_path, text, "7 macro steps, more than limits.max_steps = 6")
    else:
        refused(tmp_path, text, "8 rows x 2 columns = 16 recorded values (0.0 GiB), more than "
                                "limits.max_recorded_values = 15")


# -- input tables and changes ---------------------------------------------------------

def test_an_input_table_interpolates_continuous_reals_and_holds_the_rest(c_fmus, tmp_path):
    """Rows at 0, 0.25 (twice: the later row counts), 0.5; ticks every 0.1 s to 0.7 s. real_in
    (continuous): 0 -> 1 over [0, 0.25], then 3 -> 4 over [0.25, 0.5], held at 4 after.
    int_in (discrete): the row at or before each tick."""
    (tmp_path / "in.csv").write_text("time,real_in,int_in\n0.0,0,1\n0.25,1,2\n0.25,3,5\n0.5,4,7\n")
    s = resolved(tmp_path, ft(c_fmus, f"    input_file: {tmp_path / 'in.csv'}\n"))
    names, rows = s.components["ft"].input_table
    assert names == ["real_in", "int_in"]
    assert rows[:, 0] == pytest.approx([0.0, 0.4, 0.8, 3.2, 3.6, 4.0, 4.0, 4.0], abs=1e-12)
    assert list(rows[:, 1]) == [1, 1, 1, 5, 5, 7, 7, 7]
    values = s.components["ft"].values
    assert values["real_in"] == 0.0 and values["int_in"] == 1 and type(values["int_in"]) is int


def test_an_input_table_that_starts_late_holds_its_first_row_before_it(c_fmus, tmp_path):
    """First row at 0.15 s: ticks 0 and 0.1 hold it; then 2 -> 4 over [0.15, 0.35]."""
    (tmp_path / "in.csv").write_text("time,real_in\n0.15,2\n0.35,4\n")
    s = resolved(tmp_path, ft(c_fmus, f"    input_file: {tmp_path / 'in.csv'}\n", clock="step: 0.1\nstop_time: 0.4\n"))
    assert s.components["ft"].input_table[1][:, 0] == pytest.approx([2.0, 2.0, 2.5, 3.5, 4.0], abs=1e-12)
    assert s.components["ft"].values["real_in"] == 2.0


@pytest.mark.filterwarnings("error")  # numpy's warning of a table without rows too
@pytest.mark.parametrize("table, words", [
    ("time,int_in\n0,2.5\n", "row 2, column 'int_in': 2.5: expected a whole number from -2147483648 to 2147483647"),
    ("time,int_in\n0,2147483648\n", "row 2, column 'int_in': 2147483648.0: expected a whole number"),
    ("time,bool_in\n0,1\n1,2\n", "row 3, column 'bool_in': 2.0: expected 0 or 1 (a Boolean input)"),
    ("time,real_in\n0,1\n1,nan\n", "row 3, column 'real_in': nan: expected a finite number"),
    ("time,real_in\n0.5,1\n0.2,2\n", "the time decreases at row 3 (0.2 after 0.5)"),
    ("time,real_out\n0,1\n", "column 'real_out' names no input of 'ft'"),
    ("time,string_in\n0,1\n", "column 'string_in': String inputs do not come from files"),
    ("t,real_in\n0,1\n", "expected a header 'time' then input names"),
    ("time,real_in\n0,1,2\n", "expected a header 'time' then input names, and rows of as many numbers"),
    ("time,real_in\n0,one\n", "expected numbers under the header"),
    ("time,real_in\n", "expected a header 'time' then input names, and rows of as many numbers"),
])
def test_what_an_input_table_may_not_hold_is_named_by_row_and_column(c_fmus, tmp_path, table, words):
    (tmp_path / "in.csv").write_text(table)
    refused(tmp_path, ft(c_fmus, f"    input_file: {tmp_path / 'in.csv'}\n"), "components.ft.input_file", words)


def test_the_integer_range_holds_at_its_ends_in_a_table(c_fmus, tmp_path):
    (tmp_path / "in.csv").write_text("time,int_in\n0,-2147483648\n0.3,2147483647\n")
    rows = resolved(tmp_path, ft(c_fmus, f"    input_file: {tmp_path / 'in.csv'}\n")).components["ft"].input_table[1]
    assert list(rows[:, 0]) == [-2 ** 31] * 3 + [2 ** 31 - 1] * 5


def test_changes_take_effect_at_the_first_tick_at_or_after_their_time(c_fmus, tmp_path):
    """at 0.25 s: tick 3 (0.3 s); at 0.3 s (3 steps, 0.3 / 0.1 = 2.9999999999999996): tick 3;
    at 0.5 s: tick 5. A change at the start time is the input's start value."""
    s = resolved(tmp_path, ft(c_fmus, rest="changes:\n  - {at: 0.25, set: {ft.int_in: 4}}\n"
                                           "  - {at: 0.5, set: {ft.int_in: 6}}\n"
                                           "  - {at: 0.0, set: {ft.real_in: 2.0}}\n"
                                           "  - {at: 0.3, set: {ft.bool_in: true}}\n"))
    names, rows = s.components["ft"].input_table
    table = dict(zip(names, rows.T))
    assert list(table["int_in"]) == [0, 0, 0, 4, 4, 6, 6, 6]
    assert list(table["real_in"]) == [2.0] * 8 and s.components["ft"].values["real_in"] == 2.0
    assert list(table["bool_in"]) == [0, 0, 0, 1, 1, 1, 1, 1] and "bool_in" not in s.components["ft"].values


def test_a_later_change_of_the_same_input_wins_from_its_tick(c_fmus, tmp_path):
    s = resolved(tmp_path, ft(c_fmus, rest="changes:\n  - {at: 0.5, set: {ft.int_in: 6}}\n"
                                           "  - {at: 0.2, set: {ft.int_in: 4}}\n"))
    assert list(s.components["ft"].input_table[1][:, 0]) == [0, 0, 4, 4, 4, 6, 6, 6]


@pytest.mark.parametrize("change, words", [
    ("{at: 0.8, set: {ft.int_in: 1}}", "changes[0].at = 0.8: expected a time from 0 s to 0.7 s"),
    ("{at: -0.1, set: {ft.int_in: 1}}", "changes[0].at = -0.1: expected a time from 0 s to 0.7 s"),
    ("{at: .nan, set: {ft.int_in: 1}}", "changes[0].at = nan: expected a time"),
    ("{at: 0.1, set: {ft.real_param: 1.0}}", "changes[0].set.ft.real_param: ft.real_param is a parameter (Real); a "
                                            "change sets numeric inputs only"),
    ("{at: 0.1, set: {ft.string_in: a}}", "ft.string_in is a input (String); a change sets numeric inputs only"),
    ("{at: 0.1, set: {ft.int_in: 2147483648}}", "changes[0].set.ft.int_in: int_in is Integer; 2147483648 is outside [-2147483648, 2147483647]"),
    ("{at: 0.1, set: {ft.int_in: [1, 2]}}", "changes[0].set.ft.int_in: 2 values for 1 elements"),
])
def test_what_a_change_may_not_set_is_named(c_fmus, tmp_path, change, words):
    refused(tmp_path, ft(c_fmus, rest=f"changes:\n  - {change}\n"), words)


def test_a_change_of_an_input_from_the_table_or_a_connection_is_refused(c_fmus, tmp_path):
    (tmp_path / "in.csv").write_text("time,int_in\n0,1\n")
    refused(tmp_path, ft(c_fmus, f"    input_file: {tmp_path / 'in.csv'}\n",
                         rest="changes:\n  - {at: 0.1, set: {ft.int_in: 2}}\n"), "ft.int_in comes from the input file")
    refused(tmp_path, ft(c_fmus, rest=f"  d: {{fmu: {c_fmus['Dahlquist']}}}\nconnections: [d.x -> ft.real_in]\n"
                                      "changes:\n  - {at: 0.1, set: {ft.real_in: 2.0}}\n"),
            "changes[0].set.ft.real_in: ft.real_in is driven by d.x")


# -- components -----------------------------------------------------------------------

@pytest.mark.parametrize("name", ["1ft", "f-t", "ft.x", "f t"])
def test_a_component_name_is_an_identifier(c_fmus, tmp_path, name):
    refused(tmp_path, f"step: 0.1\nstop_time: 0.7\ncomponents:\n  '{name}': {{fmu: {c_fmus['Feedthrough']}}}\n",
            "a component name is ASCII letters, digits and '_', not starting with a digit")


@pytest.mark.parametrize("multiple, words", [
    ("0", "step_multiple = 0: expected a whole number >= 1"), ("-2", "step_multiple = -2: expected a whole number"),
    ("true", "step_multiple: True is not of type 'integer'"), ("1.5", "step_multiple: 1.5 is not of type 'integer'"),
    ("2", "step_multiple = 2: the run's 7 steps are not a whole number of steps of this component"),
])
def test_a_step_multiple_is_a_whole_divisor_of_the_run(c_fmus, tmp_path, multiple, words):
    refused(tmp_path, ft(c_fmus, f"    step_multiple: {multiple}\n"), f"components.ft.{words}")


def test_a_step_multiple_that_divides_the_run_is_kept(c_fmus, tmp_path):
    assert resolved(tmp_path, ft(c_fmus, "    step_multiple: 7\n")).components["ft"].step_multiple == 7


def test_a_sample_period_parameter_is_set_to_the_components_period(c_fmus, tmp_path):
    """step 0.1 s x step_multiple 2 = 0.2 s into the Real parameter named; a value given
    must agree within 1e-9 of the period."""
    clock = "step: 0.1\nstop_time: 0.8\n"
    entry = "    step_multiple: 2\n    sample_period_parameter: real_param\n"
    s = resolved(tmp_path, ft(c_fmus, entry, clock=clock))
    assert s.components["ft"].values["real_param"] == pytest.approx(0.2, abs=1e-15)
    s = resolved(tmp_path, ft(c_fmus, entry + "    parameters: {real_param: 0.2000000001}\n", clock=clock))
    assert s.components["ft"].values["real_param"] == 0.2000000001
    refused(tmp_path, ft(c_fmus, entry + "    parameters: {real_param: 0.2000000003}\n", clock=clock),
            "components.ft.parameters.real_param = 0.2 s, but the component steps every 0.2 s (step 0.1 s x "
            "step_multiple 2)")
    refused(tmp_path, ft(c_fmus, "    sample_period_parameter: int_param\n"),
            "components.ft.sample_period_parameter = 'int_param': expected a Real parameter of the FMU")
    refused(tmp_path, ft(c_fmus, "    sample_period_parameter: real_in\n"), "expected a Real parameter of the FMU")
    s = resolved(tmp_path, ft(c_fmus, "    sample_period_parameter: false\n"))
    assert "real_param" not in s.components["ft"].values


# -- connections, records, metrics ----------------------------------------------------

def test_a_connections_factor_and_offset_per_element_or_for_all(c_fmus, tmp_path):
    ss = c_fmus["StateSpace3"]
    text = (f"step: 0.1\nstop_time: 0.5\ncomponents:\n  a: {{fmu: {ss}}}\n  b: {{fmu: {ss}}}\nconnections:\n"
            "  - {from: a.y, to: b.u, factor: [1, 2.5, -1], offset: 0.5}\n")
    s = resolved(tmp_path, text)
    assert [(c.src_var, c.dst_var, c.factor, c.offset) for c in s.connections] == [
        ("y[1]", "u[1]", 1.0, 0.5), ("y[2]", "u[2]", 2.5, 0.5), ("y[3]", "u[3]", -1.0, 0.5)]
    assert all(type(c.factor) is float for c in s.connections)
    refused(tmp_path, text.replace("[1, 2.5, -1]", "[1, 2]"), "connections[0].factor: 2 values for 3 connected signals")
    refused(tmp_path, text.replace("[1, 2.5, -1]", "[1, true, 2]"), "connections[0].factor: expected finite numbers, "
                                                                    "not [1, True, 2]")
    refused(tmp_path, text.replace("offset: 0.5", "offset: .inf"), "connections[0].offset: expected finite numbers, "
                                                                   "not inf")


def test_by_default_every_numeric_output_is_recorded_in_listing_order_and_the_metrics_after(c_fmus, tmp_path):
    s = resolved(tmp_path, ft(c_fmus, rest=f"  d: {{fmu: {c_fmus['Dahlquist']}}}\n"))
    assert s.record == [("ft", "real_out"), ("ft", "int_out"), ("ft", "enum_out"), ("ft", "bool_out"), ("d", "x")]


@pytest.mark.parametrize("record, words", [
    ("[ft.string_out]", "record ft.string_out: String variables are not written to results.csv (numbers only)"),
    ("[ft.real_param]", "record ft.real_param: only outputs and connected inputs are recorded"),
    ("[ft.real_in]", "record ft.real_in: only outputs and connected inputs are recorded"),
    ("[ft.nothing]", "record 'ft.nothing': component 'ft' has no variable 'nothing'"),
    ("[nobody.x]", "record 'nobody.x': no component 'nobody'"),
    ("[ft]", "record 'ft': expected 'component.variable'"),
])
def test_what_cannot_be_recorded_is_named(c_fmus, tmp_path, record, words):
    refused(tmp_path, ft(c_fmus, rest=f"record: {record}\n"), words)


def test_a_connected_input_may_be_recorded(c_fmus, tmp_path):
    s = resolved(tmp_path, ft(c_fmus, rest=f"  d: {{fmu: {c_fmus['Dahlquist']}}}\nconnections: [d.x -> ft.real_in]\n"
                                           "record: [ft.real_in]\n"))
    assert s.record == [("ft", "real_in")]


def test_a_metric_is_a_six_vector(c_fmus, tmp_path):
    ss = c_fmus["StateSpace3"]
    refused(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  a: {{fmu: {ss}}}\nmetrics: {{actual: a.y}}\n",
            "metrics.actual = a.y: expected a 6-vector")


# -- loops, real time, order ----------------------------------------------------------

@pytest.mark.parametrize("loops, words", [
    ("{tolerance: 0}", "loops.tolerance = 0: expected a number > 0"),
    ("{tolerance: .inf}", "loops.tolerance = inf: expected a number > 0"),
    ("{max_iterations: 0}", "loops.max_iterations = 0: expected an integer >= 1"),
    ("{max_iterations: 2.0}", "loops.max_iterations = 2.0: expected an integer >= 1"),
    ("{max_iterations: true}", "loops.max_iterations: True is not of type 'integer'"),
    ("{relaxation: 0}", "loops.relaxation = 0: expected a number between 0 and 2"),
    ("{relaxation: 2}", "loops.relaxation = 2: expected a number between 0 and 2"),
    ("{relaxation: true}", "loops.relaxation: True is not of type 'number'"),
    ("{relaxation: -0.5}", "loops.relaxation = -0.5: expected a number between 0 and 2"),
])
def test_loop_settings_out_of_range_are_named(c_fmus, tmp_path, loops, words):
    refused(tmp_path, ft(c_fmus, rest=f"loops: {loops}\n"), words)


def test_loop_settings_at_their_bounds_are_kept_over_the_defaults(c_fmus, tmp_path):
    s = resolved(tmp_path, ft(c_fmus, rest="loops: {tolerance: 1.0e-300, max_iterations: 1, relaxation: 1.999}\n"))
    assert s.loop_settings == {**LOOP_DEFAULTS, "tolerance": 1e-300, "max_iterations": 1, "relaxation": 1.999}
    assert resolved(tmp_path, ft(c_fmus)).loop_settings == LOOP_DEFAULTS


@pytest.mark.parametrize("factor, expected", [(None, None), (1, 1.0), (0.001, 0.001)])
def test_a_real_time_factor_is_positive(c_fmus, tmp_path, factor, expected):
    s = resolved(tmp_path, ft(c_fmus, rest="" if factor is None else f"real_time: {factor}\n"))
    assert s.real_time == expected and (expected is None or type(s.real_time) is float)


@pytest.mark.parametrize("factor", ["0", "-1.0", ".inf"])
def test_a_real_time_factor_not_positive_and_finite_is_refused(c_fmus, tmp_path, factor):
    refused(tmp_path, ft(c_fmus, rest=f"real_time: {factor}\n"), "real_time = ", ": expected a factor > 0")


def test_the_order_under_gauss_seidel_follows_the_feedthrough(c_fmus, tmp_path):
    """b reads a's feedthrough output (Affine: y = k u + ...): a steps first, whatever the
    listing; a Dahlquist state output implies nothing."""
    text = (f"step: 0.1\nstop_time: 0.5\ncomponents:\n  b: {{fmu: {c_fmus['Affine']}}}\n"
            f"  a: {{fmu: {c_fmus['Affine']}}}\n  d: {{fmu: {c_fmus['Dahlquist']}}}\nconnections: [a.y -> b.u]\n")
    s = resolved(tmp_path, text)
    assert s.order.index("a") < s.order.index("b") and sorted(s.order) == ["a", "b", "d"] and s.loops == []
    assert resolved(tmp_path, text + "algorithm: jacobi\n").order is None
    assert resolved(tmp_path, text + "order: [b, d, a]\n").order == ["b", "d", "a"]
    refused(tmp_path, text + "order: [b, a]\n", "order must list every component once; missing ['d']")
    refused(tmp_path, text + "order: [b, a, e]\n", "order: no component 'e'")
