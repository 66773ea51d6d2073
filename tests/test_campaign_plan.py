"""A campaign's plan (orchestration/campaign/plan.py) in this process, without running it:
campaign files written by hand over a base scenario of the C test FMUs, their runs' ids,
values and overrides against docs/campaigns.md (the last grid axis fastest; sample j's
draws from numpy.random.default_rng(SeedSequence([seed, j])) in the file's order, the same
at every grid point; run g x N + j), derived values and nominal(), the plan's hash, and
every refusal in one line naming the file, the line and the key."""
import re

import numpy as np
import pytest
import yaml

from orchestration.campaign import expressions, plan
from orchestration.errors import BadInput, CampaignError


def base(tmp_path, c_fmus):
    (tmp_path / "base.yaml").write_text(yaml.safe_dump({
        "name": "base", "step": 0.1, "stop_time": 1.0, "seed": 3,
        "components": {"d": {"fmu": str(c_fmus["Dahlquist"]), "parameters": {"k": -0.5}},
                       "ss": {"fmu": str(c_fmus["StateSpace3"]), "parameters": {"x0": [1.0, 2.0, 3.0]}},
                       "ft": {"fmu": str(c_fmus["Feedthrough"])}}}))


def campaign(tmp_path, c_fmus, text):
    base(tmp_path, c_fmus)
    (tmp_path / "c.yaml").write_text("base: base.yaml\n" + text)
    return plan.read(tmp_path / "c.yaml")


def refused(tmp_path, c_fmus, text, *words):
    with pytest.raises(CampaignError) as raised:
        campaign(tmp_path, c_fmus, text)
    message = str(raised.value)
    assert "\n" not in message and message.startswith(f"{tmp_path / 'c.yaml'}:"), message
    for w in words:
        assert w in message, message
    return message


def numpy_draws(seed, j, draws):
    """docs/campaigns.md's definition, with numpy alone."""
    rng = np.random.default_rng(np.random.SeedSequence([seed, j]))
    out = {}
    for name, (kind, (a, b)) in draws.items():
        out[name] = (float(rng.uniform(a, b)) if kind == "uniform" else float(rng.normal(a, b)) if kind == "normal"
                     else int(rng.integers(a, b, endpoint=True)))
    return out


def test_a_grid_is_every_combination_the_last_axis_fastest(c_fmus, tmp_path):
    c = campaign(tmp_path, c_fmus, "grid:\n  d.k: [-1.0, -2.0]\n  step: [0.1, 0.05, 0.025]\n")
    assert [r.values for r in c.runs] == [{"d.k": k, "step": h} for k in (-1.0, -2.0) for h in (0.1, 0.05, 0.025)]
    assert [r.id for r in c.runs] == [f"run{i}" for i in range(6)] and [r.index for r in c.runs] == list(range(6))
    assert all(r.overrides == r.values for r in c.runs) and c.axes == ["d.k", "step"] and c.samples == 1


@pytest.mark.parametrize("n, first, last", [(10, "run0", "run9"), (11, "run00", "run10")])
def test_run_ids_are_as_wide_as_the_last_runs_number(c_fmus, tmp_path, n, first, last):
    c = campaign(tmp_path, c_fmus, f"grid:\n  d.k: {[-float(i) for i in range(n)]}\n")
    assert (c.runs[0].id, c.runs[-1].id, len(c.runs)) == (first, last, n)


def test_each_sample_draws_from_its_own_generator_the_same_at_every_grid_point(c_fmus, tmp_path):
    draws = {"d.k": ("uniform", [-2.0, -1.0]), "noise": ("normal", [0.0, 0.5]), "seed": ("integers", [1, 6])}
    c = campaign(tmp_path, c_fmus, "seed: 2026\ngrid:\n  stop_time: [1.0, 2.0]\nmonte_carlo:\n  samples: 3\n  draws:\n"
                                   "    d.k: {uniform: [-2.0, -1.0]}\n    noise: {normal: [0.0, 0.5]}\n"
                                   "    seed: {integers: [1, 6]}\nderive:\n  ss.x0[1]: noise\n")
    assert len(c.runs) == 6 and c.axes == ["stop_time", "d.k", "noise", "seed", "ss.x0[1]"]
    for g, stop in enumerate((1.0, 2.0)):
        for j in range(3):
            r = c.runs[g * 3 + j]
            expected = numpy_draws(2026, j, draws)
            assert r.values == {"stop_time": stop, **expected, "ss.x0[1]": expected["noise"]}, (g, j)
            assert r.overrides == {"stop_time": stop, "d.k": expected["d.k"], "seed": expected["seed"],
                                   "ss.x0[1]": expected["noise"]}
            assert type(r.values["seed"]) is int and type(r.values["d.k"]) is float
    # the first samples of a longer campaign are those of a shorter one
    longer = campaign(tmp_path, c_fmus, "seed: 2026\nmonte_carlo:\n  samples: 5\n  draws:\n"
                                        "    d.k: {uniform: [-2.0, -1.0]}\n")
    shorter = campaign(tmp_path, c_fmus, "seed: 2026\nmonte_carlo:\n  samples: 2\n  draws:\n"
                                         "    d.k: {uniform: [-2.0, -1.0]}\n")
    assert [r.values for r in longer.runs[:2]] == [r.values for r in shorter.runs]
    assert campaign(tmp_path, c_fmus, "monte_carlo:\n  samples: 1\n  draws:\n    d.k: {uniform: [-2.0, -1.0]}\n"
                    ).runs[0].values == {"d.k": numpy_draws(0, 0, {"d.k": ("uniform", [-2.0, -1.0])})["d.k"]}


def test_a_bound_may_be_an_expression_and_bounds_may_be_equal(c_fmus, tmp_path):
    c = campaign(tmp_path, c_fmus, "monte_carlo:\n  samples: 2\n  draws:\n    d.k: {uniform: [-pi, -pi]}\n"
                                   "    seed: {integers: [4, 4]}\n    ft.real_in: {normal: [1.5, 0]}\n")
    assert [r.values for r in c.runs] == [{"d.k": -np.pi, "seed": 4, "ft.real_in": 1.5}] * 2
    assert c.draws == {"d.k": ("uniform", [-np.pi, -np.pi]), "seed": ("integers", [4, 4]),
                       "ft.real_in": ("normal", [1.5, 0])}


def test_derived_values_read_the_axes_the_draws_and_the_nominal_values(c_fmus, tmp_path):
    """nominal('d.k'): the base's -0.5; nominal('ss.x0[2]'): an element of the base's list;
    nominal('ss.B'): the FMU's start values; nominal('step'): a top-level key."""
    c = campaign(tmp_path, c_fmus, "grid:\n  scale: [2.0, 3.0]\nderive:\n  d.k: scale * nominal('d.k')\n"
                                   "  ss.x0:\n    - nominal('ss.x0[2]')\n    - scale\n    - 0\n"
                                   "  stop_time: 10 * nominal('step')\n"
                                   "  ft.real_in: 1.5\n")
    assert [r.values for r in c.runs] == [{"scale": s, "d.k": -0.5 * s, "ss.x0": [2.0, s, 0], "stop_time": 1.0,
                                           "ft.real_in": 1.5} for s in (2.0, 3.0)]
    assert "scale" not in c.runs[0].overrides and c.runs[0].overrides["d.k"] == -1.0


def test_nominal_falls_back_to_the_fmus_start_values(c_fmus, tmp_path):
    from fmpy import read_model_description
    md = read_model_description(str(c_fmus["Dahlquist"]))
    starts = {v.name: float(v.start) for v in md.modelVariables if v.start is not None}
    c = campaign(tmp_path, c_fmus, "grid:\n  s: [1.0]\nderive:\n  d.stop_at: s * nominal('d.stop_at')\n")
    assert c.runs[0].values["d.stop_at"] == starts["stop_at"]


@pytest.mark.parametrize("expression, words", [
    ("nominal('nothing')", "nominal('nothing'): the base scenario has no key 'nothing'"),
    ("nominal('components')", "nominal('components'): the base scenario has no key 'components'"),
    ("nominal('nobody.k')", "nominal('nobody.k'): expected a top-level key or component.parameter of the base "
                            "scenario (its components: d, ft, ss)"),
    ("nominal('d.fmu')", "nominal('d.fmu'): expected a top-level key or component.parameter"),
    ("nominal('d.nothing')", "has no variable nothing with a start value"),
])
def test_a_nominal_of_nothing_is_named(c_fmus, tmp_path, expression, words):
    refused(tmp_path, c_fmus, f"grid:\n  s: [1.0]\nderive:\n  d.k: s * {expression}\n", "derive.d.k", words)


def test_a_run_scenario_is_the_base_with_its_values(c_fmus, tmp_path):
    c = campaign(tmp_path, c_fmus, "set: [stop_time=2.0]\ngrid:\n  d.k: [-1.0, -2.0]\n")
    s = c.runs[1].scenario()
    assert s.data["components"]["d"]["parameters"]["k"] == -2.0 and s.data["stop_time"] == 2.0
    assert s.data["name"] == "run1" and c.base_data["components"]["d"]["parameters"]["k"] == -0.5  # not changed


def test_from_time_makes_the_values_changes_of_inputs(c_fmus, tmp_path):
    c = campaign(tmp_path, c_fmus, "from_time: 0.5\ngrid:\n  ft.real_in: [1.0, 2.0]\n")
    s = c.runs[1].scenario()
    assert s.data["changes"] == [{"at": 0.5, "set": {"ft.real_in": 2.0}}] and c.from_time == 0.5
    assert "parameters" not in s.data["components"]["ft"] and c.shared_prefix is True


def test_the_plan_hash_changes_with_the_runs_and_with_from_time(c_fmus, tmp_path):
    def hashed(text):
        return campaign(tmp_path, c_fmus, text).plan_hash()
    one = hashed("grid:\n  ft.real_in: [1.0, 2.0]\n")
    assert one == hashed("grid:\n  ft.real_in: [1.0, 2.0]\n") and len(one) == 64
    assert one != hashed("grid:\n  ft.real_in: [1.0, 3.0]\n")
    assert one != hashed("from_time: 0.5\ngrid:\n  ft.real_in: [1.0, 2.0]\n")
    assert hashed("from_time: 0.5\ngrid:\n  ft.real_in: [1.0, 2.0]\n") != \
        hashed("from_time: 0.6\ngrid:\n  ft.real_in: [1.0, 2.0]\n")


def test_the_defaults(c_fmus, tmp_path):
    c = campaign(tmp_path, c_fmus, "grid:\n  d.k: [-1.0]\n")
    assert (c.seed, c.timeout, c.keep_runs, c.from_time, c.passes, c.derive) == (0, 3600.0, False, None, {}, {})
    assert type(c.timeout) is float


@pytest.mark.parametrize("text, key, words", [
    ("monte_carlo:\n  samples: 2\n  draws:\n    d.k: {normal: [0.0, -0.1]}\n", "monte_carlo.draws.d.k.normal",
     "[0.0, -0.1]: the second number may not be below the zero"),
    ("monte_carlo:\n  samples: 2\n  draws:\n    d.k: {uniform: [1.0, 0.5]}\n", "monte_carlo.draws.d.k.uniform",
     "[1.0, 0.5]: the second number may not be below the first"),
    ("monte_carlo:\n  samples: 2\n  draws:\n    seed: {integers: [5, 4]}\n", "monte_carlo.draws.seed.integers",
     "[5, 4]: the second number may not be below the first"),
    ("monte_carlo:\n  samples: 2\n  draws:\n    d.k: {uniform: [0, .inf]}\n", "monte_carlo.draws.d.k.uniform",
     "expected finite numbers, not [0, inf]"),
    ("monte_carlo:\n  samples: 2\n  draws:\n    d.k: {uniform: [0, nope]}\n", "monte_carlo.draws.d.k.uniform", ""),
    ("grid:\n  d.k: [1.0]\nmonte_carlo:\n  samples: 2\n  draws:\n    d.k: {uniform: [0, 1]}\n",
     "monte_carlo.draws.d.k", "is a grid axis too"),
    ("grid:\n  s: [1.0]\nderive:\n  nothing: s\n", "derive.nothing", "expected a scenario key"),
    ("grid:\n  d.k: [1.0]\nderive:\n  d.k: 2\n", "derive.d.k", "is a grid axis or a draw too"),
    ("grid:\n  s: [1.0]\nderive:\n  d.k: s * t\n", "derive.d.k",
     "'s * t' reads t, which is neither a grid axis nor a draw (they are: s)"),
    ("derive:\n  d.k: t\n", "derive.d.k", "'t' reads t, which is neither a grid axis nor a draw (they are: none)"),
    ("grid:\n  s: [1.0]\nderive:\n  d.k: s +\n", "derive.d.k", ""),
    ("grid:\n  s: [1.0]\n", "grid.s", "is neither a scenario key (a top-level key or component.parameter) nor read "
                                      "by any derive expression"),
    ("monte_carlo:\n  samples: 2\n  draws:\n    s: {uniform: [0, 1]}\n", "monte_carlo.draws.s", "is neither a "
                                                                                            "scenario key"),
    ("grid:\n  d.k: [1.0]\npass:\n  x_error_max: .nan\n", "pass.x_error_max", "expected a finite number, not nan"),
    ("grid:\n  d.k: [1.0]\ntimeout: .inf\n", "timeout", "expected finite seconds > 0, not inf"),
    ("from_time: .inf\ngrid:\n  ft.real_in: [1.0]\n", "from_time", "expected a finite time in s, not inf"),
    ("from_time: 0.5\ngrid:\n  stop_time: [1.0]\n", "from_time",
     "the runs may differ only in inputs set from from_time on; stop_time is a top-level key of the scenario"),
    ("base: nothing.yaml\n", "base", "no file"),
])
def test_what_a_campaign_may_not_say_is_one_line_naming_the_key(c_fmus, tmp_path, text, key, words):
    if text.startswith("base: "):
        base(tmp_path, c_fmus)
        (tmp_path / "c.yaml").write_text(text)
        with pytest.raises(CampaignError) as raised:
            plan.read(tmp_path / "c.yaml")
        assert f": {key}: {words}" in str(raised.value)
        return
    refused(tmp_path, c_fmus, text, f": {key}: {words}")


@pytest.mark.parametrize("runs, ok", [(4, True), (5, False)])
def test_the_number_of_runs_is_bounded_at_its_value(c_fmus, tmp_path, monkeypatch, runs, ok):
    monkeypatch.setattr(plan, "MAX_RUNS", 4)
    text = f"grid:\n  d.k: {[-1.0] * runs}\n"
    if ok:
        assert len(campaign(tmp_path, c_fmus, text).runs) == 4
    else:
        refused(tmp_path, c_fmus, text, ": grid: 5 runs (at most 4)")
    text = f"monte_carlo:\n  samples: {runs}\n  draws:\n    d.k: {{uniform: [0, 1]}}\n"
    if ok:
        assert len(campaign(tmp_path, c_fmus, text).runs) == 4
    else:
        refused(tmp_path, c_fmus, text, ": monte_carlo.samples: 5 runs (at most 4)")


def test_a_campaign_file_is_a_mapping_with_a_base(c_fmus, tmp_path):
    base(tmp_path, c_fmus)
    (tmp_path / "c.yaml").write_text("base: base.yaml\ngrid: {d.k: [1.0]}\n")
    (tmp_path / "list.yaml").write_text("- a\n- b\n")
    assert plan.is_campaign_file(tmp_path / "c.yaml")
    assert not plan.is_campaign_file(tmp_path / "base.yaml")  # a scenario
    assert not plan.is_campaign_file(tmp_path / "list.yaml") and not plan.is_campaign_file(tmp_path / "none.yaml")


def test_a_one_element_list_derived_is_its_element_and_a_key_of_no_component_is_refused(c_fmus, tmp_path):
    c = campaign(tmp_path, c_fmus, "grid:\n  s: [2.0]\nderive:\n  d.k:\n    - s * 3\n")
    assert c.runs[0].values["d.k"] == [6.0]  # a list given is a list
    c = campaign(tmp_path, c_fmus, "grid:\n  s: [2.0]\nderive:\n  d.k: '[s * 3]'\n")
    assert c.runs[0].values["d.k"] == 6.0  # an expression whose value is a list of one: its element
    refused(tmp_path, c_fmus, "grid:\n  s: [1.0]\nderive:\n  nobody.k: s\n", ": derive.nobody.k: expected a scenario key")


def test_nominal_of_a_vector_takes_the_bases_element_settings_over_the_start_values(fmus, tmp_path):
    """The plant's eta0[1..6] (FMI 2.0 structured names), eta0[3] set in the base."""
    from fmpy import read_model_description
    plant = fmus["UnderwaterVehicle"]
    starts = {v.name: float(v.start) for v in read_model_description(str(plant)).modelVariables if v.start is not None}
    (tmp_path / "base.yaml").write_text(yaml.safe_dump({"name": "b", "step": 0.01, "stop_time": 0.05, "components": {
        "p": {"fmu": str(plant), "parameters": {"eta0[3]": 7.5}}}}))
    (tmp_path / "c.yaml").write_text("base: base.yaml\ngrid:\n  s: [2.0]\nderive:\n  p.eta0: s * nominal('p.eta0')\n")
    values = plan.read(tmp_path / "c.yaml").runs[0].values["p.eta0"]
    expected = [starts[f"eta0[{i}]"] for i in range(1, 7)]
    expected[2] = 7.5
    assert values == [2.0 * x for x in expected]


def test_a_campaign_is_a_mapping_checked_against_its_schema(c_fmus, tmp_path):
    (tmp_path / "list.yaml").write_text("- a\n")
    with pytest.raises(BadInput) as raised:
        plan.read(tmp_path / "list.yaml")
    assert str(raised.value) == f"{tmp_path / 'list.yaml'}: a campaign is a YAML mapping of keys, not list"
    refused(tmp_path, c_fmus, "grdi: {d.k: [1.0]}\n", "unknown key 'grdi'")


def test_what_the_file_says_is_kept_with_the_plan(c_fmus, c_fmu_builder, tmp_path):
    """The file's own mapping (for the provenance), a pass bound, the ranking (default: the
    first analysis's, docs/campaigns.md), the base's changes with from_time's after them,
    and FMU swaps (--native) applied to the base."""
    from orchestration import analysis
    c = campaign(tmp_path, c_fmus, "grid:\n  d.k: [-1.0]\npass:\n  x_error_max: 0.05\n")
    assert c.passes == {"x_error_max": 0.05} and c.rank_by == analysis.default_rank()
    assert c.data == {"base": "base.yaml", "grid": {"d.k": [-1.0]}, "pass": {"x_error_max": 0.05}}
    base(tmp_path, c_fmus)
    data = yaml.safe_load((tmp_path / "base.yaml").read_text())
    data["changes"] = [{"at": 0.2, "set": {"ft.int_in": 3}}]
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(data))
    (tmp_path / "c.yaml").write_text("base: base.yaml\nfrom_time: 0.5\ngrid:\n  ft.real_in: [1.0]\n")
    assert plan.read(tmp_path / "c.yaml").runs[0].scenario().data["changes"] == [
        {"at": 0.2, "set": {"ft.int_in": 3}}, {"at": 0.5, "set": {"ft.real_in": 1.0}}]
    (tmp_path / "swap").mkdir()
    other = c_fmu_builder.build("Dahlquist", tmp_path / "swap")
    swapped = plan.read(tmp_path / "c.yaml", swap={str(c_fmus["Dahlquist"]): str(other)})
    assert swapped.base_data["components"]["d"]["fmu"] == str(other)


def test_an_integer_draws_bounds_are_whole_numbers_not_expressions(c_fmus, tmp_path):
    refused(tmp_path, c_fmus, "monte_carlo:\n  samples: 2\n  draws:\n    seed: {integers: [1, pi]}\n",
            ": monte_carlo.draws.seed.integers.1: 'pi' is not of type 'integer'")


def test_a_derive_expression_that_does_not_parse_is_named_with_why(c_fmus, tmp_path):
    message = refused(tmp_path, c_fmus, "grid:\n  s: [1.0]\nderive:\n  d.k: s +\n", ": derive.d.k: ")
    assert message.split(": derive.d.k: ", 1)[1].strip() not in ("", "None"), message


def test_a_runs_scenario_names_the_base_file_and_the_hash_reads_the_runs_with_from_time(c_fmus, tmp_path):
    c = campaign(tmp_path, c_fmus, "from_time: 0.5\ngrid:\n  ft.real_in: [1.0, 2.0]\n")
    assert c.runs[0].scenario().file == tmp_path / "base.yaml"
    other = campaign(tmp_path, c_fmus, "from_time: 0.5\ngrid:\n  ft.real_in: [1.0, 3.0]\n")
    assert c.plan_hash() != other.plan_hash()  # the same time, other runs


def test_a_campaign_keeps_its_base_and_its_ranking_and_names_what_it_cannot_read(c_fmus, tmp_path):
    c = campaign(tmp_path, c_fmus, "grid:\n  d.k: [-1.0]\nrank_by: x_error_max\n")
    assert (c.base_file, c.rank_by) == (tmp_path / "base.yaml", "x_error_max")
    where = c.runs[0].scenario().where("components", "d", "parameters", "k")  # a run's lines are the base's
    base_lines = (tmp_path / "base.yaml").read_text().splitlines()
    assert where == f"{tmp_path / 'base.yaml'}:{next(i for i, l in enumerate(base_lines, 1) if 'k: -0.5' in l)}"
    refused(tmp_path, c_fmus, "grid:\n  s: [1.0]\nmonte_carlo:\n  samples: 2\n  draws:\n    t: {uniform: [0, 1]}\n"
                              "derive:\n  d.k: s * t * u\n", "(they are: s, t)")
    message = refused(tmp_path, c_fmus, "monte_carlo:\n  samples: 2\n  draws:\n    d.k: {uniform: [0, nope]}\n",
                      ": monte_carlo.draws.d.k.uniform: ")
    assert "nope" in message.split(": monte_carlo.draws.d.k.uniform: ", 1)[1], message


def test_the_derive_arithmetic_keeps_integers_and_names_what_it_refuses():
    """docs/campaigns.md: an integer expression stays an integer (a seed), + - * of two
    integers only; the rest is float arithmetic. A name that is not a draw or an axis is
    refused with the names there are; a call with keywords or any other node is "not allowed"."""
    for text, want in [("2 + 3", 5), ("7 - 9", -2), ("n * 5", 15)]:
        got = expressions.value(text, {"n": 3})
        assert got == want and type(got) is int, (text, got)
    for text, want in [("7 / 2", 3.5), ("2 ** 3", 8.0), ("7 % 4", 3.0), ("n * 0.5", 1.5), ("n + 1.0", 4.0)]:
        got = expressions.value(text, {"n": 3})
        assert got == want and type(got) is float, (text, got)
    for variables, names in [({"b": 1.0, "a": 2.0}, "a, b"), ({}, "none")]:
        with pytest.raises(expressions.ExpressionError) as raised:
            expressions.value("q + 1", variables)
        assert str(raised.value) == f"'q + 1': no variable 'q' (the draws and grid axes are {names})"
    with pytest.raises(expressions.ExpressionError) as raised:
        expressions.value("foo(1)", {})
    assert str(raised.value) == ("'foo(1)': no function 'foo' (there are abs, cos, exp, log, max, min, round, sin, "
                                 "sqrt, tan and nominal('component.parameter'))")
    for text, node in [("sin(x=1)", "sin(x=1)"), ("a < b", "a < b"), ("2 * (a if a else b)", "a if a else b")]:
        with pytest.raises(expressions.ExpressionError, match=f"^{re.escape(repr(text))}: {re.escape(repr(node))} "
                                                                r"is not allowed \(numbers, names"):
            expressions.value(text, {"a": 1.0, "b": 2.0})


def test_many_scenarios_report_a_bad_one_by_its_file_and_the_summary_makes_its_folder(tmp_path):
    """orchestration/campaign/lists.py in this process, nothing run: a scenario that is bad
    input is reported as such, named by its file; the summary's folder is made with its
    parents."""
    from orchestration.campaign import lists
    bad = tmp_path / "bad.yaml"
    bad.write_text("step: 0.1\n")
    (result,) = lists.run_many([bad], tmp_path / "out", quiet=True)
    assert (result.name, result.file, result.out_dir) == ("bad", str(bad), "")
    assert result.error == f"bad input: {bad}:1: (top level): 'components' is a required property"
    csv = lists.summary_table([result], tmp_path / "a" / "b")
    assert csv == tmp_path / "a" / "b" / "campaign.csv"
    assert csv.read_text().splitlines() == ["name,file,error", f"bad,{bad},{result.error}"]


def test_a_folders_scenarios_are_its_yaml_files_but_partials_and_a_run_not_run_says_so(tmp_path):
    from orchestration.campaign import lists
    for name in ("b.yaml", "a.yaml", "_base.yaml", "c.yml", "d.yaml.bak"):
        (tmp_path / name).write_text("")
    assert lists.scenario_files(tmp_path) == [tmp_path / "a.yaml", tmp_path / "b.yaml"]
    r = lists.not_run(tmp_path / "a.yaml")
    assert (r.name, r.file, r.out_dir, r.error) == ("a", str(tmp_path / "a.yaml"), "",
                                                    "not run: the campaign was interrupted")


def test_with_a_scheduler_the_files_the_runs_read_are_sent_once_by_their_sha256(tmp_path, c_fmus, monkeypatch):
    """lists.run_many for a Dask scheduler (no shared disk): the pool is handed every FMU and
    input table the runs read once, as {sha256: bytes} (hashlib here), and each run the
    map {path: sha256} it finds its copies by. Seen at the pool's door, so nothing runs."""
    import hashlib

    from orchestration.campaign import lists
    seen = {}

    class Door:
        def __init__(self, scheduler):
            seen["scheduler"] = scheduler

        def run(self, tasks, done, blobs=None):
            seen["tasks"], seen["blobs"] = tasks, blobs

    monkeypatch.setattr(lists, "DaskPool", Door)
    (tmp_path / "u.csv").write_text('"time","u"\n0.0,1.0\n1.0,2.0\n')
    paths = []
    for name, extra in (("one", {}), ("two", {"input_file": str(tmp_path / "u.csv")})):
        paths.append(tmp_path / f"{name}.yaml")
        paths[-1].write_text(yaml.safe_dump({"name": name, "step": 0.1, "stop_time": 0.2, "components": {
            "d": {"fmu": str(c_fmus["Dahlquist"])}, "a": {"fmu": str(c_fmus["Affine"]), **extra}}}))
    results = lists.run_many(paths, tmp_path / "out", scheduler="tcp://127.0.0.1:1", quiet=True)
    read = [str(c_fmus["Dahlquist"]), str(c_fmus["Affine"]), str(tmp_path / "u.csv")]
    sha = {p: hashlib.sha256(open(p, "rb").read()).hexdigest() for p in read}
    assert seen["scheduler"] == "tcp://127.0.0.1:1"
    assert seen["blobs"] == {sha[p]: open(p, "rb").read() for p in read}
    assert [t.files for t in seen["tasks"]] == [sha, sha]  # each run: every file, by path
    assert [r.error for r in results] == [lists.NOT_RUN] * 2  # the door ran nothing: each is said not run


def test_scenarios_that_share_a_name_get_numbered_folders_by_the_name_the_overrides_give(tmp_path, c_fmus):
    """lists.unique_folders (docs/scenarios.md: `name`, `name-2`, ...): three scenarios
    named alike, one of another name, and one that is bad input (named by its file); with
    `--set name=...` every one is named by the override, so all but the bad one share it."""
    from orchestration.campaign import lists
    paths = []
    for file, name in (("a", "same"), ("b", "same"), ("c", "other"), ("d", "same")):
        paths.append(tmp_path / f"{file}.yaml")
        paths[-1].write_text(yaml.safe_dump({"name": name, "step": 0.1, "stop_time": 0.2,
                                             "components": {"d": {"fmu": str(c_fmus["Dahlquist"])}}}))
    paths.append(tmp_path / "broken.yaml")
    paths[-1].write_text("step: 0.1\n")
    assert lists.unique_folders(paths) == ["same", "same-2", "other", "same-3", "broken"]
    assert lists.unique_folders(paths, ["name=run"]) == ["run", "run-2", "run-3", "run-4", "broken"]


def test_the_derive_arithmetic_signs_functions_and_floating_point_errors():
    """Unary plus keeps the sign and minus flips it; a function's argument is the
    expression's value (sqrt(2 * 8) = 4); a float division by zero or an overflow is refused
    in one line, not an inf (numpy's errstate raises)."""
    assert expressions.value("+2.5", {}) == 2.5 and expressions.value("-2.5", {}) == -2.5
    assert expressions.value("+n", {"n": 3}) == 3 and expressions.value("-(-n)", {"n": 3}) == 3
    assert expressions.value("sqrt(2 * 8)", {}) == 4.0 and expressions.value("max(1, n) * 2", {"n": 3}) == 6.0
    assert expressions.value("[1, n] * 0.5", {"n": 3}) == [0.5, 1.5]
    for text in ("1.0 / 0.0", "exp(1000.0)", "n / 0", "log(0.0)"):
        with pytest.raises(expressions.ExpressionError) as raised:
            expressions.value(text, {"n": 3})
        assert str(raised.value).startswith(f"{text!r}: ") and "\n" not in str(raised.value)


def test_nominal_is_a_call_of_one_quoted_key_and_only_where_there_is_a_base():
    """nominal('key') is the one call that takes a quoted key, and only where a base scenario
    gives it (derive:); a function of the list given a quoted key, nominal() of no key and
    nominal(...) without a base are the expression's errors, named."""
    base = lambda key: 2.0
    assert expressions.value("3 * nominal('d.k')", {}, base) == 6.0
    with pytest.raises(expressions.ExpressionError) as e:
        expressions.value("sin('d.k')", {}, base)
    assert str(e.value) == "\"sin('d.k')\": \"'d.k'\" is not allowed (numbers, names, + - * / ** %, lists and the " \
                           f"functions {', '.join(sorted(expressions.FUNCTIONS))})"
    for text in ("nominal()", "nominal('d.k')"):
        with pytest.raises(expressions.ExpressionError) as e:
            expressions.value(text, {}, base if text == "nominal()" else None)
        assert str(e.value).startswith(f"{text!r}: no function 'nominal' (there are "), str(e.value)


class _HerePool:
    """A pool that runs each task in this process (worker.execute), in order: what
    lists.run_many makes of each outcome is then seen by a mutation run too. ``made``: the
    number of workers each pool was asked for."""
    made: list = []

    def __init__(self, workers=None):
        self.made.append(workers)

    def run(self, tasks, done, blobs=None):
        from orchestration.campaign import worker
        for t in tasks:
            done(worker.execute(t, blobs))


def _scenario_files(tmp_path, c_fmus):
    d = str(c_fmus["Dahlquist"])
    paths = []
    for file, labels, parameters, extra in (
            ("ok", {"case": "a"}, {}, {}),
            ("stops", {}, {"stop_at": 0.15}, {}),
            ("fails", {}, {"fail_at": 0.15}, {}),
            ("unresolved", {}, {}, {"connections": ["d.x -> d.nothing"]})):
        paths.append(tmp_path / f"{file}.yaml")
        paths[-1].write_text(yaml.safe_dump({"name": file, "step": 0.1, "stop_time": 0.3, "labels": labels, **extra,
                                             "components": {"d": {"fmu": d, "parameters": parameters}}}))
    return paths


def test_many_scenarios_run_give_each_its_folder_labels_metrics_and_error(tmp_path, c_fmus, monkeypatch):
    """lists.run_many with the pool in this process: a run that finished has its folder (the
    one the worker wrote), its labels and the metrics of its metrics.json; a run the FMU asked
    to stop finished too; a failed run has the FMU's reason as its error; a scenario that
    loads but does not resolve is bad input, named by its file, with no folder."""
    import json
    import os

    from orchestration.campaign import lists
    monkeypatch.setattr(lists, "LocalPool", _HerePool)
    paths = _scenario_files(tmp_path, c_fmus)
    out = tmp_path / "out"
    ok, stops, fails, unresolved = lists.run_many(paths, out, quiet=True)
    assert (ok.name, ok.file, ok.out_dir, ok.labels, ok.error) == ("ok", str(paths[0]), str(out / "ok"), {"case": "a"},
                                                                  None)
    assert ok.metrics and ok.metrics == json.loads((out / "ok" / "metrics.json").read_text())
    assert (stops.out_dir, stops.error) == (str(out / "stops"), None)
    assert fails.out_dir == str(out / "fails") and "fail_at = 0.15 s reached" in fails.error, fails.error
    assert (unresolved.name, unresolved.file, unresolved.out_dir) == ("unresolved", str(paths[3]), "")
    assert unresolved.error.startswith("bad input: ") and "d.nothing" in unresolved.error, unresolved.error
    assert _HerePool.made[-1] == min(os.cpu_count(), 4)  # by default a worker per core, at most one per run
    lists.run_many(paths[:2], tmp_path / "jobs", quiet=True, jobs=1)
    lists.run_many(paths[:1], tmp_path / "one", quiet=True, jobs=2)
    assert _HerePool.made[-2:] == [1, 1]  # as asked; no more workers than runs
    again = lists.summary_table([ok, fails], out)  # into the folder the runs made
    assert again.read_text().splitlines()[0] == "name,file,error"
    (late,) = lists.run_many(paths[:1], tmp_path / "late", quiet=True, timeout=1e-9)  # ends at its first step
    assert (late.out_dir, late.metrics) == ("", {}) and late.error.startswith("longer than timeout = 1e-09 s"), \
        late.error
    with pytest.raises(BadInput, match="core = 'fast': expected one of auto, c, python"):
        lists.run_many(paths[:1], tmp_path / "fast", quiet=True, core="fast")


def test_many_scenarios_show_their_progress_on_a_terminal_unless_quiet(tmp_path, c_fmus, monkeypatch):
    """A progress bar (tqdm) on stderr when it is a terminal, by default; none with quiet."""
    import io
    import sys
    import threading

    import tqdm

    from orchestration.campaign import lists
    monkeypatch.setattr(lists, "LocalPool", _HerePool)
    # a lock of this process's own, no monitor thread: tqdm's default lock is a multiprocessing
    # one, shared with every process forked after it was made (mutmut forks a child per mutant
    # from the process that ran this test first), and one child killed holding it deadlocked
    # the next ones (seen, py-spy: TqdmDefaultWriteLock.acquire)
    monkeypatch.setattr(tqdm.tqdm, "_lock", threading.RLock(), raising=False)  # made on first use
    monkeypatch.setattr(tqdm.tqdm, "monitor_interval", 0)

    class Terminal(io.StringIO):
        def isatty(self):
            return True
    for quiet in (False, True):
        monkeypatch.setattr(sys, "stderr", Terminal())
        kw = {"quiet": True} if quiet else {}
        lists.run_many(_scenario_files(tmp_path, c_fmus)[:1], tmp_path / "out", **kw)
        assert ("0/1 [" in sys.stderr.getvalue()) == (not quiet), sys.stderr.getvalue()  # tqdm: n/total [time
    # a bad scenario counts as done from the start (1/2); a run of 0.3 s (tests/fmus/Slow.c),
    # longer than tqdm's 0.1 s between refreshes, is shown done (2/2) before the bar is cleared
    bad, slow = tmp_path / "bad.yaml", tmp_path / "slow.yaml"
    bad.write_text("step: 0.1\n")
    slow.write_text(yaml.safe_dump({"name": "slow", "step": 0.1, "stop_time": 0.1, "components": {
        "s": {"fmu": str(c_fmus["Slow"]), "parameters": {"busy": 0.3}}}}))
    monkeypatch.setattr(sys, "stderr", Terminal())
    lists.run_many([bad, slow], tmp_path / "out2")
    text = sys.stderr.getvalue()
    assert "1/2 [" in text and "2/2 [" in text and "3/2" not in text and "run/s" in text, text
    assert text.endswith("\r") and "\n" not in text, text  # leave=False: the line is cleared, not left


def test_many_scenarios_take_the_overrides_the_swapped_fmus_and_the_core_asked_for(tmp_path, c_fmus, monkeypatch):
    """run_many's ``overrides`` name the folders (--set name=run: run, run-2), ``swap`` puts
    another FMU file in place of one the scenarios name (its provenance is the copy's), and
    ``core`` is each run's step loop (metrics.json says which ran and why)."""
    import shutil
    from pathlib import Path

    from orchestration.campaign import lists
    monkeypatch.setattr(lists, "LocalPool", _HerePool)
    other = tmp_path / "other.fmu"
    shutil.copy(c_fmus["Dahlquist"], other)
    out = tmp_path / "out"
    results = lists.run_many(_scenario_files(tmp_path, c_fmus)[:2], out, quiet=True, overrides=["name=run"],
                             swap={str(Path(c_fmus["Dahlquist"]).resolve()): str(other)}, core="python")
    assert [r.out_dir for r in results] == [str(out / "run"), str(out / "run-2")]
    for r in results:
        provenance = yaml.safe_load((Path(r.out_dir) / "scenario.resolved.yaml").read_text())["provenance"]
        assert provenance["fmus"]["d"]["path"] == str(other)
        assert r.metrics["core"] == {"path": "python", "why": "asked for (--core python)"}
