"""An execution: slaves, the connections between them, an integer clock, the algorithm
that steps it and the observers that record it.

Time runs on integer ticks, t_k = t_0 + k H (never by adding floats). A component with
step multiple n steps every n ticks with step n H. How the components are stepped in a
macro step is the algorithm's business (``algorithm.py``, bound once); what is recorded,
the observers' (``observer.py``): after macro step k, each component's ``row`` holds its
outputs at t_k, and every observer is told ``step_complete(k, t_k)``. The execution knows
nothing about vehicles.
"""
from __future__ import annotations

from typing import Any, Callable

import numpy as np

from .fmi import STOP
from .observer import as_slice as _as_slice


class Component:
    """A slave in an execution, with its value buffers.

    ``outputs`` holds the outputs the execution needs (connected or observed), read with
    one FMI call per type; ``inputs`` the connected inputs, written likewise; ``row`` the
    numeric outputs at the current communication point (what observers record): those before the
    step for a component whose outputs after ``doStep(t, H)`` belong to t + H, those after
    it for one whose outputs are its sample of t. The algorithm says which, once, through
    ``record_after_step``."""

    def __init__(self, name: str, slave: Any, step_multiple: int = 1, sampled: bool = False,
                 feedthrough: bool = False, stops: list | None = None, values: dict | None = None):
        self.name, self.slave, self.step_multiple = name, slave, step_multiple
        self.values = dict(values or {})  # parameters and start values, set before exitInitializationMode
        self.stops = stops if stops is not None else []  # (component, time): FMUs that asked to stop
        self.sampled = sampled          # its outputs after doStep(t, H) are its sample of t
        self.feedthrough = feedthrough  # some output it gives depends directly on an input
        self.output_names, self.input_names = [], []
        self.record_after_step = False
        self.table: tuple | None = None  # (rows per tick, input names): inputs from an input file
        self.incoming = []  # (source, output name, input name, factor, offset), as connected

    def need_output(self, var: str) -> int:
        if var not in self.output_names:
            self.output_names.append(var)
        return self.output_names.index(var)

    def need_input(self, var: str) -> int:
        if var not in self.input_names:
            self.input_names.append(var)
        return self.input_names.index(var)

    def add_link(self, source: Component, output_var: str, input_var: str, factor: float = 1.0,
                 offset: float = 0.0) -> None:
        """input_var = factor * source.output_var + offset, at every gather() (an Integer into
        a Real, a Float32 into a Float64, converted by value)."""
        source.need_output(output_var)
        self.need_input(input_var)
        self.incoming.append((source, output_var, input_var, factor, offset))

    def open_ports(self) -> None:
        self.outputs = self.slave.ports(self.output_names)
        self.inputs = self.slave.ports(self.input_names)
        for port in self.inputs.partial:  # an array input written whole keeps its other elements
            port.read()
        self.row = np.zeros(self.outputs.row_size)
        self.row_is_buffer = False

    def settle_row(self) -> None:
        """Once the algorithm has said when it is recorded: a component recorded after its
        step whose numeric outputs are one Real port records from that port's buffer, the
        row being the buffer (no copy in the step loop)."""
        numeric = self.outputs.numeric
        if (self.record_after_step and len(numeric) == 1 and numeric[0][0].dtype == np.float64
                and numeric[0][1] == slice(0, self.outputs.row_size)):
            self.row, self.row_is_buffer = numeric[0][0], True

    def to_row(self) -> None:
        """The numeric outputs as they are now into ``row``."""
        if not self.row_is_buffer:
            self.outputs.to_row(self.row)

    def take_inputs_from(self, names: list[str], rows: Any) -> None:
        """Inputs ``names`` from ``rows[k]`` at tick k (an input file, resampled by resolve())."""
        for n in names:
            self.need_input(n)
        self.table = (np.asarray(rows, float), list(names))

    def bind_links(self) -> None:
        """The connections into this component as copies between typed ports (once every
        component's ports are open)."""
        self.table_links = []
        if self.table is not None:
            by_port = {}
            for col, name in enumerate(self.table[1]):
                port, i = self.inputs.where[name]
                g = by_port.setdefault(id(port), (port.values, [], []))
                g[1].append(i), g[2].append(col)
            self.table_links = [(values, np.array(i), np.array(cols)) for values, i, cols in by_port.values()]
        grouped = {}
        for src, sv, dv, f, o in self.incoming:
            (sp, si), (dp, di) = src.outputs.where[sv], self.inputs.where[dv]
            g = grouped.setdefault((id(sp), id(dp)), (sp, dp, [], [], [], []))
            g[2].append(si), g[3].append(di), g[4].append(f), g[5].append(o)
        self.links = []  # per pair of typed ports, ready for gather()
        for sp, dp, si, di, f, o in grouped.values():
            f, o = np.array(f), np.array(o)
            identity = bool(np.all(f == 1.0) and np.all(o == 0.0))
            self.links.append((sp.values, _as_slice(si), dp.values, _as_slice(di), None if identity else (f, o)))

    def gather(self, k: int) -> None:
        """Inputs of tick k (pull), written to the FMU."""
        self.pull(k)
        self.inputs.write()

    def pull(self, k: int) -> None:
        """Inputs of tick k into the buffers: from the sources' current outputs, through the
        linear transformations, and from the input file."""
        for src, si, dst, di, transform in self.links:
            if transform is None:
                dst[di] = src[si]
            else:
                dst[di] = src[si] * transform[0] + transform[1]
        if self.table_links:
            row = self.table[0][k]  # type: ignore[index]  # table_links come from the table
            for values, i, cols in self.table_links:
                values[i] = row[cols]

    def advance(self, t: float, H: float) -> None:
        """doStep(t, n H), the outputs read, ``row`` kept for the communication point t."""
        if not self.record_after_step:
            self.outputs.to_row(self.row)
        if self.slave.do_step(t, self.step_multiple * H) is STOP:
            self.stops.append((self.name, self.slave.stop_time))
        self.outputs.read()
        if self.record_after_step and not self.row_is_buffer:
            self.outputs.to_row(self.row)

    def due(self, k: int) -> bool:
        return k % self.step_multiple == 0


class Execution:
    def __init__(self, start_time: float, step: float, n_steps: int, algorithm: Any):
        self.start_time, self.step, self.n_steps = start_time, step, n_steps
        self.algorithm = algorithm
        self.components = {}
        self.observers = []
        self.stops = []  # (component, time) of FMUs that asked to end the simulation

    def time(self, k: int) -> float:
        return self.start_time + k * self.step

    def add_component(self, name: str, slave: Any, step_multiple: int = 1, sampled: bool = False,
                      feedthrough: bool = False, values: dict | None = None) -> Component:
        c = Component(name, slave, step_multiple, sampled, feedthrough, self.stops, values)
        self.components[name] = c
        return c

    def connect(self, src: str, src_var: str, dst: str, dst_var: str, factor: float = 1.0,
                offset: float = 0.0) -> None:
        self.components[dst].add_link(self.components[src], src_var, dst_var, factor, offset)

    def add_observer(self, observer: Any) -> None:
        self.observers.append(observer)

    def initialize(self, values: dict | None = None) -> None:
        """Parameters and start values (each component's, or ``values`` {component: {...}})
        before exitInitializationMode; then the initial outputs propagated along the
        connections in the algorithm's order."""
        stop = self.time(self.n_steps)
        for c in self.components.values():
            given = c.values if values is None else values.get(c.name) or {}
            c.slave.instantiate()
            c.slave.configure(given)
            c.slave.enter_initialization(self.start_time, stop)
            if given:
                c.slave.set_values(given)
        for c in self.components.values():
            c.slave.exit_initialization()
            c.open_ports()
            c.outputs.read()
        for c in self.components.values():
            c.bind_links()
        self.algorithm.attach(self)
        for c in self.components.values():
            c.settle_row()
        for c in self.algorithm.order:
            c.gather(0)
            c.outputs.read()
        for o in self.observers:
            o.started(self)

    def buffers(self) -> dict[str, list[np.ndarray]]:
        """What the master holds of each component between macro steps, besides the FMU's own
        state: the values of its ports and its row (what the next macro step reads)."""
        return {c.name: [p.values for p in (*c.outputs.ports, *c.inputs.ports)] + [c.row]
                for c in self.components.values()}

    def run(self, progress: Callable[[int], None] | None = None, start: int = 0, end: int | None = None) -> int:
        """Step from tick ``start`` (0, or where a checkpoint put the execution) to ``end``
        (default n_steps), or to the end of the macro step in which an FMU asked to stop
        (``stops``); observers told of every communication point, the last one included.
        ``progress(k)`` after each macro step, if given. Returns the last tick."""
        step, observers, stops = self.algorithm.step, self.observers, self.stops
        lagging = [c for c in self.components.values() if c.step_multiple > 1]
        last = self.n_steps if end is None else end
        for k in range(start, last):
            step(k)
            for c in lagging:  # between its steps a component holds its outputs
                if not c.due(k):
                    c.to_row()
            t = self.time(k)
            for o in observers:
                o.step_complete(k, t)
            if progress:
                progress(k + 1)
            if stops:
                last = k + 1
                break
        self.algorithm.finish(last)
        for c in self.components.values():  # the last time: what each component holds there
            c.to_row()
        for o in observers:
            o.step_complete(last, self.time(last))
        return last

    def close(self) -> list[Exception]:
        """Every slave terminated and freed as its state allows; the errors of doing so."""
        errors = []
        for c in self.components.values():
            try:
                c.slave.close()
            except Exception as e:  # free every slave, then report
                errors.append(e)
        return errors
