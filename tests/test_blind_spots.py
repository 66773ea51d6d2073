"""Where the suite was blind (issue 17): bugs planted one at a time that no test saw. Each
is checked here against a hand-computed value and, where it is cheap, end to end.
- the heading wrap of the tracking metrics;
- the PD's integral, z_k = z_{k-1} + lambda e_k (Ki = 0 everywhere else);
- the validation harness's determinism check;
- a unit factor of the validation map applied the wrong way;
- each verdict of the paper report's claims, flipped by constructed errors;
- condition (26) against its closed form for a diagonal inertia."""
import json
import math
from pathlib import Path

import numpy as np
import pytest

from study import cli
from study.tracking import tracking_errors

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
        data = RunFolder(out).read()
        ends[ki] = abs(tracking_errors(data.metric_signal("actual"), data.metric_signal("reference"))[-1, 0])
    assert 0.005 < ends[0.0] < 0.04 and ends[1.0] < 0.1 * ends[0.0], ends


# -- the validation harness's guards ----------------------------------------------------------

def test_a_controller_that_never_repeats_a_run_fails_the_determinism_check(fmus, third_party, tmp_path):
    """Misbehaving mode 10 adds 1e-9 N of OS entropy to its command: the two runs of every
    case differ, and the harness says so, even where every other criterion passes."""
    from test_validation import MISBEHAVING_SUITE, VALIDATION

    from study.validation.harness import validate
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


def test_the_judge_compares_the_two_runs_byte_for_byte(fmus, tmp_path):
    """The harness's verdict on two real runs of the paper's noisy loop (1 s): the same seed
    twice is deterministic; seeds 1 and 2 are not, and the reason says so."""
    from study.validation.harness import CaseRun, _judge
    from study.validation.suite import Case
    noisy = ROOT / "scenarios" / "paper" / "helix_lambda0.1_current_noise.yaml"
    for seeds, same in (((1, 1), True), ((1, 2), False)):
        case_dir = tmp_path / f"seeds{seeds[0]}{seeds[1]}"
        for k, seed in enumerate(seeds, 1):
            assert cli.main([str(noisy), "--out", str(case_dir / f"run{k}"), "--quiet", "--plots", "none",
                             "--set", "stop_time=1.0", "--set", f"seed={seed}"]) == 0
        case = Case("noisy", noisy, criteria={})
        res = _judge(case, case_dir, CaseRun({"rows": 11, "wall_time_s": 1.0}), CaseRun({"rows": 11}), None)
        criteria = {c["name"]: c["passed"] for c in res["criteria"]}
        assert criteria == {"finished": True, "finite": True, "deterministic": same} and res["passed"] is same
        assert (res["reason"] is None) if same else (res["reason"] == "the second run gave other results than the first")


@pytest.mark.parametrize("port, wrong", [("eta", "[0.001, 0.001, 0.001, 1, 1, 1]"), ("tau", "0.001")])
def test_a_unit_factor_the_wrong_way_round_fails_the_vendor_controller(fmus, third_party, tmp_path, port, wrong):
    """The vendor's controller works in mm and kN (tests/test_validation.py's map, which
    passes). With the factor inverted on the measured position (it sees 1e6 times too
    little) or on the command (the plant gets 1e6 times too little), the 1 m step is not
    within 5 cm of its target after 9 s, and the case fails."""
    from test_validation import MISBEHAVING_SUITE, VALIDATION, VENDOR_MAP

    from study.validation.harness import validate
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
    """What study/claims.py reads of a run (study/report.Run), from made-up errors:
    ``errors(t)`` gives the N x 6 tracking errors at the times t (0 to 32 s, 0.01 s apart)."""

    def __init__(self, name, lam, errors):
        from study.report import Run
        from study.tracking import summarize
        self.name, self.lam = name, lam
        self.t = np.arange(0.0, 32.0 + 1e-9, 0.01)
        self.e = np.asarray(errors(self.t), float)
        self.window, self.norms = Run.window.__get__(self), Run.norms.__get__(self)
        self.summary = summarize(self.e)


def bump(a, b, height, floor=0.001):
    """Every axis: ``height`` in [a, b] s, ``floor`` elsewhere."""
    return lambda t: np.column_stack([np.where((t >= a) & (t <= b), height, floor)] * 6)


def level(value):
    return lambda t: np.full((len(t), 6), value)


def verdict(runs, number):
    """The verdict the paper report gives claim ``number`` on these runs."""
    import yaml

    from study.claims import paper_claims
    spec = yaml.safe_load((ROOT / "scenarios" / "paper" / "_report.yaml").read_text())
    text = paper_claims(runs, spec).split(f"### {number}.")[1].split("###")[0]
    return text.split("**Verdict: ")[1].split(".**")[0]


@pytest.mark.parametrize("a, b, expected", [(1.0, 3.0, "agrees"), (28.0, 31.0, "agrees"), (12.0, 14.0, "differs")])
def test_the_claim_2_verdict_follows_where_the_largest_error_is(a, b, expected):
    """The paper: "the error is higher during the acceleration and deceleration". A peak
    while accelerating (1-3 s) or decelerating (28-31 s) agrees; a peak mid-cruise (12-14 s)
    differs, however large."""
    runs = {n: SyntheticRun(n, lam, bump(a, b, 0.5)) for n, lam in (("helix_lambda0.01", 0.01), ("helix_lambda0.1", 0.1))}
    assert verdict(runs, 2) == expected


@pytest.mark.parametrize("ratio, expected", [(5.0, "agrees"), (3.6, "agrees"), (10.0, "differs"), (2.0, "differs")])
def test_the_claim_1_verdict_is_the_band_around_five(ratio, expected):
    """"Nearly five times": the maxima's ratio in [3.5, 6.5] (scenarios/paper/_report.yaml)."""
    runs = {"helix_lambda0.01": SyntheticRun("helix_lambda0.01", 0.01, level(0.001)),
            "helix_lambda0.1": SyntheticRun("helix_lambda0.1", 0.1, level(0.001 * ratio))}
    assert verdict(runs, 1) == expected


@pytest.mark.parametrize("after_10_s, expected", [(0.0012, "agrees"), (0.003, "differs")])
def test_the_claim_3_verdict_compares_the_late_errors_with_the_nominal_run(after_10_s, expected):
    """Converged: from 10 s on, within 1.5 times the nominal run's errors (0.001 here)."""
    start = lambda t: np.column_stack([np.where(t < 10.0, 0.8, after_10_s)] * 6)
    runs = {"helix_lambda0.1_initial_error": SyntheticRun("helix_lambda0.1_initial_error", 0.1, start),
            "helix_lambda0.1": SyntheticRun("helix_lambda0.1", 0.1, level(0.001))}
    assert verdict(runs, 3) == expected


def test_a_swing_is_a_strict_local_extremum_beyond_the_threshold():
    """Claim 4's count by hand: the strict extrema of this signal are 1, -2, 0.5, 0.8 and
    -2.9 (the plateau 3, 3 is none, the ends are none); beyond 1 in magnitude: -2 and -2.9."""
    from study.claims import extrema_count
    e = np.array([0.0, 1.0, 0.0, -2.0, -1.0, 3.0, 3.0, 0.5, 0.8, 0.7, -2.9, 1.9, 2.5])
    assert extrema_count(e, 1.0) == 2
    assert extrema_count(e, 0.6) == 4 and extrema_count(e, 0.0) == 5


@pytest.mark.parametrize("swinging, expected", [("helix_lambda0.1_current", "agrees"),
                                                ("helix_lambda0.01_current", "differs")])
def test_the_claim_4_verdict_counts_the_early_swings(swinging, expected):
    """Oscillations in the first 5 s at lambda = 0.1 s and not at 0.01 s: a decaying 2 Hz
    swing in x, y and psi, twice the size, against a plain decay, then the other way round.
    Either way the text gives the ratio of the position errors' maxima (numpy here): 2 at
    t = 0, smaller or larger."""
    swing = lambda t: np.column_stack([2 * np.exp(-t) * np.cos(4 * np.pi * t)] * 6)
    decay = lambda t: np.column_stack([np.exp(-t)] * 6)
    runs = {n: SyntheticRun(n, lam, swing if n == swinging else decay)
            for n, lam in (("helix_lambda0.1_current", 0.1), ("helix_lambda0.01_current", 0.01))}
    assert verdict(runs, 4) == expected
    peak = {n: np.max(np.linalg.norm(r.e[:, :3], axis=1)) for n, r in runs.items()}
    ratio = peak["helix_lambda0.1_current"] / peak["helix_lambda0.01_current"]
    assert ratio == pytest.approx(2.0 if expected == "agrees" else 0.5, rel=1e-12)
    says = (f"the lambda = 0.01 s run has {ratio:.3g} times smaller position errors" if expected == "agrees" else
            f"the lambda = 0.1 s ones {ratio:.3g} times larger in position")
    assert says in section(runs, 4).replace("\n", " ")


@pytest.mark.parametrize("small, large, expected", [(0.001, 0.004, "agrees"), (0.004, 0.001, "differs")])
def test_the_claim_5_verdict_wants_the_lower_delay_better_under_noise(small, large, expected):
    runs = {"helix_lambda0.01_current_noise": SyntheticRun("helix_lambda0.01_current_noise", 0.01, level(small)),
            "helix_lambda0.1_current_noise": SyntheticRun("helix_lambda0.1_current_noise", 0.1, level(large))}
    assert verdict(runs, 5) == expected


def section(runs, number):
    import yaml

    from study.claims import paper_claims
    spec = yaml.safe_load((ROOT / "scenarios" / "paper" / "_report.yaml").read_text())
    return paper_claims(runs, spec).split(f"### {number}.")[1].split("###")[0]


def vectors(pos, att):
    """Constant errors: the position part ``pos``, the attitude part ``att`` (3 each)."""
    return lambda t: np.tile(np.concatenate([pos, att]), (len(t), 1))


@pytest.mark.parametrize("pos_ratio, att_ratio, expected", [(3.5, 6.5, "agrees"), (6.5, 3.5, "agrees"),
                                                          (3.5, 6.625, "differs"), (6.625, 3.5, "differs")])
def test_claim_1s_band_includes_its_ends_and_its_table_is_the_ratios(pos_ratio, att_ratio, expected):
    """Errors (1, 2, 2)/8 m and (2, 3, 6)/64 rad (norms 3/8 and 7/64, exact in binary), the
    lambda = 0.1 s run ``pos_ratio`` and ``att_ratio`` times larger: 3.5 and 6.5 are the band's ends."""
    pos, att = np.array([1.0, 2.0, 2.0]) / 8, np.array([2.0, 3.0, 6.0]) / 64
    runs = {"helix_lambda0.01": SyntheticRun("helix_lambda0.01", 0.01, vectors(pos, att)),
            "helix_lambda0.1": SyntheticRun("helix_lambda0.1", 0.1, vectors(pos_ratio * pos, att_ratio * att))}
    text = section(runs, 1)
    p, a = f"{pos_ratio:.3g}", f"{att_ratio:.3g}"
    assert f"| max | {p} | {p} | {p} | {a} | {a} | {a} | {p} | {a} |" in text
    assert f"| RMS | {p} | {p} | {p} | {a} | {a} | {a} | {p} | {a} |" in text
    assert f"| | x | y | z | phi | theta | psi | position | attitude |\n|---|{'---|' * 8}\n" in text
    assert f"**Verdict: {expected}.** Measured overall ratios: {p} in position and\n{a} in attitude (max), {p} and {a} (RMS)." \
        in text
    assert ("in proportion to lambda" in text) is (expected == "differs")  # the explanation goes with the verdict


def split_errors(position, attitude):
    """x carries ``position``(t), phi ``attitude``(t); the other axes 0."""
    return lambda t: np.column_stack([position(t), 0 * t, 0 * t, attitude(t), 0 * t, 0 * t])


def peak_in(a, b, height, floor=0.01):
    return lambda t: np.where((t >= a) & (t <= b), height, floor)


@pytest.mark.parametrize("flat", ["position", "attitude"])
def test_claim_2_needs_both_parts_in_both_runs(flat):
    """lambda = 0.01 s: a peak while accelerating in one part only, the other flat (its
    transient maximum equal to its cruise maximum, not larger); lambda = 0.1 s: both
    peak. Claim 2 wants both parts of both runs: it differs."""
    bump, level_ = peak_in(1.0, 2.0, 0.5), (lambda t: np.full(len(t), 0.01))
    first = split_errors(level_, bump) if flat == "position" else split_errors(bump, level_)
    runs = {"helix_lambda0.01": SyntheticRun("helix_lambda0.01", 0.01, first),
            "helix_lambda0.1": SyntheticRun("helix_lambda0.1", 0.1, split_errors(bump, bump))}
    text = section(runs, 2)
    assert "**Verdict: differs.** The cruise phase holds an error as large as the transients." in text


@pytest.mark.parametrize("late_pos, late_att, expected", [(0.375, 0.0625, "agrees"), (0.25, 0.09375, "agrees"),
                                                          (0.5, 0.0625, "differs"), (0.25, 0.125, "differs")])
def test_claim_3_wants_both_parts_within_the_factor_its_ends_included(late_pos, late_att, expected):
    """After 10 s the nominal run's errors are 0.25 m and 0.0625 rad; the factor is 1.5, so
    0.375 m and 0.09375 rad (exact in binary) are its ends, still agreeing."""
    nominal = split_errors(lambda t: np.full(len(t), 0.25), lambda t: np.full(len(t), 0.0625))
    initial = split_errors(lambda t: np.where(t < 10.0, 0.8, late_pos), lambda t: np.where(t < 10.0, 0.3, late_att))
    runs = {"helix_lambda0.1_initial_error": SyntheticRun("helix_lambda0.1_initial_error", 0.1, initial),
            "helix_lambda0.1": SyntheticRun("helix_lambda0.1", 0.1, nominal)}
    text = section(runs, 3)
    assert f"**Verdict: {expected}.**" in text
    assert ("has not died out by 10 s" in text) is (expected == "differs")


def test_claim_4_wants_more_swings_at_the_larger_delay_not_as_many():
    swing = lambda t: np.column_stack([np.exp(-t) * np.cos(4 * np.pi * t)] * 6)
    runs = {n: SyntheticRun(n, lam, swing) for n, lam in (("helix_lambda0.1_current", 0.1), ("helix_lambda0.01_current", 0.01))}
    assert "**Verdict: differs.** The lambda = 0.1 s run swings" in section(runs, 4)


def test_claim_4_counts_each_axis_by_itself():
    """x swings, y decays, psi swings at lambda = 0.1 s: the table's columns say so."""
    from study.claims import extrema_count
    t = np.arange(0.0, 32.0 + 1e-9, 0.01)
    sw, dc = np.exp(-t) * np.cos(4 * np.pi * t), np.exp(-t)
    e = np.column_stack([sw, dc, sw, dc, dc, sw])  # y decays between x and z that swing
    runs = {"helix_lambda0.1_current": SyntheticRun("helix_lambda0.1_current", 0.1, lambda tt: e),
            "helix_lambda0.01_current": SyntheticRun("helix_lambda0.01_current", 0.01, lambda tt: np.column_stack([dc] * 6))}
    w = t <= 5.0 + 1e-9
    n = extrema_count(sw[w], 0.1 * np.max(np.abs(sw[w])))
    runs["helix_lambda0.01"] = SyntheticRun("helix_lambda0.01", 0.01, lambda tt: np.column_stack([dc] * 6))
    text = section(runs, 4)  # helix_lambda0.1 absent: its row left out, helix_lambda0.01's still there
    assert n > 0 and f"| `helix_lambda0.1_current` | {n} | 0 | {n} |" in text and "| `helix_lambda0.01` | 0 | 0 | 0 |" in text
    assert "**Verdict: agrees.** At lambda = 0.1 s the errors swing" in text


@pytest.mark.parametrize("small, large, expected", [((0.002, 0.002), (0.008, 0.008), "agrees"),
                                                    ((0.002, 0.009), (0.008, 0.008), "differs"),
                                                    ((0.008, 0.002), (0.008, 0.008), "differs"),
                                                    ((0.002, 0.008), (0.008, 0.008), "differs")])
def test_claim_5_wants_both_parts_strictly_better_at_the_lower_delay(small, large, expected):
    level2 = lambda p_, a_: split_errors(lambda t: np.full(len(t), p_), lambda t: np.full(len(t), a_))
    runs = {"helix_lambda0.01_current_noise": SyntheticRun("helix_lambda0.01_current_noise", 0.01, level2(*small)),
            "helix_lambda0.1_current_noise": SyntheticRun("helix_lambda0.1_current_noise", 0.1, level2(*large))}
    text = section(runs, 5)
    assert f"**Verdict: {expected}.**" in text and "m).\n\n**Verdict" in text  # without the current runs: no comparison
    runs["helix_lambda0.1_current"] = SyntheticRun("helix_lambda0.1_current", 0.1, level(0.001))
    assert "m).\n\n**Verdict" in section(runs, 5)  # one of the two: still none
    assert ("does not track better under noise here" in text) is (expected == "differs")


def test_a_claim_whose_runs_are_not_all_there_is_left_out():
    """Only one run of claims 4 and 5 each: neither is judged (and nothing fails)."""
    import yaml

    from study.claims import paper_claims
    spec = yaml.safe_load((ROOT / "scenarios" / "paper" / "_report.yaml").read_text())
    runs = {n: SyntheticRun(n, lam, level(0.001)) for n, lam in (("helix_lambda0.1_current", 0.1),
                                                                 ("helix_lambda0.1_current_noise", 0.1))}
    assert paper_claims(runs, spec) == ""


def test_the_numbers_of_claims_2_to_5_are_the_runs(tmp_path):
    """Each number the text of claims 2-5 prints, computed here with numpy from the made-up
    errors: phase maxima (spikes on the phases' boundary samples, 5 s and 27 s, belong to
    the transients, not to the cruise), the late-cruise share, the initial-error windows,
    claim 4's swing counts and amplitudes, claim 5's RMS values and growth."""
    t = np.arange(0.0, 32.0 + 1e-9, 0.01)
    on = lambda a, b: (t >= a - 1e-9) & (t <= b + 1e-9)

    def profile(scale, early=False):
        x = np.full(len(t), 0.01)
        x[on(1.0, 2.0)] = 0.5
        x[on(10.0, 25.0)] = 0.02
        x[on(29.0, 30.0)] = 0.4
        x[np.isclose(t, 5.0)] = x[np.isclose(t, 27.0)] = 0.3  # the cruise's ends: outside its window
        # inside it, near each end: the cruise's largest error just after its start (early) or
        # just before its end, so that its window's two ends are each checked by a run
        x[np.isclose(t, 5.5)], x[np.isclose(t, 26.5)] = (0.28, 0.25) if early else (0.2, 0.25)
        e = np.zeros((len(t), 6))
        e[:, 0], e[:, 1], e[:, 2] = scale * x, 1e-3, 1e-3
        e[:, 3], e[:, 4], e[:, 5] = scale * x / 2, 1e-3, 1e-3
        return e

    runs = {}
    for name, lam, scale, early in (("helix_lambda0.01", 0.01, 1.0, True), ("helix_lambda0.1", 0.1, 3.0, False)):
        runs[name] = SyntheticRun(name, lam, lambda tt, s=scale, at_start=early: profile(s, at_start))
    initial = profile(3.0)
    initial[t < 10.0] += 0.7
    initial[t < 0.5] += 2.0  # the largest initial error in the first second: "over the whole run" means from 0
    initial[on(12.0, 12.0), 0] = 0.04  # one late sample, above the nominal's 0.03 there
    runs["helix_lambda0.1_initial_error"] = SyntheticRun("helix_lambda0.1_initial_error", 0.1, lambda tt: initial)
    swing, decay = np.exp(-t) * np.cos(4 * np.pi * t), np.exp(-t)
    runs["helix_lambda0.1_current"] = SyntheticRun("helix_lambda0.1_current", 0.1,
                                                   lambda tt: np.column_stack([swing * (i + 1) for i in range(6)]))
    runs["helix_lambda0.01_current"] = SyntheticRun("helix_lambda0.01_current", 0.01,
                                                    lambda tt: np.column_stack([decay * (i + 1) / 10 for i in range(6)]))
    runs["helix_lambda0.01_current_noise"] = SyntheticRun("helix_lambda0.01_current_noise", 0.01,
                                                          lambda tt: np.full((len(t), 6), 0.002))
    runs["helix_lambda0.1_current_noise"] = SyntheticRun("helix_lambda0.1_current_noise", 0.1,
                                                         lambda tt: np.full((len(t), 6), 0.008))
    g = lambda x, d=3: f"{x:.{d}g}"
    norm = lambda e, i: np.linalg.norm(e[:, i:i + 3], axis=1)

    def peak(e, i, a, b):
        return np.max(norm(e, i)[on(a, b)])

    import yaml

    from study.claims import paper_claims
    whole = paper_claims(runs, yaml.safe_load((ROOT / "scenarios" / "paper" / "_report.yaml").read_text()))
    assert whole.startswith("### 1. ") and all(f"\n### {n}. " in whole for n in range(2, 6))
    assert all(line.endswith("|") for line in whole.splitlines() if line.startswith("|"))  # every table row closed
    text = section(runs, 2)
    for name, scale in (("helix_lambda0.01", 1.0), ("helix_lambda0.1", 3.0)):
        e = runs[name].e
        cells = [peak(e, i, a, b) for i in (0, 3) for a, b in ((0.0, 5.0), (5.01, 26.99), (10.0, 25.0), (27.0, 32.0))]
        assert f"| `{name}` | " + " | ".join(g(c) for c in cells) + " |" in text
        assert 0.25 * scale < cells[1] < 0.3 * scale  # the cruise: its 5.5 s or 26.5 s value, not the 5 s and 27 s spikes
    e = runs["helix_lambda0.01"].e
    share = (peak(e, 0, 10.0, 25.0) / max(peak(e, 0, 0.0, 5.0), peak(e, 0, 27.0, 32.0)),
             peak(e, 3, 10.0, 25.0) / max(peak(e, 3, 0.0, 5.0), peak(e, 3, 27.0, 32.0)))
    assert f"{g(100 * share[0], 2)} % (position) and {g(100 * share[1], 2)} % (attitude) of the phase peaks at lambda = 0.01 s" in text
    assert "**Verdict: agrees.**" in text

    text = section(runs, 3)
    ini, nom = runs["helix_lambda0.1_initial_error"].e, runs["helix_lambda0.1"].e
    p0, a0 = peak(ini, 0, 0.0, 32.0), peak(ini, 3, 0.0, 32.0)
    pi, ai, pn, an = peak(ini, 0, 10.0, 32.0), peak(ini, 3, 10.0, 32.0), peak(nom, 0, 10.0, 32.0), peak(nom, 3, 10.0, 32.0)
    assert f"{g(p0)} m and {g(a0)} rad over the whole" in text
    assert f"from 10 s on, {g(pi)} m and {g(ai)} rad, against {g(pn)} m and\n{g(an)} rad" in text
    assert f"(ratios {g(pi / pn)} and {g(ai / an)})" in text
    assert ("agrees" if pi <= 1.5 * pn and ai <= 1.5 * an else "differs") in text.split("**Verdict: ")[1]

    text = section(runs, 4)
    from scipy.signal import find_peaks
    for name in ("helix_lambda0.1_current", "helix_lambda0.01_current"):  # smooth: find_peaks counts as claim 4 does
        e = runs[name].e[on(0.0, 5.0)]
        counts = [sum(len(find_peaks(sg * e[:, i], height=0.1 * np.max(np.abs(e[:, i])))[0]) for sg in (1, -1))
                  for i in (0, 1, 5)]
        amp = [g(np.max(np.abs(e[:, i]))) for i in (0, 1, 5)]
        assert f"| `{name}` | {counts[0]} | {counts[1]} | {counts[2]} | {amp[0]} | {amp[1]} | {amp[2]} |" in text
    assert "local extrema larger than 10 % of that" in text
    smaller = runs["helix_lambda0.1_current"].summary["position_error_max_m"] / \
        runs["helix_lambda0.01_current"].summary["position_error_max_m"]
    assert f"{g(smaller)} times" in text

    text = section(runs, 5)
    a, b = runs["helix_lambda0.01_current_noise"].e, runs["helix_lambda0.1_current_noise"].e
    rms = lambda e, i: np.sqrt(np.mean(norm(e, i) ** 2))
    assert f"{g(rms(a, 0))} m and\n{g(rms(a, 3))} rad at lambda = 0.01 s; {g(rms(b, 0))} m and" in text
    assert f"{g(rms(b, 3))} rad at lambda = 0.1 s (max {g(peak(a, 0, 0, 32))} m and\n{g(peak(b, 0, 0, 32))} m)" in text
    growth_a = rms(a, 0) / rms(runs["helix_lambda0.01_current"].e, 0)
    growth_b = rms(b, 0) / rms(runs["helix_lambda0.1_current"].e, 0)
    assert f"grows by a factor {g(growth_a)} at lambda = 0.01 s and {g(growth_b)} at lambda = 0.1 s:" in text
    assert "**Verdict: agrees.**" in text


# -- condition (26) by hand -------------------------------------------------------------------

@pytest.mark.parametrize("k", [0.5, 1.0, 1.5])
def test_condition_26_eigenvalues_are_the_added_mass_fractions_by_hand(fmus, k):
    """For the reference vehicle (CG at the origin: M_RB and M_A diagonal) and M_bar = M_RB,
    I - M^-1 M_RB is diagonal with entries k a_i / (m_i + k a_i): eq. (30) in numbers, from
    the plant FMU's declared masses, inertias and added masses."""
    from fmpy import read_model_description

    from study import condition26
    start = {v.name: float(v.start) for v in
             read_model_description(str(ROOT / "build" / "fmus" / "UnderwaterVehicle.fmu")).modelVariables
             if v.causality == "parameter"}
    rigid = [start["m"]] * 3 + [start[f"I[{i}]"] for i in (1, 2, 3)]
    added = [start[f"added_mass[{i}]"] for i in range(1, 7)]
    by_hand = sorted(k * a / (r + k * a) for r, a in zip(rigid, added))
    eig = condition26.eigenvalues(rigid, k)
    assert np.allclose([z.real for z in eig], by_hand, rtol=1e-12, atol=1e-15) and max(abs(z.imag) for z in eig) == 0
    assert condition26.holds(rigid, k) and all(0.0 <= x < 1.0 for x in by_hand)
