"""Campaign throughput: runs per minute on 1 and 2 local workers and through Dask with 2
workers, and what a worker saves by keeping its FMUs loaded between runs.

    python benchmarks/campaigns.py [--runs N] [--stop S] [--rounds R]
    python benchmarks/campaigns.py --shipped [--rounds R]

The campaign: N variations (Monte Carlo over added mass, damping and current) of the
paper's lambda = 0.01 s helix, S s each. Each configuration runs R times, interleaved
(1 worker, 2 workers, Dask, 1 worker, ...), and the median is reported; the scaling
efficiency is (runs/min with 2) / (2 x runs/min with 1), measured in the same run. The
Dask scheduler and workers are started here on 127.0.0.1 (2 processes, 1 thread each).

``--shipped``: the Monte Carlo campaign shipped in scenarios/campaigns/ (200 runs of 32 s)
with the native FMUs on 2 local workers, each run's step loop the Python one (as before the
compiled core) and the core, R interleaved rounds: wall time and runs per second.
"""
import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from dask_cluster import LocalCluster  # noqa: E402

from fmus.build import build  # noqa: E402
from orchestration import campaign, fmi  # noqa: E402
from orchestration.resolve import resolve  # noqa: E402
from orchestration.run import step_through  # noqa: E402
from orchestration.scenario import load  # noqa: E402

CAMPAIGN = """\
base: {base}
set: [stop_time={stop}]
seed: 1
monte_carlo:
  samples: {runs}
  draws:
    a: {{uniform: [0.5, 1.5]}}
    d: {{uniform: [0.5, 1.5]}}
    V: {{uniform: [0.0, 1.0]}}
derive:
  plant.added_mass: a * nominal('plant.added_mass')
  plant.D_lin: d * nominal('plant.D_lin')
  plant.D_quad: d * nominal('plant.D_quad')
  plant.current: [V, 0, 0]
"""


def one_campaign(plan, pool, folder):
    t0 = time.perf_counter()
    report = campaign.run_campaign(plan, folder, pool, quiet=True)
    wall = time.perf_counter() - t0
    assert report.failed == 0 and report.recorded == len(plan.runs), report
    return 60.0 * len(plan.runs) / wall


def loading_saved(stop):
    """One process, one short run: its wall time loading the FMUs anew against resetting
    FMUs kept loaded (fmi.Reuse), best of 5 each."""
    r = resolve(load(ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml", [f"stop_time={stop}"]))
    reuse = fmi.Reuse()
    step_through(r, loader=reuse.load)
    fresh, kept = [], []
    for _ in range(5):
        for loader, times in ((None, fresh), (reuse.load, kept)):
            t0 = time.perf_counter()
            _, error, _ = step_through(r, loader=loader)
            times.append(time.perf_counter() - t0)
            assert error is None
    reuse.close()
    return min(fresh), min(kept)


def shipped(rounds):
    """The shipped Monte Carlo campaign, native, 2 local workers: {step loop: [wall times]}."""
    from study.cli import native_swap
    path = ROOT / "scenarios" / "campaigns" / "tdc_monte_carlo.yaml"
    plan = campaign.read(path, (), native_swap())
    walls = {"python": [], "c": []}
    with tempfile.TemporaryDirectory() as d:
        for r in range(rounds):
            for core in walls:
                t0 = time.perf_counter()
                report = campaign.run_campaign(plan, Path(d) / f"{core}-{r}", campaign.LocalPool(2), quiet=True,
                                               core=core)
                walls[core].append(time.perf_counter() - t0)
                assert report.failed == 0 and report.recorded == len(plan.runs), report
    print(f"{path.relative_to(ROOT)}: {len(plan.runs)} runs of 32 s, native, 2 local workers, median of {rounds} "
          f"interleaved rounds\n")
    print("| each run's step loop | wall time (s, median) | spread (s) | runs/s |\n|---|---|---|---|")
    for core, ws in walls.items():
        m = statistics.median(ws)
        name = "the Python step loop (--core python)" if core == "python" else "the compiled step core (--core c)"
        print(f"| {name} | {m:.1f} | {min(ws):.1f}-{max(ws):.1f} | {len(plan.runs) / m:.1f} |")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--runs", type=int, default=24)
    p.add_argument("--stop", type=float, default=4.0, help="simulated seconds per run")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--shipped", action="store_true", help="the shipped Monte Carlo campaign, native, Python and C")
    args = p.parse_args()
    build()
    if args.shipped:
        shipped(args.rounds)
        fmi.exit_process(0)
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "campaign.yaml"
        f.write_text(CAMPAIGN.format(base=ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml", stop=args.stop,
                                     runs=args.runs))
        plan = campaign.read(f)
        with LocalCluster(Path(d), workers=2) as cluster:
            configs = {"local, 1 worker": lambda: campaign.LocalPool(1),
                       "local, 2 workers": lambda: campaign.LocalPool(2),
                       "Dask, 2 workers (1 thread each)": lambda: campaign.DaskPool(cluster.address)}
            rates = {k: [] for k in configs}
            for r in range(args.rounds):
                for name, pool in configs.items():
                    rates[name].append(one_campaign(plan, pool(), Path(d) / f"out-{r}-{len(rates[name])}-{id(pool)}"))
    one = statistics.median(rates["local, 1 worker"])
    print(f"{args.runs} runs of {args.stop:g} s (lambda = 0.01 s), median of {args.rounds} interleaved rounds\n")
    print("| configuration | runs/min (median) | spread (min-max) | scaling efficiency |\n|---|---|---|---|")
    for name, rs in rates.items():
        m = statistics.median(rs)
        eff = f"{m / (2 * one):.2f}" if "2 workers" in name else "-"
        print(f"| {name} | {m:.0f} | {min(rs):.0f}-{max(rs):.0f} | {eff} |")
    fresh, kept = loading_saved(0.5)
    print(f"\none 0.5 s run in one process: {1000 * fresh:.0f} ms loading its 4 FMUs anew, {1000 * kept:.0f} ms with "
          f"them kept loaded and reset (fmi.Reuse): {fresh / kept:.1f} times")
    fmi.exit_process(0)


if __name__ == "__main__":
    main()
