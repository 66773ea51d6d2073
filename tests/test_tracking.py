"""The tracking analysis of every run (study/tracking.py's Tracking, registered with the
master): its metrics.json sections, its summary lines, its runs.csv columns and its figures,
on three rows whose errors are chosen so that every number is known by hand. In this
process, on a stand-in for the recorded series, so that a mutation run sees it."""
from math import pi, sqrt
from pathlib import Path

import numpy as np
import pytest

from orchestration import analysis
from study.tracking import Tracking

# e = reference - actual per row, axes x y z phi theta psi; the heading of row 2 is
# 2 pi - 0.5 apart, which is -0.5 wrapped
E = np.array([[3.0, 4.0, 0.0, 0.0, 0.0, 0.0],
              [0.0, 0.0, 0.0, 0.1, 0.2, 0.2],
              [1.0, 0.0, 0.0, 0.0, 0.0, -0.5]])
REFERENCE = np.array([[0.5, -1.0, 2.0, 0.0, 0.1, 0.3],
                      [1.0, -1.0, 2.5, 0.2, 0.1, 0.4],
                      [1.5, -1.0, 3.0, 0.0, 0.1, 2 * pi - 0.25]])
ACTUAL = REFERENCE - E
ACTUAL[2, 5] = 0.25  # 2 pi - 0.25 - 0.25 = 2 pi - 0.5
TAU = np.array([[1.0, 0.0], [-2.0, 0.0], [2.0, -3.0]])
ROLES = {"actual": [("plant", f"eta[{i}]") for i in range(1, 7)],
         "reference": [("reference", f"eta_ref[{i}]") for i in range(1, 7)],
         "command": [("controller", "tau[1]"), ("controller", "tau[2]")]}
# by hand: |e[0:3]| = 5, 0, 1; |e[3:6]| = 0, 0.3, 0.5
HAND = {"position_error_max_m": 5.0, "position_error_rms_m": sqrt(26 / 3),
        "attitude_error_max_rad": 0.5, "attitude_error_rms_rad": sqrt((0.09 + 0.25) / 3)}
PER_AXIS = {"x": (3.0, sqrt(10 / 3)), "y": (4.0, sqrt(16 / 3)), "z": (0.0, 0.0), "phi": (0.1, sqrt(0.01 / 3)),
            "theta": (0.2, sqrt(0.04 / 3)), "psi": (0.5, sqrt(0.29 / 3))}


class Recorded:
    """What Tracking reads of orchestration.observer.TimeSeries: ``rows`` and ``column``."""

    def __init__(self, columns: dict, rows: int | None = None):
        self.columns = columns
        self.rows = len(next(iter(columns.values()))) if rows is None else rows

    def column(self, name: str) -> np.ndarray:
        return self.columns[name][:self.rows]


def recorded(rows=None):
    columns = {}
    for role, values in (("actual", ACTUAL), ("reference", REFERENCE), ("command", TAU)):
        for j, (c, v) in enumerate(ROLES[role]):
            columns[f"{c}.{v}"] = values[:, j]
    return Recorded(columns, rows)


def test_the_metrics_are_the_errors_and_the_command_by_hand():
    m = Tracking().metrics(recorded(), ROLES)
    assert set(m) == {"tracking", "control"}
    tr = m["tracking"]
    for key, value in HAND.items():
        assert tr[key] == pytest.approx(value, rel=1e-12, abs=1e-15), key
    assert list(tr["per_axis"]) == ["x", "y", "z", "phi", "theta", "psi"]
    for axis, (largest, rms) in PER_AXIS.items():
        assert tr["per_axis"][axis]["max"] == pytest.approx(largest, rel=1e-12, abs=1e-15), axis
        assert tr["per_axis"][axis]["rms"] == pytest.approx(rms, rel=1e-12, abs=1e-15), axis
    assert m["control"]["tau_rms"] == pytest.approx([sqrt(3.0), sqrt(3.0)], rel=1e-12)
    assert m["control"]["tau_max_abs"] == [2.0, 3.0]


def test_each_section_needs_its_roles_and_rows():
    only_command = {"command": ROLES["command"]}
    assert set(Tracking().metrics(recorded(), only_command)) == {"control"}
    assert set(Tracking().metrics(recorded(), {"actual": ROLES["actual"]})) == set()
    assert set(Tracking().metrics(recorded(), {k: ROLES[k] for k in ("actual", "reference")})) == {"tracking"}
    assert Tracking().metrics(recorded(rows=0), ROLES) == {}  # a run that recorded nothing
    two = Tracking().metrics(recorded(rows=2), ROLES)["tracking"]  # the rows recorded, not the buffer
    assert two["position_error_max_m"] == 5.0 and two["attitude_error_max_rad"] == pytest.approx(0.3, rel=1e-12)


def test_the_summary_is_a_table_of_the_axes_and_a_line_of_the_norms():
    lines = Tracking().summary(Tracking().metrics(recorded(), ROLES))
    assert len(lines) == 1 + 6 + 1
    header = lines[0]
    assert header.split() == ["axis", "max", "rms"] and header.startswith("  axis")
    for line, (axis, (largest, rms)) in zip(lines[1:7], PER_AXIS.items()):
        name, shown_max, shown_rms, unit = line.split()
        assert name == axis and unit == ("m" if axis in ("x", "y", "z") else "rad")
        assert float(shown_max) == pytest.approx(largest, rel=5e-4) and float(shown_rms) == pytest.approx(rms, rel=5e-4)
        # numbers right-aligned under their headings, the unit after them
        assert line.index(shown_max) + len(shown_max) == header.index("max") + 3
        assert line.index(shown_rms, header.index("max") + 3) + len(shown_rms) == len(header)
        assert line[len(header):] == f"  {unit}"
    numbers = [float(x) for x in lines[7].replace(";", " ").replace(",", " ").split() if x[0].isdigit()]
    assert numbers == pytest.approx([5.0, sqrt(26 / 3), 0.5, sqrt(0.34 / 3)], rel=5e-4)
    assert lines[7].startswith("  position error max ") and " m, rms " in lines[7]
    assert "; attitude error max " in lines[7] and lines[7].endswith(" rad")
    assert Tracking().summary({"control": {}}) == []


def test_the_runs_csv_columns_are_named_before_any_run_and_filled_from_metrics():
    norms = ["position_error_max_m", "position_error_rms_m", "attitude_error_max_rad", "attitude_error_rms_rad"]
    axes = [f"{a}_error_{s}" for a in ("x", "y", "z", "phi", "theta", "psi") for s in ("max", "rms")]
    assert Tracking().column_names(ROLES) == norms + axes + ["tau_rms[1]", "tau_rms[2]", "tau_max_abs[1]",
                                                            "tau_max_abs[2]"]
    six = [f"tau_{s}[{i}]" for s in ("rms", "max_abs") for i in range(1, 7)]
    assert Tracking().column_names({}) == norms + axes + six  # no command named: the paper's six
    assert Tracking().column_names({"command": []}) == norms + axes + six
    row = Tracking().columns(Tracking().metrics(recorded(), ROLES))
    assert set(row) == set(Tracking().column_names(ROLES))
    for key, value in HAND.items():
        assert row[key] == pytest.approx(value, rel=1e-12)
    for axis, (largest, rms) in PER_AXIS.items():
        assert row[f"{axis}_error_max"] == pytest.approx(largest, rel=1e-12, abs=1e-15)
        assert row[f"{axis}_error_rms"] == pytest.approx(rms, rel=1e-12, abs=1e-15)
    assert row["tau_max_abs[2]"] == 3.0 and row["tau_rms[1]"] == pytest.approx(sqrt(3.0), rel=1e-12)
    assert Tracking().columns({}) == {}


@pytest.mark.parametrize("plots", ["summary", "all"])
def test_the_figures_asked_for_are_the_roles_there(plots):
    t, folder = np.array([0.0, 0.1, 0.2]), Path("run")
    signals = {"actual": ACTUAL, "reference": REFERENCE, "command": TAU}
    jobs = Tracking().figures(t, signals.get, "paper", plots, folder)
    names = [name for name, _ in jobs]
    assert names == (["errors_figure"] if plots == "summary" else ["errors_figure", "path_figure", "control_figure"])
    t0, e, panels, title, path = jobs[0][1]
    assert t0 is t and np.allclose(e, E, rtol=0, atol=1e-12) and panels == ["position", "attitude"]
    assert title == "paper: tracking errors" and path == folder / "errors.png"
    if plots == "all":
        assert jobs[1][1][1:] == (ACTUAL, REFERENCE, "paper: path", folder / "path.png")
        assert jobs[2][1][1:] == (TAU, "paper: command", folder / "control.png")
    without_pose = Tracking().figures(t, {"command": TAU}.get, "paper", plots, folder)
    assert [name for name, _ in without_pose] == ([] if plots == "summary" else ["control_figure"])
    without_command = Tracking().figures(t, {"actual": ACTUAL, "reference": REFERENCE}.get, "paper", plots, folder)
    assert [name for name, _ in without_command] == names[:2]
    for half in ({"actual": ACTUAL}, {"reference": REFERENCE}):  # errors need both
        assert Tracking().figures(t, half.get, "paper", plots, folder) == []


def test_it_is_registered_ranks_by_the_largest_position_error_and_heads_with_the_norms():
    assert any(isinstance(a, Tracking) for a in analysis.registered())
    assert Tracking.name == "tracking" and Tracking.rank_by == "position_error_max_m"
    assert Tracking.headline == ["position_error_max_m", "position_error_rms_m", "attitude_error_max_rad",
                                 "attitude_error_rms_rad"]
