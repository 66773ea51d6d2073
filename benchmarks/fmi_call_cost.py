"""What one FMI call into a pythonfmu FMU costs, against the maths it runs.

    python benchmarks/fmi_call_cost.py [--calls N]

getReal of 6 and of 18 values and doStep of the helix reference, each N times through the
master's fast path (orchestration.fmi), and the helix maths alone; us per call.
"""
import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from fmus import build  # noqa: E402
from fmus.common.trajectory import helix  # noqa: E402
from orchestration import fmi  # noqa: E402


def per_call(f, n):
    t0 = time.perf_counter()
    for _ in range(n):
        f()
    return 1e6 * (time.perf_counter() - t0) / n


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--calls", type=int, default=20000)
    n = p.parse_args().calls
    slave = fmi.load(build.build(["HelixTrajectory"])["HelixTrajectory"], "reference")
    slave.instantiate()
    slave.enter_initialization(0.0, 32.0)
    slave.exit_initialization()
    six = slave.real_port([f"eta_ref[{i}]" for i in range(1, 7)])
    eighteen = slave.real_port([f"eta_ref{s}[{i}]" for s in ("", "_dot", "_ddot") for i in range(1, 7)])
    rows = [("getReal, 6 values", per_call(six.read, n)), ("getReal, 18 values", per_call(eighteen.read, n)),
            ("doStep (helix)", per_call(lambda: slave.do_step(1.0, 0.01), n)),
            ("helix maths alone", per_call(lambda: helix(1.0), n))]
    slave.close()
    print(f"{'call':<22}{'us per call':>12}   ({n} calls each)")
    for name, us in rows:
        print(f"{name:<22}{us:>12.2f}")


if __name__ == "__main__":
    main()
