"""The paper's scenarios against the independent closed loop of tests/reference_loop.py
(the paper and Fossen's textbook in numpy, nothing of fmus/ or the master): the tracking
metrics agree to 0.1 % (issue 17 asks 1 %). Seen on 2026-12-13: 1e-11 to 6e-5 relative.
The two differ by round-off, by the reference's RK4 on the relative velocity and by its
finite-difference J'. The point is that each metric comes from an independent source, not
from the code under test."""
from pathlib import Path

import pytest

from orchestration.metrics import compute
from orchestration.run import simulate
from orchestration.scenario import load, resolve
from reference_loop import reference_metrics

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "scenarios" / "paper"


def vehicle_parameters(md):
    """The plant's parameter values as the FMU declares them (data, not code)."""
    start = {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter"}
    vec = lambda name, n: [start[f"{name}[{i}]"] for i in range(1, n + 1)]
    return {"m": start["m"], "I": vec("I", 3), "r_g": vec("r_g", 3), "r_b": vec("r_b", 3), "W": start["W"],
            "B": start["B"], "added_mass": vec("added_mass", 6), "D_lin": vec("D_lin", 6), "D_quad": vec("D_quad", 6)}


@pytest.mark.parametrize("name", ["helix_lambda0.01", "helix_lambda0.1", "helix_lambda0.01_current",
                                  "helix_lambda0.1_current"])
def test_the_paper_scenarios_agree_with_the_independent_loop(fmus, name):
    r = resolve(load(PAPER / f"{name}.yaml"))
    series, error = simulate(r)
    assert error is None
    ours = compute(series, r.metrics, 1.0, 32.0)["tracking"]
    v_c = [r.values["plant"].get(f"current[{i}]", 0.0) for i in range(1, 4)]
    theirs = reference_metrics(vehicle_parameters(r.model_descriptions["plant"]), r.step, v_c)
    for key, value in theirs.items():
        assert ours[key] == pytest.approx(value, rel=1e-3), (key, ours[key], value)
