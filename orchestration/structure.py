"""A system structure: what resolution (resolve.py) makes of a scenario and what every
consumer reads (the execution, the SSP and libcosim exports, the run folder, the
validation harness): one record per component, one per connection, the clock and the
algorithm. Like libcosim's ``system_structure``, it knows nothing about how it is run.

    structure.components["plant"].fmu, .values, .step_multiple, .sampled, .feedthrough, ...
    structure.connections[0].src, .src_var, .dst, .dst_var, .factor, .offset
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .fmi.types import interface_element


@dataclass
class Connection:
    """dst.dst_var = factor * src.src_var + offset, at every communication point."""
    src: str
    src_var: str
    dst: str
    dst_var: str
    factor: float = 1.0
    offset: float = 0.0


@dataclass
class ComponentSpec:
    """One component: its FMU and how it takes part. ``values``: parameters and start values
    by variable (array elements by element), typed; ``feedthrough``: {output element: [the
    inputs it depends on directly]}; ``shapes``: FMI 3.0 array sizes; ``input_table``: (input
    names, values at every tick) from an input file; ``runs_in``: master, sandbox or process
    (orchestration/remote); ``names``: the FMU's variables with vector shorthand (resolve.py);
    ``compiled``: for a source-code FMU, its copy with a binary compiled here; ``way``: how it
    runs here (fmi/binaries.py: binary, sources, or wine: then always in a process of its own)."""
    name: str
    fmu: Path
    model_description: Any = field(repr=False)
    interface: str = "co-simulation"
    solver: dict = field(default_factory=dict)
    step_multiple: int = 1
    sampled: bool = False
    feedthrough: dict = field(default_factory=dict)
    shapes: dict = field(default_factory=dict)
    values: dict = field(default_factory=dict)
    input_table: tuple | None = None
    runs_in: str = "master"
    names: Any = field(default=None, repr=False)
    compiled: Path | None = None
    way: str = "binary"

    @property
    def runnable(self) -> Path:
        """The file its slave loads."""
        return self.compiled or self.fmu

    @property
    def interface_element(self) -> Any:
        """The model description's <CoSimulation> or <ModelExchange> this component uses."""
        return interface_element(self.model_description, self.interface)


@dataclass
class SystemStructure:
    """A scenario checked against its FMUs: everything a run needs, scalar by scalar.
    ``record``: [(component, variable)] recorded; ``metrics``: {"actual": [(c, v)] * 6, ...}
    (the scenario's signal roles, for the observers that use them); ``data``: the merged
    scenario it was resolved from."""
    name: str
    file: str
    data: dict
    start_time: float
    step: float
    n_steps: int
    algorithm: str
    order: list | None
    components: dict[str, ComponentSpec]
    connections: list[Connection]
    record: list
    metrics: dict
    seed: int | None = None
    real_time: float | None = None  # pace the run to the wall clock at this factor (realtime.py)
    loops: list = field(default_factory=list)  # algebraic loops: each one's components, in the order (loops.py)
    loop_settings: dict = field(default_factory=dict)  # the scenario's loops: solver, tolerance, ...

    def time(self, k: int) -> float:
        return self.start_time + k * self.step

    @property
    def stop_time(self) -> float:
        return self.time(self.n_steps)
