"""Tracking metrics from recorded signals: the true pose against the reference.

e = eta_ref - eta per axis (x, y, z, phi, theta, psi), the heading error wrapped to
(-pi, pi]. Position error = |e[0:3]| (Euclidean), attitude error = |e[3:6]|; max and RMS
over every recorded row.
"""
import numpy as np

AXES = ["x", "y", "z", "phi", "theta", "psi"]


def tracking_errors(actual, reference):
    e = np.asarray(reference, float) - np.asarray(actual, float)
    e[:, 5] = (e[:, 5] + np.pi) % (2 * np.pi) - np.pi
    e[:, 5][e[:, 5] == -np.pi] = np.pi
    return e


def rms(x):
    return float(np.sqrt(np.mean(np.square(x)))) if len(x) else float("nan")


def summarize(e):
    pos, att = np.linalg.norm(e[:, :3], axis=1), np.linalg.norm(e[:, 3:], axis=1)
    return {
        "position_error_max_m": float(np.max(pos)),
        "position_error_rms_m": rms(pos),
        "attitude_error_max_rad": float(np.max(att)),
        "attitude_error_rms_rad": rms(att),
        "per_axis": {a: {"max": float(np.max(np.abs(e[:, i]))), "rms": rms(e[:, i])} for i, a in enumerate(AXES)},
    }


def compute(series, spec, wall_time, simulated_time):
    """metrics.json's content for a run; ``spec`` maps actual/reference/command to signals."""
    out = {}
    cols = {k: [f"{c}.{v}" for c, v in sigs] for k, sigs in spec.items()}
    if "actual" in cols and "reference" in cols and series.rows:
        actual = np.column_stack([series.column(n) for n in cols["actual"]])
        ref = np.column_stack([series.column(n) for n in cols["reference"]])
        out["tracking"] = summarize(tracking_errors(actual, ref))
    if "command" in cols and series.rows:
        tau = np.column_stack([series.column(n) for n in cols["command"]])
        out["control"] = {"tau_rms": [rms(c) for c in tau.T], "tau_max_abs": [float(np.max(np.abs(c))) for c in tau.T]}
    out["wall_time_s"] = wall_time
    out["real_time_factor"] = simulated_time / wall_time if wall_time > 0 else float("inf")
    return out

