"""Tracking: the true pose against the reference, this study's analysis of every run
(registered with the master: orchestration/analysis.py).

e = eta_ref - eta per axis (x, y, z, phi, theta, psi), the heading error wrapped to
(-pi, pi]. Position error = |e[0:3]| (Euclidean), attitude error = |e[3:6]|; max and RMS
over every recorded row. The scenario's signal roles say which signals are the pose
(``actual``), the reference and the command.
"""
from __future__ import annotations

from typing import Any, Callable

import numpy as np

from orchestration import analysis

AXES = ["x", "y", "z", "phi", "theta", "psi"]
TRACKING = ["position_error_max_m", "position_error_rms_m", "attitude_error_max_rad", "attitude_error_rms_rad"]


def tracking_errors(actual: Any, reference: Any) -> np.ndarray:
    e = np.asarray(reference, float) - np.asarray(actual, float)
    e[:, 5] = (e[:, 5] + np.pi) % (2 * np.pi) - np.pi
    e[:, 5][e[:, 5] == -np.pi] = np.pi
    return e


def rms(x: Any) -> float:
    return float(np.sqrt(np.mean(np.square(x)))) if len(x) else float("nan")


def summarize(e: np.ndarray) -> dict:
    pos, att = np.linalg.norm(e[:, :3], axis=1), np.linalg.norm(e[:, 3:], axis=1)
    return {
        "position_error_max_m": float(np.max(pos)),
        "position_error_rms_m": rms(pos),
        "attitude_error_max_rad": float(np.max(att)),
        "attitude_error_rms_rad": rms(att),
        "per_axis": {a: {"max": float(np.max(np.abs(e[:, i]))), "rms": rms(e[:, i])} for i, a in enumerate(AXES)},
    }


def _signals(series: Any, roles: dict, key: str) -> np.ndarray | None:
    if key not in roles or not series.rows:
        return None
    return np.column_stack([series.column(f"{c}.{v}") for c, v in roles[key]])


class Tracking(analysis.Analysis):
    name = "tracking"
    rank_by = "position_error_max_m"
    headline = TRACKING

    def metrics(self, series: Any, roles: dict) -> dict | None:
        out = {}
        actual, ref, tau = (_signals(series, roles, k) for k in ("actual", "reference", "command"))
        if actual is not None and ref is not None:
            out["tracking"] = summarize(tracking_errors(actual, ref))
        if tau is not None:
            out["control"] = {"tau_rms": [rms(c) for c in tau.T],
                              "tau_max_abs": [float(np.max(np.abs(c))) for c in tau.T]}
        return out

    def summary(self, m: dict) -> list[str]:
        if "tracking" not in m:
            return []
        tr = m["tracking"]
        lines = [f"  {'axis':<6}{'max':>12}{'rms':>12}"]
        for axis, v in tr["per_axis"].items():
            unit = "m" if axis in ("x", "y", "z") else "rad"
            lines.append(f"  {axis:<6}{v['max']:>12.3e}{v['rms']:>12.3e}  {unit}")
        lines.append(f"  position error max {tr['position_error_max_m']:.3e} m, rms {tr['position_error_rms_m']:.3e} m;"
                     f" attitude error max {tr['attitude_error_max_rad']:.3e} rad, rms "
                     f"{tr['attitude_error_rms_rad']:.3e} rad")
        return lines

    def column_names(self, roles: dict) -> list[str]:
        """The tracking metrics, per axis, and the command's."""
        n_command = len(roles.get("command") or []) or 6
        per_axis = [f"{a}_error_{s}" for a in AXES for s in ("max", "rms")]
        command = [f"tau_{s}[{i}]" for s in ("rms", "max_abs") for i in range(1, n_command + 1)]
        return TRACKING + per_axis + command

    def columns(self, m: dict) -> dict[str, float]:
        tr, out = m.get("tracking", {}), {}
        out.update({k: tr[k] for k in TRACKING if k in tr})
        for a, v in tr.get("per_axis", {}).items():
            out[f"{a}_error_max"], out[f"{a}_error_rms"] = v["max"], v["rms"]
        for s in ("rms", "max_abs"):
            for i, x in enumerate(m.get("control", {}).get(f"tau_{s}", []), 1):
                out[f"tau_{s}[{i}]"] = x
        return out

    def figures(self, t: np.ndarray, signal: Callable[[str], np.ndarray | None], title: str, plots: str,
                folder: Any) -> list[tuple[str, tuple]]:
        jobs: list[tuple[str, tuple]] = []
        actual, reference, command = signal("actual"), signal("reference"), signal("command")
        if actual is not None and reference is not None:
            jobs.append(("errors_figure", (t, tracking_errors(actual, reference), ["position", "attitude"],
                                           f"{title}: tracking errors", folder / "errors.png")))
            if plots == "all":
                jobs.append(("path_figure", (t, actual, reference, f"{title}: path", folder / "path.png")))
        if command is not None and plots == "all":
            jobs.append(("control_figure", (t, command, f"{title}: command", folder / "control.png")))
        return jobs


analysis.register(Tracking())
