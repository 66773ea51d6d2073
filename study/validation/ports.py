"""The standard controller ports (docs/interfaces.md), the map onto a vendor's names and
units, and the static checks made before anything runs."""
from __future__ import annotations

import difflib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from fmpy import read_model_description
from fmpy.validation import validate_fmu

from orchestration.errors import BadInput, ScenarioError
from orchestration.fmi import binaries
from orchestration.fmi.types import connectable, typed
from orchestration.remote import wine
from orchestration.yamlio import load_checked, missing

INPUTS = {"eta": ("m", "rad"), "eta_dot": ("m/s", "rad/s"), "eta_ddot": ("m/s2", "rad/s2"),
          "eta_ref": ("m", "rad"), "eta_ref_dot": ("m/s", "rad/s"), "eta_ref_ddot": ("m/s2", "rad/s2")}
OUTPUTS = {"tau": ("N", "N.m")}
STANDARD = {**INPUTS, **OUTPUTS}
MAP_SCHEMA = json.loads(Path(__file__).with_name("map_schema.json").read_text())  # a map file's keys and types
# spellings of the same unit that tools write
ALIASES = {"N.m": {"N.m", "N*m", "Nm", "N m"}, "m/s2": {"m/s2", "m/s^2", "m/(s*s)", "m/s**2"},
           "rad/s2": {"rad/s2", "rad/s^2", "rad/s**2"}}


def port_names() -> list[str]:
    return [f"{base}[{i}]" for base in STANDARD for i in range(1, 7)]


def expected_unit(port: str) -> str:
    base, i = port.split("[")
    return STANDARD[base][0 if int(i[:-1]) <= 3 else 1]


def same_unit(a: str, b: str) -> bool:
    return a == b or any(a in s and b in s for s in ALIASES.values())


class _Real:
    """The standard ports' side of a connection: Real (the plant, the reference, the sensors)."""
    type = "Real"


REAL = _Real()


@dataclass
class Port:
    standard: str          # eta[1]
    variable: str | None = None  # the FMU's variable, None when not used
    factor: float = 1.0    # inputs: fmu = factor * standard + offset; outputs: standard = factor * fmu + offset
    offset: float = 0.0


@dataclass
class ControllerSpec:
    fmu: Path
    ports: dict                       # standard name -> Port
    parameters: dict = field(default_factory=dict)
    inertia_parameter: str | None = None  # the FMU's diagonal inertia estimate (for condition 26)
    map_file: str | None = None
    sample_period_parameter: str | bool | None = None  # the FMU's period parameter, if not 'sample_period'; false: none


def load_map(path: Path | str) -> tuple[dict, dict, str | None, str | bool | None]:
    """The map file (docs/validation.md) -> (ports {standard: Port}, parameters, inertia_parameter)."""
    path = Path(path)
    data = load_checked(path, MAP_SCHEMA, "map", BadInput, empty={})  # the structure; what it means, below
    ports = {}
    for key, spec in (data.get("ports") or {}).items():
        key = str(key)
        base = key.split("[")[0]
        if base not in STANDARD:
            near = difflib.get_close_matches(base, list(STANDARD), 1)
            raise BadInput(f"{path}: ports.{key}: not a standard port"
                           + (f" (did you mean '{near[0]}'?)" if near else "")
                           + f"; standard ports: {', '.join(STANDARD)}")
        targets = [key] if "[" in key else [f"{key}[{i}]" for i in range(1, 7)]
        for n, std in enumerate(targets, 1):
            if spec is None:
                ports[std] = Port(std, None)
                continue
            s = {"variable": spec} if isinstance(spec, str) else dict(spec)
            var = s["variable"]
            for k in ("factor", "offset"):
                if isinstance(s.get(k), list) and len(s[k]) != len(targets):
                    raise BadInput(f"{path}: ports.{key}.{k}: {len(s[k])} values; expected {len(targets)} (one per "
                                   "element) or one number")
            if len(targets) > 1:  # vector shorthand: eta -> y means eta[i] -> y[i]
                var = f"{var}[{n}]"
            pick = lambda v: v[n - 1] if isinstance(v, list) else v
            ports[std] = Port(std, var, _number(pick(s.get("factor", 1.0)), f"{path}: ports.{key}.factor"),
                              _number(pick(s.get("offset", 0.0)), f"{path}: ports.{key}.offset"))
    return ports, data.get("parameters") or {}, data.get("inertia_parameter"), data.get("sample_period_parameter")


def _number(x: Any, where: str) -> float:
    """A finite number, or bad input naming where it was given."""
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        raise BadInput(f"{where} = {x!r}: expected a finite number")
    return float(x)


def controller_spec(fmu: Path | str, map_path: Path | str | None = None) -> ControllerSpec:
    ports, params, inertia, period = ({}, {}, None, None) if map_path is None else load_map(map_path)
    for std in port_names():
        ports.setdefault(std, Port(std, std))  # without a map: the standard names
    return ControllerSpec(Path(fmu), ports, params, inertia, str(map_path) if map_path else None, period)


@dataclass
class Finding:
    check: str
    ok: bool
    message: str
    fatal: bool = False   # bad input: nothing can run


def static_checks(spec: ControllerSpec, sample_period: float, plant_steps: list[float]) -> list[Finding]:
    """Findings about the FMU itself; fatal ones are bad input."""
    out = []
    where = spec.map_file or "the FMU (no --map: standard names expected)"
    if missing(spec.fmu):
        return [Finding("file", False, f"{spec.fmu}: no such FMU file", True)]
    try:
        md = read_model_description(str(spec.fmu))
    except Exception as e:
        return [Finding("modelDescription", False, f"{spec.fmu}: not a readable FMU: {e}", True)]
    problems = validate_fmu(str(spec.fmu))
    out.append(Finding("fmpy validate", not problems, "no problems" if not problems else "; ".join(problems)))
    if md.coSimulation is None:
        return out + [Finding("co-simulation", False, f"{spec.fmu.name} has no co-simulation interface", True)]
    if not md.fmiVersion.startswith(("2.", "3.")):
        return out + [Finding("FMI version", False, f"FMI {md.fmiVersion}; 2.0 or 3.0 expected (FMI 1.0 runs in "
                                                     f"scenarios, not yet in validation: docs/validation.md)", True)]
    out.append(Finding("FMI version", True, f"FMI {md.fmiVersion} co-simulation"))
    how = binaries.how_it_runs(spec.fmu, md)
    try:  # a source-code FMU compiled, wine's server and prefix made, once here, before the cases
        if how.way == "sources":
            binaries.runnable(spec.fmu, md)
        elif how.way == "wine":
            wine.prepare()
    except BadInput as e:
        return out + [Finding("runs here", False, str(e), True)]
    if how.way == "none":
        return out + [Finding("runs here", False, how.line, True)]
    out.append(Finding("runs here", True, how.line))
    variables = {v.name: v for v in md.modelVariables}
    for std, port in spec.ports.items():
        causality = "output" if std.startswith("tau") else "input"
        if port.variable is None:
            if causality == "output":
                out.append(Finding(f"port {std}", False, f"{where}: {std} is the command; it cannot be unused", True))
            continue
        v = variables.get(port.variable)
        if v is None:
            near = difflib.get_close_matches(port.variable, list(variables), 3)
            out.append(Finding(f"port {std}", False,
                               f"{where}: {std} -> '{port.variable}': the FMU has no such variable"
                               + (f" (close: {', '.join(near)})" if near else ""), True))
            continue
        if v.causality != causality:
            out.append(Finding(f"port {std}", False, f"{where}: {std} -> '{port.variable}' is {v.causality}; "
                                                     f"expected an {causality}", True))
            continue
        # the master's rule, so that validate and orchestrate.py accept the same FMUs
        problem = connectable(v, REAL) if causality == "output" else connectable(REAL, v)
        if problem:
            out.append(Finding(f"port {std}", False, f"{where}: {std} -> '{port.variable}' is {v.type}: {problem}",
                               True))
            continue
        unit = getattr(v, "unit", None) or (v.declaredType.unit if getattr(v, "declaredType", None) else None)
        want = expected_unit(std)
        if unit and not same_unit(unit, want):
            scaled = port.factor != 1.0 or port.offset != 0.0
            out.append(Finding(f"unit {std}", scaled,
                               f"'{port.variable}' is in {unit}, {std} in {want}: "
                               + (f"converted by the map's factor {port.factor:g} and offset {port.offset:g}" if scaled
                                  else "give a factor (and offset) in the map to convert")))
    for name, value in spec.parameters.items():
        elements = [name] if name in variables else [k for k in variables if k.startswith(name + "[")]
        if not elements:
            near = difflib.get_close_matches(name, list(variables), 3)
            out.append(Finding(f"parameter {name}", False, f"{where}: parameters.{name}: the FMU has no such variable"
                               + (f" (close: {', '.join(near)})" if near else ""), True))
            continue
        for element, item in zip(elements, value if isinstance(value, list) else [value]):
            try:  # an Integer mode, a Boolean enable held true: typed as the master types them
                typed(item, variables[element], where, f"parameters.{name}")
            except ScenarioError as e:
                out.append(Finding(f"parameter {name}", False, str(e), True))
    for h in plant_steps:  # the reference plants' RK4 steps, as the suite's scenarios set them
        ratio = sample_period / h
        if not sample_period > 0 or abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
            out.append(Finding("sample period", False, f"--sample-period {sample_period} s is not a whole number "
                                                       f"(>= 1) of the plant's {h} s RK4 steps", True))
        else:
            out.append(Finding("sample period", True, f"{sample_period} s = {round(ratio)} plant steps of {h} s"))
    cs = md.coSimulation
    if cs.canBeInstantiatedOnlyOncePerProcess:
        out.append(Finding("capabilities", True,
                           "canBeInstantiatedOnlyOncePerProcess: every case runs in its own process"))
    if cs.needsExecutionTool:
        out.append(Finding("capabilities", True, "needsExecutionTool: the tool must be installed where the FMU runs"))
    if not cs.canHandleVariableCommunicationStepSize:
        out.append(Finding("capabilities", True, "fixed communication step: the harness never varies it"))
    return out


def default_sample_period(fmu: Path | str) -> float:
    md = read_model_description(str(fmu))
    de = md.defaultExperiment
    if de is not None and de.stepSize:
        return float(de.stepSize)
    return 0.01


def inertia_estimate(spec: ControllerSpec) -> list[float] | None:
    """The FMU's diagonal inertia estimate, if it has one (M_bar[1..6], or the map's
    inertia_parameter), from the map's parameters or the FMU's start values."""
    md = read_model_description(str(spec.fmu))
    variables = {v.name: v for v in md.modelVariables}
    name = spec.inertia_parameter or "M_bar"
    values = []
    for i in range(1, 7):
        key = f"{name}[{i}]"
        if key not in variables:
            return None
        given = spec.parameters.get(name)
        values.append(float(given[i - 1]) if isinstance(given, list) else
                      float(spec.parameters.get(key, variables[key].start)))
    return values if all(math.isfinite(v) for v in values) else None
