"""Figures of a run: errors against time, control forces, the path in 3D."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .metrics import tracking_errors  # noqa: E402

POS_LABELS = ["x", "y", "z"]
ATT_LABELS = [r"$\phi$", r"$\theta$", r"$\psi$"]


def _errors_figure(t, e, labels, ylabel, title, path):
    fig, ax = plt.subplots(figsize=(7, 4))
    for i, label in enumerate(labels):
        ax.plot(t, e[:, i], label=label, lw=1.0)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110, metadata={"Software": None})
    plt.close(fig)


def run_figures(t, actual, reference, command, folder, title=""):
    """position_error.png, attitude_error.png, control.png, path3d.png in ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    if actual is not None and reference is not None:
        e = tracking_errors(actual, reference)
        _errors_figure(t, e[:, :3], POS_LABELS, "position error (m)", f"{title} position error",
                       folder / "position_error.png")
        _errors_figure(t, e[:, 3:], ATT_LABELS, "attitude error (rad)", f"{title} attitude error",
                       folder / "attitude_error.png")
        fig = plt.figure(figsize=(6, 5))
        ax = fig.add_subplot(projection="3d")
        ax.plot(reference[:, 0], reference[:, 1], reference[:, 2], "k--", lw=1, label="reference")
        ax.plot(actual[:, 0], actual[:, 1], actual[:, 2], lw=1.2, label="vehicle")
        ax.set_xlabel("x (m)"), ax.set_ylabel("y (m)"), ax.set_zlabel("z (m)")
        ax.invert_zaxis()  # NED: down is positive
        ax.legend()
        ax.set_title(f"{title} path")
        fig.tight_layout()
        fig.savefig(folder / "path3d.png", dpi=110, metadata={"Software": None})
        plt.close(fig)
        written += ["position_error.png", "attitude_error.png", "path3d.png"]
    if command is not None:
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
        for i, n in enumerate(["X", "Y", "Z"]):
            a1.plot(t, command[:, i], label=n, lw=1)
        for i, n in enumerate(["K", "M", "N"]):
            a2.plot(t, command[:, 3 + i], label=n, lw=1)
        a1.set_ylabel("force (N)"), a2.set_ylabel("moment (N m)"), a2.set_xlabel("time (s)")
        for a in (a1, a2):
            a.grid(True, alpha=0.3), a.legend(loc="upper right")
        a1.set_title(f"{title} control")
        fig.tight_layout()
        fig.savefig(folder / "control.png", dpi=110, metadata={"Software": None})
        plt.close(fig)
        written.append("control.png")
    return written


def columns(series, signals):
    if not signals:
        return None
    return np.column_stack([series.column(f"{c}.{v}") for c, v in signals])
