"""Resolution: a scenario (scenario.py) checked against its FMUs' model descriptions (read,
never run) and made into a system structure (structure.py). A pure function of the files;
every problem a ``ScenarioError`` of one line naming the file, the line, the key and what
was expected.

    structure = resolve(load(path, overrides))
"""
from __future__ import annotations

import csv
import io
import math
import re
import warnings
import zipfile
from pathlib import Path
from typing import Any, Callable
from xml.etree import ElementTree as ET

import numpy as np

from . import archive, fmi
from .errors import BadInput, ScenarioError
from .fmi import arrays, binaries
from .fmi.types import INTEGER_RANGE, TEXT, connectable, direct_inputs, interface_element, is_real, typed
from .loops import DEFAULTS as LOOP_DEFAULTS
from .loops import order_with_loops, tears
from .remote import wine
from .structure import ComponentSpec, Connection, SystemStructure
from .text import printable
from .yamlio import close, missing, read_text

INDEXED = re.compile(r"^(.*)\[(\d+)\]$")
COMPONENT_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
Where = Callable[..., str]


class Element:
    """One element of an FMI 3.0 array variable, seen as a scalar variable of its own name."""

    def __init__(self, variable: Any, name: str, index: int, size: int):
        self.variable, self.name, self.index, self.size = variable, name, index, size

    def __getattr__(self, attribute: str) -> Any:
        return getattr(self.variable, attribute)


class _Names:
    """Variables of one component's FMU, with vector shorthand: structured names
    ``eta[1]``.. (FMI 2.0) and the elements of FMI 3.0 arrays (fmi/arrays.py)."""

    def __init__(self, cname: str, md: Any, shape_of: dict | None = None):
        self.cname = cname
        self.shape_of = shape_of or {}
        self.vars: dict[str, Any] = {}
        self.arrays: dict[str, list[str]] = {}
        for name, (v, i, size) in arrays.elements(md, self.shape_of).items():
            self.vars[name] = v if v.name == name else Element(v, name, i, size)
        for v in md.modelVariables:
            if v.name in self.shape_of:
                self.arrays[v.name] = arrays.element_names(v.name, self.shape_of[v.name])
        self.vectors: dict[str, list[int]] = {}
        for v in md.modelVariables:
            m = INDEXED.match(v.name)
            if m:
                self.vectors.setdefault(m.group(1), []).append(int(m.group(2)))

    def expand(self, var: str) -> list[str] | None:
        """['x'] for a scalar, ['eta[1]', .., 'eta[6]'] for a vector or an array, or None."""
        if var in self.arrays:
            return self.arrays[var]
        if var in self.vars:
            return [var]
        if var in self.vectors:
            return [f"{var}[{i}]" for i in sorted(self.vectors[var])]
        return None

    def base(self, name: str) -> str:
        """The FMU variable a name belongs to (an array for its elements)."""
        v = self.vars.get(name)
        return v.variable.name if isinstance(v, Element) else name

    def suggest(self, var: str) -> str:
        return close(var, list(self.vars) + list(self.vectors) + list(self.arrays), n=3)


def _signal(spec: Any, names: dict, where: str, what: str) -> tuple[str, list[str]]:
    if not isinstance(spec, str) or "." not in spec:
        raise ScenarioError(f"{where}: {what} {spec!r}: expected 'component.variable'")
    cname, var = spec.strip().split(".", 1)
    if cname not in names:
        raise ScenarioError(f"{where}: {what} {spec!r}: no component '{cname}'{close(cname, names)}")
    expanded = names[cname].expand(var)
    if expanded is None:
        raise ScenarioError(f"{where}: {what} {spec!r}: component '{cname}' has no variable '{var}'"
                            f"{names[cname].suggest(var)}")
    return cname, expanded


def resolve(scenario: Any) -> SystemStructure:
    """The scenario checked against its FMUs: its system structure."""
    data, where = scenario.data, scenario.where
    start, step, n = _clock(data, where)
    comps = {c: _component(c, entry, n, where) for c, entry in data["components"].items()}
    _check_once_per_process(comps.values(), where)
    names = {c: spec.names for c, spec in comps.items()}
    for spec in comps.values():
        spec.values = _values(spec, data, where)
    _sample_periods(data["components"], comps, step, where)
    connections, driven = _connections(data, names, where)
    for spec in comps.values():
        spec.input_table = _input_table(spec, data["components"][spec.name], driven, start, step, n, where)
    _changes(data, comps, driven, start, step, n, where)
    metrics = _metrics(data, names, where)
    record = _record(data, comps, metrics, driven, where)
    _check_size(data, n, len(record), where)
    algorithm = data.get("algorithm", "gauss-seidel")
    settings = _loop_settings(data, where)
    order, loops = _order(data, algorithm, connections, comps, settings, where)
    return SystemStructure(name=str(data["name"]), file=str(scenario.file), data=data, start_time=start, step=step,
                           n_steps=n, algorithm=algorithm, order=order, components=comps, connections=connections,
                           record=record, metrics=metrics, seed=data.get("seed"), real_time=_real_time(data, where),
                           loops=loops, loop_settings=settings)


def _loop_settings(data: dict, where: Where) -> dict:
    """The scenario's ``loops:`` over the defaults (loops.py), each checked."""
    given = data.get("loops") or {}
    settings = {**LOOP_DEFAULTS, **given}
    def number(v: Any) -> bool:
        return isinstance(v, (int, float)) and not isinstance(v, bool)
    checks = {"tolerance": (lambda v: number(v) and 0 < v < math.inf, "a number > 0"),
              "max_iterations": (lambda v: number(v) and isinstance(v, int) and v >= 1, "an integer >= 1"),
              "relaxation": (lambda v: number(v) and 0 < v < 2, "a number between 0 and 2")}
    for key, (ok, expected) in checks.items():
        if key in given and not ok(given[key]):
            raise ScenarioError(f"{where('loops', key)}: loops.{key} = {given[key]!r}: expected {expected}")
    return settings


def _real_time(data: dict, where: Where) -> float | None:
    factor = data.get("real_time")
    if factor is None:
        return None
    if not (math.isfinite(factor) and factor > 0):
        raise ScenarioError(f"{where('real_time')}: real_time = {factor}: expected a factor > 0 (1.0: the simulation "
                            f"runs as fast as the wall clock)")
    return float(factor)


def _component(cname: str, comp: dict, n: int, where: Where) -> ComponentSpec:
    """One component's FMU read and checked, and what its entry says of it."""
    if not COMPONENT_NAME.match(str(cname)):
        raise ScenarioError(f"{where('components', cname)}: components.{printable(cname)}: a component name is "
                            f"ASCII letters, digits and '_', not starting with a digit (it names the FMU "
                            f"instance, its connections and its files)")
    w = where("components", cname, "fmu")
    path = Path(str(comp["fmu"]))
    if missing(path):
        raise ScenarioError(f"{w}: components.{cname}.fmu: no FMU file {path}")
    try:
        archive.check(path, "FMU")
    except BadInput as e:
        raise ScenarioError(f"{w}: components.{cname}.fmu: {e}")
    try:
        md = fmi.model_description(path)
    except Exception as e:
        raise ScenarioError(f"{w}: components.{cname}.fmu: {path} is not a readable FMU: {e}")
    interface = _interface(cname, comp, path, md, where)
    try:  # how it runs here, decided before any run: its binary, compiled from its sources, under wine, or not
        runnable = binaries.runnable(path, md, interface)
        way = binaries.how_it_runs(path, md, interface).way
        if way == "wine":
            wine.prepare()
    except BadInput as e:
        raise ScenarioError(f"{w}: components.{cname}.fmu: {e}")
    try:
        shape_of = arrays.shapes(md, comp.get("parameters") or {})
    except (TypeError, ValueError) as e:
        raise ScenarioError(f"{where('components', cname, 'parameters')}: components.{cname}: an array size "
                            f"from a structural parameter is not a whole number: {e}")
    names = _Names(cname, md, shape_of)
    sm = comp.get("step_multiple", 1)
    w = where("components", cname, "step_multiple")
    if isinstance(sm, bool) or not isinstance(sm, int) or sm < 1:
        raise ScenarioError(f"{w}: components.{cname}.step_multiple = {sm!r}: expected a whole number >= 1")
    if n % sm:
        raise ScenarioError(f"{w}: components.{cname}.step_multiple = {sm}: the run's {n} steps are not a "
                            f"whole number of steps of this component")
    feedthrough = {e: deps for out, deps in direct_inputs(md).items() for e in names.expand(out) or []}
    return ComponentSpec(cname, path, md, interface, _solver(cname, comp, interface, where), sm,
                         bool(comp.get("sampled", declares_sampled(path))), feedthrough, shape_of,
                         runs_in=comp.get("runs_in", "master"), names=names,
                         compiled=runnable if runnable != path else None, way=way)


SAMPLED_TOOL = "org.tdc-cosim"  # the vendor annotation by which this project's FMUs say they are sampled


def declares_sampled(path: Path) -> bool:
    """Whether the FMU's model description says, in a <VendorAnnotations><Tool name=
    "org.tdc-cosim"><Sampled/> element (FMI 3.0: <Annotations><Annotation type=...>), that
    its outputs after doStep(t, H) are its sample of t (docs/interfaces.md). FMI has no
    attribute for it; other FMUs follow FMI."""
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    return (root.find(f"VendorAnnotations/Tool[@name='{SAMPLED_TOOL}']/Sampled") is not None
            or root.find(f"Annotations/Annotation[@type='{SAMPLED_TOOL}']/Sampled") is not None)


LIMITS = {"max_steps": 10_000_000, "max_recorded_values": 200_000_000}  # raised by a scenario's 'limits:'


def _check_size(data: dict, n: int, columns: int, where: Where) -> None:
    """Refuse a run whose size is absurd before it starts (docs/scenarios.md, limits)."""
    limits = {**LIMITS, **(data.get("limits") or {})}
    if n > limits["max_steps"]:
        raise ScenarioError(f"{where('step')}: {n} macro steps, more than limits.max_steps = {limits['max_steps']}; "
                            f"raise it in the scenario ('limits: {{max_steps: ...}}') if that is meant")
    values = (n + 1) * (columns + 1)
    if values > limits["max_recorded_values"]:
        raise ScenarioError(f"{where('record')}: {n + 1} rows x {columns + 1} columns = {values} recorded values "
                            f"({8 * values / 2 ** 30:.1f} GiB), more than limits.max_recorded_values = "
                            f"{limits['max_recorded_values']}; record fewer signals, or raise the limit")


def _clock(data: dict, where: Where) -> tuple[float, float, int]:
    """(start time, macro step, number of steps)."""
    for key in ("step", "start_time", "stop_time"):
        if key in data and not math.isfinite(data[key]):
            raise ScenarioError(f"{where(key)}: {key} = {data[key]}: expected a finite number of seconds")
    step = float(data["step"])
    if not step > 0:
        raise ScenarioError(f"{where('step')}: step = {step}: the macro step must be positive")
    start = float(data.get("start_time", 0.0))
    stop = float(data["stop_time"])
    n = round((stop - start) / step)
    if n < 1 or abs(n * step - (stop - start)) > 1e-9 * step:
        raise ScenarioError(f"{where('stop_time')}: stop_time = {stop}: expected start_time + a whole "
                            f"number (>= 1) of steps of {step} s")
    return start, step, n


def _interface(cname: str, comp: dict, path: Path, md: Any, where: Where) -> str:
    """The interface the entry asks for (one of the schema's), else
    co-simulation where the FMU has it."""
    interface = comp.get("interface") or ("co-simulation" if md.coSimulation is not None else "model-exchange")
    if interface_element(md, interface) is None:
        raise ScenarioError(f"{where('components', cname, 'fmu')}: components.{cname}.fmu: {path} has no "
                            f"{interface} interface")
    return interface


def _solver(cname: str, comp: dict, interface: str, where: Where) -> dict:
    """A model-exchange component's integrator settings: tolerance and max_step."""
    given = comp.get("solver") or {}
    w = where("components", cname, "solver")
    if given and interface != "model-exchange":
        raise ScenarioError(f"{w}: components.{cname}.solver: only a model-exchange component has a solver")
    for key, value in given.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
            raise ScenarioError(f"{w}: components.{cname}.solver.{key} = {value!r}: expected a positive number")
    return {k: float(v) for k, v in given.items()}


def _values(spec: ComponentSpec, data: dict, where: Where) -> dict:
    """{variable: typed value} of one component, vector shorthand expanded; the scenario's
    seed given to its 'seed' parameter if not set."""
    cname, names, vals = spec.name, spec.names, {}
    for var, value in (data["components"][cname].get("parameters") or {}).items():
        key = f"components.{cname}.parameters.{var}"
        w = where("components", cname, "parameters", var)
        expanded = names.expand(var)
        if expanded is None:
            raise ScenarioError(f"{w}: {key}: '{cname}' has no variable '{var}'{names.suggest(var)}")
        if isinstance(value, list) and value and all(isinstance(row, list) for row in value):
            shape = names.shape_of.get(var)  # a 2-D array, row by row
            if not shape or len(shape) != 2 or len(value) != shape[0] or any(len(r) != shape[1] for r in value):
                raise ScenarioError(f"{w}: {key}: a nested list needs a 2-D array variable of that shape"
                                    f" ({var} is {shape or 'not an array'})")
            value = [x for row in value for x in row]
        if isinstance(value, list):
            if len(expanded) == 1 and expanded[0] == var:
                raise ScenarioError(f"{w}: {key}: '{var}' is a scalar; give one value, not a list")
            if len(value) != len(expanded):
                raise ScenarioError(f"{w}: {key}: {len(value)} values for {var}[1..{len(expanded)}]: "
                                    f"vector shorthand needs one value per element")
        elif len(expanded) > 1:
            raise ScenarioError(f"{w}: {key}: '{var}' is a vector {var}[1..{len(expanded)}]; give a list")
        for v_name, v_value in zip(expanded, value if isinstance(value, list) else [value]):
            mv = names.vars[v_name]
            if mv.causality not in ("parameter", "structuralParameter", "input"):
                raise ScenarioError(f"{w}: {key}: '{v_name}' is {mv.causality} ({mv.variability}); only "
                                    f"parameters and inputs take values")
            vals[v_name] = typed(v_value, mv, w, key)
    seed = data.get("seed")
    if seed is not None and "seed" in names.vars and "seed" not in vals:
        vals["seed"] = seed
    return vals


SAMPLE_PERIOD_PARAMETER = "sample_period"  # what this project's sampled FMUs call it


def _sample_periods(entries: dict, comps: dict[str, ComponentSpec], step: float, where: Where) -> None:
    """lambda once: a sampled component's period is the macro step times its step multiple.
    The master sets the component's period parameter (``sample_period_parameter``, default
    'sample_period' where the FMU has one; ``false`` for none) to it; a value the scenario
    gives must agree."""
    for cname, comp in entries.items():
        spec = comps[cname]
        explicit = "sample_period_parameter" in comp
        param = comp.get("sample_period_parameter", SAMPLE_PERIOD_PARAMETER)
        if param is False:
            continue
        w = where("components", cname, "sample_period_parameter")
        mv = spec.names.vars.get(param) if isinstance(param, str) else None
        if mv is None or mv.causality != "parameter" or not is_real(mv):
            if explicit:
                raise ScenarioError(f"{w}: components.{cname}.sample_period_parameter = {param!r}: expected a Real "
                                    f"parameter of the FMU{spec.names.suggest(str(param))}, or false")
            continue
        period = step * spec.step_multiple
        given = spec.values.get(param)
        if given is not None and abs(given - period) > 1e-9 * period:
            raise ScenarioError(f"{where('components', cname, 'parameters', param)}: components.{cname}.parameters."
                                f"{param} = {given:g} s, but the component steps every {period:g} s (step "
                                f"{step:g} s x step_multiple {spec.step_multiple}); state the period once, as 'step' "
                                f"(and step_multiple), and leave {param} out")
        spec.values[param] = period if given is None else given


def _connections(data: dict, names: dict, where: Where) -> tuple[list[Connection], dict]:
    connections, driven = [], {}
    for i, spec in enumerate(data.get("connections") or []):
        w = where("connections", i)
        if isinstance(spec, str):
            if spec.count("->") != 1:
                raise ScenarioError(f"{w}: connection {spec!r}: expected one 'component.output -> component.input'")
            a, b = [s.strip() for s in spec.split("->")]
            factor, offset = 1.0, 0.0
        else:
            a, b, factor, offset = spec["from"], spec["to"], spec.get("factor", 1.0), spec.get("offset", 0.0)
        sc, s_vars = _signal(a, names, w, "connection from")
        dc, d_vars = _signal(b, names, w, "connection to")
        if len(s_vars) != len(d_vars):
            raise ScenarioError(f"{w}: connection {a} -> {b}: {len(s_vars)} outputs to {len(d_vars)} inputs; "
                                f"vector shorthand needs equal lengths")
        factors = _per_element(factor, len(s_vars), w, f"connections[{i}].factor")
        offsets = _per_element(offset, len(s_vars), w, f"connections[{i}].offset")
        for sv, dv, f, o in zip(s_vars, d_vars, factors, offsets):
            smv, dmv = names[sc].vars[sv], names[dc].vars[dv]
            if smv.causality != "output":
                raise ScenarioError(f"{w}: connection {a} -> {b}: {sc}.{sv} is {smv.causality}, not an output"
                                    + (" (an input connected to an input)" if smv.causality == "input" else ""))
            if dmv.causality != "input":
                raise ScenarioError(f"{w}: connection {a} -> {b}: {dc}.{dv} is {dmv.causality}, not an input")
            problem = connectable(smv, dmv, f, o)
            if problem:
                raise ScenarioError(f"{w}: connection {a} -> {b}: {sc}.{sv} ({smv.type}) -> {dc}.{dv} ({dmv.type}): "
                                    f"{problem}")
            if (dc, dv) in driven:
                raise ScenarioError(f"{w}: connection {a} -> {b}: input {dc}.{dv} is already driven by "
                                    f"{driven[(dc, dv)]}")
            driven[(dc, dv)] = f"{sc}.{sv}"
            connections.append(Connection(sc, sv, dc, dv, f, o))
    return connections, driven


def _input_table(spec: ComponentSpec, comp: dict, driven: dict, start: float, step: float, n: int,
                 where: Where) -> tuple | None:
    """Each component's ``input_file`` (the FMI cross-check layout: a header of names, time
    first, then one row per time) resampled at every tick t_k: continuous Real inputs
    interpolated linearly, the others held from the last row at or before t_k (at a time
    given twice, the later row); before the first row and after the last, held. Its
    values at t_0 are also the inputs' start values."""
    cname, names = spec.name, spec.names
    if "input_file" not in comp:
        return None
    key, w = f"components.{cname}.input_file", where("components", cname, "input_file")
    path = Path(comp["input_file"])
    try:
        text = read_text(path, "table of inputs")  # a regular file of a bounded size: never a FIFO or a device
    except ScenarioError as e:
        raise ScenarioError(f"{w}: {key}: {e}")
    header = next(csv.reader(io.StringIO(text)), [])
    try:
        with warnings.catch_warnings():  # a header alone: no rows, refused below, not warned of
            warnings.simplefilter("ignore", UserWarning)
            rows = np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1, ndmin=2)
    except ValueError as e:
        raise ScenarioError(f"{w}: {key}: {path}: expected numbers under the header: {e}")
    header = [h.strip() for h in header]
    if not header or header[0] != "time" or rows.shape[1] != len(header) or not len(rows):
        raise ScenarioError(f"{w}: {key}: {path}: expected a header 'time' then input names, and rows of "
                            f"as many numbers")
    bad = np.argwhere(~np.isfinite(rows))
    if len(bad):  # a NaN would reach the FMU as an input, and its failure be blamed on it
        i, j = bad[0]
        raise ScenarioError(f"{w}: {key}: {path}: row {i + 2}, column '{header[j]}': {rows[i, j]}: expected a "
                            f"finite number")
    t = rows[:, 0]
    if np.any(np.diff(t) < 0):
        i = int(np.nonzero(np.diff(t) < 0)[0][0])
        raise ScenarioError(f"{w}: {key}: {path}: the time decreases at row {i + 3} ({t[i + 1]} after {t[i]})")
    for name in header[1:]:
        mv = names.vars.get(name)
        if mv is None or mv.causality != "input":
            raise ScenarioError(f"{w}: {key}: {path}: column '{name}' names no input of '{cname}'"
                                f"{names.suggest(name)}")
        if mv.type in TEXT:
            raise ScenarioError(f"{w}: {key}: {path}: column '{name}': {mv.type} inputs do not come from files")
        if (cname, name) in driven:
            raise ScenarioError(f"{w}: {key}: {path}: column '{name}': the input is driven by {driven[(cname, name)]}")
        if not is_real(mv):
            for i, x in enumerate(rows[:, header.index(name)].tolist()):
                if (why := _not_tabled(x, mv)) is not None:
                    raise ScenarioError(f"{w}: {key}: {path}: row {i + 2}, column '{name}': {x!r}: {why}")
    ticks = start + np.arange(n + 1) * step
    last = np.maximum(np.searchsorted(t, ticks, side="right") - 1, 0)  # the row at or before t_k (or the first)
    columns = []
    for j, name in enumerate(header[1:], 1):
        held = rows[last, j]
        mv = names.vars[name]
        if is_real(mv) and mv.variability == "continuous":
            after = np.minimum(last + 1, len(t) - 1)
            span = t[after] - t[last]
            frac = np.where((span > 0) & (ticks > t[last]), (ticks - t[last]) / np.where(span > 0, span, 1.0), 0.0)
            held = held + frac * (rows[after, j] - held)
        columns.append(held)
        spec.values[name] = typed(_number(held[0], mv), mv, w, key)
    return header[1:], np.column_stack(columns)


def _changes(data: dict, comps: dict[str, ComponentSpec], driven: dict, start: float, step: float, n: int,
             where: Where) -> None:
    """The scenario's ``changes``: inputs that take new values from a time on (held until the
    next change of the same input), as columns of their component's input table: before the
    first change an input keeps its start value."""
    columns: dict[str, dict[str, list]] = {}  # component -> input -> [(first tick, value)]
    for i, change in enumerate(data.get("changes") or []):
        w, at = where("changes", i), change["at"]
        finite = isinstance(at, (int, float)) and math.isfinite(at)
        k = math.ceil((at - start) / step - 1e-9) if finite else -1  # the first tick at or after it
        if not 0 <= k <= n:
            raise ScenarioError(f"{w}: changes[{i}].at = {at!r}: expected a time from {start:g} s to "
                                f"{start + n * step:g} s")
        for key, value in change["set"].items():
            cname, vs = _signal(key, {c: s.names for c, s in comps.items()}, w, f"changes[{i}].set")
            values = value if isinstance(value, list) else [value]
            if len(values) != len(vs):
                raise ScenarioError(f"{w}: changes[{i}].set.{key}: {len(values)} values for {len(vs)} elements")
            for v, x in zip(vs, values):
                mv = comps[cname].names.vars[v]
                what = f"changes[{i}].set.{key}"
                if mv.causality != "input" or mv.type in TEXT:
                    raise ScenarioError(f"{w}: {what}: {cname}.{v} is a {mv.causality} ({mv.type}); a change sets "
                                        f"numeric inputs only")
                if (cname, v) in driven:
                    raise ScenarioError(f"{w}: {what}: {cname}.{v} is driven by {driven[(cname, v)]}")
                table = comps[cname].input_table
                if table is not None and v in table[0]:
                    raise ScenarioError(f"{w}: {what}: {cname}.{v} comes from the input file")
                x = typed(x, mv, w, what)
                if not is_real(mv) and (why := _not_tabled(x, mv)) is not None:
                    raise ScenarioError(f"{w}: {what}: {cname}.{v} = {x!r}: {why}")
                columns.setdefault(cname, {}).setdefault(v, []).append((k, x))
    for cname, inputs in columns.items():
        spec = comps[cname]
        rows = np.empty((n + 1, len(inputs)))
        for j, (v, steps) in enumerate(inputs.items()):
            mv = spec.names.vars[v]
            rows[:, j] = before = float(spec.values.get(v, _start(mv)))
            for k, x in sorted(steps, key=lambda s: s[0]):  # a later change of the same input wins
                rows[k:, j] = float(x)
            if rows[0, j] != before:  # a change at the start: its value is the start value
                spec.values[v] = _number(rows[0, j], mv)
        names = list(inputs)
        if spec.input_table is not None:
            names, rows = spec.input_table[0] + names, np.column_stack([spec.input_table[1], rows])
        spec.input_table = (names, rows)


EXACT = 2 ** 53  # the integers a float64 holds exactly, every one up to it


def _not_tabled(x: float | int, mv: Any) -> str | None:
    """Why ``x`` cannot be the value of the integer or Boolean input ``mv`` in an input
    table, whose values are float64 (cast to the input's type at each tick); None if it can."""
    if mv.type == "Boolean":
        return None if x in (0, 1) else "expected 0 or 1 (a Boolean input)"
    lo, hi = INTEGER_RANGE[mv.type]  # every integer type has its range there
    lo, hi = max(lo, -EXACT), min(hi, EXACT)
    if x != int(x) or not lo <= x <= hi:
        return (f"expected a whole number from {lo} to {hi} (the input is {mv.type}, and an input table holds "
                f"float64 values, exact up to 2^53)")
    return None


def _start(mv: Any) -> float:
    """An input's start value as a number (fmpy gives FMI 2.0's as text, "false" and "true"
    for Booleans; an FMI 3.0 array element's is its place in the array's start values)."""
    if isinstance(mv, Element):
        return float(arrays.start_values(mv.variable, mv.size)[mv.index])
    s = mv.start
    if isinstance(s, str):
        text = s.strip().lower()
        return 1.0 if text == "true" else 0.0 if text in ("false", "") else float(text)
    return 0.0 if s is None else float(s)


def _number(x: float, mv: Any) -> float | int | bool:
    """A table value as the variable's kind of number."""
    if mv.type == "Boolean":
        return bool(x)
    return float(x) if is_real(mv) else int(round(x))


def _order(data: dict, algorithm: str, connections: list[Connection], comps: dict[str, ComponentSpec],
           settings: dict, where: Where) -> tuple[list | None, list]:
    """(order, loops): the order given, or under Gauss-Seidel the one the connections imply:
    each component after the sampled components it reads and the feedthrough outputs it reads
    (algorithm.py), the members of each algebraic loop together (loops.py)."""
    order = data.get("order")
    if order is None and algorithm == "gauss-seidel":
        by_label = {f"{c.src}.{c.src_var} -> {c.dst}.{c.dst_var}": c for c in connections
                    if comps[c.src].sampled or c.src_var in comps[c.src].feedthrough}
        constraints = [(c.src, c.dst, label) for label, c in by_label.items()]
        order, loops = order_with_loops(list(comps), constraints)
        for members in loops:
            _check_loop(members, constraints, by_label, comps, settings, where)
        return order, loops
    if order is not None:
        unknown = [c for c in order if c not in comps]
        if unknown:
            raise ScenarioError(f"{where('order')}: order: no component '{unknown[0]}'{close(unknown[0], comps)}")
        if sorted(order) != sorted(comps):
            missing = [c for c in comps if c not in order]
            raise ScenarioError(f"{where('order')}: order must list every component once; missing {missing}")
    return order, []


def _check_loop(members: list[str], constraints: list, by_label: dict, comps: dict[str, ComponentSpec],
                settings: dict, where: Where) -> None:
    """An algebraic loop the master can solve, and is asked to; else one line saying why and
    what else runs it."""
    inside = [label for s, d, label in constraints if s in members and d in members]
    what = (f"the connections {', '.join(inside)} form a loop: each of {', '.join(members)} takes the others' "
            f"outputs of the same communication point (an algebraic loop)")
    others = ("algorithm: jacobi (every component steps with the outputs of the last communication point: a "
              "delay of one step on each connection), or an order: of your own (a delay of one step on the "
              "connections against it)")
    w = where("connections")
    if settings["solver"] == "refuse":
        raise ScenarioError(f"{w}: {what}, and loops: {{solver: refuse}} refuses it; three ways to run it: "
                            f"loops: {{solver: newton}} (or fixed-point) solves it at each communication point, "
                            f"{others}")
    sampled = [m for m in members if comps[m].sampled]
    if sampled:
        raise ScenarioError(f"{w}: {what} through the sampled component '{sampled[0]}', whose outputs come from "
                            f"its doStep: the master solves loops of feedthrough components only; run it with "
                            f"{others}")
    if len({comps[m].step_multiple for m in members}) > 1:
        raise ScenarioError(f"{w}: {what} whose components have different step multiples: give them one, or "
                            f"run it with {others}")
    for label in tears(members, constraints):
        c = by_label[label]
        mv = comps[c.dst].names.vars[c.dst_var]
        if mv.type not in ("Real", "Float64"):
            article = "an" if mv.type[0] in "AEIOU" else "a"
            raise ScenarioError(f"{w}: {what}, torn at {label}, {article} {mv.type} input: the master iterates Real "
                                f"(Float64) variables only; list the components so that the loop is torn at "
                                f"a Real connection (the input fed from a component listed later), or run it "
                                f"with {others}")


def _metrics(data: dict, names: dict, where: Where) -> dict:
    metrics = {}
    for key, spec in (data.get("metrics") or {}).items():
        c, vs = _signal(spec, names, where("metrics", key), f"metrics.{key}")
        if len(vs) != 6:
            raise ScenarioError(f"{where('metrics', key)}: metrics.{key} = {spec}: expected a 6-vector")
        metrics[key] = [(c, v) for v in vs]
    return metrics


def _record(data: dict, comps: dict[str, ComponentSpec], metrics: dict, driven: dict, where: Where) -> list:
    names = {c: spec.names for c, spec in comps.items()}
    if "record" in data:
        record = []
        for i, spec in enumerate(data["record"]):
            c, vs = _signal(spec, names, where("record", i), "record")
            record += [(c, v) for v in vs]
    else:  # every output a CSV column can hold
        record = [(c, e) for c in data["components"] for v in comps[c].model_description.modelVariables
                  if v.causality == "output" and v.type not in TEXT for e in names[c].expand(v.name)]
    for sig in [s for sigs in metrics.values() for s in sigs]:
        if sig not in record:
            record.append(sig)
    for c, v in record:
        mv = names[c].vars[v]
        if mv.type in TEXT:
            raise ScenarioError(f"{where('record')}: record {c}.{v}: {mv.type} variables are not written to "
                                f"results.csv (numbers only)")
        if mv.causality not in ("output", "input") or (mv.causality == "input" and (c, v) not in driven):
            raise ScenarioError(f"{where('record')}: record {c}.{v}: only outputs and connected inputs "
                                f"are recorded")
    return record


def _per_element(x: Any, n: int, where: str, what: str) -> list[float]:
    values = x if isinstance(x, list) else [x] * n
    if len(values) != n:
        raise ScenarioError(f"{where}: {what}: {len(values)} values for {n} connected signals")
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in values):
        raise ScenarioError(f"{where}: {what}: expected finite numbers, not {x!r}")
    return [float(v) for v in values]


def _check_once_per_process(comps: Any, where: Where) -> None:
    seen: dict = {}
    for spec in comps:
        if spec.runs_in != "master":
            continue  # a process of its own
        if spec.interface_element.canBeInstantiatedOnlyOncePerProcess:
            key = spec.fmu.resolve()
            if key in seen:
                raise ScenarioError(f"{where('components', spec.name, 'fmu')}: components.{spec.name}: {spec.fmu.name} "
                                    f"declares canBeInstantiatedOnlyOncePerProcess, and '{seen[key]}' already uses it")
            seen[key] = spec.name
