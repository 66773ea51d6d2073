"""The validation suite (study/validation/suite.py) in this process: the shipped suite read
back against its file, suites written by hand for each refusal (one line naming the key),
and the controller's and thrusters' rewiring of a case's scenario against the composition
docs/validation.md states: into the FMU, fmu_in = f_map (f_conn src + o_conn) + o_map; out
of it, dst = f_conn (f_map fmu_out + o_map) + o_conn."""
import math

import pytest
import yaml

from orchestration.errors import BadInput
from study.validation import ports, suite
from study.validation.harness import DEFAULT_SUITE


def test_the_shipped_suite_is_its_file(fmus):
    data = yaml.safe_load(DEFAULT_SUITE.read_text())
    s = suite.load_suite(DEFAULT_SUITE)
    base = list(data["cases"])
    assert [c.name for c in s.cases[:len(base)]] == base
    defaults = data["defaults"]
    for c in s.cases[:len(base)]:
        given = data["cases"][c.name]
        assert c.scenario == (DEFAULT_SUITE.parent / given["scenario"]).resolve()
        assert c.criteria == {**defaults["criteria"], **given.get("criteria", {})}
        assert c.timeout_s == max(60.0, 20 * defaults["reference_cpu_time_s"]) and c.vehicle == "spheroid"
        assert c.plant_fmu is None and c.thrusters_fmu is None and c.description == given["description"]
        assert c.plant_step == 0.01  # scenarios/paper/_base.yaml, which every case extends: "plant RK4 at 0.01 s"
    assert s.vehicles[0] == "spheroid" and s.vehicles == list(dict.fromkeys(c.vehicle for c in s.cases))
    assert s.plant_steps == sorted({c.plant_step for c in s.cases})
    for vehicle, entry in (data.get("vehicles") or {}).items():
        for group, prefix in (("cases", f"{vehicle}/"), ("thrusters", f"{vehicle}/thrusters/")):
            for name in (entry or {}).get(group) or {}:
                (c,) = [c for c in s.cases if c.name == prefix + name]
                b = next(b for b in s.cases if b.name == name)
                assert c.vehicle == vehicle and c.plant_fmu.endswith(f"UnderwaterVehicle_{vehicle}.fmu")
                assert (c.thrusters_fmu is not None) == (group == "thrusters") and c.inertia is not None
                from fmus import vehicles
                title = vehicles.load(vehicle).title
                assert c.description == f"{title}{', with its thrusters' if group == 'thrusters' else ''}: " \
                                        f"{b.description}"
                assert c.set == b.set + list(entry.get("set") or []) + list(((entry[group] or {}).get(name) or {})
                                                                           .get("set") or [])
    only = s.only(["spheroid"])
    assert [c.name for c in only.cases] == base and s.only(None) is s


def write(tmp_path, text):
    path = tmp_path / "suite.yaml"
    path.write_text(text)
    return path


CASE = f"cases:\n  s:\n    scenario: {DEFAULT_SUITE.parent / 'step.yaml'}\n"


@pytest.mark.parametrize("text, words", [
    (CASE + "    criteria: {overshot_max: 0.1}\n", "cases.s.criteria.overshot_max: unknown criterion (did you mean "
                                                  "'overshoot_max'?)"),
    (CASE + "    criteria: {zzz: 0.1}\n", "cases.s.criteria.zzz: unknown criterion; known: position_error_max_m,"),
    (CASE + "    criteria: {overshoot_max: .nan}\n", "cases.s.criteria.overshoot_max = nan: expected a number"),
    (CASE + "    timeout_s: .inf\n", "cases.s.timeout_s = inf: expected a finite number of seconds"),
    ("defaults: {reference_wall_time_s: 1}\n" + CASE, "defaults.reference_wall_time_s: renamed reference_cpu_time_s"),
    ("defaults: {reference_cpu_time_s: .inf}\n" + CASE, "defaults.reference_cpu_time_s = inf: expected a number of "
                                                        "seconds"),
    ("cases:\n  s: {scenario: none.yaml}\n", "cases.s.scenario: no file "),
    (CASE + "vehicles:\n  nautilus: {}\n", "vehicles.nautilus: no vehicle file vehicles/nautilus.yaml; vehicles: "
                                            "['bluerov2_heavy', 'rexrov', 'spheroid']"),
    (CASE + "vehicles:\n  spheroid: {set: [a=1]}\n", "vehicles.spheroid: the spheroid is the cases' own plant; give it "
                                                    "a description only"),
    (CASE + "vehicles:\n  rexrov: {cases: {t: {}}}\n", "vehicles.rexrov.cases.t: no such case; cases: s"),
    (CASE + "vehicles:\n  rexrov: {cases: {s: {criteria: {bad: 1}}}}\n", "vehicles.rexrov.cases.s.criteria.bad: "
                                                                         "unknown criterion"),
])
def test_a_bad_suite_is_one_line_naming_the_key(tmp_path, fmus, text, words):
    path = write(tmp_path, text)
    with pytest.raises(BadInput) as e:
        suite.load_suite(path)
    assert str(e.value).startswith(f"{path}: {words}"), str(e.value)
    assert "\n" not in str(e.value)


def test_a_suite_of_one_case_derives_its_budget_and_refuses_an_unknown_vehicle(tmp_path, fmus):
    path = write(tmp_path, "defaults: {reference_cpu_time_s: 4.5}\n" + CASE)
    s = suite.load_suite(path)
    assert [c.timeout_s for c in s.cases] == [90.0]  # 20 x 4.5 s, above the 60 s floor
    assert s.description == "" and s.cases[0].description == "" and s.cases[0].set == []
    with pytest.raises(BadInput) as e:
        s.only(["rexrov"])
    assert str(e.value) == f"{path}: no vehicle ['rexrov']; the suite's vehicles: ['spheroid']"
    assert suite.load_suite(write(tmp_path, CASE)).cases[0].timeout_s == 60.0


def test_the_controller_is_rewired_through_the_map_with_factors_and_offsets_composed(tmp_path, tdc_spec):
    data = {"components": {"controller": {"fmu": "old.fmu"}, "plant": {}}, "metrics": {},
            "connections": ["plant.eta -> controller.eta",
                            {"from": "reference.eta_ref[2]", "to": "controller.eta_ref[2]", "factor": 3.0,
                             "offset": 0.25},
                            {"from": "controller.tau", "to": "plant.tau", "factor": [1, 2, 3, 4, 5, 6], "offset": 1.0},
                            "plant.eta -> sensors.eta", "plant.nu -> log.bus.nu",
                            {"from": "reference.eta_ref_dot", "to": "controller.eta_ref_dot", "factor": 2.0,
                             "offset": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]}]}
    out = suite.substitute_controller(data, tdc_spec)
    c = out["components"]["controller"]
    assert c == {"fmu": str(tdc_spec.fmu.resolve()), "parameters": {"Kp": 2.0}, "sampled": True,
                 "sample_period_parameter": "lam"}
    conns = out["connections"]
    into = [x for x in conns if isinstance(x, dict) and x["to"].startswith("controller.")]
    # eta mapped onto y with factor 1000 (m -> mm) on 1..3 and an offset 0.5: fmu_in = 1000 (1 src + 0) + 0.5
    assert into[:6] == [{"from": f"plant.eta[{i}]", "to": f"controller.y[{i}]",
                         "factor": 1000.0 if i <= 3 else 1.0, "offset": 0.5} for i in range(1, 7)]
    # eta_ref[2] under its standard name: fmu_in = 1 (3 src + 0.25) + 0
    assert into[6] == {"from": "reference.eta_ref[2]", "to": "controller.eta_ref[2]", "factor": 3.0, "offset": 0.25}
    out_of = [x for x in conns if isinstance(x, dict) and x["from"].startswith("controller.")]
    # tau from F in kN: dst = f_i (1000 F + 0) + 1
    assert out_of == [{"from": f"controller.F[{i}]", "to": f"plant.tau[{i}]", "factor": i * 1000.0, "offset": 1.0}
                      for i in range(1, 7)]
    # eta_ref_dot under its standard names, an offset per element: fmu_in = 1 (2 src + o_i) + 0
    assert into[7:] == [{"from": f"reference.eta_ref_dot[{i}]", "to": f"controller.eta_ref_dot[{i}]", "factor": 2.0,
                         "offset": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6][i - 1]} for i in range(1, 7)]
    assert "plant.eta -> sensors.eta" in conns and "plant.nu -> log.bus.nu" in conns  # a dotted variable name kept
    assert len(conns) == 6 + 1 + 6 + 2 + 6
    assert out["metrics"]["command"] == "plant.tau"
    assert out["record"] == ["plant.eta", "reference.eta_ref", "plant.tau"]


def test_a_port_left_unused_is_not_connected_and_no_period_parameter_is_not_set(tdc_spec):
    tdc_spec.ports["eta[2]"] = ports.Port("eta[2]", None)
    tdc_spec.sample_period_parameter = None
    data = {"components": {"controller": {}}, "metrics": {}, "connections": ["plant.eta -> controller.eta"]}
    out = suite.substitute_controller(data, tdc_spec, name="controller")
    assert [x["to"] for x in out["connections"]] == [f"controller.y[{i}]" for i in (1, 3, 4, 5, 6)]
    assert "sample_period_parameter" not in out["components"]["controller"]


def test_the_thrusters_go_between_what_drove_the_plant_and_the_plant():
    data = {"components": {"plant": {"fmu": "p.fmu"}, "controller": {}},
            "connections": [{"from": "controller.tau", "to": "plant.tau", "factor": 2.0, "offset": 0.5},
                            "controller.tau[3] -> plant.tau[3]", "plant.eta -> controller.eta"],
            "order": ["reference", "controller", "plant"]}
    out = suite.substitute_vehicle(data, "v.fmu", "t.fmu")
    assert out["components"]["plant"]["fmu"] == "v.fmu"
    assert out["components"]["thrusters"] == {"fmu": "t.fmu", "sampled": True}
    assert out["connections"] == [
        {"from": "controller.tau", "to": "thrusters.tau_c", "factor": 2.0, "offset": 0.5},
        {"from": "controller.tau[3]", "to": "thrusters.tau_c[3]", "factor": 1.0, "offset": 0.0},
        "plant.eta -> controller.eta", "thrusters.tau -> plant.tau"]
    assert out["order"] == ["reference", "controller", "thrusters", "plant"]
    plain = suite.substitute_vehicle({"components": {"plant": {"fmu": "p.fmu"}}, "connections": ["a.x -> b.y"]},
                                     "v.fmu")
    assert plain == {"components": {"plant": {"fmu": "v.fmu"}}, "connections": ["a.x -> b.y"]}


@pytest.fixture
def tdc_spec(tmp_path, fmus):
    (tmp_path / "map.yaml").write_text(
        "ports:\n  eta: {variable: y, factor: [1000, 1000, 1000, 1, 1, 1], offset: 0.5}\n"
        "  tau: {variable: F, factor: 1000}\nparameters: {Kp: 2.0}\nsample_period_parameter: lam\n")
    return ports.controller_spec(fmus["TDCController"], tmp_path / "map.yaml")


def test_a_case_scenario_without_a_plant_or_its_step_is_refused(tmp_path, c_fmus):
    (tmp_path / "s.yaml").write_text(f"step: 0.1\nstop_time: 1\ncomponents:\n  d: {{fmu: {c_fmus['Dahlquist']}}}\n")
    with pytest.raises(BadInput) as e:
        suite._plant_step(tmp_path / "s.yaml")
    assert str(e.value) == f"{tmp_path / 's.yaml'}: components: a validation case needs a 'plant' component"
    with pytest.raises(BadInput) as e:
        suite._plant_step(tmp_path / "s.yaml", "d")
    assert str(e.value) == f"{tmp_path / 's.yaml'}: components.d: the plant has no RK4 step parameter 'h'"
    assert math.isfinite(suite._plant_step(DEFAULT_SUITE.parent / "step.yaml"))


def test_a_case_plant_step_is_the_scenarios_h_else_the_plant_fmus(tmp_path, fmus):
    from fmpy import read_model_description
    plant = fmus["UnderwaterVehicle"]
    default = next(float(v.start) for v in read_model_description(str(plant)).modelVariables if v.name == "h")
    (tmp_path / "a.yaml").write_text(f"step: 0.1\nstop_time: 1\ncomponents:\n  plant: {{fmu: {plant}, "
                                     f"parameters: {{h: 0.02}}}}\n")
    (tmp_path / "b.yaml").write_text(f"step: 0.1\nstop_time: 1\ncomponents:\n  plant: {{fmu: {plant}}}\n")
    assert suite._plant_step(tmp_path / "a.yaml") == 0.02 != default
    assert suite._plant_step(tmp_path / "b.yaml") == default


def test_a_case_connection_is_the_arrow_or_the_mapping_with_factor_1_and_offset_0_by_default():
    """docs/validation.md's case connections: 'a.y -> b.u', or {from, to, factor, offset}
    with the identity's factor 1 and offset 0 where they are not given (as a scenario's)."""
    from study.validation.suite import _parse
    assert _parse(" a.y ->  b.u ") == ("a.y", "b.u", 1.0, 0.0)
    assert _parse({"from": "a.y", "to": "b.u"}) == ("a.y", "b.u", 1.0, 0.0)
    assert _parse({"from": "a.y", "to": "b.u", "factor": 2.0}) == ("a.y", "b.u", 2.0, 0.0)
    assert _parse({"from": "a.y", "to": "b.u", "offset": -1.0}) == ("a.y", "b.u", 1.0, -1.0)


def test_a_vehicles_set_comes_between_the_base_cases_and_its_own_and_a_folder_is_no_suite(tmp_path, fmus):
    """docs/validation.md: a vehicle's ``set:`` applies to each of its cases, after the base
    case's and before the vehicle case's own. A folder given as the suite is named so."""
    path = write(tmp_path, CASE + "    set: [a=1]\nvehicles:\n  rexrov:\n    set: [b=2]\n    cases: {s: {set: [c=3]}}\n")
    (c,) = [c for c in suite.load_suite(path).cases if c.name == "rexrov/s"]
    assert c.set == ["a=1", "b=2", "c=3"]
    with pytest.raises(BadInput) as e:
        suite.load_suite(tmp_path)
    assert str(e.value) == f"{tmp_path}: not a regular file; a suite is a text file"
