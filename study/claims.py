"""The claims of the paper's text (section 4), each measured on the runs that
scenarios/paper/_report.yaml names for it, with the verdict's thresholds from there.
The prose is here; which runs and which numbers decide, there."""
from __future__ import annotations

import numpy as np

from .tracking import AXES


def g(x: float, digits: int = 3) -> str:
    return f"{x:.{digits}g}"


def ratio(a: float, b: float) -> float:
    """a / b; nan where an axis of the smaller run has no error at all (a 2-D scenario)."""
    return a / b if b else float("nan")


def extrema_count(e: np.ndarray, threshold: float) -> int:
    """Local extrema of a signal whose magnitude exceeds threshold: a count of swings."""
    d = np.sign(np.diff(e))
    turns = np.nonzero(d[1:] * d[:-1] < 0)[0] + 1
    return int(np.sum(np.abs(e[turns]) > threshold))


def paper_claims(runs: dict, spec: dict) -> str:
    """Each claim of the text, measured, as Markdown; ``spec`` is _report.yaml's content
    (which runs test each claim, the phases, the thresholds)."""
    out = []
    claims, phases = spec["claims"], spec["phases"]
    ACCEL, CRUISE, DECEL = phases["accelerating"], phases["cruising"], phases["decelerating"]
    c1 = claims["lambda_ratio"]
    r01, r1 = runs.get(c1["small"]), runs.get(c1["large"])
    if r01 and r1:
        s01, s1 = r01.summary, r1.summary
        pos = s1["position_error_max_m"] / s01["position_error_max_m"]
        att = s1["attitude_error_max_rad"] / s01["attitude_error_max_rad"]
        pos_rms = s1["position_error_rms_m"] / s01["position_error_rms_m"]
        att_rms = s1["attitude_error_rms_rad"] / s01["attitude_error_rms_rad"]
        per_axis = " | ".join(g(ratio(s1["per_axis"][a]["max"], s01["per_axis"][a]["max"])) for a in AXES)
        per_axis_rms = " | ".join(g(ratio(s1["per_axis"][a]["rms"], s01["per_axis"][a]["rms"])) for a in AXES)
        lo, hi = c1["band"]
        agrees = lo <= pos <= hi and lo <= att <= hi
        out.append(f"""### 1. "The errors with lambda = 0.1 s are nearly five times the errors with lambda = 0.01 s"

Ratio of the errors of `{r1.name}` to those of `{r01.name}`:

| | {' | '.join(AXES)} | position | attitude |
|---|{'---|' * 8}
| max | {per_axis} | {g(pos)} | {g(att)} |
| RMS | {per_axis_rms} | {g(pos_rms)} | {g(att_rms)} |

**Verdict: {'agrees' if agrees else 'differs'}.** Measured overall ratios: {g(pos)} in position and
{g(att)} in attitude (max), {g(pos_rms)} and {g(att_rms)} (RMS). """ + (
            "" if agrees else
            "The project finds the error growing about in proportion to lambda, as the "
            "estimation error of eq. (14) does for smooth motion (H(t) - H(t - lambda) is of order "
            "lambda dH/dt). The paper's smaller ratio may come from its vehicle (Spangelo and "
            "Egeland's, whose parameters and thus whose H differ from the stand-in spheroid's), "
            "from a different plant integration or sampling detail it does not state, or from "
            "reading the ratio off its figures by eye.") + "\n")
    c2 = claims["phases"]
    phase_runs = [runs[n] for n in c2["runs"] if n in runs]
    if len(phase_runs) == len(c2["runs"]):
        rows, late = [], []
        holds = True
        for r in phase_runs:
            pa, aa = (np.max(x) for x in r.norms(*ACCEL))
            pc, ac = (np.max(x) for x in r.norms(CRUISE[0] + 0.01, CRUISE[1] - 0.01))
            pl, al = (np.max(x) for x in r.norms(*c2["late_cruise"]))
            pd, ad = (np.max(x) for x in r.norms(*DECEL))
            holds &= max(pa, pd) > pc and max(aa, ad) > ac
            late.append((pl / max(pa, pd), al / max(aa, ad)))
            rows.append(f"| `{r.name}` | {g(pa)} | {g(pc)} | {g(pl)} | {g(pd)} | {g(aa)} | {g(ac)} | {g(al)} | {g(ad)} |")
        (s0, s1), (c0, c1), (d0, d1), (l0, l1) = ACCEL, CRUISE, DECEL, c2["late_cruise"]
        out.append(f"""### 2. "The error is higher during the acceleration and deceleration of the vehicle"

Maximum position and attitude error norms in the phases of the profile: accelerating
({g(s0)}-{g(s1)} s), cruising at 2 m/s ({g(c0)}-{g(c1)} s, and its part from {g(l0)} to {g(l1)} s, after the transient of
the acceleration), decelerating ({g(d0)}-{g(d1)} s).

| scenario | position, accelerating (m) | cruising | cruising, {g(l0)}-{g(l1)} s | decelerating | attitude, accelerating (rad) | cruising | cruising, {g(l0)}-{g(l1)} s | decelerating |
|---|---|---|---|---|---|---|---|---|
""" + "\n".join(rows) + f"""

**Verdict: {'agrees' if holds else 'differs'}.** """ + (
            "In both cases the largest errors fall in the accelerating or decelerating phase. "
            f"From {g(l0)} to {g(l1)} s the largest error is " +
            ", ".join(f"{g(100 * a, 2)} % (position) and {g(100 * b, 2)} % (attitude) of the phase peaks at "
                      f"lambda = {r.lam} s" for (a, b), r in zip(late, phase_runs)) +
            "; what is left of the cruise maximum is the tail of the acceleration transient."
            if holds else "The cruise phase holds an error as large as the transients.") + "\n")
    c3 = claims["initial_error"]
    ri, rn = runs.get(c3["run"]), runs.get(c3["nominal"])
    if ri and rn:
        end = DECEL[1]
        pi, ai = (np.max(x) for x in ri.norms(c3["after"], end))
        pn, an = (np.max(x) for x in rn.norms(c3["after"], end))
        p0, a0 = (np.max(x) for x in ri.norms(0.0, end))
        ok = pi <= c3["factor"] * pn and ai <= c3["factor"] * an
        out.append(f"""### 3. "All the errors converge to a small set" (initial error of 0.6, 0.5, 0.4 m and 10, 15, 20 deg)

Largest position and attitude errors of `{ri.name}`: {g(p0)} m and {g(a0)} rad over the whole
run (the initial error); from {g(c3['after'])} s on, {g(pi)} m and {g(ai)} rad, against {g(pn)} m and
{g(an)} rad for the nominal `{rn.name}` over the same window (ratios {g(pi / pn)} and {g(ai / an)}).

**Verdict: {'agrees' if ok else 'differs'}.** """ + (
            "After the transient the errors are those of the run without initial error: the set "
            "they converge to is the one the approximation error sets." if ok else
            f"The initial error has not died out by {g(c3['after'])} s.") + "\n")
    c4 = claims["current"]
    rc1, rc01 = runs.get(c4["large"]), runs.get(c4["small"])
    if rc1 and rc01:
        lines, counts = [], {}
        for r in (rc1, rc01, r1, r01):
            if r is None:
                continue
            t, e = r.window(*c4["window"])
            c = {}
            for i, a in ((0, "x"), (1, "y"), (5, "psi")):
                c[a] = extrema_count(e[:, i], c4["swing"] * np.max(np.abs(e[:, i])))
            counts[r.name] = c
            amp = [g(np.max(np.abs(e[:, i]))) for i in (0, 1, 5)]
            lines.append(f"| `{r.name}` | {c['x']} | {c['y']} | {c['psi']} | {' | '.join(amp)} |")
        osc1 = sum(counts[rc1.name].values())
        osc01 = sum(counts[rc01.name].values())
        ok = osc1 > osc01
        out.append(f"""### 4. With the ocean current, "some oscillations during the initial phase" at lambda = 0.1 s, and "better performance ... without such oscillations" at lambda = 0.01 s

Swings of the x, y and psi errors in the first {g(c4['window'][1])} s: local extrema larger than {g(100 * c4['swing'])} % of that
error's largest value there. The runs without current are shown for comparison.

| scenario | swings x | swings y | swings psi | max x (m) | max y (m) | max psi (rad) |
|---|---|---|---|---|---|---|
""" + "\n".join(lines) + f"""

**Verdict: {'agrees' if ok else 'differs'}.** """ + (
            f"At lambda = {rc1.lam} s the errors swing {osc1} times in the first {g(c4['window'][1])} s against "
            f"{osc01} at lambda = {rc01.lam} s; the current's errors are largest in x, y and psi, as the paper "
            f"says, and the lambda = {rc01.lam} s run has "
            f"{g(rc1.summary['position_error_max_m'] / rc01.summary['position_error_max_m'])} times "
            f"smaller position errors." if ok else
            f"The lambda = {rc1.lam} s run swings {osc1} times, the lambda = {rc01.lam} s run {osc01} times: both "
            f"show the same early swings of x and psi as the current sets in (figures 9 and 11), the "
            f"lambda = {rc1.lam} s ones {g(rc1.summary['position_error_max_m'] / rc01.summary['position_error_max_m'])} "
            f"times larger in position, but no oscillation that only the larger delay has. The "
            f"difference may come from the stand-in vehicle (its damping and added mass set how the "
            f"current's sudden force excites it), or from the current vector, whose second component "
            f"is cut from the paper's text and is read here as 0.7071.") + "\n")
    c5 = claims["noise"]
    rn01, rn1 = runs.get(c5["small"]), runs.get(c5["large"])
    if rn01 and rn1:
        a, b = rn01.summary, rn1.summary
        ok = a["position_error_rms_m"] < b["position_error_rms_m"] and a["attitude_error_rms_rad"] < b["attitude_error_rms_rad"]
        extra = ""
        if rc01 and rc1:
            extra = (f" Against the same runs without noise, the RMS position error grows by a factor "
                     f"{g(a['position_error_rms_m'] / rc01.summary['position_error_rms_m'])} at lambda = {rn01.lam} s "
                     f"and {g(b['position_error_rms_m'] / rc1.summary['position_error_rms_m'])} at lambda = {rn1.lam} s: "
                     f"at {rn01.lam} s the errors are of the order of the noise itself (Table 1: 1 mm in position), "
                     f"which is why Fig. 13 looks noisier, as the paper explains.")
        out.append(f"""### 5. With sensor noise "the performance is found to be satisfactory ... better for lower time delay"

RMS errors with Table 1's noise and the current: {g(a['position_error_rms_m'])} m and
{g(a['attitude_error_rms_rad'])} rad at lambda = {rn01.lam} s; {g(b['position_error_rms_m'])} m and
{g(b['attitude_error_rms_rad'])} rad at lambda = {rn1.lam} s (max {g(a['position_error_max_m'])} m and
{g(b['position_error_max_m'])} m).{extra}

**Verdict: {'agrees' if ok else 'differs'}.** """ + (
            "Noise does not destabilize the loop, and the lower delay tracks better." if ok else
            "The lower delay does not track better under noise here.") + "\n")
    return "\n".join(out)
