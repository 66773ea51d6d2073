"""Running scenarios in libcosim (Open Simulation Platform) through libcosimpy, to compare
our master with a co-simulation master nobody in this project wrote.

    times, values = run_ssp(ssp_path, signals, n_steps)          # from an exported SSP
    times, values = run_local_slaves(resolved, signals)           # FMUs added one by one

``signals`` are (component, variable) pairs; ``values[k]`` holds them at ``times[k]``
(the communication points after each step). libcosim's time is in integer nanoseconds.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .errors import BadInput


def quiet() -> None:
    """libcosim logs every FMU load at debug level; keep its warnings and errors only."""
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level  # optional: libcosimpy (.[dev])
    log_output_level(CosimLogLevel.WARNING)


def _observe(ex: Any, signals: list, n_steps: int) -> tuple[np.ndarray | None, np.ndarray]:
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimObserver import CosimObserver
    obs = CosimObserver.create_time_series(buffer_size=n_steps + 2)
    ex.add_observer(obs)
    refs = []
    for comp, var in signals:
        idx = ex.slave_index_from_instance_name(comp)
        vr = {v.name.decode(): v.reference for v in ex.slave_variables(idx)}[var]
        obs.start_time_series(idx, vr, CosimVariableType.REAL)
        refs.append((idx, vr))
    if not ex.step(n_steps):
        raise RuntimeError("libcosim: a step failed")
    columns, times = [], None
    for idx, vr in refs:
        t, steps, v = obs.time_series_real_samples(idx, vr, from_step=1, sample_count=n_steps)
        columns.append(np.array(v))
        times = np.array(t) * 1e-9
    return times, np.column_stack(columns)


def run_ssp(path: Path | str, signals: list, n_steps: int) -> tuple[np.ndarray | None, np.ndarray]:
    from libcosimpy.CosimExecution import CosimExecution
    quiet()
    ex = CosimExecution.from_ssp_file(str(path))
    return _observe(ex, signals, n_steps)


def run_local_slaves(resolved: Any, signals: list) -> tuple[np.ndarray | None, np.ndarray]:
    """The resolved scenario built by hand in libcosim: local slaves, start values,
    connections (identity transformations only), its fixed-step algorithm."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimSlave import CosimLocalSlave
    quiet()
    ex = CosimExecution.from_step_size(round(resolved.step * 1e9))
    index, refs = {}, {}
    for name, spec in resolved.components.items():
        if spec.way == "wine":
            raise BadInput(f"component '{name}': {spec.fmu}: its win64 binary runs here only under wine, in "
                           f"this project's remote slave; libcosim loads binaries for this platform")
        index[name] = ex.add_local_slave(CosimLocalSlave(fmu_path=str(spec.runnable), instance_name=name))
        refs[name] = {v.name.decode(): v.reference for v in ex.slave_variables(index[name])}
    for name, spec in resolved.components.items():
        types = {v.name: v.type for v in spec.model_description.modelVariables}
        for var, value in spec.values.items():
            if types[var] in ("Real", "Float64"):
                ex.real_initial_value(index[name], refs[name][var], float(value))
            else:
                ex.integer_initial_value(index[name], refs[name][var], int(value))
    for c in resolved.connections:
        if c.factor != 1.0 or c.offset != 0.0:
            raise ValueError("run_local_slaves: linear transformations need libcosim functions; use run_ssp")
        ex.connect_real_variables(index[c.src], refs[c.src][c.src_var], index[c.dst], refs[c.dst][c.dst_var])
    return _observe(ex, signals, resolved.n_steps)
