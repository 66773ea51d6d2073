"""A scenario as one co-simulation FMU, for a tool that wants the closed loop as one block
(a Simulink FMU Import block, a Dymola or OpenModelica FMU import): fmpy's container FMU
(``fmpy.container_fmu``, with its runtime for x86_64 Linux and Windows and for macOS)
holding the scenario's FMUs, its connections, its parameters and start values, its
recorded signals as outputs and its unconnected inputs as inputs.

    export(resolved, "loop.fmu") -> Path      # a resolved scenario (resolve.py)

fmpy's container steps every component, then passes every connection (its doFixedStep):
Jacobi, whatever its parallelDoStep says. So the scenario is exported as a Jacobi master
runs it (the CLI applies the scenario's ``for_jacobi`` overrides, as for an SSP), and the
container then equals our Jacobi run of it bit for bit (tests/test_container.py).
What it cannot hold is refused in one line: pythonfmu components (each needs this
machine's Python on the importing side: export their native twins, ``--native``), model
exchange, step multiples, connection factors and offsets, input files, FMI 3.0
components, Boolean and String parameters.
"""
from __future__ import annotations

import hashlib
import json
import shutil
import tempfile
import uuid
import zipfile
from pathlib import Path

from fmpy.container_fmu import Configuration
from fmpy.container_fmu.cli import create_container_fmu
from fmpy.container_fmu.config import Component, Connection
from fmpy.model_description import CoSimulation, DefaultExperiment, ModelDescription, ModelVariable, Unknown

from .errors import BadInput
from .fmi import binaries
from .structure import SystemStructure

# fmpy 0.3.32 writes FMI 2.0 type names into container.json; its runtime reads FMI 3.0 ones
RUNTIME_TYPES = {"Real": "Float64", "Integer": "Int32", "Enumeration": "Int32"}
ZIP_TIME = (1980, 1, 1, 0, 0, 0)  # the archive's bytes depend on its contents only


class ContainerError(BadInput):
    """A scenario the container cannot hold (exit code 2: nothing written)."""


def _refuse_what_it_cannot_hold(s: SystemStructure) -> None:
    for c in s.components.values():
        where = f"component '{c.name}' ({c.fmu.name})"
        tool = c.model_description.generationTool or ""
        if tool.startswith("PythonFMU"):
            raise ContainerError(f"{where} is a pythonfmu FMU: it runs only where this machine's Python is, so a "
                                 f"container of it would not run elsewhere; export the native twins (--native)")
        if not c.model_description.fmiVersion.startswith("2."):
            raise ContainerError(f"{where} is FMI {c.model_description.fmiVersion}: the container is exported "
                                 f"for FMI 2.0 components only")
        if c.interface != "co-simulation" or c.step_multiple != 1 or c.input_table is not None:
            what = ("model exchange" if c.interface != "co-simulation" else
                    f"step_multiple {c.step_multiple}" if c.step_multiple != 1 else "an input file")
            raise ContainerError(f"{where} uses {what}, which fmpy's container cannot do (it steps every component "
                                 f"by the one step, co-simulation only)")
        for var, value in c.values.items():
            if isinstance(value, (bool, str)):
                raise ContainerError(f"{where}: parameter {var} = {value!r}: the container is exported with Real "
                                     f"and Integer parameters only")
    for k in s.connections:
        if k.factor != 1.0 or k.offset != 0.0:
            raise ContainerError(f"connection {k.src}.{k.src_var} -> {k.dst}.{k.dst_var} has a factor or an offset, "
                                 f"which fmpy's container cannot apply")


def _variable(name: str, causality: str, like: ModelVariable | None = None, start: str | None = None) -> ModelVariable:
    """A container variable like the component's ``like`` (an Enumeration as Integer: the
    container declares no types of its own); ``start``: its start as the XML writes it."""
    typ = "Integer" if like is not None and like.type == "Enumeration" else like.type if like is not None else "Real"
    v = ModelVariable(type=typ, variability="fixed" if causality == "parameter" else
                      (like.variability if like is not None else "continuous"), causality=causality, name=name)
    v.start = start
    if causality == "output":
        v.initial = "calculated"
    if like is not None:
        v.description, v.unit = like.description, getattr(like, "unit", None)
    return v


def configuration(s: SystemStructure) -> Configuration:
    """fmpy's container configuration of the structure: variable 0 is time (the runtime's
    value reference 0); then each component's scenario values as parameters, its
    unconnected inputs as inputs and the recorded signals as outputs, named
    ``component.variable`` as in results.csv."""
    _refuse_what_it_cannot_hold(s)
    comps = {c.name: Component(name=c.name, filename=Path(c.runnable), modelDescription=c.model_description)
             for c in s.components.values()}
    by_name = {c.name: {v.name: v for v in c.model_description.modelVariables} for c in s.components.values()}
    variables = [_variable("time", "independent")]
    mappings: dict = {}

    def add(v: ModelVariable, component: str, var: str) -> None:
        variables.append(v)
        mappings[v] = [(comps[component], by_name[component][var])]

    fed = {(k.dst, k.dst_var) for k in s.connections}
    for c in s.components.values():
        for var, value in c.values.items():  # Real or Integer (_refuse_what_it_cannot_hold)
            like = by_name[c.name][var]
            add(_variable(f"{c.name}.{var}", "parameter", like, repr(float(value)) if like.type == "Real" else
                          str(int(value))), c.name, var)
        for v in c.model_description.modelVariables:
            if v.causality == "input" and (c.name, v.name) not in fed and v.name not in c.values:
                add(_variable(f"{c.name}.{v.name}", "input", v, v.start), c.name, v.name)
    for cname, var in s.record:
        add(_variable(f"{cname}.{var}", "output", by_name[cname][var]), cname, var)
    connections = [Connection(comps[k.src], [by_name[k.src][k.src_var]], comps[k.dst], [by_name[k.dst][k.dst_var]])
                   for k in s.connections]

    md = ModelDescription()
    md.fmiVersion, md.modelName = "2.0", s.name
    md.description = f"the scenario {s.name} as one FMU (tdc-cosim export-fmu, fmpy's container FMU)"
    md.generationTool = "tdc-cosim export-fmu with fmpy.container_fmu"
    md.guid = "{" + str(uuid.uuid5(uuid.NAMESPACE_URL, "tdc-cosim:" + _identity(s))) + "}"
    md.coSimulation = CoSimulation()
    md.coSimulation.modelIdentifier = "container_fmu"
    md.coSimulation.fixedInternalStepSize = s.step
    md.defaultExperiment = DefaultExperiment()
    md.defaultExperiment.startTime = repr(s.start_time)
    md.defaultExperiment.stopTime = repr(s.start_time + s.n_steps * s.step)
    md.defaultExperiment.stepSize = repr(s.step)
    md.modelVariables = variables
    units = {u.name: u for c in s.components.values() for u in c.model_description.unitDefinitions}
    md.unitDefinitions = [units[n] for n in sorted(units)]
    md.outputs = [Unknown(variable=v) for v in variables if v.causality == "output"]
    md.initialUnknowns = list(md.outputs)
    return Configuration(parallelDoStep=False, modelDescription=md, components=list(comps.values()),
                         connections=connections, variableMappings=mappings)


def _identity(s: SystemStructure) -> str:
    """What makes the container what it is: its FMUs' bytes and the scenario's values."""
    h = hashlib.sha256()
    for c in s.components.values():
        h.update(f"{c.name} {binaries._sha256(Path(c.runnable))} {sorted(c.values.items())!r}".encode())
    h.update(repr([(k.src, k.src_var, k.dst, k.dst_var) for k in s.connections] + list(s.record)).encode())
    return h.hexdigest()


def platforms(s: SystemStructure) -> list[str]:
    """Where the container runs: the platforms every component has a binary for."""
    have = [set(binaries.how_it_runs(c.runnable, c.model_description).platforms) for c in s.components.values()]
    return sorted(set.intersection(*have)) if have else []


def export(s: SystemStructure, path: Path | str) -> Path:
    path = Path(path)
    if not path.parent.is_dir():
        raise ContainerError(f"{path}: no folder {path.parent} to write the FMU into")
    config = configuration(s)
    with tempfile.TemporaryDirectory() as tmp:
        built, unzipped = Path(tmp) / "container.fmu", Path(tmp) / "unzipped"
        unzipped.mkdir()
        create_container_fmu(config, unzipped, built)
        staged = path.with_name(f".{path.name}.part")
        with zipfile.ZipFile(built) as src, zipfile.ZipFile(staged, "w", zipfile.ZIP_DEFLATED) as dst:
            for name in sorted(src.namelist()):
                if name.endswith("/") or name == "Container.zip":  # fmpy 0.3.32 zips its own archive in, half made
                    continue
                data = src.read(name)
                if name == "resources/container.json":
                    data = _runtime_types(data)
                dst.writestr(zipfile.ZipInfo(name, ZIP_TIME), data, zipfile.ZIP_DEFLATED)
        shutil.move(str(staged), path)
    return path


def _runtime_types(data: bytes) -> bytes:
    conf = json.loads(data)
    for k in conf["connections"]:
        k["variableType"] = RUNTIME_TYPES.get(k["variableType"], k["variableType"])
    return json.dumps(conf, indent=1).encode()
