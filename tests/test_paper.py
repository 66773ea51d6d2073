"""The paper's simulations and the robustness set: bounds from the paper's text and from
physics (not numbers captured from a run), the report's determinism, the noise's seed."""
import math
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description

from study import cli
from study.report import generate

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "scenarios" / "paper"


@pytest.fixture(scope="session")
def paper(fmus, tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    readme, failed = generate(PAPER, out / "report", out / "runs", jobs=2, quiet=True)
    assert not failed, [c.error for c in failed]
    runs = {d.name: d for d in (out / "runs").iterdir()}
    return out, {name: _run(path) for name, path in runs.items()}


def _run(path):
    from orchestration.campaign import CaseResult
    from study.report import Run
    return Run(CaseResult(path.name, "", str(path)))


def maxima(run, a=-1.0, b=1e9):
    p, att = run.norms(a, b)
    return np.max(p), np.max(att)


def test_every_paper_scenario_runs_to_32_s_with_finite_errors(paper):
    _, runs = paper
    assert sorted(runs) == sorted(p.stem for p in PAPER.glob("helix*.yaml"))
    for name, r in runs.items():
        assert r.t[-1] == pytest.approx(32.0) and np.all(np.isfinite(r.e)), name


def test_an_initial_error_never_grows_much_beyond_where_it_started(paper):
    """With the initial error (0.6, 0.5, 0.4) m and (10, 15, 20) deg, a critically damped
    error dynamics never exceeds where it started by much. (The runs without one are compared
    with the independent loop of tests/reference_loop.py, in test_reference_loop.py.)"""
    _, runs = paper
    p, a = maxima(runs["helix_lambda0.1_initial_error"])
    start = math.dist((0, 0, 0), (0.6, 0.5, 0.4))
    assert start * (1 - 1e-12) <= p < 1.1 * start  # it starts there
    assert a < 1.1 * math.radians(math.hypot(10, 15, 20))


@pytest.mark.parametrize("case", ["", "_current"])
def test_the_lambda_ratio_of_the_errors_is_the_independent_loops(paper, case):
    """The errors at lambda = 0.1 s over those at 0.01 s (about 10 here, the paper's claim 1
    says five), the same within 0.5 % as the ratio of the independent loop of
    tests/reference_loop.py, which shares no code with the FMUs."""
    from reference_loop import reference_metrics
    from test_reference_loop import vehicle_parameters
    _, runs = paper
    fast, slow = runs[f"helix_lambda0.01{case}"], runs[f"helix_lambda0.1{case}"]
    params = vehicle_parameters(read_model_description(str(ROOT / "build" / "fmus" / "UnderwaterVehicle.fmu")))
    v_c = (0.7071, 0.7071, 0.0) if case else (0.0, 0.0, 0.0)
    ref = [reference_metrics(params, lam, v_c) for lam in (0.01, 0.1)]
    for i, key in enumerate(("position_error_max_m", "attitude_error_max_rad")):
        ours = maxima(slow)[i] / maxima(fast)[i]
        assert ours == pytest.approx(ref[1][key] / ref[0][key], rel=5e-3) and ours > 3


def test_initial_error_has_died_out_after_10_s(paper):
    _, runs = paper
    p, a = maxima(runs["helix_lambda0.1_initial_error"], 10.0, 32.0)
    pn, an = maxima(runs["helix_lambda0.1"], 10.0, 32.0)
    assert p <= 1.5 * pn and a <= 1.5 * an


@pytest.mark.parametrize("name", ["helix_lambda0.01", "helix_lambda0.1"])
def test_errors_are_largest_while_accelerating_and_decelerating(paper, name):
    _, runs = paper
    r = runs[name]
    transients = [max(maxima(r, 0, 5)[i], maxima(r, 27, 32)[i]) for i in (0, 1)]
    cruise = maxima(r, 5.01, 26.99)
    assert transients[0] > cruise[0] and transients[1] > cruise[1]


def test_report_names_every_figure_and_claim(paper):
    out, _ = paper
    text = (out / "report" / "README.md").read_text()
    for n in range(2, 15):
        assert f"fig{n:02d}_" in text and any((out / "report").glob(f"fig{n:02d}_*.png")), n
    for claim in ("nearly five times", "acceleration and deceleration", "converge to a small set",
                  "oscillations", "satisfactory"):
        assert claim in text
    assert text.count("**Verdict:") == 5 and "Stand-ins" in text


def test_each_verdict_of_the_report_is_the_one_its_runs_give(paper):
    """The five verdicts of the generated page, against each claim judged here from the runs
    with the thresholds of scenarios/paper/_report.yaml (claim 4's swings by scipy's
    find_peaks, not the report's own count)."""
    import re

    import yaml
    from scipy.signal import find_peaks
    out, runs = paper
    text = (out / "report" / "README.md").read_text()
    verdicts = [v == "agrees" for v in re.findall(r"\*\*Verdict: (agrees|differs)\.\*\*", text)]
    spec = yaml.safe_load((PAPER / "_report.yaml").read_text())
    c, ph = spec["claims"], spec["phases"]
    lo, hi = c["lambda_ratio"]["band"]
    small, large = (runs[c["lambda_ratio"][k]] for k in ("small", "large"))
    ratios = [maxima(large)[i] / maxima(small)[i] for i in (0, 1)]
    expected = [all(lo <= r <= hi for r in ratios)]
    holds = True
    for name in c["phases"]["runs"]:
        r = runs[name]
        transients = [max(maxima(r, *ph["accelerating"])[i], maxima(r, *ph["decelerating"])[i]) for i in (0, 1)]
        cruise = maxima(r, ph["cruising"][0] + 0.01, ph["cruising"][1] - 0.01)
        holds &= transients[0] > cruise[0] and transients[1] > cruise[1]
    expected.append(holds)
    ci = c["initial_error"]
    late, nominal = maxima(runs[ci["run"]], ci["after"], ph["decelerating"][1]), \
        maxima(runs[ci["nominal"]], ci["after"], ph["decelerating"][1])
    expected.append(all(late[i] <= ci["factor"] * nominal[i] for i in (0, 1)))

    def swings(run):
        t, e = run.window(*c["current"]["window"])
        n = 0
        for i in (0, 1, 5):
            height = c["current"]["swing"] * np.max(np.abs(e[:, i]))
            n += sum(len(find_peaks(sign * e[:, i], height=height)[0]) for sign in (1, -1))
        return n
    expected.append(swings(runs[c["current"]["large"]]) > swings(runs[c["current"]["small"]]))
    a, b = (runs[c["noise"][k]].summary for k in ("small", "large"))
    expected.append(a["position_error_rms_m"] < b["position_error_rms_m"]
                    and a["attitude_error_rms_rad"] < b["attitude_error_rms_rad"])
    assert verdicts == expected


def test_report_is_deterministic(paper, tmp_path):
    out, _ = paper
    again, failed = generate(PAPER, tmp_path / "report", tmp_path / "runs", jobs=2, quiet=True)
    assert not failed
    for f in sorted((out / "report").iterdir()):
        assert (tmp_path / "report" / f.name).read_bytes() == f.read_bytes(), f.name


def test_noise_is_reproducible_with_a_seed_and_differs_with_another(fmus, tmp_path):
    scenario = str(PAPER / "helix_lambda0.01_current_noise.yaml")
    runs = {}
    for label, seed in (("a", 1), ("b", 1), ("c", 2)):
        out = tmp_path / label
        assert cli.main([scenario, "--set", "stop_time=2.0", "--set", f"seed={seed}", "--out", str(out),
                         "--quiet", "--no-plots"]) == 0
        runs[label] = (out / "results.csv").read_bytes()
    assert runs["a"] == runs["b"]
    assert runs["a"] != runs["c"]


# -- robustness -------------------------------------------------------------------

@pytest.fixture(scope="session")
def robustness(fmus, tmp_path_factory):
    out = tmp_path_factory.mktemp("robustness")
    readme, failed = generate(ROOT / "scenarios" / "robustness", out / "report", out / "runs", jobs=2, quiet=True)
    assert not failed, [c.error for c in failed]
    return {d.name: _run(d) for d in (out / "runs").iterdir()}


MISMATCHED = ["hydro0.5", "hydro1.5", "current"]


@pytest.mark.parametrize("lam", ["0.01", "0.1"])
def test_tdc_position_error_barely_depends_on_the_hydrodynamics(robustness, lam):
    """Only M_RB is needed: scaling added mass and damping by 0.5 .. 1.5 moves the TDC's
    largest position error by less than a factor 3 (issue 5's bound)."""
    pos = [maxima(robustness[f"tdc_{p}_lambda{lam}"])[0] for p in ("hydro0.5", "nominal", "hydro1.5")]
    assert max(pos) / min(pos) < 3


def test_tdc_beats_computed_torque_tenfold_on_mismatched_plants_at_lambda_0_01(robustness):
    for p in MISMATCHED:
        tdc, ct = maxima(robustness[f"tdc_{p}_lambda0.01"]), maxima(robustness[f"computed_torque_{p}_lambda0.01"])
        assert ct[0] > 10 * tdc[0] and ct[1] > 10 * tdc[1], p


def test_computed_torque_with_the_true_model_beats_tdc(robustness):
    """The ideal controller: the nominal model is the plant, and no current."""
    for lam in ("0.01", "0.1"):
        assert maxima(robustness[f"computed_torque_nominal_lambda{lam}"])[0] < maxima(robustness[f"tdc_nominal_lambda{lam}"])[0]


def test_pd_without_the_estimate_does_far_worse(robustness):
    for p in ["nominal"] + MISMATCHED:
        assert maxima(robustness[f"pd_{p}_lambda0.01"])[0] > 100 * maxima(robustness[f"tdc_{p}_lambda0.01"])[0]


def test_condition_26_holds_for_every_added_mass():
    """Eqs. (27)-(30): the eigenvalues of I - M^-1 M_RB are real, in [0, 1), equal to k a / (m + k a)
    per axis for a diagonal M_A and the CG at the origin."""
    from fmus.common.spheroid import reference_vehicle, rigid_body_diagonal
    from study import condition26
    v = reference_vehicle()
    m = rigid_body_diagonal(v)
    M_RB = condition26.rigid_body_inertia()
    for k in (0.5, 1.0, 1.5, 10.0):
        expected = sorted(k * a / (mi + k * a) for a, mi in zip(v["added_mass"], m))
        eig = condition26.eigenvalues(M_RB, k)
        assert np.allclose(np.real(eig), expected) and np.allclose(np.imag(eig), 0) and condition26.holds(M_RB, k)
    assert not condition26.holds(3.0 * np.array(m))  # M_bar > 2 M: an eigenvalue beyond -1
