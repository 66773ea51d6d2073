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


def refused(tmp_path, text, *words, at=None):
    """The one-line refusal of the scenario ``text``, with ``words`` in it; ``at``: a piece of
    the text on whose line the message must say the problem is (docs/scenarios.md: the
    file, the line, the key)."""
    with pytest.raises(ScenarioError) as raised:
        resolved(tmp_path, text)
    message = str(raised.value)
    line = "" if at is None else f":{next(i for i, l in enumerate(text.splitlines(), 1) if at in l)}:"
    assert "\n" not in message and message.startswith(f"{tmp_path / 's.yaml'}{line}"), message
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
    ("step: 0.1\nstart_time: 1.0\nstop_time: 1.0\n", "stop_time = 1.0: expected start_time + a whole number (>= 1)"),
    ("step: 0.1\nstart_time: 1.0\nstop_time: 0.9\n", "stop_time = 0.9: expected start_time + a whole number (>= 1)"),
    ("stop_time: 1.0\nstep: 0.0\n", "step = 0.0: the macro step must be positive"),  # step not on line 1
    ("stop_time: 1.0\nstep: -0.1\n", "step = -0.1: the macro step must be positive"),
    ("step: 0.1\nstop_time: .inf\n", "stop_time = inf: expected a finite number of seconds"),
    ("step: 0.1\nstart_time: .nan\nstop_time: 1.0\n", "start_time = nan: expected a finite number of seconds"),
])
def test_a_clock_that_is_not_a_whole_number_of_positive_steps_is_refused(c_fmus, tmp_path, clock, words):
    refused(tmp_path, ft(c_fmus, clock=clock), words, at=words.split(" =")[0].split(": ")[-1] + ":")


@pytest.mark.parametrize("limits, ok", [("{max_steps: 7}", True), ("{max_steps: 6}", False),
                                        ("{max_recorded_values: 16}", True), ("{max_recorded_values: 15}", False)])
def test_the_limits_hold_at_their_values_and_not_one_more(c_fmus, tmp_path, limits, ok):
    """7 steps (8 rows) of one recorded signal: 8 x (1 + time) = 16 values."""
    text = ft(c_fmus, rest=f"record: [ft.real_out]\nlimits: {limits}\n")
    if ok:
        assert resolved(tmp_path, text).n_steps == 7
    elif "max_steps" in limits:
        refused(tmp_path, text, "7 macro steps, more than limits.max_steps = 6", at="step:")
    else:
        refused(tmp_path, text, "8 rows x 2 columns = 16 recorded values (0.0 GiB), more than "
                                "limits.max_recorded_values = 15", at="record:")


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
    assert values["real_in"] == 0.0 and type(values["real_in"]) is float
    assert values["int_in"] == 1 and type(values["int_in"]) is int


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
    refused(tmp_path, ft(c_fmus, f"    input_file: {tmp_path / 'in.csv'}\n"), "components.ft.input_file", words,
            at="input_file:")


def test_the_integer_range_holds_at_its_ends_in_a_table(c_fmus, tmp_path):
    (tmp_path / "in.csv").write_text("time,int_in\n0,-2147483648\n0.3,2147483647\n")
    rows = resolved(tmp_path, ft(c_fmus, f"    input_file: {tmp_path / 'in.csv'}\n")).components["ft"].input_table[1]
    assert list(rows[:, 0]) == [-2 ** 31] * 3 + [2 ** 31 - 1] * 5


def test_changes_take_effect_at_the_first_tick_at_or_after_their_time(c_fmus, tmp_path):
    """at 0.25 s: tick 3 (0.3 s); at 0.3 s (3 steps, 0.3 / 0.1 = 2.9999999999999996): tick 3;
    at 0.5 s: tick 5. A change at the start time is the input's start value."""
    s = resolved(tmp_path, ft(c_fmus, rest="changes:\n  - {at: 0.25, set: {ft.int_in: 4}}\n"
                                           "  - {at: 0.5, set: {ft.int_in: 6}}\n"
                                           "  - {at: 0.0, set: {ft.real_in: 2.5}}\n"
                                           "  - {at: 0.3, set: {ft.bool_in: true}}\n"
                                           "  - {at: 0.7, set: {ft.enum_in: 2}}\n"))  # at the stop time: its row
    names, rows = s.components["ft"].input_table
    table = dict(zip(names, rows.T))
    assert list(table["int_in"]) == [0, 0, 0, 4, 4, 6, 6, 6] and list(table["enum_in"]) == [1] * 7 + [2]
    assert list(table["real_in"]) == [2.5] * 8 and s.components["ft"].values["real_in"] == 2.5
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
    refused(tmp_path, ft(c_fmus, rest=f"changes:\n  - {{at: 0.1, set: {{ft.int_in: 1}}}}\n  - {change}\n"),
            words.replace("changes[0]", "changes[1]"), at=change)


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
    refused(tmp_path, f"step: 0.1\nstop_time: 0.7\ncomponents:\n  ok: {{fmu: {c_fmus['Dahlquist']}}}\n"
                      f"  '{name}': {{fmu: {c_fmus['Feedthrough']}}}\n",
            "a component name is ASCII letters, digits and '_', not starting with a digit", at=name)


@pytest.mark.parametrize("multiple, words", [
    ("0", "step_multiple = 0: expected a whole number >= 1"), ("-2", "step_multiple = -2: expected a whole number"),
    ("true", "step_multiple: True is not of type 'integer'"), ("1.5", "step_multiple: 1.5 is not of type 'integer'"),
    ("2", "step_multiple = 2: the run's 7 steps are not a whole number of steps of this component"),
])
def test_a_step_multiple_is_a_whole_divisor_of_the_run(c_fmus, tmp_path, multiple, words):
    refused(tmp_path, ft(c_fmus, f"    step_multiple: {multiple}\n"), f"components.ft.{words}", at="step_multiple:")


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
    refused(tmp_path, ft(c_fmus, entry + "    parameters:\n      real_in: 1.0\n      real_param: 0.2000000003\n",
                         clock=clock),
            "components.ft.parameters.real_param = 0.2 s, but the component steps every 0.2 s (step 0.1 s x "
            "step_multiple 2)", at="real_param: 0.2000000003")
    refused(tmp_path, ft(c_fmus, "    sample_period_parameter: real_parm\n"),
            "sample_period_parameter = 'real_parm': expected a Real parameter of the FMU (did you mean 'real_param' ",
            at="sample_period_parameter:")
    refused(tmp_path, ft(c_fmus, "    sample_period_parameter: int_param\n"),
            "components.ft.sample_period_parameter = 'int_param': expected a Real parameter of the FMU",
            at="sample_period_parameter:")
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
    refused(tmp_path, ft(c_fmus, rest=f"record: {record}\n"), words, at="record:")


def test_a_connected_input_may_be_recorded(c_fmus, tmp_path):
    s = resolved(tmp_path, ft(c_fmus, rest=f"  d: {{fmu: {c_fmus['Dahlquist']}}}\nconnections: [d.x -> ft.real_in]\n"
                                           "record: [ft.real_in]\n"))
    assert s.record == [("ft", "real_in")]


def test_a_metric_is_a_six_vector(c_fmus, fmus, tmp_path):
    ss = c_fmus["StateSpace3"]
    refused(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  a: {{fmu: {ss}}}\nmetrics: {{actual: a.y}}\n",
            "metrics.actual = a.y: expected a 6-vector", at="metrics:")
    refused(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  a: {{fmu: {ss}}}\nmetrics: {{actual: b.y}}\n",
            "metrics.actual 'b.y': no component 'b'", at="metrics:")
    refused(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  a: {{fmu: {ss}}}\n  p: {{fmu: {fmus['UnderwaterVehicle']}}}\n"
                      f"metrics:\n  reference: p.eta\n  actual: b.y\n", "metrics.actual 'b.y': no component 'b'",
            at="actual: b.y")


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
    refused(tmp_path, ft(c_fmus, rest=f"loops: {loops}\n"), words, at="loops:")
    if "=" in words:  # a block mapping: the key's own line
        key, value = loops.strip("{}").split(": ")
        refused(tmp_path, ft(c_fmus, rest=f"loops:\n  solver: newton\n  {key}: {value}\n"), words, at=f"{key}: {value}")


def test_loop_settings_at_their_bounds_are_kept_over_the_defaults(c_fmus, tmp_path):
    s = resolved(tmp_path, ft(c_fmus, rest="loops: {tolerance: 1.0e-300, max_iterations: 1, relaxation: 1.999}\n"))
    assert s.loop_settings == {**LOOP_DEFAULTS, "tolerance": 1e-300, "max_iterations": 1, "relaxation": 1.999}
    assert resolved(tmp_path, ft(c_fmus, rest="loops: {relaxation: 0.001}\n")).loop_settings["relaxation"] == 0.001
    assert resolved(tmp_path, ft(c_fmus)).loop_settings == LOOP_DEFAULTS


@pytest.mark.parametrize("factor, expected", [(None, None), (1, 1.0), (0.001, 0.001)])
def test_a_real_time_factor_is_positive(c_fmus, tmp_path, factor, expected):
    s = resolved(tmp_path, ft(c_fmus, rest="" if factor is None else f"real_time: {factor}\n"))
    assert s.real_time == expected and (expected is None or type(s.real_time) is float)


@pytest.mark.parametrize("factor", ["0", "-1.0", ".inf"])
def test_a_real_time_factor_not_positive_and_finite_is_refused(c_fmus, tmp_path, factor):
    refused(tmp_path, ft(c_fmus, rest=f"real_time: {factor}\n"), "real_time = ", ": expected a factor > 0 (1.0: the "
            "simulation runs as fast as the wall clock)", at="real_time:")


def test_the_order_under_gauss_seidel_follows_the_feedthrough(c_fmus, tmp_path):
    """b reads a's feedthrough output (Affine: y = k u + ...): a steps first, whatever the
    listing; a Dahlquist state output implies nothing."""
    text = (f"step: 0.1\nstop_time: 0.5\ncomponents:\n  b: {{fmu: {c_fmus['Affine']}}}\n"
            f"  a: {{fmu: {c_fmus['Affine']}}}\n  d: {{fmu: {c_fmus['Dahlquist']}}}\nconnections: [a.y -> b.u]\n")
    s = resolved(tmp_path, text)
    assert s.order.index("a") < s.order.index("b") and sorted(s.order) == ["a", "b", "d"] and s.loops == []
    assert resolved(tmp_path, text + "algorithm: jacobi\n").order is None
    assert resolved(tmp_path, text + "order: [b, d, a]\n").order == ["b", "d", "a"]
    refused(tmp_path, text + "order: [b, a]\n", "order must list every component once; missing ['d']", at="order:")
    refused(tmp_path, text + "order: [b, a, e]\n", "order: no component 'e'", at="order:")


# -- what each component's entry becomes ------------------------------------------------

def test_a_components_spec_holds_what_its_entry_and_its_fmu_say(c_fmus, c_fmu_builder, tmp_path):
    """Feedthrough's outputs each depend on their input (its ModelStructure); a C FMU is not
    sampled unless the entry says so (only this project's FMUs declare it, by annotation);
    runs in the master unless told; a source-code FMU is compiled, a binary one is not;
    an FMU with model exchange only runs as model exchange."""
    scale = c_fmu_builder.source_fmu("Scale3", tmp_path)
    s = resolved(tmp_path, ft(c_fmus, rest=f"  d: {{fmu: {c_fmus['Dahlquist']}, sampled: true, runs_in: sandbox}}\n"
                                           f"  sc: {{fmu: {scale}}}\n  b: {{fmu: {c_fmus['BouncingBall']}}}\n"))
    f, d, sc, b = (s.components[c] for c in ("ft", "d", "sc", "b"))
    assert f.feedthrough["real_out"] == ["real_in"] and f.feedthrough["int_out"] == ["int_in"]
    assert (f.sampled, d.sampled, f.runs_in, d.runs_in) == (False, True, "master", "sandbox")
    assert f.compiled is None and sc.compiled is not None and sc.compiled.exists() and sc.compiled != scale
    assert (f.interface, b.interface, d.interface) == ("co-simulation", "model-exchange", "co-simulation")


def test_our_fmus_declare_themselves_sampled(fmus, tmp_path):
    s = resolved(tmp_path, f"step: 0.01\nstop_time: 0.05\ncomponents:\n  c: {{fmu: {fmus['TDCController']}}}\n"
                           f"  r: {{fmu: {fmus['HelixTrajectory']}, sampled: false}}\n")
    assert (s.components["c"].sampled, s.components["r"].sampled) == (True, False)


@pytest.mark.parametrize("content, words", [
    (b"not a zip", "not a readable FMU (a zip file)"),
    (None, "no FMU file"),
])
def test_an_fmu_file_that_is_not_one_is_named(c_fmus, tmp_path, content, words):
    path = tmp_path / "bad.fmu"
    if content is not None:
        path.write_bytes(content)
    refused(tmp_path, f"step: 0.1\nstop_time: 0.7\ncomponents:\n  ft:\n    fmu: {path}\n", "components.ft.fmu: ", words,
            at="fmu:")


def test_a_zip_without_a_model_description_is_not_a_readable_fmu(tmp_path):
    import zipfile
    with zipfile.ZipFile(tmp_path / "empty.fmu", "w") as z:
        z.writestr("readme.txt", "nothing")
    refused(tmp_path, f"step: 0.1\nstop_time: 0.7\ncomponents:\n  ft:\n    fmu: {tmp_path / 'empty.fmu'}\n",
            f"components.ft.fmu: {tmp_path / 'empty.fmu'} is not a readable FMU: ", at="fmu:")


@pytest.mark.parametrize("entry, words, at", [
    ("    interface: model-exchange\n", "components.ft.fmu: FT has no model-exchange interface", "fmu:"),
    ("INTERFACE_FIRST", "components.ft.fmu: FT has no model-exchange interface", "fmu:"),
    ("    solver: {tolerance: 1.0e-6}\n", "components.ft.solver: only a model-exchange component has a solver",
     "solver:"),
])
def test_an_interface_the_fmu_lacks_or_a_solver_without_one_is_named(c_fmus, tmp_path, entry, words, at):
    text = ft(c_fmus, entry) if entry != "INTERFACE_FIRST" else (  # fmu: not the entry's first line
        f"step: 0.1\nstop_time: 0.7\ncomponents:\n  ft:\n    interface: model-exchange\n    fmu: {c_fmus['Feedthrough']}\n")
    refused(tmp_path, text, words.replace("FT", str(c_fmus["Feedthrough"])), at=at)


@pytest.mark.parametrize("solver, expected", [("{}", {}), ("{tolerance: 1.0e-9, max_step: 1}", {"tolerance": 1e-9,
                                                                                               "max_step": 1.0})])
def test_a_model_exchange_solver_takes_positive_numbers(c_fmus, tmp_path, solver, expected):
    s = resolved(tmp_path, f"step: 0.1\nstop_time: 0.7\ncomponents:\n  b:\n    fmu: {c_fmus['BouncingBall']}\n"
                           f"    solver: {solver}\n")
    assert s.components["b"].solver == expected and all(type(v) is float for v in s.components["b"].solver.values())
    refused(tmp_path, f"step: 0.1\nstop_time: 0.7\ncomponents:\n  b:\n    fmu: {c_fmus['BouncingBall']}\n"
                      f"    solver: {{max_step: 0}}\n", "components.b.solver.max_step = 0: expected a positive number",
            at="solver:")


def test_a_structural_parameter_sizes_the_arrays(c_fmus, tmp_path):
    """StateSpace3's n (FMI 3.0 structuralParameter, 3 by default) sizes u, y and x0."""
    ss = c_fmus["StateSpace3"]
    s = resolved(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  a:\n    fmu: {ss}\n    parameters: {{n: 2}}\n")
    assert s.components["a"].names.expand("y") == ["y[1]", "y[2]"] and s.components["a"].names.shape_of["y"] == (2,)
    assert resolved(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  a: {{fmu: {ss}}}\n"
                    ).components["a"].names.expand("y") == ["y[1]", "y[2]", "y[3]"]


def test_a_nested_list_fills_a_matrix_row_by_row(c_fmus, tmp_path):
    ss = c_fmus["StateSpace3"]
    s = resolved(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  a:\n    fmu: {ss}\n"
                           f"    parameters: {{A: [[1, 2, 3], [4, 5, 6], [7, 8, 9]]}}\n")
    values = s.components["a"].values
    assert [values[f"A[{i},{j}]"] for i in (1, 2, 3) for j in (1, 2, 3)] == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0,
                                                                            9.0]


@pytest.mark.parametrize("parameters, words", [
    ("{A: [[1, 2], [3, 4]]}", "components.a.parameters.A: a nested list needs a 2-D array variable of that shape "
                              "(A is (3, 3))"),
    ("{A: [[1, 2, 3], [4, 5, 6], [7, 8]]}", "(A is (3, 3))"),
    ("{x0: [[1], [2], [3]]}", "a nested list needs a 2-D array variable of that shape (x0 is (3,))"),
    ("{x0: [1.0, 2.0]}", "components.a.parameters.x0: 2 values for x0[1..3]: vector shorthand needs one value per "
                         "element"),
    ("{x0: 1.0}", "components.a.parameters.x0: 'x0' is a vector x0[1..3]; give a list"),
    ("{y: [1, 2, 3]}", "components.a.parameters.y: 'y[1]' is output (continuous); only parameters and inputs take "
                       "values"),
    ("{nothing: 1}", "components.a.parameters.nothing: 'a' has no variable 'nothing'"),
])
def test_what_a_parameter_may_not_be_given_is_named(c_fmus, tmp_path, parameters, words):
    refused(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  a:\n    fmu: {c_fmus['StateSpace3']}\n"
                      f"    parameters: {parameters}\n", words, at="parameters:")


def test_the_scenarios_seed_goes_to_a_seed_parameter_unless_given(fmus, tmp_path):
    sensors = fmus["NavigationSensors"]
    s = resolved(tmp_path, f"step: 0.01\nstop_time: 0.05\nseed: 11\ncomponents:\n  s: {{fmu: {sensors}}}\n"
                           f"  t: {{fmu: {sensors}, parameters: {{seed: 5}}}}\n")
    assert (s.components["s"].values["seed"], s.components["t"].values["seed"], s.seed) == (11, 5, 11)
    s = resolved(tmp_path, f"step: 0.01\nstop_time: 0.05\ncomponents:\n  s: {{fmu: {sensors}}}\n")
    assert "seed" not in s.components["s"].values and s.seed is None


def test_structured_names_are_vectors_and_a_metric_of_six_is_recorded_after_the_rest(fmus, tmp_path):
    """FMI 2.0 structured names eta[1] .. eta[6] (section 2.2.9) make the vector eta."""
    plant = fmus["UnderwaterVehicle"]
    s = resolved(tmp_path, f"step: 0.01\nstop_time: 0.05\ncomponents:\n  p: {{fmu: {plant}}}\n"
                           f"metrics: {{actual: p.eta}}\nrecord: ['p.nu[1]']\n")
    eta = [f"eta[{i}]" for i in range(1, 7)]
    assert s.components["p"].names.expand("eta") == eta and s.metrics == {"actual": [("p", e) for e in eta]}
    assert s.record == [("p", "nu[1]")] + [("p", e) for e in eta]


def test_an_empty_input_file_and_a_late_decrease_are_named(c_fmus, tmp_path):
    (tmp_path / "in.csv").write_text("")
    refused(tmp_path, ft(c_fmus, f"    input_file: {tmp_path / 'in.csv'}\n"), "expected a header 'time' then input names",
            at="input_file:")
    (tmp_path / "in.csv").write_text("time,real_in\n0,1\n0.5,2\n0.2,3\n")  # rises, then falls at row 4
    refused(tmp_path, ft(c_fmus, f"    input_file: {tmp_path / 'in.csv'}\n"), "the time decreases at row 4 (0.2 after 0.5)",
            at="input_file:")


def test_a_tables_boolean_is_a_boolean_and_an_input_before_its_first_change_keeps_its_start(c_fmus, tmp_path):
    """bool_in from a table: its start value True (not the number 1); enum_in's start value is
    1 in the model description: held until the change at 0.3 s."""
    (tmp_path / "in.csv").write_text("time,bool_in\n0,1\n0.5,0\n")  # both of a Boolean's values
    s = resolved(tmp_path, ft(c_fmus, f"    input_file: {tmp_path / 'in.csv'}\n",
                              rest="changes:\n  - {at: 0.3, set: {ft.enum_in: 3}}\n"))
    spec = s.components["ft"]
    assert spec.values["bool_in"] is True
    names, rows = spec.input_table
    assert list(rows[:, names.index("enum_in")]) == [1, 1, 1, 3, 3, 3, 3, 3]


def test_a_sample_period_is_set_in_every_component_that_has_the_parameter(c_fmus, tmp_path):
    """d has no sample_period parameter (skipped); ft, listed after it, gets its period."""
    s = resolved(tmp_path, f"step: 0.1\nstop_time: 0.8\ncomponents:\n  d: {{fmu: {c_fmus['Dahlquist']}}}\n"
                           f"  ft: {{fmu: {c_fmus['Feedthrough']}, sample_period_parameter: real_param, "
                           f"step_multiple: 4}}\n")
    assert s.components["ft"].values["real_param"] == pytest.approx(0.4, abs=1e-15)
    assert "sample_period" not in s.components["d"].values


@pytest.mark.parametrize("connection, words", [
    ("d.x->ft.real_in->ft.int_in", "connection 'd.x->ft.real_in->ft.int_in': expected one "
                                   "'component.output -> component.input'"),  # the schema's pattern lets it by
    ("e.x -> ft.real_in", "connection from 'e.x': no component 'e'"),
    ("d.x -> ft.nothing", "connection to 'ft.nothing': component 'ft' has no variable 'nothing' (did you mean "
                          "'string_in'?)"),
    ("ft.real_in -> d.k", "connection ft.real_in -> d.k: ft.real_in is input, not an output (an input connected to "
                          "an input)"),
    ("ft.real_param -> ft.real_in", "ft.real_param is parameter, not an output"),
    ("d.x -> ft.real_out", "connection d.x -> ft.real_out: ft.real_out is output, not an input"),
])
def test_what_a_connection_may_not_join_is_named(c_fmus, tmp_path, connection, words):
    message = refused(tmp_path, ft(c_fmus, rest=f"  d: {{fmu: {c_fmus['Dahlquist']}}}\nconnections:\n  - {connection}\n"),
                      words, at=f"- {connection}")
    assert message.endswith(words), message  # nothing after: an input's hint only for an input


def test_a_connection_as_a_mapping_takes_factor_1_and_offset_0_by_default(c_fmus, tmp_path):
    s = resolved(tmp_path, ft(c_fmus, rest=f"  d: {{fmu: {c_fmus['Dahlquist']}}}\n"
                                           "connections:\n  - {from: d.x, to: ft.real_in}\n"))
    (c,) = s.connections
    assert (c.src, c.src_var, c.dst, c.dst_var, c.factor, c.offset) == ("d", "x", "ft", "real_in", 1.0, 0.0)


def test_an_algebraic_loop_is_found_and_what_the_master_cannot_solve_is_named(c_fmus, tmp_path):
    """a.y = k a.u + .. feeds b.u and b.y feeds a.u: both outputs depend on their inputs (Affine's
    ModelStructure), a loop the master solves (Newton by default); refused when asked, through
    a sampled component, or across step multiples."""
    affine = c_fmus["Affine"]
    text = (f"step: 0.1\nstop_time: 0.4\ncomponents:\n  a: {{fmu: {affine}}}\n  b: {{fmu: {affine}}}\n"
            f"connections: [a.y -> b.u, b.y -> a.u]\n")
    s = resolved(tmp_path, text)
    assert [sorted(m) for m in s.loops] == [["a", "b"]] and sorted(s.order) == ["a", "b"]
    loop = "the connections a.y -> b.u, b.y -> a.u form a loop: each of"
    refused(tmp_path, text + "loops: {solver: refuse}\n", loop, "and loops: {solver: refuse} refuses it",
            at="connections:")
    refused(tmp_path, text.replace(f"  b: {{fmu: {affine}}}", f"  b: {{fmu: {affine}, sampled: true}}"), loop,
            "through the sampled component 'b'", at="connections:")
    refused(tmp_path, text.replace(f"  b: {{fmu: {affine}}}", f"  b: {{fmu: {affine}, step_multiple: 2}}"), loop,
            "whose components have different step multiples", at="connections:")


def test_an_fmu_that_may_be_instantiated_once_per_process_is_refused_twice_unless_in_its_own(c_fmus, tmp_path):
    from test_fmi_world import _rewritten
    once = _rewritten(c_fmus["Dahlquist"], tmp_path / "Once.fmu", lambda xml: xml.replace(
        b'<CoSimulation modelIdentifier="Dahlquist"', b'<CoSimulation modelIdentifier="Dahlquist" '
        b'canBeInstantiatedOnlyOncePerProcess="true"'))
    text = f"step: 0.1\nstop_time: 0.4\ncomponents:\n  a: {{fmu: {once}}}\n  b: {{fmu: {once}}}\n"
    refused(tmp_path, text, "components.b: Once.fmu declares canBeInstantiatedOnlyOncePerProcess, and 'a' already "
                            "uses it", at="  b:")
    assert sorted(resolved(tmp_path, text.replace(f"  b: {{fmu: {once}}}", f"  b: {{fmu: {once}, runs_in: sandbox}}")
                           ).components) == ["a", "b"]


def test_a_windows_only_fmu_has_its_wine_server_made_at_resolution_and_its_failure_named(c_fmus, tmp_path,
                                                                                           monkeypatch):
    """How each FMU runs is decided before any run; for one that runs under wine, that is
    when its server and prefix are made (wine.prepare), so a failure there is the
    component's one-line refusal, not an error midway through a campaign. The binary is
    not run: only its folder (binaries/win64) and file name decide the way."""
    import zipfile

    from orchestration.errors import BadInput
    from orchestration.fmi import binaries
    from orchestration.remote import wine
    win = tmp_path / "Counter.fmu"
    with zipfile.ZipFile(c_fmus["Counter"]) as src, zipfile.ZipFile(win, "w") as dst:
        for name in src.namelist():
            if not name.startswith("sources/"):
                dst.writestr(name.replace("binaries/linux64/Counter.so", "binaries/win64/Counter.dll"), src.read(name))
    monkeypatch.setattr(binaries, "wine_missing", lambda: None)  # as on a machine with wine
    made = []
    monkeypatch.setattr(wine, "prepare", lambda platform="win64": made.append(platform))
    def text(fmu):
        return f"step: 0.1\nstop_time: 0.2\ncomponents:\n  c: {{fmu: {fmu}}}\n"
    assert resolved(tmp_path, text(c_fmus["Counter"])).components["c"].way == "binary" and made == []
    c = resolved(tmp_path, text(win)).components["c"]
    assert (c.way, c.compiled, made) == ("wine", None, ["win64"])

    def broken(platform="win64"):
        raise BadInput("wine could not make its prefix")
    monkeypatch.setattr(wine, "prepare", broken)
    refused(tmp_path, text(win), "components.c.fmu: wine could not make its prefix", at="  c:")


def test_a_dotted_variable_name_is_the_part_after_the_components(c_fmus, tmp_path):
    """A Modelica FMU's variables are dotted (body.r_0[1]): 'ft.sub.real_out' is component ft,
    variable sub.real_out."""
    from test_fmi_world import _rewritten
    dotted = _rewritten(c_fmus["Feedthrough"], tmp_path / "Dotted.fmu",
                        lambda xml: xml.replace(b'name="real_out"', b'name="sub.real_out"'))
    s = resolved(tmp_path, f"step: 0.1\nstop_time: 0.3\ncomponents:\n  ft: {{fmu: {dotted}}}\nrecord: [ft.sub.real_out]\n")
    assert s.record == [("ft", "sub.real_out")]


def test_an_array_element_belongs_to_its_array(c_fmus, tmp_path):
    s = resolved(tmp_path, f"step: 0.1\nstop_time: 0.3\ncomponents:\n  a: {{fmu: {c_fmus['StateSpace3']}}}\n")
    names = s.components["a"].names
    assert (names.base("y[2]"), names.base("A[1,3]"), names.base("n")) == ("y", "A", "n")


def test_an_input_before_its_first_change_keeps_the_start_value_its_description_gives(c_fmus, tmp_path):
    """int_in's start 4 (FMI 2.0, read by fmpy as text), an FMI 3.0 array element's (u[2] of
    StateSpace3: 0 0 0)."""
    from test_fmi_world import _rewritten
    four = _rewritten(c_fmus["Feedthrough"], tmp_path / "Four.fmu", lambda xml: xml.replace(
        b'name="int_in" valueReference="0" causality="input" variability="discrete"><Integer start="0"/>',
        b'name="int_in" valueReference="0" causality="input" variability="discrete"><Integer start="4"/>'))
    s = resolved(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  ft: {{fmu: {four}}}\n"
                           f"  a: {{fmu: {c_fmus['StateSpace3']}}}\n"
                           "changes:\n  - {at: 0.3, set: {ft.int_in: 2, 'a.u[2]': 1.5}}\n")
    assert list(s.components["ft"].input_table[1][:, 0]) == [4, 4, 4, 2, 2, 2]
    assert list(s.components["a"].input_table[1][:, 0]) == [0.0, 0.0, 0.0, 1.5, 1.5, 1.5]


@pytest.mark.parametrize("model, out, inp, words", [
    # torn where a, listed first, reads b, listed after it
    ("Feedthrough", "int_out", "int_in", "torn at b.int_out -> a.int_in, an Integer input: the master iterates Real "
                                          "(Float64) variables only"),
    ("Feedthrough", "bool_out", "bool_in", "torn at b.bool_out -> a.bool_in, a Boolean input"),
    ("Feedthrough3", "float64_out", "float64_in", None),  # a Float64 loop, solved
])
def test_a_loop_torn_at_a_connection_that_is_not_real_is_refused(c_fmus, tmp_path, model, out, inp, words):
    fmu = c_fmus[model]
    text = (f"step: 0.1\nstop_time: 0.3\ncomponents:\n  a: {{fmu: {fmu}}}\n  b: {{fmu: {fmu}}}\n"
            f"connections: [a.{out} -> b.{inp}, b.{out} -> a.{inp}]\n")
    if words is None:
        assert [sorted(m) for m in resolved(tmp_path, text).loops] == [["a", "b"]]
        return
    message = refused(tmp_path, text, words, at="connections:")
    assert message.endswith("or run it with algorithm: jacobi (every component steps with the outputs of the last "
                            "communication point: a delay of one step on each connection), or an order: of your own "
                            "(a delay of one step on the connections against it)"), message


def test_the_structure_has_the_scenarios_name_and_more_refusals_by_their_line(c_fmus, tmp_path):
    s = resolved(tmp_path, "name: pair_run\n" + ft(c_fmus))
    assert s.name == "pair_run" and s.file == str(tmp_path / "s.yaml")
    refused(tmp_path, ft(c_fmus, rest="changes:\n  - {at: 0.1, set: {nobody.x: 1}}\n"),
            "changes[0].set 'nobody.x': no component 'nobody'", at="nobody.x")
    refused(tmp_path, ft(c_fmus, "    parameters: {real_param: [[1]]}\n"),
            "a nested list needs a 2-D array variable of that shape (real_param is not an array)", at="parameters:")
    refused(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  a:\n    fmu: {c_fmus['StateSpace3']}\n"
                      f"    parameters: {{n: three}}\n", "components.a: an array size from a structural parameter is "
                                                         "not a whole number: invalid literal", at="parameters:")
    (tmp_path / "folder.csv").mkdir()
    refused(tmp_path, ft(c_fmus, f"    input_file: {tmp_path / 'folder.csv'}\n"),
            "not a regular file; a table of inputs is a text file", at="input_file:")
    (tmp_path / "in.csv").write_text("time,real_in\n0,1\n0.25,2\n0.25,3\n0.2,4\n")  # a time twice, then a fall
    refused(tmp_path, ft(c_fmus, f"    input_file: {tmp_path / 'in.csv'}\n"),
            "the time decreases at row 5 (0.2 after 0.25)", at="input_file:")


def test_a_change_beyond_what_a_float64_table_holds_exactly_is_refused(c_fmus, tmp_path):
    """Feedthrough3's Int64 input: 2^60 is an Int64, but not exactly a float64 table's value."""
    refused(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  f:\n    fmu: {c_fmus['Feedthrough3']}\n"
                      f"changes:\n  - {{at: 0.1, set: {{f.int64_in: {2 ** 60}}}}}\n",
            f"changes[0].set.f.int64_in: f.int64_in = {2 ** 60}: expected a whole number from -9007199254740992 to "
            f"9007199254740992 (the input is Int64, and an input table holds float64 values, exact up to 2^53)",
            at="int64_in")


def test_the_size_of_a_record_is_said_in_gib(c_fmus, tmp_path):
    """2 x 10^8 steps of one column: (2 x 10^8 + 1) x 2 values of 8 bytes, 2.98 GiB."""
    refused(tmp_path, ft(c_fmus, clock="step: 1.0e-8\nstop_time: 2.0\n",
                         rest="record: [ft.real_out]\nlimits: {max_steps: 1000000000, max_recorded_values: 1000}\n"),
            "200000001 rows x 2 columns = 400000002 recorded values (3.0 GiB), more than limits.max_recorded_values = "
            "1000", at="record:")


def test_more_values_and_their_refusals(c_fmus, fmus, tmp_path):
    """An Enumeration input in a table (no integer range of its own: up to 2^53); a Boolean
    input whose start is true (fmpy gives it as text); a scalar given a list; an array of one
    element given a list of one; an array element's name in a refusal; the default sample
    period parameter of this project's FMUs; an FMU with nothing that runs here."""
    from test_fmi_world import _rewritten
    (tmp_path / "in.csv").write_text("time,enum_in\n0,2\n0.3,-1\n")
    rows = resolved(tmp_path, ft(c_fmus, f"    input_file: {tmp_path / 'in.csv'}\n")).components["ft"].input_table[1]
    assert list(rows[:, 0]) == [2, 2, 2, -1, -1, -1, -1, -1]
    true = _rewritten(c_fmus["Feedthrough"], tmp_path / "True.fmu", lambda xml: xml.replace(
        b'name="bool_in" valueReference="0" causality="input" variability="discrete"><Boolean start="false"/>',
        b'name="bool_in" valueReference="0" causality="input" variability="discrete"><Boolean start="true"/>'))
    s = resolved(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  ft: {{fmu: {true}}}\n"
                           "changes:\n  - {at: 0.3, set: {ft.bool_in: false}}\n")
    assert list(s.components["ft"].input_table[1][:, 0]) == [1, 1, 1, 0, 0, 0]
    refused(tmp_path, ft(c_fmus, "    parameters:\n      real_param: [1, 2]\n"),
            "components.ft.parameters.real_param: 'real_param' is a scalar; give one value, not a list",
            at="real_param:")
    ss = c_fmus["StateSpace3"]
    s = resolved(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  a:\n    fmu: {ss}\n"
                           f"    parameters: {{n: 1, x0: [2.5]}}\n")
    assert s.components["a"].values["x0[1]"] == 2.5
    refused(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  a:\n    fmu: {ss}\n"
                      f"    parameters: {{x0: [1.0, x, 3.0]}}\n", "x0[2] is Real; 'x' is not a number",
            at="parameters:")
    s = resolved(tmp_path, f"step: 0.01\nstop_time: 0.04\ncomponents:\n  c: {{fmu: {fmus['TDCController']}, "
                           f"step_multiple: 2}}\n")
    assert s.components["c"].values["sample_period"] == pytest.approx(0.02, abs=1e-15)
    import zipfile
    bare = tmp_path / "Bare.fmu"
    with zipfile.ZipFile(c_fmus["Dahlquist"]) as src, zipfile.ZipFile(bare, "w") as dst:
        dst.writestr("modelDescription.xml", src.read("modelDescription.xml"))  # no binaries, no sources
    message = refused(tmp_path, f"step: 0.1\nstop_time: 0.5\ncomponents:\n  d:\n    fmu: {bare}\n", "components.d.fmu: ",
                      at="fmu:")
    assert "linux64" in message or "binar" in message, message


# -- types: what drives what, a value typed for its variable ---------------------------
INTEGER_TYPES = ["Integer", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64"]
EVERY_TYPE = ["Real", "Float64", "Float32", *INTEGER_TYPES, "Boolean", "String", "Binary", "Enumeration"]
# docs/scenarios.md, "Connections": the same type (FMI 2.0's Real is FMI 3.0's Float64, its
# Integer an Int32), an integer into a Real or Float64, a Float32 into a Float64
ALLOWED = ({(t, t) for t in EVERY_TYPE if t != "Binary"}
           | {("Real", "Float64"), ("Float64", "Real"), ("Integer", "Int32"), ("Int32", "Integer")}
           | {(i, r) for i in INTEGER_TYPES for r in ("Real", "Float64")}
           | {("Float32", "Float64"), ("Float32", "Real")})


def test_what_may_drive_what_is_the_rule_of_docs_scenarios():
    from types import SimpleNamespace

    from orchestration.fmi.types import connectable
    other = "only the same type is connected, or an integer into a Real/Float64 and a Float32 into a Float64 " \
            "(docs/scenarios.md)"
    for s in EVERY_TYPE:
        for d in EVERY_TYPE:
            got = connectable(SimpleNamespace(type=s), SimpleNamespace(type=d))
            want = "Binary variables are not connected" if "Binary" in (s, d) else None if (s, d) in ALLOWED else other
            assert got == want, (s, d, got)
    real = ("Real", "Float64", "Float32")
    for d in EVERY_TYPE:  # a factor or an offset: into a Real destination only
        for factor, offset in ((2.0, 0.0), (1.0, 0.5)):
            got = connectable(SimpleNamespace(type=d), SimpleNamespace(type=d), factor, offset)
            want = "Binary variables are not connected" if d == "Binary" else \
                None if d in real else "a factor or offset needs a Real destination"
            assert got == want, (d, factor, offset, got)


def test_a_value_is_typed_for_its_variable_or_refused_naming_the_key():
    from types import SimpleNamespace

    from orchestration.fmi.types import typed
    v = lambda t: SimpleNamespace(name="v", type=t)
    where, key = "s.yaml:3", "components.c.parameters.v"
    assert typed(2, v("Float64"), where, key) == 2.0 and type(typed(2, v("Float64"), where, key)) is float
    assert typed(-128, v("Int8"), where, key) == -128 and typed(2 ** 64 - 1, v("UInt64"), where, key) == 2 ** 64 - 1
    assert typed(True, v("Boolean"), where, key) is True and typed(7, v("String"), where, key) == "7"
    assert typed("0a ff", v("Binary"), where, key) == b"\x0a\xff" and typed(b"\x01", v("Binary"), where, key) == b"\x01"
    for value, t, words in [
            ([1.0], "Float64", "expected a single value for v, got [1.0]"), ({"a": 1}, "Int32", "expected a single value"),
            (True, "Float64", "v is Real; True is not a number"), ("1", "Real", "v is Real; '1' is not a number"),
            (1.5, "Int32", "v is Int32; 1.5 is not a whole number"), (False, "Int8", "v is Int8; False is not a whole"),
            (128, "Int8", "v is Int8; 128 is outside [-128, 127]"), (-1, "UInt16", "v is UInt16; -1 is outside [0, 65535]"),
            (1, "Boolean", "v is Boolean; expected true or false"),
            ("0g", "Binary", "v is Binary; expected hex digits (e.g. '0a1b') or !!binary, not '0g'")]:
        with pytest.raises(ScenarioError) as raised:
            typed(value, v(t), where, key)
        assert words in str(raised.value) and str(raised.value).startswith(f"{where}: {key}: "), str(raised.value)


# -- extends: a scenario over its parents (orchestration/scenario.py) ---------------------
def test_extends_merges_key_by_key_null_removes_and_another_fmu_replaces_the_component(tmp_path, c_fmus):
    """docs/scenarios.md, "extends": mappings merge key by key, anything else replaces, null
    removes an inherited key; a component given another FMU is replaced whole (the parent's
    parameters were for the other FMU)."""
    (tmp_path / "base.yaml").write_text(
        f"step: 0.1\nstop_time: 0.5\ncomponents:\n  d: {{fmu: {c_fmus['Dahlquist']}, parameters: {{k: -0.5, x0: 2.0}}}}\n"
        f"  f: {{fmu: {c_fmus['Dahlquist']}, parameters: {{k: -2.0}}}}\n")
    (tmp_path / "s.yaml").write_text(f"extends: base.yaml\nstop_time: 0.3\ncomponents:\n  d: {{parameters: {{k: null}}}}\n"
                                     f"  f: {{fmu: {c_fmus['Feedthrough']}}}\n")
    data = load(tmp_path / "s.yaml").data
    assert data["stop_time"] == 0.3 and data["step"] == 0.1
    assert data["components"]["d"] == {"fmu": str(c_fmus["Dahlquist"]), "parameters": {"x0": 2.0}}
    assert data["components"]["f"] == {"fmu": str(c_fmus["Feedthrough"])}  # not Dahlquist's k


def test_an_fmu_path_that_cannot_be_followed_is_named_by_its_line(tmp_path):
    (tmp_path / "loop").symlink_to(tmp_path / "loop")
    text = "step: 0.1\nstop_time: 0.5\ncomponents:\n  d:\n    fmu: loop/x.fmu\n"
    (tmp_path / "s.yaml").write_text(text)
    with pytest.raises(ScenarioError) as e:
        load(tmp_path / "s.yaml")
    assert str(e.value).startswith(f"{tmp_path / 's.yaml'}:5: components.d.fmu: {tmp_path / 'loop' / 'x.fmu'}: cannot "
                                   "be followed ("), str(e.value)


def test_a_scenario_given_as_data_is_as_its_file_would_be(tmp_path, c_fmus):
    """scenario.load_data (SSP, the API): paths relative to the folder it is said to be in,
    its name the one given unless it has one, and a value that is not a mapping refused."""
    from orchestration.scenario import load_data
    (tmp_path / "d.fmu").symlink_to(c_fmus["Dahlquist"])
    s = load_data({"step": 0.1, "stop_time": 0.5, "components": {"d": {"fmu": "d.fmu"}}}, tmp_path, "given")
    assert s.data["name"] == "given" and s.file == tmp_path / "given.yaml"
    assert s.data["components"]["d"]["fmu"] == str(c_fmus["Dahlquist"].resolve())
    named = load_data({"name": "own", "step": 0.1, "stop_time": 0.5, "components": {"d": {"fmu": "d.fmu"}}},
                      tmp_path, "given", ["stop_time=0.3"])
    assert named.data["name"] == "own" and named.data["stop_time"] == 0.3
    with pytest.raises(ScenarioError) as e:
        load_data([1, 2], tmp_path, "given")
    assert str(e.value) == "given: a scenario is a mapping of keys, not list"


def test_a_set_value_may_hold_an_equals_sign(c_fmus, tmp_path):
    """--set KEY=VALUE splits at the first '=' only (docs/scenarios.md): the rest is the value."""
    path = tmp_path / "s.yaml"
    path.write_text(f"step: 0.1\nstop_time: 0.2\ncomponents:\n  d: {{fmu: {c_fmus['Dahlquist']}}}\n")
    assert load(path, ["description=x = 1 + y"]).data["description"] == "x = 1 + y"
    with pytest.raises(ScenarioError, match="expected KEY=VALUE"):
        load(path, ["description"])


@pytest.mark.parametrize("name", [".", ".."])
def test_a_name_that_is_a_folder_of_its_own_is_refused(c_fmus, tmp_path, name):
    """A run's name names its folder under results/ (docs/scenarios.md): '.' and '..' would
    be the results folder itself or its parent."""
    path = tmp_path / "s.yaml"
    path.write_text(f"name: '{name}'\nstep: 0.1\nstop_time: 0.2\ncomponents:\n  d: {{fmu: {c_fmus['Dahlquist']}}}\n")
    with pytest.raises(ScenarioError) as raised:
        load(path)
    assert f"{name!r}" in str(raised.value) and "\n" not in str(raised.value), str(raised.value)


def test_extends_that_loops_or_names_no_file_is_one_line_with_the_file_and_line(c_fmus, tmp_path):
    body = f"step: 0.1\nstop_time: 0.2\ncomponents:\n  d: {{fmu: {c_fmus['Dahlquist']}}}\n"
    (tmp_path / "a.yaml").write_text("extends: b.yaml\n" + body)
    (tmp_path / "b.yaml").write_text("name: b\nextends: a.yaml\n" + body)
    with pytest.raises(ScenarioError) as raised:
        load(tmp_path / "a.yaml")
    assert str(raised.value) == f"{tmp_path / 'a.yaml'}: 'extends' loops back to this file"
    (tmp_path / "c.yaml").write_text("name: c\n# a comment\nextends: [none.yaml]\n" + body)
    with pytest.raises(ScenarioError) as raised:
        load(tmp_path / "c.yaml")
    assert str(raised.value) == f"{tmp_path / 'c.yaml'}:3: extends: no file {tmp_path / 'none.yaml'}"


def test_a_missing_parent_in_a_block_list_is_named_at_its_own_line(tmp_path):
    """Each item of a block list of ``extends`` has a line of its own: the message names
    the item's (line 4 here), not the key's."""
    (tmp_path / "a.yaml").write_text("step: 0.1\nstop_time: 0.2\n")
    (tmp_path / "s.yaml").write_text("name: s\nextends:\n  - a.yaml\n  - none.yaml\n")
    with pytest.raises(ScenarioError) as raised:
        load(tmp_path / "s.yaml")
    assert str(raised.value) == f"{tmp_path / 's.yaml'}:4: extends: no file {tmp_path / 'none.yaml'}"


def test_a_scenario_given_as_data_has_no_lines_and_its_messages_say_so(tmp_path):
    """scenario.load_data (api.simulate with a dict): its keys have no line in any file, and
    a message puts '?' where the line would be."""
    from orchestration.scenario import load_data
    where = tmp_path / "d.yaml"
    with pytest.raises(ScenarioError) as raised:
        load_data({"extends": "none.yaml"}, tmp_path, "d")
    assert str(raised.value) == f"{where}:?: extends: no file {tmp_path / 'none.yaml'}"
    (tmp_path / "loop.fmu").symlink_to("loop.fmu")
    with pytest.raises(ScenarioError) as raised:
        load_data({"components": {"c": {"fmu": "loop.fmu"}}}, tmp_path, "d")
    assert str(raised.value).startswith(f"{where}:?: components.c.fmu: {tmp_path / 'loop.fmu'}: cannot be followed"), \
        str(raised.value)


def test_a_scenario_file_that_is_not_a_mapping_and_an_unknown_set_key_are_named(tmp_path):
    """A YAML list is no scenario; ``--set`` of a key that is neither a scenario key nor a
    component is the option's error, named as the user typed it."""
    (tmp_path / "l.yaml").write_text("- a\n- b\n")
    with pytest.raises(ScenarioError) as raised:
        load(tmp_path / "l.yaml")
    assert str(raised.value) == f"{tmp_path / 'l.yaml'}: a scenario is a YAML mapping of keys, not list"
    (tmp_path / "a.yaml").write_text("step: 0.1\nstop_time: 0.2\n")
    with pytest.raises(ScenarioError) as raised:
        load(tmp_path / "a.yaml", ["zzz=1"])
    assert str(raised.value) == "--set zzz: neither a scenario key nor a component", str(raised.value)


def test_a_child_that_restates_its_parents_fmu_keeps_the_parents_parameters(c_fmus, tmp_path):
    """docs/scenarios.md: "a component whose fmu the child changes is replaced whole"; one
    given the same FMU again is merged key by key, so the parent's parameters stay."""
    d = c_fmus["Dahlquist"]
    (tmp_path / "base.yaml").write_text(f"step: 0.1\nstop_time: 0.2\ncomponents:\n  d: {{fmu: {d}, parameters: {{k: 2.0}}}}\n")
    (tmp_path / "s.yaml").write_text(f"extends: base.yaml\ncomponents:\n  d: {{fmu: {d}, parameters: {{stop_at: 1.0}}}}\n")
    assert load(tmp_path / "s.yaml").data["components"]["d"]["parameters"] == {"k": 2.0, "stop_at": 1.0}


def test_an_extends_that_is_neither_a_file_nor_a_list_is_named_at_its_line(tmp_path):
    """``extends: 3``: the key's line in a file, '?' for a scenario given as data."""
    from orchestration.scenario import load_data
    (tmp_path / "s.yaml").write_text("name: s\nextends: 3\n")
    with pytest.raises(ScenarioError) as raised:
        load(tmp_path / "s.yaml")
    assert str(raised.value) == f"{tmp_path / 's.yaml'}:2: extends: expected a file or a list of files"
    with pytest.raises(ScenarioError) as raised:
        load_data({"extends": 3}, tmp_path, "d")
    assert str(raised.value) == f"{tmp_path / 'd.yaml'}:?: extends: expected a file or a list of files"


def test_set_of_a_components_parameter_and_key_and_where_their_messages_point(c_fmus, tmp_path):
    """``--set d.k=3`` gives a component with no ``parameters`` yet its first; a key given
    only by ``--set`` has no line of its own, so a message about it names the line of the
    nearest key the file gives (here the component's, line 4); a bad name names its line."""
    path = tmp_path / "s.yaml"
    path.write_text(f"step: 0.1\nstop_time: 0.2\ncomponents:\n  d: {{fmu: {c_fmus['Dahlquist']}}}\n")
    assert load(path, ["d.k=3"]).data["components"]["d"]["parameters"] == {"k": 3}
    with pytest.raises(ScenarioError) as raised:
        load(path, ["d.sampled=3"])
    assert str(raised.value) == f"{path}:4: components.d.sampled: 3 is not of type 'boolean'", str(raised.value)
    (tmp_path / "n.yaml").write_text(path.read_text() + "name: a b\n")  # line 5, not the top level's 1
    with pytest.raises(ScenarioError) as raised:
        load(tmp_path / "n.yaml")
    assert str(raised.value).startswith(f"{tmp_path / 'n.yaml'}:5: name = 'a b': a run's name is a file name"), \
        str(raised.value)


def test_a_scenario_given_as_data_is_not_changed_by_loading_it(c_fmus, tmp_path):
    """scenario.load_data works on a copy: the caller's mapping (api.simulate's dict) keeps
    its relative FMU path and has no name added."""
    import shutil

    from orchestration.scenario import load_data
    shutil.copy(c_fmus["Dahlquist"], tmp_path / "d.fmu")
    data = {"step": 0.1, "stop_time": 0.2, "components": {"d": {"fmu": "d.fmu"}}}
    loaded = load_data(data, tmp_path, "s")
    assert loaded.data["components"]["d"]["fmu"] == str(tmp_path / "d.fmu") and loaded.data["name"] == "s"
    assert data == {"step": 0.1, "stop_time": 0.2, "components": {"d": {"fmu": "d.fmu"}}}
