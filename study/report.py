"""Reports over a folder of scenarios: ``orchestrate.py report FOLDER --out DIR``.

The scenarios run on the one run engine (orchestration/campaign: local processes or Dask); the folder's
``_report.yaml`` says which report it is and what it measures: ``kind: paper`` (one
figure per paper figure, a results table and a verdict on each claim of the paper's
text, study/claims.py), ``kind: robustness`` (controllers x plants x lambda), ``kind:
vehicles`` (the study on each shipped vehicle, study/vehicles.py, which writes the runs'
scenarios itself); without one, a table of errors. Figures and README.md are deterministic: the same runs give the
same bytes (no timings in them).
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from fmus.common.trajectory import arc_length
from orchestration import plots
from orchestration.campaign import run_many, scenario_files
from orchestration.errors import BadInput
from orchestration.runfolder import DEFAULT_ROOT, RunFolder
from orchestration.yamlio import load_checked

from . import condition26, vehicles
from .claims import paper_claims
from .tracking import AXES, summarize, tracking_errors

SCHEMA = json.loads(Path(__file__).with_name("report_schema.json").read_text())  # _report.yaml's keys by kind


class Run:
    """One finished case read back: its errors, summary, labels and lambda (its step)."""

    def __init__(self, case: Any):
        data = RunFolder(case.out_dir).read()
        self.name, self.labels, self.data = case.name, case.labels, data
        self.lam = data.scenario["step"]
        self.t, self.reference = data.time, data.metric_signal("reference")
        self.e = tracking_errors(data.metric_signal("actual"), self.reference)
        self.summary = summarize(self.e)

    def window(self, a: float, b: float) -> tuple[np.ndarray, np.ndarray]:
        m = (self.t >= a - 1e-9) & (self.t <= b + 1e-9)
        return self.t[m], self.e[m]

    def norms(self, a: float = -np.inf, b: float = np.inf) -> tuple[np.ndarray, np.ndarray]:
        _, e = self.window(a, b)
        return np.linalg.norm(e[:, :3], axis=1), np.linalg.norm(e[:, 3:], axis=1)


def read_spec(folder: Path | str) -> dict:
    """The folder's _report.yaml, or {} (a table of errors)."""
    path = Path(folder) / "_report.yaml"
    if not path.exists():
        return {}
    spec = load_checked(path, SCHEMA, "report", BadInput, text_keys=False, empty={})  # figures are numbered
    return vehicles.check(spec, path) if spec["kind"] == "vehicles" else spec


def generate(folder: Path | str, out: Path | str, runs_dir: Path | str | None = None, jobs: int | None = None,
             quiet: bool = False, scheduler: str | None = None, swap: dict | None = None) -> tuple[Path, list]:
    folder, out = Path(folder), Path(out)
    spec = read_spec(folder)
    runs_dir = Path(runs_dir or DEFAULT_ROOT / f"report-{folder.resolve().name}")
    if spec.get("kind") == "vehicles":
        paths, vehicle_cases = vehicles.scenarios(spec, folder, runs_dir / "scenarios")
    else:
        paths = scenario_files(folder)
    if not paths:
        raise BadInput(f"{folder}: no scenarios (*.yaml not starting with '_')")
    cases = run_many(paths, runs_dir, jobs, quiet=quiet, scheduler=scheduler, swap=swap)
    failed = [c for c in cases if c.error]
    runs = {c.name: Run(c) for c in cases if not c.error}
    out.mkdir(parents=True, exist_ok=True)
    if spec.get("kind") == "paper":
        text = paper_report(runs, spec, out)
    elif spec.get("kind") == "robustness":
        text = robustness_report(runs, spec, out)
    elif spec.get("kind") == "vehicles":
        text = vehicles.page(runs, vehicle_cases, spec, out)
    else:
        text = summary_report(runs)
    if failed:
        text += "\n## Runs that failed\n" + "".join(f"- `{c.name}`: {c.error}\n" for c in failed)
    (out / "README.md").write_text(text)
    return out / "README.md", failed


# -- formatting -------------------------------------------------------------------

def g(x: float, digits: int = 3) -> str:
    return f"{x:.{digits}g}"


def axis_table(runs: dict, names: list[str], key: str) -> str:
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


def summary_report(runs: dict) -> str:
    return "# Results\n\n## Maximum errors\n\n" + axis_table(runs, sorted(runs), "max") + \
           "\n## RMS errors\n\n" + axis_table(runs, sorted(runs), "rms")


# -- the paper report ----------------------------------------------------------------

def fig_six_panels(run: Run, title: str, path: Path) -> None:
    """Figs. 13-14: the six error components, one panel each."""
    fig, axes = plots.figure((7.5, 7), 3, 2, sharex=True)
    names = ["x (m)", "y (m)", "z (m)", "phi (rad)", "theta (rad)", "psi (rad)"]
    for i, (ax, letter) in enumerate(zip(axes.T.flat, "abcdef")):
        ax.plot(run.t, run.e[:, i], lw=0.6)
        ax.set_title(f"({letter}) error in {names[i].split()[0]}", fontsize=9)
        ax.set_ylabel(names[i], fontsize=8)
        ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(title, fontsize=10)
    plots.save(fig, path)


def fig_trajectory(run: Run, path: Path) -> None:
    """Fig. 2: the reference against its arc length s."""
    s = np.array([arc_length(t)[0] for t in run.t])
    fig, axes = plots.figure((6.4, 5), 2, 1, sharex=True)
    a1, a2 = axes[:, 0]
    for i, lab in enumerate(("x", "y", "z")):
        a1.plot(s, run.reference[:, i], label=lab)
    a2.plot(s, run.reference[:, 5], label="psi")
    a1.set_ylabel("position (m)"), a2.set_ylabel("psi (rad)"), a2.set_xlabel("arc length s (m)")
    for a in (a1, a2):
        a.grid(True, alpha=0.3), a.legend(fontsize=8)
    a1.set_title("Fig. 2. Trajectory as a function of arc length s", fontsize=10)
    plots.save(fig, path)


def paper_report(runs: dict, spec: dict, out: Path) -> str:
    captions = spec["figures"]
    figures = []
    ordered = sorted(runs.values(), key=lambda r: min(r.labels.get("figures", [99])))
    if spec["trajectory"] in runs:
        fig_trajectory(runs[spec["trajectory"]], out / "fig02_trajectory.png")
        figures.append((2, "fig02_trajectory.png", "Trajectory as a function of arc length s (from the reference FMU's output)"))
    for r in ordered:
        nums = r.labels.get("figures", [])
        if len(nums) == 2:
            for which, n in zip(("position", "attitude"), nums):
                name = f"fig{n:02d}_{which}_error.png"
                plots.errors_figure(r.t, r.e, [which], f"Fig. {n}. {captions.get(n, '')}", out / name)
                figures.append((n, name, f"{captions.get(n, '')} (`{r.name}`)"))
        elif len(nums) == 1:
            n = nums[0]
            name = f"fig{n:02d}_tracking_errors.png"
            fig_six_panels(r, f"Fig. {n}. {captions.get(n, '')}", out / name)
            figures.append((n, name, f"{captions.get(n, '')} (`{r.name}`)"))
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

{paper_claims(runs, spec)}
## Figures

""" + "".join(f"![Fig. {n}]({name})\n\n*Fig. {n}. {cap}*\n\n" for n, name, cap in figures)
    return text


# -- the robustness report ---------------------------------------------------------------

def robustness_report(runs: dict, spec: dict, out: Path) -> str:
    order = {c: i for i, c in enumerate(spec["controllers"])}
    controllers = sorted({r.labels.get("controller") for r in runs.values()}, key=lambda c: order.get(c, len(order)))
    plants = spec["plants"]
    plant = {p["short"]: p["label"] for p in plants}
    lams = sorted({r.lam for r in runs.values()})
    find = lambda c, p, l: next((r for r in runs.values() if r.labels.get("controller") == c
                                 and r.labels.get("plant") == p and r.lam == l), None)
    head = "| controller | plant | " + " | ".join(
        f"pos max (m), lambda {l} | pos RMS | att max (rad) | att RMS" for l in lams) + " |\n|---|---|" + \
        "---|---|---|---|" * len(lams) + "\n"
    rows = ""
    for c in controllers:
        for p in plants:
            cells = []
            for l in lams:
                r = find(c, p["label"], l)
                s = r.summary if r else None
                cells += [g(s["position_error_max_m"]), g(s["position_error_rms_m"]), g(s["attitude_error_max_rad"]),
                          g(s["attitude_error_rms_rad"])] if s else ["failed"] * 4
            rows += f"| {c} | {p['label']} | " + " | ".join(cells) + " |\n"
    spread, ratio = spec["claims"]["spread"], spec["claims"]["baseline_ratio"]
    claims = []
    for l in lams:
        tdc = [find(spread["controller"], plant[p], l) for p in spread["plants"]]
        if all(tdc):
            pos = [r.summary["position_error_max_m"] for r in tdc if r]
            att = [r.summary["attitude_error_max_rad"] for r in tdc if r]
            sp, sa = max(pos) / min(pos), max(att) / min(att)
            claims.append(f"- lambda = {l} s: across the x0.5, nominal and x1.5 plants the TDC's largest "
                          f"position errors differ by a factor {g(sp)}, its attitude errors by {g(sa)} "
                          f"(**{'within' if max(sp, sa) <= spread['within'] else 'beyond'} a factor "
                          f"{spread['within']}**).")
        ratios = []
        for p in ratio["plants"]:
            t, ct = find(ratio["controller"], plant[p], l), find(ratio["baseline"], plant[p], l)
            if t and ct:
                ratios.append((plant[p], ct.summary["position_error_max_m"] / t.summary["position_error_max_m"],
                               ct.summary["attitude_error_max_rad"] / t.summary["attitude_error_max_rad"]))
        if ratios:
            ok = all(min(a, b) >= ratio["at_least"] for _, a, b in ratios)
            claims.append(f"- lambda = {l} s: computed-torque / TDC error ratios (position, attitude): " +
                          "; ".join(f"{p}: {g(a)}, {g(b)}" for p, a, b in ratios) +
                          f" (**{'all' if ok else 'not all'} at least {ratio['at_least']}**).")
    M_RB = condition26.rigid_body_inertia()
    scales = sorted(p["added_mass_scale"] for p in plants if "added_mass_scale" in p)
    eig = "\n".join(f"| added mass x{k} | " + ", ".join(g(z.real, 4) for z in condition26.eigenvalues(M_RB, k)) +
                    f" | {'yes' if condition26.holds(M_RB, k) else 'no'} |" for k in scales)
    _robustness_figures(find, controllers, plants, lams, plant[spec["detail_plant"]], out)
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


def _robustness_figures(find, controllers, plants, lams, detail, out):
    """The largest position errors per case; the errors against time on the detail plant."""
    fig, axes = plots.figure((4.2 * len(lams), 3.8), 1, len(lams), sharey=True)
    for ax, l in zip(axes[0], lams):
        w = 0.8 / max(1, len(controllers))
        for j, c in enumerate(controllers):
            vals = [find(c, p["label"], l).summary["position_error_max_m"] if find(c, p["label"], l) else np.nan
                    for p in plants]
            ax.bar(np.arange(len(plants)) + j * w, vals, w, label=c)
        ax.set_yscale("log")
        ax.set_xticks(np.arange(len(plants)) + w * (len(controllers) - 1) / 2, [p["short"] for p in plants],
                      fontsize=8)
        ax.set_title(f"lambda = {l} s", fontsize=10)
        ax.grid(True, axis="y", alpha=0.3)
    axes[0][0].set_ylabel("largest position error (m)")
    axes[0][-1].legend(fontsize=8)
    plots.save(fig, out / "position_error_max.png")
    fig, axes = plots.figure((6.4, 3.6))
    ax = axes[0, 0]
    for c in controllers:
        r = find(c, detail, lams[0])
        if r:
            ax.semilogy(r.t, np.maximum(np.linalg.norm(r.e[:, :3], axis=1), 1e-9), lw=1, label=c)
    ax.set_xlabel("time (s)"), ax.set_ylabel("position error (m)")
    ax.set_title(f"Plant with {detail}, lambda = {lams[0]} s", fontsize=10)
    ax.grid(True, alpha=0.3), ax.legend(fontsize=8)
    plots.save(fig, out / "position_error_hydro1.5.png")
