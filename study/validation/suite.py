"""The suite file: cases (scenarios run with the controller under test in place of the
'controller' component) and their acceptance criteria (judged by criteria.py)."""
from __future__ import annotations

import difflib
import json
import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from fmpy import read_model_description

from fmus import build, vehicles
from orchestration.errors import BadInput
from orchestration.scenario import load
from orchestration.yamlio import load_checked, missing

from .criteria import CRITERIA

SCHEMA = json.loads(Path(__file__).with_name("suite_schema.json").read_text())  # a suite file's keys and types


@dataclass
class Case:
    name: str
    scenario: Path
    set: list = field(default_factory=list)
    criteria: dict = field(default_factory=dict)
    description: str = ""
    timeout_s: float = 60.0
    plant_step: float | None = None  # s: the reference plant's RK4 step, as the case's scenario sets it
    vehicle: str = "spheroid"  # the reference plant: a vehicle file's (vehicles/), see load_suite
    plant_fmu: str | None = None      # the vehicle's plant FMU in place of the scenario's; None: the scenario's
    thrusters_fmu: str | None = None  # the vehicle's Thrusters FMU between controller and plant; None: ideal
    inertia: list | None = None       # the vehicle's diag(M_RB), told to the controller as its M_bar


@dataclass
class Suite:
    file: Path
    description: str
    cases: list

    @property
    def plant_steps(self) -> list[float]:
        return sorted({c.plant_step for c in self.cases})

    @property
    def vehicles(self) -> list[str]:
        return list(dict.fromkeys(c.vehicle for c in self.cases))

    def only(self, vehicles: list[str] | None) -> Suite:
        """The suite restricted to ``vehicles`` (names; None: all)."""
        if not vehicles:
            return self
        unknown = [v for v in vehicles if v not in self.vehicles]
        if unknown:
            raise BadInput(f"{self.file}: no vehicle {unknown}; the suite's vehicles: {self.vehicles}")
        return Suite(self.file, self.description, [c for c in self.cases if c.vehicle in vehicles])


def load_suite(path: Path | str) -> Suite:
    path = Path(path)
    data = load_checked(path, SCHEMA, "suite", BadInput)  # the structure; what it means, below
    defaults = data.get("defaults") or {}
    cases = []
    for name, c in data["cases"].items():
        sets = c.get("set") or []
        criteria = {**(defaults.get("criteria") or {}), **(c.get("criteria") or {})}
        _check_criteria(f"{path}: cases.{name}.criteria", criteria)
        scenario = (path.parent / c["scenario"]).resolve()
        if missing(scenario):
            raise BadInput(f"{path}: cases.{name}.scenario: no file {scenario}")
        timeout = c.get("timeout_s", defaults.get("timeout_s", _derived_timeout(defaults, path)))
        if not timeout < math.inf:
            raise BadInput(f"{path}: cases.{name}.timeout_s = {timeout!r}: expected a finite number of seconds")
        cases.append(Case(str(name), scenario, sets, criteria, str(c.get("description", "")),
                          float(timeout), _plant_step(scenario)))
    base = {c.name: c for c in cases}
    for vehicle, entry in (data.get("vehicles") or {}).items():
        cases += _vehicle_cases(path, str(vehicle), entry or {}, base)
    return Suite(path, str(data.get("description", "")), cases)


def _vehicle_cases(path: Path, vehicle: str, entry: dict, base: dict) -> list[Case]:
    """The cases of one vehicle: each named base case again on the vehicle's plant FMU
    (UnderwaterVehicle_<vehicle>), with the entry's ``set`` and the case's own ``set`` and
    criteria; under ``thrusters``, again with Thrusters_<vehicle> in the loop. The spheroid
    is the base cases' own plant: its entry may only describe it."""

    where = f"{path}: vehicles.{vehicle}"
    if vehicle not in vehicles.names():
        raise BadInput(f"{where}: no vehicle file vehicles/{vehicle}.yaml; vehicles: {vehicles.names()}")
    if vehicle == "spheroid":
        if set(entry) - {"description"}:
            raise BadInput(f"{where}: the spheroid is the cases' own plant; give it a description only")
        return []
    v = vehicles.load(vehicle)
    common = entry.get("set") or []
    out = []
    for group, thrusters in (("cases", False), ("thrusters", True)):
        for name, c in (entry.get(group) or {}).items():
            c = c or {}
            if name not in base:
                raise BadInput(f"{where}.{group}.{name}: no such case; cases: {', '.join(base)}")
            if thrusters and v.thrusters is None:
                raise BadInput(f"{where}.thrusters: vehicles/{vehicle}.yaml has no thrusters")
            criteria = c.get("criteria") or {}
            _check_criteria(f"{where}.{group}.{name}.criteria", criteria)
            b = base[name]
            out.append(replace(
                b, name=f"{vehicle}/{'thrusters/' if thrusters else ''}{name}", vehicle=vehicle,
                set=b.set + list(common) + list(c.get("set") or []), criteria={**b.criteria, **criteria},
                description=f"{v.title}{', with its thrusters' if thrusters else ''}: {b.description}",
                plant_fmu=str(build.fmu_path(f"UnderwaterVehicle_{vehicle}")),
                thrusters_fmu=str(build.fmu_path(f"Thrusters_{vehicle}")) if thrusters else None,
                inertia=v.rigid_body_diagonal))
    return out


def _check_criteria(where: str, criteria: dict) -> None:
    for k, v in criteria.items():
        if k not in CRITERIA:
            near = difflib.get_close_matches(k, list(CRITERIA), 1)
            raise BadInput(f"{where}.{k}: unknown criterion"
                           + (f" (did you mean '{near[0]}'?)" if near else f"; known: {', '.join(CRITERIA)}"))
        if math.isnan(v):
            raise BadInput(f"{where}.{k} = {v!r}: expected a number")


TIMEOUT_MULTIPLE, TIMEOUT_FLOOR = 20, 60.0  # a case's budget: 20 times what the reference needs, 60 s at least


def _derived_timeout(defaults: dict, path: Path) -> float:
    """The budget of a case (``timeout_s``): TIMEOUT_MULTIPLE times the CPU time the
    reference controller's process needs (the suite's ``reference_cpu_time_s``), at least
    TIMEOUT_FLOOR. It caps both the controller's CPU seconds and its seconds asleep or
    blocked in calls, as the kernel counts them (harness.py): the machine's load changes
    neither."""
    if "reference_wall_time_s" in defaults:
        raise BadInput(f"{path}: defaults.reference_wall_time_s: renamed reference_cpu_time_s (a case's budget is "
                       f"on the controller's CPU time now, which the machine's load does not change)")
    ref = defaults.get("reference_cpu_time_s", 0.0)
    if not ref < math.inf:
        raise BadInput(f"{path}: defaults.reference_cpu_time_s = {ref!r}: expected a number of seconds")
    return max(TIMEOUT_FLOOR, TIMEOUT_MULTIPLE * ref)


def _plant_step(scenario: Path, name: str = "plant") -> float:
    """The plant's RK4 step h: what the scenario sets, else the plant FMU's default."""

    comp = load(scenario).data["components"].get(name)
    if comp is None:
        raise BadInput(f"{scenario}: components: a validation case needs a '{name}' component")
    h = (comp.get("parameters") or {}).get("h")
    if h is None:
        h = next((v.start for v in read_model_description(comp["fmu"]).modelVariables if v.name == "h"), None)
    if h is None:
        raise BadInput(f"{scenario}: components.{name}: the plant has no RK4 step parameter 'h'")
    return float(h)


# -- rewiring the controller ---------------------------------------------------------

def _parse(conn: Any) -> tuple:
    if isinstance(conn, str):
        a, b = [s.strip() for s in conn.split("->")]
        return a, b, 1.0, 0.0
    return conn["from"], conn["to"], conn.get("factor", 1.0), conn.get("offset", 0.0)


def _elements(var: str) -> list[tuple[str, int | None]]:
    """'eta' -> [(eta[1], 1), ...]; 'eta[3]' -> [(eta[3], None)]."""
    if "[" in var:
        return [(var, None)]
    return [(f"{var}[{i}]", i) for i in range(1, 7)]


def substitute_vehicle(data: dict, plant_fmu: str, thrusters_fmu: str | None = None) -> dict:
    """The scenario's plant replaced by a vehicle's plant FMU; with ``thrusters_fmu``, the
    thrusters put between what drove plant.tau and the plant (their tau_c in, tau out)."""
    data["components"]["plant"]["fmu"] = plant_fmu
    if thrusters_fmu is None:
        return data
    data["components"]["thrusters"] = {"fmu": thrusters_fmu, "sampled": True}
    conns = []
    for conn in data.get("connections") or []:
        a, b, f, o = _parse(conn)
        if b.split("[")[0] == "plant.tau":
            conns.append({"from": a, "to": b.replace("plant.tau", "thrusters.tau_c"), "factor": f, "offset": o})
        else:
            conns.append(conn)
    data["connections"] = conns + ["thrusters.tau -> plant.tau"]
    order = data.get("order")
    if order:
        order.insert(order.index("plant"), "thrusters")
    return data


def substitute_controller(data: dict, spec: Any, name: str = "controller") -> dict:
    """The scenario with the FMU under test as component ``name``: its connections rewired
    through the map (names, factors, offsets), its parameters the map's; its sample period
    is the scenario's step, set by the master into the map's ``sample_period_parameter``."""
    # a controller computes its command of t_k in doStep(t_k) (docs/interfaces.md): sampled
    data["components"][name] = {"fmu": str(spec.fmu.resolve()), "parameters": dict(spec.parameters), "sampled": True}
    if spec.sample_period_parameter is not None:
        data["components"][name]["sample_period_parameter"] = spec.sample_period_parameter
    conns = []
    for conn in data.get("connections") or []:
        a, b, f, o = _parse(conn)
        (sc, sv), (dc, dv) = a.split(".", 1), b.split(".", 1)
        if dc == name:      # into the controller: fmu_in = fp * (f src + o) + op
            for std, i in _elements(dv):
                port = spec.ports[std]
                if port.variable is None:
                    continue
                src = f"{sc}.{sv}[{i}]" if i else f"{sc}.{sv}"
                conns.append({"from": src, "to": f"{name}.{port.variable}", "factor": port.factor * _at(f, i),
                              "offset": port.factor * _at(o, i) + port.offset})
        elif sc == name:    # out of it: dst = f (fp fmu_out + op) + o
            for std, i in _elements(sv):
                port = spec.ports[std]
                dst = f"{dc}.{dv}[{i}]" if i else f"{dc}.{dv}"
                conns.append({"from": f"{name}.{port.variable}", "to": dst, "factor": _at(f, i) * port.factor,
                              "offset": _at(f, i) * port.offset + _at(o, i)})
        else:
            conns.append(conn)
    data["connections"] = conns
    data["metrics"]["command"] = "plant.tau"  # the command in standard units, whatever the FMU's
    data["record"] = ["plant.eta", "reference.eta_ref", "plant.tau"]
    return data


def _at(x: Any, i: int | None) -> Any:
    return x[i - 1] if isinstance(x, list) and i is not None else x
