"""The native FMUs against the pythonfmu ones on the paper's loop, all measured in one run.

    python benchmarks/native.py [--repeat N]

The loop: helix_lambda0.01 (lambda = 0.01 s, 32 s, 3200 macro steps; helix, sensors,
TDC, vehicle). Four ways, each timed from loading the FMUs to the last step, best of N:
- the pythonfmu FMUs through our master (the baseline);
- the native FMUs through our master (--native);
- the native FMUs through libcosim, from the exported SSP (its Jacobi algorithm, so the
  TDC with delay_samples = 3 and our master's Jacobi run as its comparison);
- the native FMUs from a C host (tests/c_host/fmi2_host.c): FMI calls with no Python and no
  master, the floor of the FMI route (reference, TDC and vehicle: three FMUs).
Prints wall times, real-time factors and ratios to the baseline; then, for our master, the
stepping alone (the 3200 macro steps, without reading the scenario, loading and
initializing the FMUs), and the master's own cost per macro step with native FMUs: its
stepping time less the C work, taken as the C host's whole run (an upper bound of it).
"""
import argparse
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "benchmarks"))

from master_overhead import best  # noqa: E402

from fmus import build  # noqa: E402
from fmus.native import build as native  # noqa: E402
from orchestration import libcosim, ssp  # noqa: E402
from orchestration.resolve import resolve  # noqa: E402
from orchestration.run import simulate  # noqa: E402
from orchestration.scenario import load  # noqa: E402

SCENARIO = ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml"
ETA = [("plant", f"eta[{i}]") for i in range(1, 7)]


def stepping(repeat, swap=None):
    """Best wall time of the macro steps alone (Execution.run), and the number of steps."""
    from orchestration.observer import TimeSeries
    from orchestration.run import build_execution
    r = resolve(load(SCENARIO, (), swap))
    times = []
    for _ in range(repeat):
        ex = build_execution(r)
        ex.add_observer(TimeSeries(r.record))
        ex.initialize()
        t0 = time.perf_counter()
        ex.run()
        times.append(time.perf_counter() - t0)
        ex.close()
    return min(times)


def master(sets=(), swap=None):
    def run():
        _, error = simulate(resolve(load(SCENARIO, list(sets), swap)))
        assert error is None, error
    return run


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    build.build()
    twins = native.build()
    swap = {str(build.fmu_path(n).resolve()): str(p) for n, p in twins.items()}
    steps, simulated = 3200, 32.0
    rows = []

    master()()  # warm-up: imports, file cache
    rows.append(("pythonfmu FMUs, our master", best(master(), args.repeat)))
    steps_python = stepping(args.repeat)
    master((), swap)()
    rows.append(("native FMUs, our master", best(master((), swap), args.repeat)))
    steps_native = stepping(args.repeat, swap)
    jacobi = ["algorithm=jacobi", "controller.delay_samples=3"]
    rows.append(("native FMUs, our master, Jacobi", best(master(jacobi, swap), args.repeat)))
    with tempfile.TemporaryDirectory() as tmp:
        path = ssp.export(resolve(load(SCENARIO, jacobi, swap)), Path(tmp) / "native.ssp")
        rows.append(("native FMUs, libcosim (Jacobi)",
                     best(lambda: libcosim.run_ssp(path, ETA, steps), args.repeat)))
        rows.append(("native FMUs, C host (3 FMUs)", best(c_host(Path(tmp), twins), args.repeat)))

    base = rows[0][1]
    print(f"paper loop, lambda = 0.01 s, {steps} macro steps, {simulated:g} s simulated; best of {args.repeat}")
    print(f"{'loop':<36}{'wall time (s)':>14}{'real-time factor':>18}{'speed-up':>10}")
    for name, t in rows:
        print(f"{name:<36}{t:>14.4f}{simulated / t:>18.1f}{base / t:>10.1f}")
    print(f"our master, the macro steps alone: pythonfmu {steps_python:.4f} s, native {steps_native:.4f} s, "
          f"speed-up {steps_python / steps_native:.1f}")
    print(f"master's own cost with native FMUs: {1e6 * (steps_native - rows[4][1]) / steps:.1f} us per macro step "
          f"(its stepping less the C host's whole run)")


def c_host(tmp, twins):
    """The C host's run of the paper loop (reference, TDC, vehicle), built and planned once."""
    from test_interop import plan_for_c_host
    host = tmp / "fmi2_host"
    subprocess.run(["gcc", "-O2", "-o", str(host), str(ROOT / "tests" / "c_host" / "fmi2_host.c"), "-ldl"], check=True)
    loop = {n: twins[n] for n in ("HelixTrajectory", "TDCController", "UnderwaterVehicle")}
    folders = {}
    for name, fmu in loop.items():
        folders[name] = tmp / name
        with zipfile.ZipFile(fmu) as z:
            z.extractall(folders[name])
    plan, _ = plan_for_c_host(tmp, loop, folders)

    def run():
        subprocess.run([str(host), str(plan)], check=True, capture_output=True, env={"PATH": "/usr/bin:/bin"})
    return run


if __name__ == "__main__":
    main()
