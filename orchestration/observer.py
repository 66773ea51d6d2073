"""Observers: what an execution records. An observer has two calls, after libcosim's:
``started(execution)`` once the components are initialized (their ports exist), and
``step_complete(k, t)`` when the values of communication point k (time t) are final: each
component's ``row`` and connected ``inputs``. ``TimeSeries`` keeps chosen signals, one row
per communication point, in a preallocated array; writers turn it into files."""
from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Iterable

import numpy as np


def as_slice(indices: Iterable[int]) -> slice | np.ndarray:
    """A run of consecutive indices as a slice (cheaper than fancy indexing in the step loop)."""
    indices = list(indices)
    if indices == list(range(indices[0], indices[0] + len(indices))):
        return slice(indices[0], indices[0] + len(indices))
    return np.array(indices)


class TimeSeries:
    """Signals ``component.variable`` (outputs, or connected inputs), rows at t_0 .. t_N.
    At each row the values are those the loop used at that time (see algorithm.py)."""

    def __init__(self, signals: Iterable[tuple[str, str]]):
        self.signals = list(signals)  # [(component, variable)]
        self.names = [f"{c}.{v}" for c, v in self.signals]

        self.rows = 0
        self.time = np.zeros(0)
        self.data = np.zeros((0, len(self.signals)))

    def started(self, execution: Any) -> None:
        n = execution.n_steps + 1
        self.time = np.full(n, np.nan)
        self.data = np.full((n, len(self.signals)), np.nan)
        groups = {}  # array -> (indices into it, columns): outputs from the row, inputs from their port
        for col, (cname, var) in enumerate(self.signals):
            c = execution.components[cname]
            if var in c.outputs.row_index:
                array, idx = c.row, c.outputs.row_index[var]
            else:
                port, idx = c.inputs.where[var]
                array = port.values
            g = groups.setdefault(id(array), (array, [], []))
            g[1].append(idx), g[2].append(col)
        self._plan = [(array, as_slice(idx), as_slice(cols)) for array, idx, cols in groups.values()]

    def step_complete(self, k: int, t: float) -> None:
        row = self.data[k]
        for array, idx, cols in self._plan:
            row[cols] = array[idx]
        self.time[k] = t
        self.rows = k + 1

    def column(self, name: str) -> np.ndarray:
        return self.data[:self.rows, self.names.index(name)]

    def recorded(self) -> tuple[np.ndarray, np.ndarray]:
        return self.time[:self.rows], self.data[:self.rows]


def write_csv(path: Path | str, series: TimeSeries) -> None:
    """The FMI cross-check layout: a header line of quoted names, "time" first, then
    one row per communication point, every value as Python's shortest exact repr."""
    t, data = series.recorded()
    with open(path, "w", newline="") as f:
        f.write(",".join(['"time"'] + [f'"{n}"' for n in series.names]) + "\n")
        f.writelines(",".join(map(repr, [ti] + row)) + "\n" for ti, row in zip(t.tolist(), data.tolist()))


def write_mat(path: Path | str, series: TimeSeries) -> None:
    """MATLAB file: ``time`` and ``data`` arrays, ``names`` as a cell array of the signal
    names, and one variable per signal (``plant_eta_1`` for ``plant.eta[1]``)."""

    from scipy.io import savemat  # here: scipy's start-up, for --mat only
    t, data = series.recorded()
    out = {"time": t, "data": data, "names": np.array(series.names, dtype=object)}
    for name, col in zip(series.names, data.T):
        key = re.sub(r"\W+", "_", name).strip("_")
        out[key] = col
    savemat(path, out, long_field_names=True, do_compression=True)
