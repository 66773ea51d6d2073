"""Every performance table of docs/performance.md from one command, measured in one go.

    python benchmarks/run.py            # the full profile (about 10 minutes on 2 cores)
    python benchmarks/run.py --quick    # a small one for CI: every kind of case, short runs
    python benchmarks/run.py --write    # the full profile, its tables into docs/performance.md

Each case is one run of the paper's loop (helix, sensors, TDC of eq. 33, vehicle) from a
resolved scenario to its last step: FMU loading and initialization included for the FMU
cases, nothing to load for the in-process loop (the same maths called directly,
study/inprocess.py) and the plain C program (benchmarks/c/paper_loop.c, the native maths
without FMI: the compiled limit). The cases run in interleaved rounds (round 1: every
case once, round 2: ...), so that a slow minute of a shared machine hits all of them;
the tables give the median and the spread, and ratios within this run. Before timing,
each case's largest position error is checked against the C loop's (the runs must be
the same loop, or the times mean nothing); a case that errors fails the command, slowness
never does.
"""
import argparse
import cProfile
import math
import os
import platform
import pstats
import statistics
import subprocess
import sys
import tempfile
import time
import zipfile
from importlib import metadata
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from fmus import build  # noqa: E402
from fmus.native import build as native  # noqa: E402
from orchestration import core as stepcore  # noqa: E402
from orchestration import fmi, libcosim, ssp  # noqa: E402
from orchestration.analysis import compute  # noqa: E402
from orchestration.fmi import binaries  # noqa: E402
from orchestration.observer import TimeSeries  # noqa: E402
from orchestration.resolve import resolve  # noqa: E402
from orchestration.run import build_execution  # noqa: E402
from orchestration.scenario import load  # noqa: E402

PAPER = ROOT / "scenarios" / "paper"
BASE = PAPER / "helix_lambda0.01.yaml"
JACOBI = ["algorithm=jacobi", "controller.delay_samples=3"]
ETA = [("plant", f"eta[{i}]") for i in range(1, 7)]
BEGIN, END = "<!-- benchmarks/run.py: begin -->", "<!-- benchmarks/run.py: end -->"


class Case:
    """A named run: ``once()`` returns (wall s, steps, largest position error or None)."""

    def __init__(self, name, once, group):
        self.name, self.once, self.group = name, once, group
        self.times, self.steps, self.first_error = [], None, None  # first_error: of the warm-up run


# -- the ways of running the loop --------------------------------------------------------

def master(sets, native_fmus=False, remote=(), compiled=False):
    """Our master: resolve outside the timing; load, initialize and step inside; the
    stepping alone is kept too (``stepping`` attribute of the returned function).
    ``remote``: components run as remote slaves, each alone in a bwrap sandbox;
    ``compiled``: the macro steps in the C step core (orchestration/core)."""
    def once():
        r = resolve(load(BASE, list(sets), SWAP if native_fmus else None))
        for c in remote:
            r.components[c].runs_in = "sandbox"
        t0 = time.perf_counter()
        ex = build_execution(r)
        series = TimeSeries(r.record)
        ex.add_observer(series)
        try:
            ex.initialize()
            if compiled and stepcore.unsuited(ex):
                raise SystemExit(f"the C step core cannot step the paper loop: {stepcore.unsuited(ex)}")
            t1 = time.perf_counter()
            stepcore.run(ex) if compiled else ex.run()
            t2 = time.perf_counter()
        finally:
            ex.close()
        once.stepping.append(t2 - t1)
        return t2 - t0, r.n_steps, compute(series, r.metrics, 1.0, 1.0)["tracking"]["position_error_max_m"]
    once.stepping = []
    return once


def windows_only(fmu, folder):
    """A copy of the native ``fmu`` with its win64 DLL alone, as Simulink Coder on Windows exports."""
    out = Path(folder) / "win64" / Path(fmu).name
    out.parent.mkdir()
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(out, "w") as dst:
        for info in src.infolist():
            if not info.filename.startswith(("binaries/linux64/", "sources/")):
                dst.writestr(info, src.read(info))
    return out


SWAP = {}  # our FMUs' native twins (main() fills it): the master's FMU-swap map


def in_process(lam, stop):
    from study.inprocess import paper_loop

    def once():
        t0 = time.perf_counter()
        rows = paper_loop(lam, T=stop)
        wall = time.perf_counter() - t0
        pos = max(math.dist(ref[:3], eta[:3]) for _, eta, ref, _ in rows)
        return wall, len(rows), pos
    return once


def c_loop(binary, lam, stop, parameters):
    def once():
        out = subprocess.run([str(binary), repr(lam), repr(stop), "3"], input=parameters, capture_output=True,
                             text=True, check=True).stdout.split()
        once.samples_only = float(out[2])  # the in-process loop records no row at the stop time
        return float(out[0]), round(stop / lam), float(out[1])
    return once


def build_c_loop(folder):
    src = ROOT / "fmus" / "native"
    binary = Path(folder) / "paper_loop"
    subprocess.run(["gcc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", f"-I{src}", "-o", str(binary),
                    str(ROOT / "benchmarks" / "c" / "paper_loop.c")]
                   + [str(src / f"{m}.c") for m in ("linalg", "kinematics", "kinetics", "vehicle", "control",
                                                     "trajectory", "pyrepr")] + ["-lm"], check=True)
    return binary


def c_parameters():
    """The numbers paper_loop.c reads: what the FMUs declare (their start values)."""
    from fmpy import read_model_description
    start = {}
    for name in ("UnderwaterVehicle", "TDCController"):
        md = read_model_description(str(build.fmu_path(name)))
        start.update({v.name: v.start for v in md.modelVariables if v.start is not None})
    r = resolve(load(BASE))
    given = {**r.components["plant"].values, **r.components["controller"].values}
    vec = lambda n, k: [given.get(f"{n}[{i}]", start.get(f"{n}[{i}]")) for i in range(1, k + 1)]  # noqa: E731
    groups = [[start["m"]], vec("I", 3), vec("r_g", 3), vec("r_b", 3), [start["W"]], [start["B"]],
              vec("added_mass", 6), vec("D_lin", 6), vec("D_quad", 6), [given.get("h", start["h"])],
              vec("M_bar", 6), vec("Kp", 6), vec("Kd", 6), vec("tau_max", 6)]
    return " ".join(repr(float(x)) for g in groups for x in g) + "\n"


def libcosim_run(path, steps):
    libcosim.quiet()

    def once():
        t0 = time.perf_counter()
        libcosim.run_ssp(path, ETA, steps)
        return time.perf_counter() - t0, steps, None
    return once


FMPY_SSP = ("not measured: `simulate_ssp` (fmpy 0.3) ignores an SSP's parameter bindings and starts every "
            "connection at 0, not at the FMUs' initial outputs; given the scenario's values as its parameter_set "
            "and the helix moved to start where the vehicle does, the loop still diverged within 0.12 s (the plant's "
            "state blew up), so its time would not be that of the same loop")


def vehicles(k, folder, stop):
    """A scenario of k independent loops (reference, sensors, controller, plant each)."""
    base = load(PAPER / "_base.yaml").data
    comps, conns = {}, []
    for i in range(1, k + 1):
        for name, comp in base["components"].items():
            comps[f"{name}{i}"] = comp
        for c in base["connections"]:
            src, dst = (s.strip().split(".", 1) for s in c.split("->"))
            conns.append(f"{src[0]}{i}.{src[1]} -> {dst[0]}{i}.{dst[1]}")
    data = {"name": f"vehicles{k}", "stop_time": stop, "step": 0.01, "seed": 1, "components": comps,
            "connections": conns, "record": [f"plant{i}.eta" for i in range(1, k + 1)]}
    path = Path(folder) / f"vehicles{k}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def scenario_run(path, sets=()):
    """The macro steps alone (Execution.run): how stepping grows, without loading."""
    def once():
        r = resolve(load(path, list(sets)))
        ex = build_execution(r)
        try:
            ex.initialize()
            t0 = time.perf_counter()
            ex.run()
            wall = time.perf_counter() - t0
        finally:
            ex.close()
        return wall, r.n_steps, None
    return once


# -- CoFmuPy in a virtual environment of its own -----------------------------------------

def cofmupy(folder, quick):
    """CoFmuPy pins older fmpy and pythonfmu: it gets a venv of its own. What became of it."""
    if quick:
        return "not measured in the quick profile"
    venv = Path(folder) / "cofmupy-venv"
    r = subprocess.run([sys.executable, "-m", "venv", str(venv)], capture_output=True, text=True)
    py = venv / "bin" / "python"
    if r.returncode == 0:
        r = subprocess.run([str(py), "-m", "pip", "install", "-q", "cofmupy"], capture_output=True, text=True,
                           timeout=900)
    if r.returncode != 0:
        return "not measured: `pip install cofmupy` failed: " + " ".join((r.stderr or r.stdout).split()[-25:])
    return "not measured: cofmupy installed, but it runs systems from its own JSON configuration, not " \
        "from an SSP archive, and no runner for our scenario was written"


# -- where the time goes --------------------------------------------------------------------

def breakdown(stop):
    """The phases of the main job (the pythonfmu loop at lambda = 0.01 s), timed one by one,
    and its stepping profiled with cProfile, the time grouped by where the code lives."""
    from orchestration.observer import write_csv
    from orchestration.run import run
    phases = {}
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import study.cli"], check=True, cwd=ROOT)
    phases["start-up: Python and the imports (a new process)"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    r = resolve(load(BASE, [f"stop_time={stop}"]))
    phases["reading the scenario and the model descriptions"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    ex = build_execution(r)
    series = TimeSeries(r.record)
    ex.add_observer(series)
    ex.initialize()
    phases["loading and initializing the 4 FMUs"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    ex.run()
    phases[f"stepping ({r.n_steps} macro steps, recording included)"] = time.perf_counter() - t0
    ex.close()
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        write_csv(Path(d) / "results.csv", series)
        phases["writing results.csv"] = time.perf_counter() - t0
        walls, d = {}, Path(d)
        for k, plots in enumerate(("none", "summary", "none", "summary")):
            t0 = time.perf_counter()
            run(r, d / f"run-{k}", plots=plots)
            walls.setdefault(plots, []).append(time.perf_counter() - t0)
        phases["plotting: what the summary figure adds to a run's wall time"] = \
            min(walls["summary"]) - min(walls["none"])
    ex = build_execution(r)
    ex.add_observer(TimeSeries(r.record))
    ex.initialize()
    prof = cProfile.Profile()
    prof.enable()
    ex.run()
    prof.disable()
    ex.close()
    groups = {}
    for (file, _, func), (_, _, tottime, _, _) in pstats.Stats(prof).stats.items():
        groups[_group(file, func)] = groups.get(_group(file, func), 0.0) + tottime
    return phases, groups


MATHS = {"vehicle", "integrators", "kinematics", "kinetics", "linalg", "control", "trajectory", "noise", "spheroid"}


def _group(file, func):
    """Where a profiled function lives: an FMU's maths or shell (its copy of fmus/common,
    unpacked under resources/_<Model>_<hash>/), pythonfmu, the master, or C calls."""
    f = file.replace("\\", "/")
    if "/resources/_" in f:
        model = f.split("/resources/_", 1)[1].split("/", 1)[0].rsplit("_", 1)[0]
        module = Path(f).stem
        return f"{model}: {'maths' if module in MATHS else 'FMU shell'}"
    if "/pythonfmu/" in f:
        return "pythonfmu's Python side"
    if "/orchestration/observer" in f:
        return "the master: recording"
    if "/orchestration/" in f:
        return "the master: algorithm, execution, FMI calls"
    if f == "~" or "ctypes" in f:
        return "C calls and builtins (the FMI calls' C side included)"
    return "other Python"


# -- the command ---------------------------------------------------------------------------

def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="short runs and one round: for CI (asserts no times)")
    p.add_argument("--rounds", type=int, help="interleaved rounds (default 5; quick: 1)")
    p.add_argument("--write", action="store_true", help="put the tables into docs/performance.md")
    args = p.parse_args()
    quick = args.quick
    rounds = args.rounds or (1 if quick else 5)
    stop = 4.0 if quick else 32.0
    build.build()
    twins = native.build()
    SWAP.update({str(build.fmu_path(n).resolve()): str(q) for n, q in twins.items()})
    sets = [f"stop_time={stop}"]
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        cbin = build_c_loop(tmp)
        params = c_parameters()
        win = windows_only(twins["TDCController"], tmp) if binaries.wine_missing() is None else None
        cases = []
        for lam in (0.01, 0.1):
            s = sets + [f"step={lam}"]
            cases += [Case(f"our master, Gauss-Seidel, pythonfmu FMUs, lambda = {lam}", master(s), f"loop{lam}"),
                      Case(f"our master, Jacobi (d = 3), pythonfmu FMUs, lambda = {lam}", master(s + JACOBI),
                           f"loop{lam}"),
                      Case(f"our master, Gauss-Seidel, native FMUs, lambda = {lam}", master(s, True), f"loop{lam}"),
                      Case(f"our master, Jacobi (d = 3), native FMUs, lambda = {lam}", master(s + JACOBI, True),
                           f"loop{lam}"),
                      Case(f"our master, Gauss-Seidel, pythonfmu FMUs, the C step core, lambda = {lam}",
                           master(s, compiled=True), f"loop{lam}"),
                      Case(f"our master, Gauss-Seidel, native FMUs, the C step core, lambda = {lam}",
                           master(s, True, compiled=True), f"loop{lam}"),
                      Case(f"our master, Jacobi (d = 3), native FMUs, the C step core, lambda = {lam}",
                           master(s + JACOBI, True, compiled=True), f"loop{lam}"),
                      Case(f"our master, Gauss-Seidel, pythonfmu FMUs, the controller a remote slave (bwrap), "
                           f"lambda = {lam}", master(s, False, ["controller"]), f"loop{lam}"),
                      Case(f"our master, Gauss-Seidel, native FMUs, the controller a remote slave (bwrap), "
                           f"lambda = {lam}", master(s, True, ["controller"]), f"loop{lam}"),
                      *([Case(f"our master, Gauss-Seidel, native FMUs, the controller its win64 DLL under wine "
                              f"(bwrap), lambda = {lam}", master(s + [f"components.controller.fmu={win}"], True,
                                                                 ["controller"]), f"loop{lam}")] if win else []),
                      Case(f"in-process (no FMI), lambda = {lam}", in_process(lam, stop), f"loop{lam}"),
                      Case(f"plain C program, lambda = {lam}", c_loop(cbin, lam, stop, params), f"loop{lam}")]
        for native_fmus in (False, True):
            jacobi = resolve(load(BASE, sets + JACOBI, SWAP if native_fmus else None))
            path = ssp.export(jacobi, tmp / f"paper{native_fmus}.ssp")
            kind = "native" if native_fmus else "pythonfmu"
            cases.append(Case(f"libcosim (libcosimpy), {kind} FMUs, Jacobi (d = 3), lambda = 0.01",
                              libcosim_run(path, round(stop / 0.01)), "others"))
        cofmupy_note = cofmupy(tmp, quick)
        for lam in (0.1, 0.01, 0.001):  # the plant's RK4 step set to lambda: one RK4 step per macro step
            if not (quick and lam == 0.001):
                cases.append(Case(f"steps: lambda = {lam}",
                                  scenario_run(BASE, sets + [f"step={lam}", f"plant.h={lam}"]),
                                  "steps"))
        for k in ((1, 2) if quick else (1, 4, 16)):
            cases.append(Case(f"vehicles: K = {k}", scenario_run(vehicles(k, tmp, 2.0 if quick else 8.0)), "K"))

        for c in cases:  # a first run: warm-up, and the check that each case runs the same loop
            wall, c.steps, c.first_error = c.once()
        for c in cases:
            if c.group.startswith("loop") and "Jacobi" not in c.name and "plain C" not in c.name:
                cl = next(x for x in cases if x.group == c.group and "plain C" in x.name)
                expected = cl.once.samples_only if "in-process" in c.name else cl.first_error
                if not math.isclose(c.first_error, expected, rel_tol=1e-9):
                    raise SystemExit(f"{c.name}: largest position error {c.first_error!r} m, the C loop's "
                                     f"{expected!r} m: not the same loop")
        for r in range(rounds):
            for c in cases:
                wall, _, _ = c.once()
                c.times.append(wall)
            print(f"round {r + 1} of {rounds} done", file=sys.stderr)
        phases, groups = breakdown(stop)
        text = report(cases, rounds, stop, quick, cofmupy_note, phases, groups)
    print(text)
    if args.write:
        doc = ROOT / "docs" / "performance.md"
        old = doc.read_text()
        head, _, rest = old.partition(BEGIN)
        _, _, tail = rest.partition(END)
        doc.write_text(head + BEGIN + "\n" + text + "\n" + END + tail)
    fmi.exit_process(0)


def median(c):
    return statistics.median(c.times)


def report(cases, rounds, stop, quick, cofmupy_note, phases, groups):
    by = {c.name: c for c in cases}
    lines = [f"Measured by `python benchmarks/run.py{' --quick' if quick else ''}` on "
             f"{time.strftime('%Y-%m-%d')}: {platform.machine()}, {os.cpu_count()} cores, {platform.platform()}, "
             f"Python {platform.python_version()}, numpy {metadata.version('numpy')}, fmpy {metadata.version('fmpy')}, "
             f"pythonfmu {metadata.version('pythonfmu')}, libcosimpy {metadata.version('libcosimpy')}, "
             f"gcc -O2; {rounds} interleaved rounds after a warm-up run, {stop:g} s simulated per loop.", ""]
    for lam in (0.01, 0.1):
        group = [c for c in cases if c.group == f"loop{lam}"]
        cl = by[f"plain C program, lambda = {lam}"]
        ip = by[f"in-process (no FMI), lambda = {lam}"]
        lines += [f"**The paper loop at lambda = {lam} s** ({group[0].steps} macro steps; time from the loaded "
                  "scenario to the last step, FMU loading and initialization included):", "",
                  "| loop | median (s) | spread (s) | us per step | x plain C | x in-process "
                  "| stepping alone, us per step |",
                  "|---|---|---|---|---|---|---|"]
        for c in group:
            alone = getattr(c.once, "stepping", [])[1:]  # the warm-up run left out
            lines.append(f"| {c.name.rsplit(', lambda', 1)[0]} | {median(c):.4f} | "
                         f"{min(c.times):.4f}-{max(c.times):.4f} | {1e6 * median(c) / c.steps:.1f} | "
                         f"{median(c) / median(cl):.1f} | {median(c) / median(ip):.2f} | "
                         + (f"{1e6 * statistics.median(alone) / c.steps:.1f} |" if alone else "- |"))
        lines.append("")
    others = [c for c in cases if c.group == "others"]
    gs = by["our master, Jacobi (d = 3), pythonfmu FMUs, lambda = 0.01"]
    gsn = by["our master, Jacobi (d = 3), native FMUs, lambda = 0.01"]
    core = by["our master, Jacobi (d = 3), native FMUs, the C step core, lambda = 0.01"]
    lines += ["**Other masters, the same FMUs** (exported as SSP for a Jacobi master, lambda = 0.01 s):", "",
              "| master | median (s) | spread (s) | x our master (Jacobi, same FMUs) | x our master's C step core "
              "(Jacobi) |", "|---|---|---|---|---|"]
    for c in others:
        ours = gsn if "native" in c.name else gs
        lines.append(f"| {c.name.rsplit(', Jacobi', 1)[0]} | {median(c):.4f} | {min(c.times):.4f}-{max(c.times):.4f} | "
                     f"{median(c) / median(ours):.2f} | "
                     + (f"{median(c) / median(core):.2f} |" if "native" in c.name else "- |"))
    lines += [f"| fmpy `simulate_ssp` | - | - | {FMPY_SSP} | - |", f"| CoFmuPy | - | - | {cofmupy_note} | - |", ""]
    steps = [c for c in cases if c.group == "steps"]
    ks = [c for c in cases if c.group == "K"]
    lines += ["**How cost grows** (our master, Gauss-Seidel, pythonfmu FMUs; the macro steps alone, "
              "`Execution.run`; the plant's RK4 step h set to lambda, so that each macro step does the same work; "
              "K independent loops of the paper's four FMUs in one scenario):", "",
              "| case | macro steps | median (s) | us per step |", "|---|---|---|---|"]
    for c in steps + ks:
        lines.append(f"| {c.name} | {c.steps} | {median(c):.4f} | {1e6 * median(c) / c.steps:.1f} |")
    if len(steps) > 1:
        slope = np.polyfit(np.log([c.steps for c in steps]), np.log([median(c) for c in steps]), 1)[0]
        kslope = np.polyfit(np.log([int(c.name.rsplit('=', 1)[1]) for c in ks]), np.log([median(c) for c in ks]), 1)[0]
        lines += ["", f"Fitted exponents (least squares on log time): time ~ steps^{slope:.2f}, time ~ K^{kslope:.2f} "
                  f"(1 is linear)."]
    profiled = sum(groups.values())
    lines += ["", "**Where the time goes**, the main job's phases one by one (the pythonfmu loop at lambda = 0.01 s):",
              "", "| phase | s |", "|---|---|"]
    lines += [f"| {name} | {t:.4f} |" for name, t in phases.items()]
    lines += ["", "Its stepping by where the code lives (cProfile's own time per function, summed; the profiler "
              "slows Python calls, so these are shares, not costs; the C-to-Python crossings of pythonfmu are inside "
              "the C calls):", "", "| code | share of the profiled time |", "|---|---|"]
    lines += [f"| {name} | {100 * t / profiled:.1f} % |" for name, t in sorted(groups.items(), key=lambda kv: -kv[1])]
    return "\n".join(lines)


if __name__ == "__main__":
    main()
