"""A validation case's criteria (docs/validation.md): what is measured from a run
(``measure``) and how each threshold judges it (``evaluate``)."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..tracking import summarize, tracking_errors

CRITERIA = {  # name: (unit, what)
    "position_error_max_m": ("m", "largest position error norm"),
    "position_error_rms_m": ("m", "RMS position error norm"),
    "attitude_error_max_rad": ("rad", "largest attitude error norm"),
    "attitude_error_rms_rad": ("rad", "RMS attitude error norm"),
    "final_position_error_m": ("m", "position error norm at the stop time"),
    "final_attitude_error_rad": ("rad", "attitude error norm at the stop time"),
    "tau_force_max_N": ("N", "largest |tau| of the forces X, Y, Z"),
    "tau_moment_max_Nm": ("N.m", "largest |tau| of the moments K, M, N"),
    "settling_time_max_s": ("s", "time from the step until the stepped axis stays within 2 % of the step"),
    "overshoot_max": ("", "overshoot of the stepped axis, as a fraction of the step"),
    "cpu_time_max_s": ("s", "CPU time of the controller's process (the FMU and its proxy server, as the kernel "
                            "counts it: the machine's load does not change it)"),
    "wall_time_max_s": ("s", "wall time of the run (FMU loading included; it grows with the machine's load)"),
}
ALWAYS = ("finished", "finite", "deterministic")

def _step_response(t: np.ndarray, actual: np.ndarray, reference: np.ndarray) -> tuple[float | None, float | None]:
    """(settling time, overshoot) of the axis whose reference steps, the step found in the
    recorded reference: settling is measured from it to the last time outside 2 %."""
    jump = reference[-1] - reference[0]
    axis = int(np.argmax(np.abs(jump)))
    A = jump[axis]
    if A == 0:
        return None, None
    t_step = t[np.nonzero(reference[:, axis] != reference[0, axis])[0][0]]
    y = (actual[:, axis] - actual[0, axis]) / A
    after = t >= t_step - 1e-9
    outside = np.nonzero(after & (np.abs(y - 1.0) > 0.02))[0]
    settling = (t[outside[-1] + 1] - t_step) if len(outside) and outside[-1] + 1 < len(t) else \
        (math.inf if len(outside) else 0.0)
    return float(settling), float(max(0.0, np.max(y[after]) - 1.0))


def measure(t: np.ndarray, actual: np.ndarray, reference: np.ndarray, tau: np.ndarray, wall_time: float,
            step_response: bool = False, cpu_time: float | None = None) -> dict:
    e = tracking_errors(actual, reference)
    s = summarize(e)
    m = {k: s[k] for k in ("position_error_max_m", "position_error_rms_m", "attitude_error_max_rad",
                           "attitude_error_rms_rad")}
    m["final_position_error_m"] = float(np.linalg.norm(e[-1, :3]))
    m["final_attitude_error_rad"] = float(np.linalg.norm(e[-1, 3:]))
    m["tau_force_max_N"] = float(np.max(np.abs(tau[:, :3])))
    m["tau_moment_max_Nm"] = float(np.max(np.abs(tau[:, 3:])))
    m["wall_time_max_s"] = wall_time
    m["cpu_time_max_s"] = math.nan if cpu_time is None else float(cpu_time)
    if step_response:
        m["settling_time_max_s"], m["overshoot_max"] = _step_response(t, actual, reference)
    return m


def evaluate(case: Any, measured: dict) -> list[tuple[str, Any, float, bool]]:
    """[(criterion, value, threshold, passed)] for the case's thresholds."""
    out = []
    for k, limit in case.criteria.items():
        v = measured.get(k)
        ok = v is not None and math.isfinite(v) and v <= limit
        out.append((k, v, limit, ok))
    return out
