"""Observers: what an execution records. ``TimeSeries`` keeps chosen signals, one row
per communication point, in a preallocated array; writers turn it into files."""
import numpy as np


class TimeSeries:
    """Signals ``component.variable`` (outputs, or connected inputs), rows at t_0 .. t_N.
    At each row the values are those the loop used at that time (see algorithm.py)."""

    def __init__(self, signals):
        self.signals = list(signals)  # [(component, variable)]
        self.names = [f"{c}.{v}" for c, v in self.signals]

    def attach(self, execution):
        self.execution = execution
        n = execution.n_steps + 1
        self.time = np.full(n, np.nan)
        self.data = np.full((n, len(self.signals)), np.nan)
        self.rows = 0
        self._plan = []  # (array getter, indices into it, columns)
        self._pending_plan = True

    def _make_plan(self):
        groups = {}
        for col, (cname, var) in enumerate(self.signals):
            c = self.execution.components[cname]
            if var in c.output_names:
                key, idx = (cname, "out"), c.output_names.index(var)
            else:
                key, idx = (cname, "in"), c.input_names.index(var)
            groups.setdefault(key, ([], []))
            groups[key][0].append(idx)
            groups[key][1].append(col)
        self._plan = []
        for (cname, kind), (idx, cols) in groups.items():
            c = self.execution.components[cname]
            source = (lambda c=c: c.seen) if kind == "out" else (lambda c=c: c.inputs.values)
            self._plan.append((source, np.array(idx), np.array(cols)))
        self._pending_plan = False

    def sample(self, k, t):
        if self._pending_plan:
            self._make_plan()
        row = self.data[k]
        for source, idx, cols in self._plan:
            row[cols] = source()[idx]
        self.time[k] = t
        self.rows = k + 1

    def column(self, name):
        return self.data[:self.rows, self.names.index(name)]

    def recorded(self):
        return self.time[:self.rows], self.data[:self.rows]


def write_csv(path, series):
    """The FMI cross-check layout: a header line of quoted names, "time" first, then
    one row per communication point; fmpy.util.read_csv reads it."""
    t, data = series.recorded()
    with open(path, "w", newline="") as f:
        f.write(",".join(['"time"'] + [f'"{n}"' for n in series.names]) + "\n")
        for ti, row in zip(t, data):
            f.write(",".join([repr(float(ti))] + [repr(float(v)) for v in row]) + "\n")


def write_mat(path, series):
    """MATLAB file: ``time`` and ``data`` arrays, ``names`` as a cell array of the signal
    names, and one variable per signal (``plant_eta_1`` for ``plant.eta[1]``)."""
    import re
    from scipy.io import savemat
    t, data = series.recorded()
    out = {"time": t, "data": data, "names": np.array(series.names, dtype=object)}
    for name, col in zip(series.names, data.T):
        key = re.sub(r"\W+", "_", name).strip("_")
        out[key] = col
    savemat(path, out, long_field_names=True, do_compression=True)
