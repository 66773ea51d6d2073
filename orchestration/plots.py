"""Figures of recorded pose signals, one function per kind of figure; every report of the
project draws its figures with these. matplotlib is imported only when a figure is drawn,
and without pyplot (no GUI machinery: the Agg canvas straight away).

    errors_figure(t, e, ["position", "attitude"], title, path)   # e = tracking errors, N x 6
    control_figure(t, tau, title, path)
    path_figure(t, actual, reference, title, path)

``Painter`` draws them in a helper process instead: started when a run starts, it imports
matplotlib on the other core while the run steps, and draws while the results are
written; a failure there costs no result.
"""
from __future__ import annotations

import os
import pickle
import signal
import subprocess
import sys
from typing import IO, TYPE_CHECKING, Any, cast

if TYPE_CHECKING:  # for the annotations only: the helper process imports what it draws with
    from pathlib import Path

    import numpy as np

DPI = 100
PANELS = {"position": ((0, 1, 2), ("x", "y", "z"), "position error (m)"),
          "attitude": ((3, 4, 5), ("phi", "theta", "psi"), "attitude error (rad)")}


def figure(figsize: tuple[float, float], rows: int = 1, cols: int = 1, **kw: Any) -> tuple:
    """(figure, axes array rows x cols) on an Agg canvas."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # here: matplotlib, in the drawing process only
    from matplotlib.figure import Figure
    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    return fig, fig.subplots(rows, cols, squeeze=False, **kw)


def save(fig: Any, path: Path) -> None:
    """The figure as a PNG at ``path``, written under a temporary name and renamed."""
    fig.tight_layout()
    tmp = path.with_name(f".{path.name}.partial")
    fig.savefig(tmp, format="png", dpi=DPI, metadata={"Software": None})
    os.replace(tmp, path)


def errors_figure(t: np.ndarray, e: np.ndarray, panels: list[str], title: str, path: Path) -> None:
    """The tracking errors against time, one panel per group ("position", "attitude")."""
    fig, axes = figure((6.4, 3.6 if len(panels) == 1 else 2.3 * len(panels)), len(panels), sharex=True)
    for ax, which in zip(axes[:, 0], panels):
        idx, labels, ylabel = PANELS[which]
        for i, lab in zip(idx, labels):
            ax.plot(t, e[:, i], lw=1.0, label=lab)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel("time (s)")
    axes[0, 0].set_title(title, fontsize=10)
    save(fig, path)


def control_figure(t: np.ndarray, tau: np.ndarray, title: str, path: Path) -> None:
    """Forces X, Y, Z and moments K, M, N against time."""
    fig, axes = figure((6.4, 4.6), 2, sharex=True)
    a1, a2 = axes[:, 0]
    for i, n in enumerate(["X", "Y", "Z"]):
        a1.plot(t, tau[:, i], label=n, lw=1)
    for i, n in enumerate(["K", "M", "N"]):
        a2.plot(t, tau[:, 3 + i], label=n, lw=1)
    a1.set_ylabel("force (N)"), a2.set_ylabel("moment (N m)"), a2.set_xlabel("time (s)")
    for a in (a1, a2):
        a.grid(True, alpha=0.3), a.legend(fontsize=8, loc="upper right")
    a1.set_title(title, fontsize=10)
    save(fig, path)


def path_figure(t: np.ndarray, actual: np.ndarray, reference: np.ndarray, title: str, path: Path) -> None:
    """The path in plan (north against east) and the depth against time, NED: two flat
    panels, a fraction of the cost of a 3-D projection."""
    fig, axes = figure((8.0, 3.6), 1, 2)
    plan, depth = axes[0]
    plan.plot(reference[:, 1], reference[:, 0], "k--", lw=1, label="reference")
    plan.plot(actual[:, 1], actual[:, 0], lw=1.2, label="vehicle")
    plan.set_xlabel("y, east (m)"), plan.set_ylabel("x, north (m)")
    plan.set_aspect("equal", adjustable="datalim")
    depth.plot(t, reference[:, 2], "k--", lw=1, label="reference")
    depth.plot(t, actual[:, 2], lw=1.2, label="vehicle")
    depth.set_xlabel("time (s)"), depth.set_ylabel("z, down (m)")
    depth.invert_yaxis()
    for a in (plan, depth):
        a.grid(True, alpha=0.3), a.legend(fontsize=8)
    plan.set_title(title, fontsize=10)
    save(fig, path)



class Painter:
    """A helper process that draws figures: ``draw([(function name, args), ...])``, then
    ``wait()``, which returns None or the helper's one-line error."""

    def __init__(self) -> None:
        self.proc = subprocess.Popen([sys.executable, "-m", "orchestration.plots"], stdin=subprocess.PIPE,
                                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        self.stdin, self.stderr = cast(IO[bytes], self.proc.stdin), cast(IO[bytes], self.proc.stderr)  # pipes

    def draw(self, jobs: list) -> None:
        try:
            pickle.dump(jobs, self.stdin)
            self.stdin.close()
        except OSError:  # the helper died; wait() says why
            pass

    def wait(self) -> str | None:
        err = self.stderr.read()
        self.stderr.close()
        lines = err.decode(errors="replace").strip().splitlines()
        return None if self.proc.wait() == 0 else (lines[-1] if lines else f"exit code {self.proc.returncode}")

    def cancel(self) -> None:
        self.proc.kill()
        self.proc.wait()
        for f in (self.stdin, self.stderr):
            f.close()


def _serve() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is for the run, which decides what to draw
    figure((1, 1))  # matplotlib imported before the jobs arrive
    for name, args in pickle.load(sys.stdin.buffer):
        globals()[name](*args)


if __name__ == "__main__":
    try:
        _serve()
    except Exception as e:
        sys.exit(f"{type(e).__name__}: {e}")
