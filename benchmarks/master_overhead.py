"""The master's cost against the same loop without FMI.

    python benchmarks/master_overhead.py [--repeat N]

Runs the paper's lambda = 0.01 s loop (32 s, 3200 macro steps, four FMUs: helix,
sensors, TDC, vehicle) through the master (FMU loading and initialization included),
and the same closed loop in-process: the FMUs' maths called directly
(study/inprocess.py). Prints wall time (best of N), real-time factor and the
master/in-process ratio, both measured in this run.
"""
import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from orchestration.resolve import resolve  # noqa: E402
from orchestration.run import simulate  # noqa: E402
from orchestration.scenario import load  # noqa: E402
from study.inprocess import paper_loop  # noqa: E402

SCENARIO = ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml"


def best(f, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    loaded = load(SCENARIO, ["record=[plant.eta, reference.eta_ref, controller.tau]"])
    resolved = resolve(loaded)

    def master():
        _, error = simulate(resolved)
        assert error is None, error

    master()  # warm-up: imports, file cache
    t_master = best(master, args.repeat)
    t_inproc = best(lambda: paper_loop(0.01, 32.0), args.repeat)
    sim_time = resolved.n_steps * resolved.step
    print(f"paper loop, lambda = 0.01 s, {resolved.n_steps} macro steps, 32 s simulated; best of {args.repeat}")
    print(f"{'loop':<28}{'wall time (s)':>15}{'real-time factor':>18}{'us per step':>14}")
    for name, t in (("master (fmpy, 4 FMUs)", t_master), ("in-process (no FMI)", t_inproc)):
        print(f"{name:<28}{t:>15.3f}{sim_time / t:>18.1f}{1e6 * t / resolved.n_steps:>14.1f}")
    print(f"overhead ratio master / in-process: {t_master / t_inproc:.2f}")


if __name__ == "__main__":
    main()
