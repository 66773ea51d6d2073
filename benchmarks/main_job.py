"""The README's main job end to end, against an earlier commit, in one run.

    python benchmarks/main_job.py [--baseline REV] [--rounds N]

Times ``python orchestrate.py scenarios/paper/helix_lambda0.01.yaml`` (the Figs. 3-4
scenario: start-up, 3200 macro steps, results and figures written; FMUs already built)
in this checkout and in REV checked out into a temporary git worktree, in interleaved
rounds with the same interpreter, and prints the medians, spreads and the ratio. The
first run of each is a warm-up (it builds that checkout's FMUs) and is not counted.
"""
import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = "scenarios/paper/helix_lambda0.01.yaml"
BASELINE = "3cbd2e1"  # main before the redesign of issue 13


def once(checkout, out):
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "orchestrate.py", SCENARIO, "--out", str(out), "--quiet"], cwd=checkout,
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--baseline", default=BASELINE, help=f"the commit to compare with (default {BASELINE})")
    p.add_argument("--rounds", type=int, default=5)
    args = p.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="main_job_") as tmp:
        base = Path(tmp) / "baseline"
        subprocess.run(["git", "worktree", "add", "--detach", str(base), args.baseline], cwd=ROOT, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            times = {"this checkout": [], f"baseline {args.baseline}": []}
            checkouts = {"this checkout": ROOT, f"baseline {args.baseline}": base}
            for name, where in checkouts.items():  # warm-up: builds the FMUs
                once(where, Path(tmp) / "out")
            for _ in range(args.rounds):
                for name, where in checkouts.items():
                    times[name].append(once(where, Path(tmp) / "out"))
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(base)], cwd=ROOT, check=False)
    print(f"{SCENARIO}, {args.rounds} interleaved rounds, Python {sys.version.split()[0]}")
    print("| checkout | median (s) | min (s) | max (s) |\n|---|---|---|---|")
    for name, t in times.items():
        print(f"| {name} | {statistics.median(t):.3f} | {min(t):.3f} | {max(t):.3f} |")
    ours, theirs = (statistics.median(t) for t in times.values())
    print(f"speed-up (baseline median / this checkout's median): {theirs / ours:.2f}")


if __name__ == "__main__":
    main()
