"""Reports over a folder of scenarios: ``orchestrate.py report FOLDER --out DIR``.

The scenarios run in parallel processes (campaign.py); the report is chosen by their
labels: ``labels.figures`` makes the paper report (one figure per paper figure, a results
table and a verdict on each claim of the paper's text), ``labels.controller`` the
robustness report (controllers x plants x lambda). Figures and README.md are
deterministic: the same runs give the same bytes (no timings in them).
"""
from pathlib import Path

import numpy as np
import yaml

from .campaign import run_many, scenario_files
from .metrics import AXES, condition_26, rms, summarize, tracking_errors

ROOT = Path(__file__).resolve().parent.parent


class Run:
    """One finished case: its time series of the actual and reference pose and command."""

    def __init__(self, case):
        from fmpy.util import read_csv
        self.case, self.name, self.labels = case, case.name, case.labels
        out = Path(case.out_dir)
        spec = yaml.safe_load((out / "scenario.resolved.yaml").read_text())["metrics"]
        rows = read_csv(str(out / "results.csv"))
        cols = lambda sig: np.column_stack([rows[f"{sig}[{i}]"] for i in range(1, 7)])
        self.t = rows["time"]
        self.actual, self.reference, self.command = cols(spec["actual"]), cols(spec["reference"]), cols(spec["command"])
        self.e = tracking_errors(self.actual, self.reference)
        self.summary = summarize(self.e)

    def window(self, a, b):
        m = (self.t >= a - 1e-9) & (self.t <= b + 1e-9)
        return self.t[m], self.e[m]

    def norms(self, a=-np.inf, b=np.inf):
        _, e = self.window(a, b)
        return np.linalg.norm(e[:, :3], axis=1), np.linalg.norm(e[:, 3:], axis=1)


def generate(folder, out, runs_dir=None, jobs=None, quiet=False, scheduler=None):
    folder, out = Path(folder), Path(out)
    paths = scenario_files(folder)
    if not paths:
        raise ValueError(f"{folder}: no scenarios (*.yaml not starting with '_')")
    runs_dir = Path(runs_dir or ROOT / "results" / f"report-{folder.resolve().name}")
    cases = run_many(paths, runs_dir, jobs, quiet=quiet, scheduler=scheduler)
    failed = [c for c in cases if c.error]
    runs = {c.name: Run(c) for c in cases if not c.error}
    out.mkdir(parents=True, exist_ok=True)
    if any("figures" in c.labels for c in cases):
        text = paper_report(runs, out)
    elif any("controller" in c.labels for c in cases):
        text = robustness_report(runs, out)
    else:
        text = summary_report(runs)
    if failed:
        text += "\n## Runs that failed\n" + "".join(f"- `{c.name}`: {c.error}\n" for c in failed)
    (out / "README.md").write_text(text)
    return out / "README.md", failed


# -- formatting -------------------------------------------------------------------

def g(x, digits=3):
    return f"{x:.{digits}g}"


def axis_table(runs, names, key):
    head = "| scenario | " + " | ".join(f"{a} ({'m' if a in 'xyz' else 'rad'})" for a in AXES) + \
           " | position (m) | attitude (rad) |\n|---|" + "---|" * 8 + "\n"
    rows = ""
    for n in names:
        s = runs[n].summary
        overall = (s["position_error_max_m"], s["attitude_error_max_rad"]) if key == "max" else \
            (s["position_error_rms_m"], s["attitude_error_rms_rad"])
        rows += f"| `{n}` | " + " | ".join(g(s["per_axis"][a][key]) for a in AXES) + \
                f" | {g(overall[0])} | {g(overall[1])} |\n"
    return head + rows


def summary_report(runs):
    return "# Results\n\n## Maximum errors\n\n" + axis_table(runs, sorted(runs), "max") + \
           "\n## RMS errors\n\n" + axis_table(runs, sorted(runs), "rms")


# -- figures ------------------------------------------------------------------------

def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=100, metadata={"Software": None})
    _plt().close(fig)


def fig_errors(run, which, number, caption, path):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    idx, labels = ((0, 1, 2), ("x", "y", "z")) if which == "position" else ((3, 4, 5), ("phi", "theta", "psi"))
    for i, lab in zip(idx, labels):
        ax.plot(run.t, run.e[:, i], lw=1.0, label=lab)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(f"{which} error ({'m' if which == 'position' else 'rad'})")
    ax.set_title(f"Fig. {number}. {caption}", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    _save(fig, path)


def fig_six_panels(run, number, caption, path):
    plt = _plt()
    fig, axes = plt.subplots(3, 2, figsize=(7.5, 7), sharex=True)
    names = ["x (m)", "y (m)", "z (m)", "phi (rad)", "theta (rad)", "psi (rad)"]
    for i, (ax, letter) in enumerate(zip(axes.T.flat, "abcdef")):
        ax.plot(run.t, run.e[:, i], lw=0.6)
        ax.set_title(f"({letter}) error in {names[i].split()[0]}", fontsize=9)
        ax.set_ylabel(names[i], fontsize=8)
        ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(f"Fig. {number}. {caption}", fontsize=10)
    _save(fig, path)


def fig_trajectory(run, path):
    from fmus.common.trajectory import arc_length
    plt = _plt()
    s = np.array([arc_length(t)[0] for t in run.t])
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.4, 5), sharex=True)
    for i, lab in enumerate(("x", "y", "z")):
        a1.plot(s, run.reference[:, i], label=lab)
    a2.plot(s, run.reference[:, 5], label="psi")
    a1.set_ylabel("position (m)"), a2.set_ylabel("psi (rad)"), a2.set_xlabel("arc length s (m)")
    for a in (a1, a2):
        a.grid(True, alpha=0.3), a.legend(fontsize=8)
    a1.set_title("Fig. 2. Trajectory as a function of arc length s", fontsize=10)
    _save(fig, path)


# -- the paper report ----------------------------------------------------------------

PAPER_FIGURES = {
    3: "Position error for lambda = 0.01 s", 4: "Attitude error for lambda = 0.01 s",
    5: "Position error for lambda = 0.1 s", 6: "Attitude error for lambda = 0.1 s",
    7: "Position error for lambda = 0.1 s with non-zero initial error",
    8: "Attitude error for lambda = 0.1 s with non-zero initial error",
    9: "Position error for lambda = 0.1 s with ocean current disturbance",
    10: "Attitude error for lambda = 0.1 s with ocean current disturbance",
    11: "Position error for lambda = 0.01 s with ocean current disturbance",
    12: "Attitude error for lambda = 0.01 s with ocean current disturbance",
    13: "Tracking errors for lambda = 0.01 s with sensor noise and ocean current disturbance",
    14: "Tracking errors for lambda = 0.1 s with sensor noise and ocean current disturbance",
}
ACCEL, CRUISE, DECEL = (0.0, 5.0), (5.0, 27.0), (27.0, 32.0)


def extrema_count(e, threshold):
    """Local extrema of a signal whose magnitude exceeds threshold: a count of swings."""
    d = np.sign(np.diff(e))
    turns = np.nonzero(d[1:] * d[:-1] < 0)[0] + 1
    return int(np.sum(np.abs(e[turns]) > threshold))


def paper_claims(runs):
    """Each claim of the text, measured. Returns Markdown."""
    out = []
    r01, r1 = runs.get("helix_lambda0.01"), runs.get("helix_lambda0.1")
    if r01 and r1:
        s01, s1 = r01.summary, r1.summary
        pos = s1["position_error_max_m"] / s01["position_error_max_m"]
        att = s1["attitude_error_max_rad"] / s01["attitude_error_max_rad"]
        pos_rms = s1["position_error_rms_m"] / s01["position_error_rms_m"]
        att_rms = s1["attitude_error_rms_rad"] / s01["attitude_error_rms_rad"]
        per_axis = " | ".join(g(s1["per_axis"][a]["max"] / s01["per_axis"][a]["max"]) for a in AXES)
        per_axis_rms = " | ".join(g(s1["per_axis"][a]["rms"] / s01["per_axis"][a]["rms"]) for a in AXES)
        agrees = 3.5 <= pos <= 6.5 and 3.5 <= att <= 6.5
        out.append(f"""### 1. "The errors with lambda = 0.1 s are nearly five times the errors with lambda = 0.01 s"

Ratio of the errors of `helix_lambda0.1` to those of `helix_lambda0.01`:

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
        rows, late = [], []
        holds = True
        for r in (r01, r1):
            pa, aa = (np.max(x) for x in r.norms(*ACCEL))
            pc, ac = (np.max(x) for x in r.norms(CRUISE[0] + 0.01, CRUISE[1] - 0.01))
            pl, al = (np.max(x) for x in r.norms(10.0, 25.0))
            pd, ad = (np.max(x) for x in r.norms(*DECEL))
            holds &= max(pa, pd) > pc and max(aa, ad) > ac
            late.append((pl / max(pa, pd), al / max(aa, ad)))
            rows.append(f"| `{r.name}` | {g(pa)} | {g(pc)} | {g(pl)} | {g(pd)} | {g(aa)} | {g(ac)} | {g(al)} | {g(ad)} |")
        out.append("""### 2. "The error is higher during the acceleration and deceleration of the vehicle"

Maximum position and attitude error norms in the phases of the profile: accelerating
(0-5 s), cruising at 2 m/s (5-27 s, and its part from 10 to 25 s, after the transient of
the acceleration), decelerating (27-32 s).

| scenario | position, accelerating (m) | cruising | cruising, 10-25 s | decelerating | attitude, accelerating (rad) | cruising | cruising, 10-25 s | decelerating |
|---|---|---|---|---|---|---|---|---|
""" + "\n".join(rows) + f"""

**Verdict: {'agrees' if holds else 'differs'}.** """ + (
            "In both cases the largest errors fall in the accelerating or decelerating phase. "
            "From 10 to 25 s the largest error is " +
            ", ".join(f"{g(100 * a, 2)} % (position) and {g(100 * b, 2)} % (attitude) of the phase peaks at "
                      f"lambda = {lam} s" for (a, b), lam in zip(late, (0.01, 0.1))) +
            "; what is left of the cruise maximum is the tail of the acceleration transient."
            if holds else "The cruise phase holds an error as large as the transients.") + "\n")
    ri = runs.get("helix_lambda0.1_initial_error")
    if ri and r1:
        pi, ai = (np.max(x) for x in ri.norms(10.0, 32.0))
        pn, an = (np.max(x) for x in r1.norms(10.0, 32.0))
        p0, a0 = (np.max(x) for x in ri.norms(0.0, 32.0))
        ok = pi <= 1.5 * pn and ai <= 1.5 * an
        out.append(f"""### 3. "All the errors converge to a small set" (initial error of 0.6, 0.5, 0.4 m and 10, 15, 20 deg)

Largest position and attitude errors of `{ri.name}`: {g(p0)} m and {g(a0)} rad over the whole
run (the initial error); from 10 s on, {g(pi)} m and {g(ai)} rad, against {g(pn)} m and
{g(an)} rad for the nominal `{r1.name}` over the same window (ratios {g(pi / pn)} and {g(ai / an)}).

**Verdict: {'agrees' if ok else 'differs'}.** """ + (
            "After the transient the errors are those of the run without initial error: the set "
            "they converge to is the one the approximation error sets." if ok else
            "The initial error has not died out by 10 s.") + "\n")
    rc1, rc01 = runs.get("helix_lambda0.1_current"), runs.get("helix_lambda0.01_current")
    if rc1 and rc01:
        lines, counts = [], {}
        for r in (rc1, rc01, r1, r01):
            if r is None:
                continue
            t, e = r.window(0.0, 5.0)
            c = {}
            for i, a in ((0, "x"), (1, "y"), (5, "psi")):
                c[a] = extrema_count(e[:, i], 0.1 * np.max(np.abs(e[:, i])))
            counts[r.name] = c
            amp = [g(np.max(np.abs(e[:, i]))) for i in (0, 1, 5)]
            lines.append(f"| `{r.name}` | {c['x']} | {c['y']} | {c['psi']} | {' | '.join(amp)} |")
        osc1 = sum(counts[rc1.name].values())
        osc01 = sum(counts[rc01.name].values())
        ok = osc1 > osc01
        out.append("""### 4. With the ocean current, "some oscillations during the initial phase" at lambda = 0.1 s, and "better performance ... without such oscillations" at lambda = 0.01 s

Swings of the x, y and psi errors in the first 5 s: local extrema larger than 10 % of that
error's largest value there. The runs without current are shown for comparison.

| scenario | swings x | swings y | swings psi | max x (m) | max y (m) | max psi (rad) |
|---|---|---|---|---|---|---|
""" + "\n".join(lines) + f"""

**Verdict: {'agrees' if ok else 'differs'}.** """ + (
            f"At lambda = 0.1 s the errors swing {osc1} times in the first 5 s against {osc01} at "
            f"lambda = 0.01 s; the current's errors are largest in x, y and psi, as the paper says, "
            f"and the lambda = 0.01 s run has "
            f"{g(rc1.summary['position_error_max_m'] / rc01.summary['position_error_max_m'])} times "
            f"smaller position errors." if ok else
            f"The lambda = 0.1 s run swings {osc1} times, the lambda = 0.01 s run {osc01} times: both "
            f"show the same early swings of x and psi as the current sets in (figures 9 and 11), the "
            f"lambda = 0.1 s ones {g(rc1.summary['position_error_max_m'] / rc01.summary['position_error_max_m'])} "
            f"times larger in position, but no oscillation that only the larger delay has. The "
            f"difference may come from the stand-in vehicle (its damping and added mass set how the "
            f"current's sudden force excites it), or from the current vector, whose second component "
            f"is cut from the paper's text and is read here as 0.7071.") + "\n")
    rn01, rn1 = runs.get("helix_lambda0.01_current_noise"), runs.get("helix_lambda0.1_current_noise")
    if rn01 and rn1:
        a, b = rn01.summary, rn1.summary
        ok = a["position_error_rms_m"] < b["position_error_rms_m"] and a["attitude_error_rms_rad"] < b["attitude_error_rms_rad"]
        extra = ""
        if rc01 and rc1:
            extra = (f" Against the same runs without noise, the RMS position error grows by a factor "
                     f"{g(a['position_error_rms_m'] / rc01.summary['position_error_rms_m'])} at lambda = 0.01 s "
                     f"and {g(b['position_error_rms_m'] / rc1.summary['position_error_rms_m'])} at lambda = 0.1 s: "
                     f"at 0.01 s the errors are of the order of the noise itself (Table 1: 1 mm in position), "
                     f"which is why Fig. 13 looks noisier, as the paper explains.")
        out.append(f"""### 5. With sensor noise "the performance is found to be satisfactory ... better for lower time delay"

RMS errors with Table 1's noise and the current: {g(a['position_error_rms_m'])} m and
{g(a['attitude_error_rms_rad'])} rad at lambda = 0.01 s; {g(b['position_error_rms_m'])} m and
{g(b['attitude_error_rms_rad'])} rad at lambda = 0.1 s (max {g(a['position_error_max_m'])} m and
{g(b['position_error_max_m'])} m).{extra}

**Verdict: {'agrees' if ok else 'differs'}.** """ + (
            "Noise does not destabilize the loop, and the lower delay tracks better." if ok else
            "The lower delay does not track better under noise here.") + "\n")
    return "\n".join(out)


def paper_report(runs, out):
    figures = []
    ordered = sorted(runs.values(), key=lambda r: min(r.labels.get("figures", [99])))
    if "helix_lambda0.01" in runs:
        fig_trajectory(runs["helix_lambda0.01"], out / "fig02_trajectory.png")
        figures.append((2, "fig02_trajectory.png", "Trajectory as a function of arc length s (from the reference FMU's output)"))
    for r in ordered:
        nums = r.labels.get("figures", [])
        if len(nums) == 2:
            for which, n in zip(("position", "attitude"), nums):
                name = f"fig{n:02d}_{which}_error.png"
                fig_errors(r, which, n, PAPER_FIGURES.get(n, ""), out / name)
                figures.append((n, name, f"{PAPER_FIGURES.get(n, '')} (`{r.name}`)"))
        elif len(nums) == 1:
            n = nums[0]
            name = f"fig{n:02d}_tracking_errors.png"
            fig_six_panels(r, n, PAPER_FIGURES.get(n, ""), out / name)
            figures.append((n, name, f"{PAPER_FIGURES.get(n, '')} (`{r.name}`)"))
    names = [r.name for r in ordered]
    table_rows = "".join(
        f"| `{r.name}` | {', '.join(str(n) for n in r.labels.get('figures', []))} | {r.labels.get('title', '')} |\n"
        for r in ordered)
    text = f"""# The paper's simulations, reproduced

Generated by `python orchestrate.py report scenarios/paper/ --out docs/paper-results/` from
the scenarios in `scenarios/paper/` (each extends `_base.yaml`): time-delay control
(eq. 33, Kp = 2.25, Kd = 3, M_bar = diag of M_RB) of the vehicle on the paper's helix for
32 s, the plant integrated by RK4 at 0.01 s, lambda the controller sample period and the
master's macro step (Gauss-Seidel, docs/interfaces.md). Errors are `eta_ref - eta` (the
paper's eta-tilde), the heading error wrapped to (-pi, pi].

**Stand-ins**, as the paper leaves them open:
- the vehicle: the paper takes its vehicle from Spangelo and Egeland (1994), whose
  parameters are not in its text; the stand-in is a neutrally buoyant prolate spheroid
  (a = 1 m, b = c = 0.25 m, m = 268.3 kg; docs/plant.md);
- the current: the text is cut after "(0.7071, 0."; read as (0.7071, 0.7071, 0) m/s in
  NED, 1 m/s at 45 deg in the horizontal plane, which fits "the effect of ocean current on
  x, y and psi is observed to be predominant".

Numbers below are measured from these runs; the same command regenerates this page and
its figures byte for byte.

| scenario | paper figures | what |
|---|---|---|
{table_rows}
## Maximum errors

{axis_table(runs, names, 'max')}
## RMS errors

{axis_table(runs, names, 'rms')}
Position and attitude: the Euclidean norms of the (x, y, z) and (phi, theta, psi) errors.

## The claims of the text, measured

{paper_claims(runs)}
## Figures

""" + "".join(f"![Fig. {n}]({name})\n\n*Fig. {n}. {cap}*\n\n" for n, name, cap in figures)
    return text


# -- the robustness report ---------------------------------------------------------------

def rigid_body_condition_26(k):
    """Condition (26) with M_bar = M_RB (eqs. 27-30) on the plant with added mass x k: real parts."""
    from fmus.common.kinetics import MRB
    from fmus.common.spheroid import reference_vehicle
    v = reference_vehicle()
    return np.array([z.real for z in condition_26(MRB(v["m"], v["r_g"], v["I"]), k)])


def robustness_report(runs, out):
    plt = _plt()
    controllers = sorted({r.labels.get("controller") for r in runs.values()},
                         key=lambda c: {"TDC": 0, "computed torque": 1, "PD": 2}.get(c, 3))
    plants = ["nominal", "added mass and damping x0.5", "added mass and damping x1.5", "current (0.7071, 0.7071, 0) m/s"]
    lams = sorted({r.labels.get("lambda") for r in runs.values()})
    find = lambda c, p, l: next((r for r in runs.values() if r.labels.get("controller") == c
                                 and r.labels.get("plant") == p and r.labels.get("lambda") == l), None)
    head = "| controller | plant | " + " | ".join(
        f"pos max (m), lambda {l} | pos RMS | att max (rad) | att RMS" for l in lams) + " |\n|---|---|" + \
        "---|---|---|---|" * len(lams) + "\n"
    rows = ""
    for c in controllers:
        for p in plants:
            cells = []
            for l in lams:
                r = find(c, p, l)
                s = r.summary if r else None
                cells += [g(s["position_error_max_m"]), g(s["position_error_rms_m"]), g(s["attitude_error_max_rad"]),
                          g(s["attitude_error_rms_rad"])] if s else ["failed"] * 4
            rows += f"| {c} | {p} | " + " | ".join(cells) + " |\n"
    claims = []
    for l in lams:
        tdc = [find("TDC", p, l) for p in plants[:3]]
        if all(tdc):
            pos = [r.summary["position_error_max_m"] for r in tdc]
            att = [r.summary["attitude_error_max_rad"] for r in tdc]
            sp, sa = max(pos) / min(pos), max(att) / min(att)
            claims.append(f"- lambda = {l} s: across the x0.5, nominal and x1.5 plants the TDC's largest "
                          f"position errors differ by a factor {g(sp)}, its attitude errors by {g(sa)} "
                          f"(**{'within' if max(sp, sa) <= 3 else 'beyond'} a factor 3**).")
        ratios = []
        for p in (plants[1], plants[2], plants[3]):
            t, ct = find("TDC", p, l), find("computed torque", p, l)
            if t and ct:
                ratios.append((p, ct.summary["position_error_max_m"] / t.summary["position_error_max_m"],
                               ct.summary["attitude_error_max_rad"] / t.summary["attitude_error_max_rad"]))
        if ratios:
            ok = all(min(a, b) >= 10 for _, a, b in ratios)
            claims.append(f"- lambda = {l} s: computed-torque / TDC error ratios (position, attitude): " +
                          "; ".join(f"{p}: {g(a)}, {g(b)}" for p, a, b in ratios) +
                          f" (**{'all at least 10' if ok else 'not all at least 10'}**).")
    eig = "\n".join(f"| added mass x{k} | " + ", ".join(g(v, 4) for v in rigid_body_condition_26(k)) +
                    f" | {'yes' if np.all(np.abs(rigid_body_condition_26(k)) < 1) else 'no'} |" for k in (0.5, 1.0, 1.5))
    # figures: largest position errors per case, and the errors on the x1.5 plant
    fig, axes = plt.subplots(1, len(lams), figsize=(4.2 * len(lams), 3.8), sharey=True, squeeze=False)
    for ax, l in zip(axes[0], lams):
        w = 0.8 / max(1, len(controllers))
        for j, c in enumerate(controllers):
            vals = [find(c, p, l).summary["position_error_max_m"] if find(c, p, l) else np.nan for p in plants]
            ax.bar(np.arange(len(plants)) + j * w, vals, w, label=c)
        ax.set_yscale("log")
        ax.set_xticks(np.arange(len(plants)) + w * (len(controllers) - 1) / 2,
                      ["nominal", "x0.5", "x1.5", "current"], fontsize=8)
        ax.set_title(f"lambda = {l} s", fontsize=10)
        ax.grid(True, axis="y", alpha=0.3)
    axes[0][0].set_ylabel("largest position error (m)")
    axes[0][-1].legend(fontsize=8)
    _save(fig, out / "position_error_max.png")
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for c in controllers:
        r = find(c, plants[2], lams[0])
        if r:
            ax.semilogy(r.t, np.maximum(np.linalg.norm(r.e[:, :3], axis=1), 1e-9), lw=1, label=c)
    ax.set_xlabel("time (s)"), ax.set_ylabel("position error (m)")
    ax.set_title(f"Plant with added mass and damping x1.5, lambda = {lams[0]} s", fontsize=10)
    ax.grid(True, alpha=0.3), ax.legend(fontsize=8)
    _save(fig, out / "position_error_hydro1.5.png")
    return f"""# Robustness: is the rigid-body inertia all the controller needs?

Generated by `python orchestrate.py report scenarios/robustness/ --out docs/robustness-results/`.
The paper claims that the time-delay controller needs only the rigid-body inertia M_RB.
Here the TDC (M_bar = diag of M_RB), the computed-torque baseline (inverse dynamics with
the nominal model, no knowledge of the current) and the PD baseline (M_bar J^-1 u, no
estimate) track the paper's helix on the reference vehicle (the stand-in of
docs/plant.md) with its nominal hydrodynamics, with added mass and damping scaled by 0.5
and by 1.5 (the controllers unchanged), and in the (0.7071, 0.7071, 0) m/s current, at
lambda = 0.01 s and 0.1 s. Kp = 2.25, Kd = 3 throughout. Numbers are measured from these
runs (scenarios in `scenarios/robustness/`, one per row and lambda).

## Errors

{head}{rows}
Position and attitude: the Euclidean norms of the (x, y, z) and (phi, theta, psi) errors.

## What it shows

{chr(10).join(claims)}

The paper's stability condition (26): the eigenvalues of I - M^-1 M_bar, with M_bar = M_RB
and M = M_RB + M_A of each plant, must lie in the unit disc. Eqs. (27)-(30) show they are
real and in [0, 1) whatever the added mass:

| plant | eigenvalues of I - M^-1 M_RB | in the unit disc |
|---|---|---|
{eig}

![largest position errors](position_error_max.png)

![position error on the x1.5 plant](position_error_hydro1.5.png)
"""
