"""The paper's study on the shipped vehicles (issue 14): ``orchestrate.py report
scenarios/vehicles/ --out docs/vehicle-results/``.

That folder's ``_report.yaml`` (``kind: vehicles``) names the controllers, vehicles,
lambdas and speed scales; ``scenarios`` writes one scenario per run from it: the paper
base with the vehicle's plant FMU (UnderwaterVehicle_<vehicle>), the helix slowed by the
vehicle's ``speed_scale``, the controller told the vehicle's diag(M_RB) (the suite's rule,
study/validation) or built on its model (ComputedTorqueController_<vehicle>), and for the
saturation study the vehicle's thrusters between controller and plant. ``page`` writes the
page from the finished runs.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from fmus import build, vehicles
from fmus.common import thrusters as thr
from fmus.common.vehicle import Vehicle
from orchestration import plots
from orchestration.errors import BadInput
from orchestration.scenario import load_data

from . import condition26
from .validation.suite import substitute_vehicle


@dataclass(frozen=True)
class Case:
    controller: str     # its label in _report.yaml
    vehicle: str
    lam: float          # s: the controller's sample period and the macro step
    speed_scale: float  # the helix's k: cruise at 2 k m/s
    thrusters: bool
    fed_back: str | None = None  # the thrusters' output fed to the TDC's tau_applied (applied_feedback = 1), if any

    @property
    def name(self) -> str:
        slug = self.controller.lower().replace(" ", "_")
        return (f"{slug}_{self.vehicle}_lambda{self.lam:g}_k{self.speed_scale:g}" + ("_thrusters" if self.thrusters else "")
                + (f"_fed_{self.fed_back}" if self.fed_back else ""))


def check(spec: dict, path: Path) -> dict:
    """What a spec that passed study/report_schema.json means: its vehicles exist, the
    saturation study's are of this file and have thrusters, the studies' controllers are
    the file's; one-line errors naming ``path`` and the key."""
    for name in spec["vehicles"]:
        if name not in vehicles.names():
            raise BadInput(f"{path}: vehicles.{name}: no vehicle file vehicles/{name}.yaml; vehicles: {vehicles.names()}")
    numbers = [("lambdas", lam) for lam in spec["lambdas"]] + [
        (f"vehicles.{n}.speed_scale", v["speed_scale"]) for n, v in spec["vehicles"].items()]
    sat = spec.get("saturation") or {}
    if sat:
        if sat["controller"] not in spec["controllers"]:
            raise BadInput(f"{path}: saturation.controller = {sat['controller']!r}: expected one of the controllers")
        for name, ks in sat["speed_scales"].items():
            if name not in spec["vehicles"] or vehicles.load(name).thrusters is None:
                raise BadInput(f"{path}: saturation.speed_scales.{name}: expected a vehicle of this file with thrusters")
            numbers += [(f"saturation.speed_scales.{name}", k) for k in ks]
        numbers.append(("saturation.lambda", sat["lambda"]))
    for key, x in numbers:  # the schema wants them positive; finite, here
        if not x < math.inf:
            raise BadInput(f"{path}: {key} = {x!r}: expected a finite positive number")
    ratio = spec.get("lambda_ratio") or {}
    if ratio and (ratio["controller"] not in spec["controllers"] or len(spec["lambdas"]) != 2):
        raise BadInput(f"{path}: lambda_ratio: expected a controller of this file and exactly two lambdas")
    return spec


def plan(spec: dict) -> list[Case]:
    """Every run: each controller on each vehicle at each lambda (ideal actuation, the
    vehicle's speed scale), then the saturation study's, without repeats."""
    cases = [Case(c, v, float(lam), float(spec["vehicles"][v]["speed_scale"]), False)
             for v in spec["vehicles"] for c in spec["controllers"] for lam in spec["lambdas"]]
    sat = spec.get("saturation") or {}
    for v, ks in (sat.get("speed_scales") or {}).items():
        for k in ks:
            for thrusters, fed in [(False, None), (True, None)] + [(True, f) for f in sat.get("feed_back") or []]:
                cases.append(Case(sat["controller"], v, float(sat["lambda"]), float(k), thrusters, fed))
    return list(dict.fromkeys(cases))


def scenarios(spec: dict, folder: Path | str, dest: Path | str) -> tuple[list[Path], dict]:
    """One scenario file per run of ``plan(spec)`` in ``dest`` (resolved: no extends), and
    {scenario name: Case}."""

    folder, dest = Path(folder).resolve(), Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    cases, paths = {}, []
    for case in plan(spec):
        c = spec["controllers"][case.controller]
        parents = [str(folder / spec["base"]), str(folder / c["extends"])]
        data = load_data({"extends": parents}, dest, case.name, list(spec.get("set") or [])).data
        v = vehicles.load(case.vehicle)
        substitute_vehicle(data, str(build.fmu_path(f"UnderwaterVehicle_{case.vehicle}")),
                           str(build.fmu_path(f"Thrusters_{case.vehicle}")) if case.thrusters else None)
        ctrl = data["components"]["controller"]
        if c.get("model_per_vehicle"):  # the baseline built on this vehicle's model
            ctrl["fmu"] = str(build.fmu_path(f"{Path(ctrl['fmu']).stem}_{case.vehicle}"))
        if c.get("inertia_parameter"):
            ctrl.setdefault("parameters", {})[c["inertia_parameter"]] = v.rigid_body_diagonal
        if case.fed_back:  # eq. (33) with what the thrusters made of the command, not the command
            ctrl.setdefault("parameters", {})["applied_feedback"] = 1
            data["connections"].append(f"thrusters.{case.fed_back} -> controller.tau_applied")
        data["components"]["reference"].setdefault("parameters", {})["speed_scale"] = case.speed_scale
        data["step"] = case.lam
        data["name"] = case.name
        data["labels"] = {"controller": case.controller, "vehicle": case.vehicle}
        data["description"] = (f"{case.controller} on the {v.title}, lambda = {case.lam:g} s, the paper's helix at "
                               f"{case.speed_scale:g} times its speed, " +
                               ("through the vehicle's thrusters" if case.thrusters else "ideal actuation")
                               + (f", fed back their {case.fed_back}" if case.fed_back else ""))
        path = dest / f"{case.name}.yaml"
        path.write_text(f"# Written by study/vehicles.py from {folder / '_report.yaml'}; runnable as it is.\n"
                        + yaml.safe_dump(data, sort_keys=False))
        cases[case.name] = case
        paths.append(path)
    return paths, cases


# -- what the page measures ---------------------------------------------------------------

def surge_speed_at_full_thrust(v: Any) -> float | None:
    """The steady surge speed (m/s) when the thrusters push straight ahead as hard as the
    allocation allows: the surge force X at which the first thruster reaches its limit,
    balanced by the surge damping D(nu) nu of the plant (bisection). None without thrusters."""
    t = v.thrusters
    if t is None:
        return None
    P = thr.pseudo_inverse(thr.allocation_matrix(t["positions"], t["directions"]))
    X = min((hi if p[0] > 0 else lo) / p[0] for p, lo, hi in zip(P, t["f_min"], t["f_max"]) if p[0] != 0.0)
    plant = Vehicle(**v.parameters)
    lo, hi = 0.0, 1.0
    while plant.damping([hi, 0, 0, 0, 0, 0])[0] < X:
        hi *= 2.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if plant.damping([mid, 0, 0, 0, 0, 0])[0] < X else (lo, mid)
    return 0.5 * (lo + hi)


CRUISE = 2.0  # m/s: the paper's helix cruises at 2 m/s (k = 1)


def saturation_figures(run: Any) -> tuple[float, float, float]:
    """(share of samples with a thruster saturated, largest |tau_c - tau| force (N) and
    moment (N m)) of a run through thrusters."""
    sat = run.data.signal("thrusters.saturated")
    gap = np.abs(run.data.metric_signal("command") - run.data.signal("thrusters.tau"))  # the command: tau_c
    return float(np.mean(sat > 0)), float(np.max(gap[:, :3])), float(np.max(gap[:, 3:]))


def g(x: float, digits: int = 3) -> str:
    return f"{x:.{digits}g}"


def page(runs: dict, cases: dict, spec: dict, out: Path) -> str:
    """The page (Markdown) from the finished runs {name: report.Run}; figures into ``out``."""
    find = {(c.controller, c.vehicle, c.lam, c.speed_scale, c.thrusters, c.fed_back): runs.get(n)
            for n, c in cases.items()}
    lams = [float(x) for x in spec["lambdas"]]
    names = list(spec["vehicles"])
    files = {n: vehicles.load(n) for n in names}
    k_of = {n: float(spec["vehicles"][n]["speed_scale"]) for n in names}

    def nominal(ctrl: str, v: str, lam: float) -> Any:
        return find.get((ctrl, v, lam, k_of[v], False, None))

    rows = []
    for n in names:
        v, full = files[n], surge_speed_at_full_thrust(files[n])
        rows.append(f"| `{n}` | {v.title} | {g(v.parameters['m'])} | {g(k_of[n])} | {g(CRUISE * k_of[n])} | "
                    + (f"{g(full)} | {g(CRUISE * k_of[n] / full, 2)}" if full is not None else "no thrusters in the file | ")
                    + " |")
    text = [f"""# The paper's study on the shipped vehicles

Generated by `python orchestrate.py report scenarios/vehicles/ --out docs/vehicle-results/` from
`scenarios/vehicles/_report.yaml` (study/vehicles.py writes one scenario per run, kept beside the runs; each runs alone with `python orchestrate.py FILE`).
{spec.get('description', '').strip()}

Each vehicle is its plant FMU `UnderwaterVehicle_<vehicle>` (vehicles/, docs/plant.md). The TDC
and the PD baseline are told the vehicle's diag(M_RB) as M_bar, as the validation suite does;
the computed-torque baseline is built on the vehicle's own model
(`ComputedTorqueController_<vehicle>`: inverse dynamics with the plant's exact coefficients, no
current), so it shows what a perfect model buys. Kp = 2.25, Kd = 3 throughout.

**Speed.** The helix's speed profile is scaled by the vehicle's `speed_scale` k (the
reference FMU's parameter: the path is the paper's, travelled k times as fast, so the
velocities scale by k and the accelerations by k^2): the paper's 2 m/s cruise is more than
an ROV can do. k is the validation suite's (docs/validation.md): the cruise well within
what the thrusters reach, against the steady surge speed at full surge thrust (the surge
force at which the first thruster meets its limit in the allocation T^+, balanced by the
surge damping D(nu) nu of the plant):

| vehicle | | m (kg) | speed_scale k | cruise (m/s) | surge speed at full thrust (m/s) | cruise / that |
|---|---|---|---|---|---|---|
""" + "\n".join(rows) + "\n"]
    text.append(_errors_section(nominal, spec, names, lams))
    text.append(_ratio_section(nominal, spec, names, lams))
    text.append(_condition_section(files, names))
    if spec.get("saturation"):
        text.append(_saturation_section(find, spec, files, out))
    _errors_figure(nominal, spec, names, lams, out / "position_error_max.png")
    text.append("## Figures\n\n![largest position errors](position_error_max.png)\n\n"
                + ("![saturation](saturation.png)\n" if spec.get("saturation") else ""))
    return "\n".join(text)


def _errors_section(nominal, spec, names, lams):
    head = "| vehicle | controller | " + " | ".join(
        f"pos max (m), lambda {lam:g} | pos RMS | att max (rad) | att RMS" for lam in lams) + \
        " |\n|---|---|" + "---|---|---|---|" * len(lams) + "\n"
    rows = ""
    for n in names:
        for c in spec["controllers"]:
            cells = []
            for lam in lams:
                r = nominal(c, n, lam)
                s = r.summary if r else None
                cells += [g(s["position_error_max_m"]), g(s["position_error_rms_m"]), g(s["attitude_error_max_rad"]),
                          g(s["attitude_error_rms_rad"])] if s else ["failed"] * 4
            rows += f"| `{n}` | {c} | " + " | ".join(cells) + " |\n"
    return f"""## Tracking errors, ideal actuation

{head}{rows}
Position and attitude: the Euclidean norms of the (x, y, z) and (phi, theta, psi) errors
`eta_ref - eta` over the 32 s.
"""


def _ratio_section(nominal, spec, names, lams):
    ratio = spec.get("lambda_ratio")
    if not ratio:
        return ""
    lo, hi = ratio["band"]
    small, large = sorted(lams)
    rows, verdicts, ratios = [], [], []
    for n in names:
        a, b = nominal(ratio["controller"], n, small), nominal(ratio["controller"], n, large)
        if not (a and b):
            rows.append(f"| `{n}` | failed | | | | |")
            continue
        r = {k: b.summary[k] / a.summary[k] for k in ("position_error_max_m", "attitude_error_max_rad",
                                                       "position_error_rms_m", "attitude_error_rms_rad")}
        agrees = lo <= r["position_error_max_m"] <= hi and lo <= r["attitude_error_max_rad"] <= hi
        verdicts.append((n, agrees))
        ratios.append(r["position_error_max_m"])
        rows.append(f"| `{n}` | {g(r['position_error_max_m'])} | {g(r['attitude_error_max_rad'])} | "
                    f"{g(r['position_error_rms_m'])} | {g(r['attitude_error_rms_rad'])} | "
                    f"**{'agrees' if agrees else 'differs'}** |")
    return f"""## "The errors with lambda = 0.1 s are nearly five times the errors with lambda = 0.01 s"

The {ratio['controller']}'s errors at lambda = {large:g} s over those at {small:g} s, on each vehicle; the
claim agrees when both ratios of the maxima fall in [{lo:g}, {hi:g}] (the band of the paper
report, docs/paper-results/).

| vehicle | position max | attitude max | position RMS | attitude RMS | verdict |
|---|---|---|---|---|---|
""" + "\n".join(rows) + "\n\n" + _ratio_summary(verdicts, ratios, large / small)


def _ratio_summary(verdicts, ratios, growth):
    if not verdicts:
        return ""
    text = (f"Measured on {len(verdicts)} vehicles: the claim agrees on "
            f"{', '.join(f'`{n}`' for n, ok in verdicts if ok) or 'none'}"
            + ("" if all(ok for _, ok in verdicts) else
               f" and differs on {', '.join(f'`{n}`' for n, ok in verdicts if not ok)}")
            + f". The position ratios lie from {g(min(ratios))} to {g(max(ratios))}; lambda grew by {g(growth)}.")
    if all(0.7 * growth <= r <= 1.3 * growth for r in ratios):
        text += (" The errors grow about in proportion to lambda on every vehicle, as the estimation error of "
                 "eq. (14), H(t) - H(t - lambda), of order lambda dH/dt for smooth motion, does.")
    return text + "\n"


def _condition_section(files, names):
    rows = []
    for n in names:
        p = files[n].parameters
        eig = condition26.eigenvalues(files[n].rigid_body_diagonal, vehicle=p)
        rows.append(f"| `{n}` | " + ", ".join(g(z.real, 4) for z in eig) + " | "
                    + g(max(abs(z) for z in eig), 4) + " |")
    return """## Condition (26) on each vehicle

The eigenvalues of I - M^-1 M_bar, with M = M_RB + M_A of the vehicle and M_bar its diag(M_RB),
must lie in the unit disc for the time-delay estimate to converge (eq. 26):

| vehicle | eigenvalues of I - M^-1 M_bar (real parts) | largest modulus |
|---|---|---|
""" + "\n".join(rows) + "\n"


def _saturation_section(find, spec, files, out):
    sat = spec["saturation"]
    ctrl, lam, fed = sat["controller"], float(sat["lambda"]), list(sat.get("feed_back") or [])
    variants = [("thrusters, own command fed back", True, None)] + [(f"thrusters, `{f}` fed back", True, f) for f in fed]
    rows, series, measured = [], {}, {}  # measured[(vehicle, fed)]: [(k, thrusters / ideal, share, gap force)]
    for n, ks in sat["speed_scales"].items():
        for k in map(float, ks):
            ideal = find.get((ctrl, n, lam, k, False, None))
            pi = ideal.summary["position_error_max_m"] if ideal else math.nan
            point = [CRUISE * k, pi]
            for label, thrusters, f in variants:
                r = find.get((ctrl, n, lam, k, thrusters, f))
                pt = r.summary["position_error_max_m"] if r else math.nan
                share, gf, gm = saturation_figures(r) if r else (math.nan,) * 3
                point += [pt, share]
                measured.setdefault((n, f), []).append((k, pt / pi, share, gf))
                rows.append(f"| `{n}` | {g(k)} | {g(CRUISE * k)} | {label} | {g(pi)} | "
                            + (f"{g(pt)} | {g(pt / pi)} | {g(100 * share, 3)} % | {g(gf)} | {g(gm)} |" if r else
                               "failed | | | | |"))
            series.setdefault(n, []).append(point)
    _saturation_figure(series, [label for label, _, _ in variants], out / "saturation.png")
    feedback = f"""
Fed back: the {ctrl} given a thrusters' output through its `tau_applied` input
(`applied_feedback = 1`), in place of its own last command in eq. (33): `tau_limited`,
T u_c after the limits and before the lag, or `tau`, the force applied over the sample
after the lag. Eq. (33) feeds back tau(t - lambda) as the input that produced the measured
acceleration; a command the thrusters cannot apply is not that input.
""" if fed else ""
    return f"""## Thruster saturation

The {ctrl} at lambda = {lam:g} s on the helix at increasing speed, with ideal actuation and
through the vehicle's thrusters (`Thrusters_<vehicle>`: the pseudo-inverse allocation, each
thruster clipped at its limit, the first-order lag of the vehicle file). Saturated: the
share of samples in which the allocation asked a thruster for more than its limit (the
FMU's `saturated` output); tau_c - tau: the largest shortfall of the applied generalized
force, in force and in moment, from saturation and from the lag.
{feedback}
| vehicle | speed_scale k | cruise (m/s) | actuation | pos max, ideal (m) | pos max, thrusters (m) | thrusters / ideal | saturated | largest tau_c - tau, force (N) | moment (N m) |
|---|---|---|---|---|---|---|---|---|---|
""" + "\n".join(rows) + "\n\n" + _saturation_findings(measured, variants, files)


WITHIN = 1.1  # "tracks as with ideal actuation": the largest position error within 10 % of the ideal run's


def _saturation_findings(measured, variants, files):
    """What the saturation table shows, each sentence from its numbers."""
    out, reaches = [], {}
    for n in dict.fromkeys(v for v, _ in measured):
        parts = []
        for label, _, f in variants:
            pts = measured[(n, f)]
            reach = None  # the fastest run before the first that does not track
            for pt in pts:
                if not pt[1] <= WITHIN:
                    break
                reach = pt
            reaches[(n, f)] = reach[0] if reach else 0.0
            parts.append(f"{label}: " + (f"up to k = {g(reach[0])} (a thruster saturated in {g(100 * reach[2], 3)} % "
                                         f"of its samples)" if reach else "at none of these speeds")
                         + f"; at k = {g(pts[-1][0])} its command exceeds the applied force by up to {g(pts[-1][3])} N")
        out.append(f"- `{n}` (thruster time constant {g(files[n].thrusters['time_constant'])} s): " + "; ".join(parts) + ".")
    fed = [f for _, _, f in variants if f]
    vehicles_ = list(dict.fromkeys(v for v, _ in measured))
    notes = []
    if fed and any(reaches[(n, None)] > reaches[(n, fed[0])] for n in vehicles_):
        notes.append(f"Fed its own command, the TDC keeps tracking on "
                     f"{', '.join(f'`{n}`' for n in vehicles_ if reaches[(n, None)] > reaches[(n, fed[0])])} while a "
                     f"thruster is clipped: eq. (33) integrates the shortfall, so its command grows until the clipped "
                     f"allocation applies the force the helix needs (the other thrusters take it up). Fed "
                     f"`{fed[0]}`, it treats the clipped force as all there is and falls behind.")
    if len(fed) > 1 and any(reaches[(n, fed[1])] < reaches[(n, fed[0])] for n in vehicles_):
        notes.append(f"Fed `{fed[1]}`, the force after the thrusters' lag, it no longer makes up for the lag and "
                     f"tracks worse where the lag is not zero, even with no thruster saturated.")
    if fed and all(measured[(n, None)][-1][3] > 10 * measured[(n, fed[0])][-1][3] for n in vehicles_):
        notes.append("Where the vehicle cannot follow at all, its own command winds up, to more than ten times "
                     f"the command fed `{fed[0]}` reaches (the last column); neither makes a vehicle follow a path "
                     "faster than its thrusters allow.")
    return ("Tracking means here: a largest position error within 10 % of the ideal run's.\n\n" + "\n".join(out)
            + "\n\n" + " ".join(notes) + "\n")


def _errors_figure(nominal, spec, names, lams, path):
    ctrls = list(spec["controllers"])
    fig, axes = plots.figure((4.2 * len(lams), 3.8), 1, len(lams), sharey=True)
    w = 0.8 / len(ctrls)
    for ax, lam in zip(axes[0], lams):
        for j, c in enumerate(ctrls):
            vals = [nominal(c, n, lam).summary["position_error_max_m"] if nominal(c, n, lam) else np.nan for n in names]
            ax.bar(np.arange(len(names)) + j * w, vals, w, label=c)
        ax.set_yscale("log")
        ax.set_xticks(np.arange(len(names)) + w * (len(ctrls) - 1) / 2, names, fontsize=8)
        ax.set_title(f"lambda = {lam:g} s", fontsize=10)
        ax.grid(True, axis="y", alpha=0.3)
    axes[0][0].set_ylabel("largest position error (m)")
    axes[0][-1].legend(fontsize=8)
    plots.save(fig, path)


def _saturation_figure(series, labels, path):
    fig, axes = plots.figure((4.2 * len(series), 3.8), 1, len(series))
    for ax, (n, pts) in zip(axes[0], series.items()):
        cols = [np.array(x) for x in zip(*pts)]
        speed = cols[0]
        ax.semilogy(speed, cols[1], "o-", label="ideal actuation")
        for j, label in enumerate(labels):
            err, share = cols[2 + 2 * j], cols[3 + 2 * j]
            ax.semilogy(speed, err, "s-" if j == 0 else "^--", label=label.replace("`", ""))
            if j == 0:  # the share saturated, on the first thrusters' line only: the others' are alike
                for s, y, f in zip(speed, err, share):
                    ax.annotate(f"{100 * f:.0f} %", (s, y), textcoords="offset points", xytext=(-4, 6), fontsize=7,
                                ha="right")
        ax.set_xlabel("cruise speed (m/s)")
        ax.set_title(f"{n} (labels: samples with a thruster saturated)", fontsize=9)
        ax.grid(True, alpha=0.3)
    axes[0][0].set_ylabel("largest position error (m)")
    axes[0][-1].legend(fontsize=8)
    plots.save(fig, path)
