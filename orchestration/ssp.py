"""SSP 1.0 (System Structure and Parameterization): export a scenario as an archive that
other tools run, and run an SSP archive as a scenario.

    export(resolved, "system.ssp")      # SystemStructure.ssd + resources/*.fmu
    scenario = load("system.ssp")       # a scenario.Scenario (its FMUs unpacked), then resolve()

The export writes one connection per scalar, a LinearTransformation where the scenario
has a factor or offset, the scenario's values as inline parameter bindings, the start and
stop time in DefaultExperiment, and the Open Simulation Platform annotations libcosim reads
(FixedStepAlgorithm baseStepSize, StepSizeHint for step multiples). What SSP has no place
for (algorithm, order, recorded signals, metrics) travels in an annotation of our own, so
that scenario -> SSP -> run equals the scenario run. The import takes inline bindings and
bindings to a separate .ssv file.
"""
from __future__ import annotations

import json
import math
import shutil
import tempfile
import zipfile
from pathlib import Path
from typing import Any, Callable, Iterable
from xml.etree import ElementTree as ET

from . import archive
from .errors import BadInput
from .fmi import work_folder
from .scenario import Scenario, Source, apply_set, check_schema
from .yamlio import missing

NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
      "osp": "https://opensimulationplatform.com/xsd/OspSystemStructure",
      "tdc": "https://tdc-cosim.org/ssp/scenario"}  # our annotation's element (SSP wants elements there)
for _p, _u in NS.items():
    ET.register_namespace(_p, _u)
OSP = "com.opensimulationplatform"
OURS = "org.tdc-cosim.scenario"
SSV_TYPES = {"Real": "Real", "Float64": "Real", "Integer": "Integer", "Enumeration": "Integer",
             "Boolean": "Boolean", "String": "String"}


def q(tag: str) -> str:
    p, t = tag.split(":")
    return f"{{{NS[p]}}}{t}"


def _num(x: float) -> str:
    return repr(float(x))


def export(resolved: Any, path: Path | str) -> Path:
    path = Path(path)
    root = ET.Element(q("ssd:SystemStructureDescription"), {"name": resolved.name, "version": "1.0"})
    system = ET.SubElement(root, q("ssd:System"), {"name": resolved.name,
                                                    "description": str(resolved.data.get("description", ""))})
    elements = ET.SubElement(system, q("ssd:Elements"))
    sources, used = {}, set()
    for spec in resolved.components.values():
        cname, fmu = spec.name, spec.fmu
        name = fmu.name
        while name in used and sources.get(fmu) is None:  # two different FMU files with one name
            name = f"{cname}_{name}"
        sources.setdefault(fmu, f"resources/{name}")
        used.add(name)
        comp = ET.SubElement(elements, q("ssd:Component"), {"name": cname, "source": sources[fmu],
                                                             "type": "application/x-fmu-sharedlibrary"})
        connectors = ET.SubElement(comp, q("ssd:Connectors"))
        md = spec.model_description
        for v in md.modelVariables:
            if v.causality in ("input", "output", "parameter") and v.type in SSV_TYPES:
                c = ET.SubElement(connectors, q("ssd:Connector"), {"name": v.name, "kind": v.causality})
                ET.SubElement(c, q(f"ssc:{SSV_TYPES[v.type]}"))
        values = spec.values
        if values:
            pset = ET.SubElement(ET.SubElement(ET.SubElement(comp, q("ssd:ParameterBindings")),
                                               q("ssd:ParameterBinding")), q("ssd:ParameterValues"))
            params = ET.SubElement(ET.SubElement(pset, q("ssv:ParameterSet"), {"version": "1.0", "name": cname}),
                                   q("ssv:Parameters"))
            variables = {v.name: v for v in md.modelVariables}
            for vname, value in values.items():
                typ = SSV_TYPES[variables[vname].type]
                # a Real's value is a float (types.typed): its str is the shortest text of its bits
                text = str(value).lower() if typ == "Boolean" else str(value)
                ET.SubElement(ET.SubElement(params, q("ssv:Parameter"), {"name": vname}), q(f"ssv:{typ}"),
                              {"value": text})
        if spec.step_multiple != 1:
            ann = ET.SubElement(ET.SubElement(comp, q("ssd:Annotations")), q("ssc:Annotation"), {"type": OSP})
            ET.SubElement(ann, q("osp:StepSizeHint"), {"value": _num(resolved.step * spec.step_multiple)})
    conns = ET.SubElement(system, q("ssd:Connections"))
    for c in resolved.connections:
        e = ET.SubElement(conns, q("ssd:Connection"), {"startElement": c.src, "startConnector": c.src_var,
                                                        "endElement": c.dst, "endConnector": c.dst_var})
        if c.factor != 1.0 or c.offset != 0.0:
            ET.SubElement(e, q("ssc:LinearTransformation"), {"factor": _num(c.factor), "offset": _num(c.offset)})
    stop = resolved.start_time + resolved.n_steps * resolved.step
    de = ET.SubElement(root, q("ssd:DefaultExperiment"),
                       {"startTime": _num(resolved.start_time), "stopTime": _num(stop)})
    anns = ET.SubElement(de, q("ssd:Annotations"))
    osp = ET.SubElement(anns, q("ssc:Annotation"), {"type": OSP})
    ET.SubElement(ET.SubElement(osp, q("osp:Algorithm")), q("osp:FixedStepAlgorithm"),
                  {"baseStepSize": _num(resolved.step)})
    ours = {"step": resolved.step, "algorithm": resolved.algorithm, "order": resolved.order,
            "record": [f"{c}.{v}" for c, v in resolved.record],
            "metrics": {k: sigs[0][0] + "." + sigs[0][1].split("[")[0] for k, sigs in resolved.metrics.items()},
            "seed": resolved.seed, "labels": resolved.data.get("labels")}
    ET.SubElement(ET.SubElement(anns, q("ssc:Annotation"), {"type": OURS}), q("tdc:Scenario")).text = json.dumps(ours)
    ET.indent(root)
    tmp = path.with_suffix(".ssp.partial")
    try:  # the archive appears whole or not at all; an earlier one stays until then
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("SystemStructure.ssd", ET.tostring(root, encoding="UTF-8", xml_declaration=True))
            for fmu, arc in sources.items():
                z.write(fmu, arc)
        tmp.replace(path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


# -- import -------------------------------------------------------------------------

class SSPError(BadInput):
    pass


def _ssv_value(param: Any, where: str) -> Any:
    for typ in ("Real", "Integer", "Boolean", "String"):
        e = param.find(q(f"ssv:{typ}"))
        if e is not None:
            v = e.get("value")
            if typ == "Real":
                return _number(v, f"{where}: parameter '{param.get('name')}'", float)
            if typ == "Integer":
                return _number(v, f"{where}: parameter '{param.get('name')}'", int)
            if typ == "Boolean":
                return v.strip().lower() in ("true", "1")
            return v
    raise SSPError(f"{where}: parameter '{param.get('name')}' has no ssv:Real/Integer/Boolean/String value")


def _parameter_set(pset: Any, where: str) -> dict:
    params = pset.find(q("ssv:Parameters"))
    return {} if params is None else {p.get("name"): _ssv_value(p, where) for p in params.findall(q("ssv:Parameter"))}


def load(path: Path | str, overrides: Iterable[str] = (), outside_sources: bool = False) -> Any:
    """An SSP archive (or an unpacked SystemStructure.ssd) as a scenario; an archive's
    FMUs are unpacked into the scenario's ``workdir`` (removed by its ``close()``)."""
    path = Path(path).resolve()
    workdir = None
    try:
        if path.suffix == ".ssp":
            workdir = tempfile.mkdtemp(prefix="ssp_", dir=work_folder())
            archive.unpack(path, workdir, "SSP archive")
            ssd = Path(workdir) / "SystemStructure.ssd"
        else:
            ssd = path
        data = _scenario_data(path, ssd, outside_sources)
        for item in overrides:
            apply_set(data, item)
        for key, what in (("step", "no step size (no osp:FixedStepAlgorithm annotation): give --set step=H"),
                          ("stop_time", "no stop time (DefaultExperiment stopTime): give --set stop_time=T")):
            if key not in data:
                raise SSPError(f"{path}: {what}")
        check_schema(data, path, Source())
    except BaseException:
        if workdir:
            shutil.rmtree(workdir, ignore_errors=True)
        raise
    return Scenario(data, Source(), path, workdir)


def _scenario_data(path: Path, ssd: Path, outside: bool) -> dict:
    """The scenario form (scenario.py's data) of a SystemStructure.ssd."""
    root = _xml(ssd, f"{path}: SystemStructure.ssd", "at the archive's root")
    system = root.find(q("ssd:System"))
    if system is None:
        raise SSPError(f"{path}: SystemStructure.ssd has no ssd:System")
    data: dict[str, Any] = {"name": root.get("name") or path.stem, "components": {}, "connections": []}
    if system.get("description"):
        data["description"] = system.get("description")
    hints = {}
    for comp in system.find(q("ssd:Elements")) or []:
        name, source = comp.get("name"), comp.get("source")
        where = f"{path}: component '{name}'"
        if comp.tag != q("ssd:Component") or not source:
            raise SSPError(f"{where}: only ssd:Component elements with a source FMU are supported")
        for ann in comp.findall(f"{q('ssd:Annotations')}/{q('ssc:Annotation')}"):
            hint = ann.find(q("osp:StepSizeHint")) if ann.get("type") == OSP else None
            if hint is not None:
                hints[name] = _number(hint.get("value"), f"{where}: osp:StepSizeHint value")
        data["components"][name] = {"fmu": str(_inside(ssd.parent, source, f"{where}: source", outside)),
                                    "parameters": _bindings(comp, ssd, where, outside)}
    for c in system.find(q("ssd:Connections")) or []:
        lt = c.find(q("ssc:LinearTransformation"))
        conn = {"from": f"{c.get('startElement')}.{c.get('startConnector')}",
                "to": f"{c.get('endElement')}.{c.get('endConnector')}"}
        if lt is not None:
            w = f"{path}: connection {conn['from']} -> {conn['to']}: ssc:LinearTransformation"
            conn.update(factor=_number(lt.get("factor", 1.0), f"{w} factor"),
                        offset=_number(lt.get("offset", 0.0), f"{w} offset"))
        data["connections"].append(conn)
    base_step, ours = _experiment(root, data, path)
    step = ours.get("step", base_step)
    if step is not None:
        data["step"] = step
        for name, h in hints.items():
            data["components"][name]["step_multiple"] = max(1, round(h / step))
    for key in ("algorithm", "order", "record", "metrics", "seed", "labels"):
        if ours.get(key) is not None:
            data[key] = ours[key]
    return data


def _bindings(comp: Any, ssd: Path, where: str, outside: bool) -> dict:
    """A component's parameter bindings, inline or from a separate .ssv file."""
    values = {}
    for binding in comp.findall(f"{q('ssd:ParameterBindings')}/{q('ssd:ParameterBinding')}"):
        if binding.find(q("ssd:ParameterMapping")) is not None:
            raise SSPError(f"{where}: ssd:ParameterMapping is not supported; bind the FMU's own names")
        prefix = binding.get("prefix", "")
        if binding.get("source"):
            ssv = _inside(ssd.parent, binding.get("source"), f"{where}: parameter binding source", outside)
            pset = _xml(ssv, f"{where}: parameter binding source {binding.get('source')}")
        else:
            pset = binding.find(f"{q('ssd:ParameterValues')}/{q('ssv:ParameterSet')}")
        if pset is not None:
            values.update({prefix + k: v for k, v in _parameter_set(pset, where).items()})
    return values


def _xml(path: Path, what: str, place: str = "") -> Any:
    """The root element of an XML file of the archive, or an SSPError saying what is wrong."""
    if missing(path):
        raise SSPError(f"{what}: not found{' ' + place if place else ''}")
    if not Path(path).is_file():  # a FIFO would hang the parser, a link to /dev/zero grow it
        raise SSPError(f"{what}: not a regular file{' ' + place if place else ''}")
    try:
        return ET.parse(path).getroot()
    except ET.ParseError as e:
        raise SSPError(f"{what}: not valid XML: {e}")


def _number(text: Any, what: str, kind: Callable = float) -> Any:
    """An attribute's number, or an SSPError saying which attribute and what it held."""
    try:
        value = kind(text)
    except (TypeError, ValueError):
        raise SSPError(f"{what} = {text!r}: expected a number")
    if kind is float and not math.isfinite(value):
        raise SSPError(f"{what} = {text!r}: expected a finite number")
    return value


def _inside(base: Path, relative: str, what: str, outside: bool) -> Path:
    """``relative`` under the folder ``base``, or an SSPError: an SSP refers only to its own
    files, unless the user allowed others (``outside``, --ssp-outside-sources)."""
    target = (base / str(relative)).resolve()
    if not outside and not target.is_relative_to(base.resolve()):
        raise SSPError(f"{what} {relative!r} points outside the archive; an SSP's files are its own "
                       "(--ssp-outside-sources allows it)")
    return target




def _experiment(root: Any, data: dict, path: Path) -> tuple[float | None, dict]:
    """Start and stop time into ``data``; (the OSP base step or None, our annotation's content)."""
    de = root.find(q("ssd:DefaultExperiment"))
    base_step, ours = None, {}
    if de is not None:
        data["start_time"] = _number(de.get("startTime", 0.0), f"{path}: DefaultExperiment startTime")
        if de.get("stopTime") is not None:
            data["stop_time"] = _number(de.get("stopTime"), f"{path}: DefaultExperiment stopTime")
        for ann in de.findall(f"{q('ssd:Annotations')}/{q('ssc:Annotation')}"):
            if ann.get("type") == OSP:
                fs = ann.find(f"{q('osp:Algorithm')}/{q('osp:FixedStepAlgorithm')}")
                if fs is not None:
                    base_step = _number(fs.get("baseStepSize"), f"{path}: osp:FixedStepAlgorithm baseStepSize")
            elif ann.get("type") == OURS:
                element = ann.find(q("tdc:Scenario"))
                text = element.text if element is not None else ann.text  # the text alone: archives before 2026-12
                try:
                    ours = json.loads(text or "{}")
                except ValueError as e:
                    raise SSPError(f"{path}: the {OURS} annotation is not JSON: {e}")
    return base_step, ours
