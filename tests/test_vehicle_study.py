"""The study page on the shipped vehicles (issue 14, study/vehicles.py), from
scenarios/vehicles/_report.yaml with two of its RexROV speeds for the saturation study
(25 runs of 32 s, about 30 s on two cores): its tables against numbers recomputed here with
numpy from each run's results.csv, its scenarios against the vehicle files and the
independent numpy model, the spheroid's runs against the paper's own scenario, the
saturation share against an allocation built here."""
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml
from fmpy import read_model_description
from reference_model import MatrixModel

from fmus import build, vehicles
from orchestration.errors import BadInput
from orchestration.resolve import resolve
from orchestration.run import simulate
from orchestration.runfolder import RunFolder
from orchestration.scenario import load
from study import report
from study import vehicles as study

ROOT = Path(__file__).resolve().parent.parent
SPEC = ROOT / "scenarios" / "vehicles" / "_report.yaml"
def short_spec():
    """The shipped spec with two of the RexROV's speeds for the saturation study: no
    thruster saturated, and one saturated most of the time yet within reach."""
    spec = yaml.safe_load(SPEC.read_text())
    spec["base"] = str(ROOT / "scenarios" / "paper" / "_base.yaml")
    spec["controllers"] = {k: {**c, "extends": str(ROOT / "scenarios" / "vehicles" / c["extends"])}
                           for k, c in spec["controllers"].items()}
    spec["saturation"]["speed_scales"] = {"rexrov": [0.5, 1.25]}
    return spec


@pytest.fixture(scope="module")
def study_runs(fmus, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("vehicles")
    (tmp / "spec").mkdir()
    (tmp / "spec" / "_report.yaml").write_text(yaml.safe_dump(short_spec(), sort_keys=False))
    readme, failed = report.generate(tmp / "spec", tmp / "page", tmp / "runs", jobs=2, quiet=True)
    assert not failed, [c.error for c in failed]
    return tmp, readme.read_text()


def run_data(tmp, name):
    return RunFolder(tmp / "runs" / name).read()


def errors(data):
    """eta_ref - eta, the heading wrapped to (-pi, pi]: written here, not metrics.py."""
    e = data.signal("reference.eta_ref") - data.signal("plant.eta")
    e[:, 3:] = np.angle(np.exp(1j * e[:, 3:]))
    return e


def table_row(page, *cells, section=None):
    """The cells of the row that starts with ``cells`` in the first table after the
    heading that starts with ``section``."""
    head = "| " + " | ".join(cells) + " | "
    page = page[page.index("\n" + section):] if section else page
    line = next(l for l in page.splitlines() if l.startswith(head))
    return [c.strip() for c in line[len(head):].strip(" |").split("|")]


def test_every_error_in_the_page_is_the_runs(study_runs):
    tmp, page = study_runs
    spec = short_spec()
    for v in spec["vehicles"]:
        k = spec["vehicles"][v]["speed_scale"]
        for c in spec["controllers"]:
            cells = table_row(page, f"`{v}`", c)
            for j, lam in enumerate(spec["lambdas"]):
                e = errors(run_data(tmp, study.Case(c, v, lam, k, False).name))
                pos, att = np.linalg.norm(e[:, :3], axis=1), np.linalg.norm(e[:, 3:], axis=1)
                expected = [np.max(pos), np.sqrt(np.mean(pos ** 2)), np.max(att), np.sqrt(np.mean(att ** 2))]
                assert cells[4 * j:4 * j + 4] == [f"{x:.3g}" for x in expected], (v, c, lam)


def test_the_lambda_ratio_is_the_ratio_of_the_maxima(study_runs):
    tmp, page = study_runs
    for v, k in (("spheroid", 1.0), ("bluerov2_heavy", 0.25), ("rexrov", 0.5)):
        pos = [np.max(np.linalg.norm(errors(run_data(tmp, study.Case("TDC", v, lam, k, False).name))[:, :3], axis=1))
               for lam in (0.01, 0.1)]
        assert table_row(page, f"`{v}`", section='## "The errors')[0] == f"{pos[1] / pos[0]:.3g}"


def test_the_spheroid_runs_are_the_papers_own_scenario(study_runs):
    """UnderwaterVehicle_spheroid told its diag(M_RB) and the helix at k = 1 is the paper's
    loop: the same numbers as scenarios/paper/helix_lambda0.01.yaml."""
    tmp, _ = study_runs
    series, error = simulate(resolve(load(ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml")))
    assert error is None
    ours = run_data(tmp, study.Case("TDC", "spheroid", 0.01, 1.0, False).name)
    paper_eta = np.column_stack([series.column(f"plant.eta[{i}]") for i in range(1, 7)])
    assert np.allclose(ours.signal("plant.eta"), paper_eta, rtol=0, atol=1e-12)


def test_each_controller_is_told_its_vehicles_inertia_or_built_on_its_model(study_runs):
    """M_bar: diag(M_RB) of the numpy model (tests/reference_model.py); the computed-torque
    FMU's start values: the vehicle file's coefficients."""
    tmp, _ = study_runs
    for v in ("spheroid", "bluerov2_heavy", "rexrov"):
        p = vehicles.load(v).parameters
        k = short_spec()["vehicles"][v]["speed_scale"]
        for c in ("TDC", "PD"):
            s = yaml.safe_load((tmp / "runs" / "scenarios" / f"{study.Case(c, v, 0.01, k, False).name}.yaml").read_text())
            assert np.allclose(s["components"]["controller"]["parameters"]["M_bar"], np.diag(MatrixModel(p).MRB),
                               rtol=1e-14)
            assert s["components"]["plant"]["fmu"] == str(build.fmu_path(f"UnderwaterVehicle_{v}"))
            assert s["components"]["reference"]["parameters"]["speed_scale"] == k
        s = yaml.safe_load((tmp / "runs" / "scenarios" /
                            f"{study.Case('computed torque', v, 0.01, k, False).name}.yaml").read_text())
        fmu = s["components"]["controller"]["fmu"]
        assert Path(fmu).name == f"ComputedTorqueController_{v}.fmu"
        start = {x.name: float(x.start) for x in read_model_description(fmu).modelVariables if x.start is not None}
        assert [start[f"added_mass[{i}]"] for i in range(1, 7)] == list(p["added_mass"])
        assert [start[f"D_quad[{i}]"] for i in range(1, 7)] == list(p["D_quad"])
        assert start["m"] == p["m"]


def test_with_its_exact_model_the_computed_torque_baseline_beats_the_tdc_on_every_vehicle(study_runs):
    """Inverse dynamics with the plant's own coefficients leaves only the sampling error;
    the TDC adds its estimation error (eq. 14): CT must do better, PD (no model, no
    estimate) far worse than both."""
    tmp, _ = study_runs
    for v, k in (("spheroid", 1.0), ("bluerov2_heavy", 0.25), ("rexrov", 0.5)):
        pos = {c: np.max(np.linalg.norm(errors(run_data(tmp, study.Case(c, v, 0.01, k, False).name))[:, :3], axis=1))
               for c in ("TDC", "computed torque", "PD")}
        assert pos["computed torque"] < pos["TDC"] < pos["PD"] / 10, (v, pos)


def numpy_allocation(t):
    """T (6 x n) from the thruster layout, written here with numpy's cross product."""
    r, d = np.array(t["positions"]), np.array(t["directions"])
    return np.vstack([d.T, np.cross(r, d).T])


def test_the_saturation_share_is_what_an_allocation_built_here_says(study_runs):
    tmp, page = study_runs
    t = vehicles.load("rexrov").thrusters
    P = np.linalg.pinv(numpy_allocation(t))
    for k in (0.5, 1.25):
        data = run_data(tmp, study.Case("TDC", "rexrov", 0.01, k, True).name)
        u = data.metric_signal("command") @ P.T  # each sample's command, allocated
        beyond = np.sum((u > np.array(t["f_max"]) + 1e-9) | (u < np.array(t["f_min"]) - 1e-9), axis=1)
        assert np.array_equal(data.signal("thrusters.saturated"), beyond)  # recorded with the command it judged
        share = np.mean(beyond > 0)
        row = table_row(page, "`rexrov`", f"{k:g}", f"{2 * k:g}", "thrusters, own command fed back")
        assert row[3] == f"{100 * share:.3g} %"  # errors ideal, thrusters, their ratio, this
        if k == 0.5:
            assert share == 0.0


def test_unsaturated_feeding_back_tau_limited_changes_nothing(study_runs):
    """T T^+ = I: with no thruster saturated, tau_limited is the command, so the run is the
    own-command run up to round-off."""
    tmp, _ = study_runs
    own, fed = (run_data(tmp, study.Case("TDC", "rexrov", 0.01, 0.5, True, f).name) for f in (None, "tau_limited"))
    assert np.allclose(own.signal("plant.eta"), fed.signal("plant.eta"), rtol=0, atol=1e-9)


def test_a_clipped_thruster_costs_the_own_command_tdc_little_because_the_force_is_feasible(study_runs):
    """RexROV at k = 1.25: a thruster saturates in most samples, yet the TDC fed its own
    command tracks within 10 % of ideal actuation. Why, checked with numpy: while cruising,
    the force applied is T u with every thrust u within its limits (a feasible force), but
    the pseudo-inverse allocation of that same force asks some thruster for more than its
    limit. The TDC's command grows until the clipped allocation applies it; fed tau_limited
    it cannot, and falls behind (the largest error ten times the ideal run's at least)."""
    tmp, _ = study_runs
    t = vehicles.load("rexrov").thrusters
    T = numpy_allocation(t)
    P = np.linalg.pinv(T)
    ideal, own, fed = (run_data(tmp, study.Case("TDC", "rexrov", 0.01, 1.25, th, f).name)
                       for th, f in ((False, None), (True, None), (True, "tau_limited")))
    pos = {k: np.max(np.linalg.norm(errors(d)[:, :3], axis=1)) for k, d in (("ideal", ideal), ("own", own), ("fed", fed))}
    assert np.mean(own.signal("thrusters.saturated") > 0) > 0.5
    assert pos["own"] <= 1.1 * pos["ideal"] and pos["fed"] > 10 * pos["ideal"], pos
    cruise = (own.time >= 10.0) & (own.time <= 25.0)
    u, tau = own.signal("thrusters.u")[cruise], own.signal("thrusters.tau")[cruise]
    assert np.all(u <= np.array(t["f_max"]) + 1e-9) and np.all(u >= np.array(t["f_min"]) - 1e-9)
    assert np.allclose(u @ T.T, tau, rtol=1e-12, atol=1e-8)
    pinv = tau @ P.T
    assert np.all(np.any((pinv > np.array(t["f_max"]) + 1.0) | (pinv < np.array(t["f_min"]) - 1.0), axis=1))


def test_the_surge_speed_at_full_thrust_is_the_closed_form(study_runs):
    """BlueROV2 (diagonal damping): the surge force X at which the first thruster of T^+ X
    e_1 meets its limit, and X = d_l u + d_q u^2 solved by hand."""
    _, page = study_runs
    v = vehicles.load("bluerov2_heavy")
    t = v.thrusters
    col = np.linalg.pinv(numpy_allocation(t))[:, 0]
    X = min((hi if c > 0 else lo) / c for c, lo, hi in zip(col, t["f_min"], t["f_max"]) if abs(c) > 1e-12)
    dl, dq = v.parameters["D_lin"][0], v.parameters["D_quad"][0]
    u = (-dl + math.sqrt(dl * dl + 4 * dq * X)) / (2 * dq)
    assert study.surge_speed_at_full_thrust(v) == pytest.approx(u, rel=1e-9)
    assert table_row(page, "`bluerov2_heavy`")[4] == f"{u:.3g}"  # title, m, k, cruise, this


def test_the_page_is_the_same_bytes_from_the_same_runs(study_runs, tmp_path):
    tmp, page = study_runs
    spec = short_spec()
    _, cases = study.scenarios(spec, tmp / "spec", tmp_path / "scenarios")
    runs = {n: report.Run(report_case(tmp, n)) for n in cases}
    again = study.page(runs, cases, spec, tmp_path)
    assert again == page.split("\n## Runs that failed")[0]
    for png in ("position_error_max.png", "saturation.png"):
        assert (tmp_path / png).read_bytes() == (tmp / "page" / png).read_bytes()


def report_case(tmp, name):
    from orchestration.campaign import CaseResult
    return CaseResult(name, "", str(tmp / "runs" / name))


@pytest.mark.parametrize("edit, words", [
    (lambda s: s.update(lambdas=[0.01, -1]), "lambdas.1: expected a positive number, not -1"),
    (lambda s: s["vehicles"].update(nautilus={"speed_scale": 1}), "vehicles.nautilus: no vehicle file"),
    (lambda s: s["saturation"]["speed_scales"].update(spheroid=[1.0]), "saturation.speed_scales.spheroid"),
    (lambda s: s["saturation"].update(feed_back=["u"]),
     "saturation.feed_back.0: expected a Thrusters output: tau_limited or tau, not 'u'"),
    (lambda s: s.update(vehicle={}), "unknown key 'vehicle'"),
    (lambda s: s["controllers"]["TDC"].pop("extends"), "controllers.TDC: 'extends' is a required property"),
    (lambda s: s["vehicles"]["rexrov"].update(speed_scale=float("inf")), "vehicles.rexrov.speed_scale = inf"),
    (lambda s: s.update(kind="vehicle"), "kind: expected 'paper', 'robustness' or 'vehicles', not 'vehicle'"),
])
def test_a_bad_spec_is_one_line_naming_the_key(tmp_path, edit, words):
    spec = yaml.safe_load(SPEC.read_text())
    edit(spec)
    shutil.copytree(SPEC.parent, tmp_path / "vehicles")
    (tmp_path / "vehicles" / "_report.yaml").write_text(yaml.safe_dump(spec))
    with pytest.raises(BadInput) as e:
        report.read_spec(tmp_path / "vehicles")
    assert words in str(e.value) and "_report.yaml" in str(e.value) and "\n" not in str(e.value)
    assert re.search(r"_report\.yaml(:\d+)?: ", str(e.value))
