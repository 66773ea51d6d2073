"""Where the suite was blind (issue 17): bugs planted one at a time that no test saw. Each
is checked here against a hand-computed value and, where it is cheap, end to end.
- the heading wrap of the tracking metrics;
- the PD's integral, z_k = z_{k-1} + lambda e_k (Ki = 0 everywhere else);
- the validation harness's determinism check;
- a unit factor of the validation map applied the wrong way."""
import json
import math
from pathlib import Path

import numpy as np
import pytest

from orchestration.metrics import tracking_errors
from study import cli

ROOT = Path(__file__).resolve().parent.parent
HELIX = ROOT / "scenarios" / "paper" / "helix_lambda0.1.yaml"


# -- the heading wrap -----------------------------------------------------------------------

@pytest.mark.parametrize("psi, psi_ref, expected", [
    (3.1, -3.1, 2 * math.pi - 6.2),     # across +-pi: 0.083 rad, not -6.2
    (-3.1, 3.1, 6.2 - 2 * math.pi),
    (0.5, 0.5 + 4 * math.pi, 0.0),      # two turns apart: the same heading
    (0.0, math.pi, math.pi),            # exactly pi: wrapped to +pi, not -pi
    (0.2, -0.3, -0.5),                  # nothing to wrap
])
def test_the_heading_error_is_wrapped_by_hand(psi, psi_ref, expected):
    e = tracking_errors([[0.0] * 5 + [psi]], [[0.0] * 5 + [psi_ref]])
    assert e[0, 5] == pytest.approx(expected, abs=1e-12) and -math.pi < e[0, 5] <= math.pi


def test_a_run_whose_plant_heading_is_a_turn_off_the_reference_has_a_small_heading_error(fmus, tmp_path):
    """The plant starts at the reference heading less 2 pi: the same heading. The TDC wraps
    its error (ssa), so the loop is the paper's, and the metrics must say so: the psi error
    stays that of the plain run (a few mrad), not 2 pi."""
    runs = {}
    for name, psi0 in (("plain", math.pi / 2), ("turned", math.pi / 2 - 2 * math.pi)):
        out = tmp_path / name
        eta0 = f"[10.0, 0.0, 0.0, 0.0, 0.0, {psi0!r}]"
        assert cli.main([str(HELIX), "--out", str(out), "--quiet", "--plots", "none",
                         "--set", f"plant.eta0={eta0}", "--set", "stop_time=8.0"]) == 0
        runs[name] = json.loads((out / "metrics.json").read_text())["tracking"]["per_axis"]["psi"]["max"]
    assert runs["turned"] < 0.05 and runs["turned"] == pytest.approx(runs["plain"], rel=1e-6, abs=1e-9)


# -- the PD's integral term -----------------------------------------------------------------

def test_the_pd_integral_grows_by_lambda_times_the_error_each_sample(fmus, unzipped):
    """Kp = Kd = 0, Ki = 2, M_bar = 1, a constant x error e = 0.5 m at zero attitude (J = I):
    tau_x after sample k is M_bar Ki z_k with z_k = k lambda e, so tau_x(k) = 2 * k * 0.05 *
    0.5 = 0.05 k N, for lambda = 0.05 s."""
    from fmi_helpers import SingleFMU
    lam = 0.05
    params = {"sample_period": lam, **{f"Kp[{i}]": 0.0 for i in range(1, 7)},
              **{f"Kd[{i}]": 0.0 for i in range(1, 7)}, **{f"Ki[{i}]": 2.0 for i in range(1, 7)},
              **{f"M_bar[{i}]": 1.0 for i in range(1, 7)}}
    f = SingleFMU(fmus["PDController"], unzipped(fmus["PDController"]), "pd", params)
    f.set({"eta_ref[1]": 0.5})
    for k in range(1, 21):
        f.step(lam)
        tau = f.get([f"tau[{i}]" for i in range(1, 7)])
        assert tau[0] == pytest.approx(0.05 * k, rel=1e-12) and tau[1:] == [0.0] * 5


def test_the_pd_integral_removes_a_constant_disturbance_in_closed_loop(fmus, tmp_path):
    """A constant 20 N surge disturbance (an offset on the command's connection) holds the
    PD without integral off the reference: its x error settles where the PD's force balances
    it, about 20 N / (M_bar Kp) = 20 / (268.3 * 2.25) = 0.033 m (less the damping's share).
    With Ki = 1 the integral removes it: the error at 40 s is a tenth of that at most."""
    from orchestration.runfolder import RunFolder
    ends = {}
    for ki in (0.0, 1.0):
        (tmp_path / f"ki{ki}.yaml").write_text(f"""extends: {ROOT}/scenarios/validation/step.yaml
name: pd_ki{ki}
stop_time: 40.0
components:
  controller:
    fmu: {fmus['PDController']}
    parameters: {{Kp: [2.25, 2.25, 2.25, 2.25, 2.25, 2.25], Kd: [3.0, 3.0, 3.0, 3.0, 3.0, 3.0], Ki: [{ki}, {ki}, {ki}, {ki}, {ki}, {ki}]}}
connections:
  - plant.eta -> sensors.eta_true
  - plant.eta_dot -> sensors.eta_dot_true
  - plant.eta_ddot -> sensors.eta_ddot_true
  - sensors.eta -> controller.eta
  - sensors.eta_dot -> controller.eta_dot
  - sensors.eta_ddot -> controller.eta_ddot
  - reference.eta_ref -> controller.eta_ref
  - reference.eta_ref_dot -> controller.eta_ref_dot
  - reference.eta_ref_ddot -> controller.eta_ref_ddot
  - {{from: controller.tau, to: plant.tau, offset: [20.0, 0.0, 0.0, 0.0, 0.0, 0.0]}}
""")
        out = tmp_path / f"out{ki}"
        assert cli.main([str(tmp_path / f"ki{ki}.yaml"), "--out", str(out), "--quiet", "--plots", "none"]) == 0
        ends[ki] = abs(RunFolder(out).read().errors[-1, 0])
    assert 0.005 < ends[0.0] < 0.04 and ends[1.0] < 0.1 * ends[0.0], ends


# -- the validation harness's guards ----------------------------------------------------------

def test_a_controller_that_never_repeats_a_run_fails_the_determinism_check(fmus, third_party, tmp_path):
    """Misbehaving mode 10 adds 1e-9 N of OS entropy to its command: the two runs of every
    case differ, and the harness says so, even where every other criterion passes."""
    from study.validation.harness import validate
    from test_validation import MISBEHAVING_SUITE, VALIDATION
    (tmp_path / "suite.yaml").write_text(MISBEHAVING_SUITE.replace("VALIDATION", str(VALIDATION)))
    (tmp_path / "map.yaml").write_text("parameters: {mode: 10}\n")
    report, code = validate(third_party["Misbehaving"], tmp_path / "map.yaml", tmp_path / "suite.yaml",
                            out=tmp_path / "out", jobs=2, log=lambda *a: None)
    assert code == 1
    for case in report["cases"]:
        criteria = {c["name"]: c["passed"] for c in case["criteria"]}
        assert criteria["finished"] and not criteria["deterministic"] and not case["passed"]
        assert "the second run gave other results than the first" in case["reason"]
    step = report["cases"][1]  # its error criterion passes: only the determinism check fails it
    assert [c["name"] for c in step["criteria"] if not c["passed"]] == ["deterministic"]


@pytest.mark.parametrize("port, wrong", [("eta", "[0.001, 0.001, 0.001, 1, 1, 1]"), ("tau", "0.001")])
def test_a_unit_factor_the_wrong_way_round_fails_the_vendor_controller(fmus, third_party, tmp_path, port, wrong):
    """The vendor's controller works in mm and kN (tests/test_validation.py's map, which
    passes). With the factor inverted on the measured position (it sees 1e6 times too
    little) or on the command (the plant gets 1e6 times too little), the 1 m step is not
    within 5 cm of its target after 9 s, and the case fails."""
    from study.validation.harness import validate
    from test_validation import MISBEHAVING_SUITE, VALIDATION, VENDOR_MAP
    strict = MISBEHAVING_SUITE.replace("final_position_error_m: 10.0", "final_position_error_m: 0.05")
    (tmp_path / "suite.yaml").write_text(strict.replace("stop_time=3.0", "stop_time=10.0").replace(
        "VALIDATION", str(VALIDATION)))
    right = {"eta": "[1000, 1000, 1000, 1, 1, 1]", "tau": "1000"}[port]
    assert f"factor: {right}" in VENDOR_MAP
    for text, passes in ((VENDOR_MAP, True), (VENDOR_MAP.replace(f"factor: {right}", f"factor: {wrong}", 1), False)):
        (tmp_path / "map.yaml").write_text(text)
        report, code = validate(third_party["VendorController"], tmp_path / "map.yaml", tmp_path / "suite.yaml",
                                out=tmp_path / f"out-{passes}", jobs=2, log=lambda *a: None)
        step = report["cases"][1]
        assert step["passed"] == passes, step["reason"]


# -- the paper report's verdict on claim 2 ----------------------------------------------------

class SyntheticRun:
    """What study/claims.py reads of a run (study/report.Run), from made-up errors: a
    tracking error of ``bump`` on every axis in the window [a, b] s, 0.001 elsewhere."""

    def __init__(self, name, lam, a, b, bump):
        from study.report import Run
        self.name, self.lam = name, lam
        self.t = np.arange(0.0, 32.0 + 1e-9, 0.1)
        level = np.where((self.t >= a) & (self.t <= b), bump, 0.001)
        self.e = np.column_stack([level] * 6)
        self.window, self.norms = Run.window.__get__(self), Run.norms.__get__(self)
        from orchestration.metrics import summarize
        self.summary = summarize(self.e)


@pytest.mark.parametrize("a, b, verdict", [(1.0, 3.0, "agrees"), (28.0, 31.0, "agrees"), (12.0, 14.0, "differs")])
def test_the_claim_2_verdict_follows_where_the_largest_error_is(a, b, verdict):
    """The paper: "the error is higher during the acceleration and deceleration". A peak
    while accelerating (1-3 s) or decelerating (28-31 s) agrees; a peak mid-cruise (12-14 s)
    differs, however large."""
    import yaml
    from study.claims import paper_claims
    spec = yaml.safe_load((ROOT / "scenarios" / "paper" / "_report.yaml").read_text())
    runs = {n: SyntheticRun(n, lam, a, b, 0.5) for n, lam in (("helix_lambda0.01", 0.01), ("helix_lambda0.1", 0.1))}
    text = paper_claims(runs, spec)
    claim2 = text.split("### 2.")[1].split("###")[0]
    assert f"**Verdict: {verdict}.**" in claim2, claim2[-400:]


def test_the_harness_judges_two_runs_that_differ_in_one_digit_not_deterministic(fmus, tmp_path):
    """The determinism criterion on its own: the same case folder twice, then the second
    run's results.csv changed in one digit of one value: passed, then not, with the reason."""
    import shutil
    from study.validation.harness import _judge
    from study.validation.suite import load_suite
    from test_validation import MISBEHAVING_SUITE, VALIDATION
    (tmp_path / "suite.yaml").write_text(MISBEHAVING_SUITE.replace("VALIDATION", str(VALIDATION)))
    case = load_suite(tmp_path / "suite.yaml").cases[1]  # the step
    run1 = tmp_path / "case" / "run1"
    assert cli.main([str(case.scenario), *sum((["--set", s] for s in case.set), []), "--out", str(run1),
                     "--quiet", "--plots", "none"]) == 0
    shutil.copytree(run1, tmp_path / "case" / "run2")
    status = {"rows": 301, "wall_time_s": 0.1}
    judged = lambda: {c["name"]: c["passed"] for c in _judge(case, tmp_path / "case", status, None, status, None,
                                                             0.01)["criteria"]}
    assert judged()["deterministic"]
    csv = tmp_path / "case" / "run2" / "results.csv"
    lines = csv.read_text().splitlines()
    last = lines[-1].split(",")
    last[1] = repr(float(last[1]) + 1e-9)  # one value, in its last digits
    csv.write_text("\n".join(lines[:-1] + [",".join(last)]) + "\n")
    result = _judge(case, tmp_path / "case", status, None, status, None, 0.01)
    assert not {c["name"]: c["passed"] for c in result["criteria"]}["deterministic"] and not result["passed"]
    assert "the second run gave other results than the first" in result["reason"]
