"""Our master against libcosim (Open Simulation Platform) on the paper's loop.

    python benchmarks/libcosim_comparison.py

Runs helix_lambda0.01 (32 s) in jacobi mode, with the TDC's lambda as three samples
(delay_samples = 3, the pairing a Jacobi loop needs, docs/controllers.md), in three ways:
our master, libcosim from the exported SSP, libcosim with the FMUs added one by one; and
our default run of the scenario (Gauss-Seidel, delay_samples = 1). Prints the largest differences of the
plant's eta per axis and the wall times (measured in this run).
"""
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from orchestration import libcosim, ssp  # noqa: E402
from orchestration.resolve import resolve  # noqa: E402
from orchestration.run import simulate  # noqa: E402
from orchestration.scenario import load  # noqa: E402

SCENARIO = ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml"
ETA = [("plant", f"eta[{i}]") for i in range(1, 7)]
AXES = ["x (m)", "y (m)", "z (m)", "phi (rad)", "theta (rad)", "psi (rad)"]


def ours(sets):
    loaded = load(SCENARIO, sets + ["record=[plant.eta]"])
    r = resolve(loaded)
    t0 = time.perf_counter()
    series, error = simulate(r)
    assert error is None, error
    wall = time.perf_counter() - t0
    return r, np.column_stack([series.column(f"plant.{v}") for _, v in ETA]), wall


def comparison():
    jacobi = ["algorithm=jacobi", "controller.delay_samples=3"]
    r, ja, t_ja = ours(jacobi)
    _, gs, t_gs = ours([])
    with tempfile.TemporaryDirectory() as tmp:
        path = ssp.export(r, Path(tmp) / "system.ssp")
        t0 = time.perf_counter()
        times, lc = libcosim.run_ssp(path, ETA, r.n_steps)
        t_lc = time.perf_counter() - t0
    t0 = time.perf_counter()
    times2, lc_local = libcosim.run_local_slaves(r, ETA)
    t_local = time.perf_counter() - t0
    # libcosim's sample k is the communication point t_(k+1); our row k is t_k
    assert np.allclose(times, r.step * np.arange(1, r.n_steps + 1))
    return {"libcosim (SSP) vs our jacobi": np.max(np.abs(lc - ja[1:]), axis=0),
            "libcosim (local slaves) vs our jacobi": np.max(np.abs(lc_local - ja[1:]), axis=0),
            "libcosim (SSP) vs our gauss-seidel": np.max(np.abs(lc - gs[1:]), axis=0)}, \
        {"our master, jacobi": t_ja, "our master, gauss-seidel": t_gs, "libcosim from SSP": t_lc,
         "libcosim, local slaves": t_local}


def main():
    diffs, walls = comparison()
    print("largest difference of plant.eta over the 32 s paper loop (lambda = 0.01 s, delay_samples = 3)")
    print(f"| comparison | {' | '.join(AXES)} |\n|---|{'---|' * 6}")
    for name, d in diffs.items():
        print(f"| {name} | " + " | ".join(f"{v:.2e}" for v in d) + " |")
    print("\n| run | wall time (s) |\n|---|---|")
    for name, t in walls.items():
        print(f"| {name} | {t:.2f} |")


if __name__ == "__main__":
    main()
