"""The scenario format (docs/scenarios.md): YAML, checked against
``scenario_schema.json``, with ``extends:`` and command-line ``--set`` overrides, then
resolved against the FMUs' model descriptions.

    scenario = load(path, overrides)    # a Scenario: merged data, where each key came from
    resolved = resolve(scenario)        # checked against the FMUs; a pure function of the files

Every problem is a ``ScenarioError`` (bad input): one line naming the file, the line
where it is known, the key, and what was expected.
"""
import copy
import csv
import difflib
import io
import json
import math
import os
import re
import shutil
import stat
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from . import archive
from .errors import BadInput
from .fmi import arrays
from .text import printable

SCHEMA = json.loads((Path(__file__).with_name("scenario_schema.json")).read_text())
TOP_KEYS = list(SCHEMA["properties"])
COMPONENT_KEYS = list(SCHEMA["properties"]["components"]["additionalProperties"]["properties"])
INDEXED = re.compile(r"^(.*)\[(\d+)\]$")
COMPONENT_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


class ScenarioError(BadInput):
    pass


NAME = re.compile(r"^[A-Za-z0-9_.+-]+$")  # a run's name: it names its folder under results/


def close(word, options, n=1):
    m = difflib.get_close_matches(word, list(options), n=n, cutoff=0.5)
    return f" (did you mean {' or '.join(repr(x) for x in m)}?)" if m else ""


# -- YAML with line numbers ------------------------------------------------------

# Limits on what a scenario file may be (docs/scenarios.md): beyond them it is refused.
MAX_FILE_BYTES = 1 << 20   # a scenario file is text of at most 1 MiB
MAX_VALUES = 100_000       # YAML values, counted after aliases are expanded
MAX_DEPTH = 50             # levels of nesting
MAX_DIGITS = 30            # digits of an integer


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader, reading floats as YAML 1.2 does (``1e-3``, ``1e12``: numbers)."""


_Loader.add_implicit_resolver("tag:yaml.org,2002:float", re.compile(r"""^[-+]?(?:
    [0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+ | \.[0-9_]+[eE][-+]?[0-9]+)$""", re.X), list("-+0123456789."))


def read_text(path, what="scenario"):
    """A small regular file's text, or a ScenarioError saying why not (a device, a folder,
    too large, not UTF-8)."""
    path = Path(path)
    try:
        info = path.stat()
        if not stat.S_ISREG(info.st_mode):
            raise ScenarioError(f"{path}: not a regular file; a {what} is a text file")
        if info.st_size > MAX_FILE_BYTES:
            raise ScenarioError(f"{path}: {info.st_size} bytes; a {what} file is at most {MAX_FILE_BYTES} bytes")
        return path.read_bytes().decode("utf-8")
    except OSError as e:
        raise ScenarioError(f"{path}: cannot read the {what}: {e.strerror}")
    except UnicodeDecodeError as e:
        raise ScenarioError(f"{path}: not UTF-8 text (byte {e.start} is 0x{e.object[e.start]:02x})")


FMU_MAP = "TDC_COSIM_FMU_MAP"


def fmu_map():
    """FMU files swapped for others wherever a scenario names them: the environment variable
    TDC_COSIM_FMU_MAP, a JSON object of absolute paths {"/a/X.fmu": "/b/X.fmu"}. A tool sets
    it for a whole command, its worker processes included (orchestrate.py --native does)."""
    text = os.environ.get(FMU_MAP)
    if not text:
        return {}
    try:
        swap = json.loads(text)
    except ValueError as e:
        raise ScenarioError(f"environment variable {FMU_MAP}: not JSON: {e}")
    if not isinstance(swap, dict) or not all(isinstance(k, str) and isinstance(v, str) for k, v in swap.items()):
        raise ScenarioError(f"environment variable {FMU_MAP}: expected a JSON object of FMU paths")
    return swap


def missing(path):
    """No file at ``path`` (a name too long for the file system is none either: exists()
    raises there)."""
    try:
        return not Path(path).exists()
    except OSError:
        return True


def parse_yaml(text, where):
    """YAML text as plain data, refusing what would hang or explode a reader."""
    return _parse(text, where)[0]


def _parse(text, where):
    try:
        node = yaml.compose(text, Loader=_Loader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        problem = getattr(e, "problem", None) or getattr(e, "reason", None) or str(e)  # ReaderError: reason
        at = f" at character {e.position}" if isinstance(e, yaml.reader.ReaderError) else ""
        raise ScenarioError(f"{where}{f':{mark.line + 1}' if mark else ''}: YAML syntax error: "
                            f"{' '.join(str(problem).split())}{at}")
    except RecursionError:
        raise ScenarioError(f"{where}: nested too deeply (at most {MAX_DEPTH} levels)")
    lines, count = {}, [0]

    def walk(n, p):
        count[0] += 1
        line = n.start_mark.line + 1
        if count[0] > MAX_VALUES:
            raise ScenarioError(f"{where}:{line}: more than {MAX_VALUES} values once YAML aliases are expanded")
        if len(p) > MAX_DEPTH:
            raise ScenarioError(f"{where}:{line}: nested too deeply (at most {MAX_DEPTH} levels)")
        lines[p] = line
        if isinstance(n, yaml.MappingNode):
            for k, v in n.value:
                if not (isinstance(k, yaml.ScalarNode) and k.tag.endswith(":str")):
                    raise ScenarioError(f"{where}:{k.start_mark.line + 1}: the key {k.value!r} is not text (YAML reads "
                                        f"it as {k.tag.rsplit(':', 1)[-1]}); quote it")
                if p + (k.value,) in lines:  # YAML keeps the last silently: a typo'd copy would win
                    raise ScenarioError(f"{where}:{k.start_mark.line + 1}: the key {k.value!r} is given twice (first "
                                        f"at line {lines[p + (k.value,)]})")
                lines[p + (k.value,)] = k.start_mark.line + 1
                walk(v, p + (k.value,))
        elif isinstance(n, yaml.SequenceNode):
            for i, v in enumerate(n.value):
                walk(v, p + (i,))
        elif n.tag.endswith(":int") and len(n.value.lstrip("+-")) > MAX_DIGITS:
            raise ScenarioError(f"{where}:{line}: an integer of {len(n.value)} digits (at most {MAX_DIGITS})")
    if node is not None:
        walk(node, ())
    try:
        return yaml.load(text, Loader=_Loader), lines
    except yaml.YAMLError as e:  # a tag it has no constructor for (!!python/object:...), say
        mark = getattr(e, "problem_mark", None)
        raise ScenarioError(f"{where}{f':{mark.line + 1}' if mark else ''}: YAML: "
                            f"{' '.join(str(getattr(e, 'problem', None) or e).split())}")


def load_yaml(path):
    """(data, lines): plain Python data and {key path tuple: line number}."""
    data, lines = _parse(read_text(path), path)
    if not isinstance(data, dict):
        raise ScenarioError(f"{path}: a scenario is a YAML mapping of keys, not {type(data).__name__}")
    return data, lines


def _merge(base, over):
    """``over`` on top of ``base``: mappings merge key by key, anything else replaces;
    ``null`` removes an inherited key."""
    out = copy.deepcopy(base)
    for k, v in over.items():
        if v is None:
            out.pop(k, None)
            continue
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else copy.deepcopy(v)
    return out


class Source:
    """Where each key came from, for messages: {path tuple: (file, line)}."""

    def __init__(self):
        self.origin = {}

    def add(self, file, lines):
        for p, line in lines.items():
            self.origin[p] = (file, line)

    def where(self, path, fallback):
        path = tuple(path)
        while path and path not in self.origin:
            path = path[:-1]
        file, line = self.origin.get(path, (fallback, None))
        return f"{file}:{line}" if line else f"{file}"


def check_schema(data, file, source):
    import jsonschema
    validator = jsonschema.Draft202012Validator(SCHEMA)
    errors = sorted(validator.iter_errors(data), key=lambda e: list(e.absolute_path))
    if not errors:
        return
    e = errors[0]
    path = list(e.absolute_path)
    key = ".".join(str(p) for p in path) or "(top level)"
    if e.validator == "additionalProperties":
        known = list(e.schema.get("properties", {}))
        extra = [k for k in e.instance if k not in known]
        raise ScenarioError(f"{source.where(path + extra[:1], file)}: unknown key '{'.'.join(map(str, path + extra[:1]))}'"
                            f"{close(extra[0], known)}; expected one of {known}")
    if e.validator == "required":
        raise ScenarioError(f"{source.where(path, file)}: {key}: {e.message}")
    if e.validator == "oneOf" and path and path[0] == "connections":
        raise ScenarioError(f"{source.where(path, file)}: {key}: a connection is 'comp.output -> comp.input' "
                            f"or {{from: comp.output, to: comp.input, factor: .., offset: ..}}, not {e.instance!r}")
    raise ScenarioError(f"{source.where(path, file)}: {key}: {e.message}")


def _load_merged(path, seen, cache):
    """A file merged over its ``extends`` parents, FMU paths made absolute; no checks yet
    (a parent may be a partial scenario). Each file is read and merged once (``cache``)."""
    if path in seen:
        raise ScenarioError(f"{path}: 'extends' loops back to this file")
    if path in cache:
        data, source = cache[path]
        return copy.deepcopy(data), source
    data, lines = load_yaml(path)
    comps = data.get("components")
    swap = fmu_map()
    for cname, comp in (comps.items() if isinstance(comps, dict) else []):
        for key in ("fmu", "input_file"):  # paths are relative to the file that gives them
            if isinstance(comp, dict) and key in comp:
                at = f"{path}:{lines.get(('components', cname, key), '?')}: components.{cname}.{key}"
                comp[key] = str(_resolved(path.parent / str(comp[key]), at))
        if isinstance(comp, dict) and comp.get("fmu") in swap:
            comp["fmu"] = swap[comp["fmu"]]
    parents = data.pop("extends", [])
    parents = [parents] if isinstance(parents, str) else parents
    if not isinstance(parents, list):
        raise ScenarioError(f"{path}:{lines.get(('extends',), '?')}: extends: expected a file or a list of files")
    merged, source = {}, Source()
    for i, parent in enumerate(parents):
        line = lines.get(("extends", i), lines.get(("extends",), "?"))
        ppath = _resolved(path.parent / str(parent), f"{path}:{line}: extends")
        if missing(ppath):
            raise ScenarioError(f"{path}:{line}: extends: no file {ppath}")
        base, psource = _load_merged(ppath, seen + [path], cache)
        merged = _merge_scenarios(merged, base)
        source.origin.update(psource.origin)
    merged.pop("name", None)  # a name belongs to its own file
    data = _merge_scenarios(merged, data)
    source.add(path, lines)
    cache[path] = (copy.deepcopy(data), source)
    return data, source


def _resolved(path, where):
    """``path`` made absolute, its links followed; a loop of links is a one-line error."""
    try:
        return path.resolve()
    except (OSError, RuntimeError) as e:  # Python 3.11 raises RuntimeError for a loop
        raise ScenarioError(f"{where}: {path}: cannot be followed ({e}): a loop of symbolic links?")


def _merge_scenarios(base, over):
    """``_merge``, except that a component given another FMU is replaced whole: the
    parent's parameters for a different FMU are not inherited."""
    base = copy.deepcopy(base)
    comps = over.get("components")
    for cname, comp in (comps.items() if isinstance(comps, dict) else []):
        inherited = (base.get("components") or {}).get(cname)
        if isinstance(comp, dict) and isinstance(inherited, dict) and "fmu" in comp \
                and comp["fmu"] != inherited.get("fmu"):
            del base["components"][cname]
    return _merge(base, over)


@dataclass
class Scenario:
    """A scenario as loaded: its data after ``extends`` and ``--set``, where each key came
    from, its file; ``workdir``, a temporary folder its FMUs were unpacked into (an SSP
    archive), removed by ``close()``."""
    data: dict
    source: "Source"
    file: Path
    workdir: str = None

    def __post_init__(self):
        name = str(self.data.get("name", ""))
        if not NAME.match(name) or name in (".", ".."):
            self.close()
            raise ScenarioError(f"{self.where('name')}: name = {name!r}: a run's name is a file name (letters, "
                                f"digits, '_', '-', '.', '+'), since it names the run folder")

    def where(self, *path):
        return self.source.where(path, self.file)

    def close(self):
        if self.workdir:
            shutil.rmtree(self.workdir, ignore_errors=True)
            self.workdir = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def load(path, overrides=()):
    """The merged scenario (after ``extends`` and ``--set``), checked against the schema."""
    path = Path(path).resolve()
    data, source = _load_merged(path, [], {})
    data.setdefault("name", path.stem)
    for item in overrides:
        apply_set(data, item)
    check_schema(data, path, source)
    return Scenario(data, source, path)


def apply_set(data, item):
    """``--set key=value``: a top-level key (``step=0.1``, ``metrics.actual=plant.eta``)
    or a component's parameter (``plant.current[1]=0.5``, ``controller.Kp=[1,2,3,4,5,6]``)."""
    if "=" not in item:
        raise ScenarioError(f"--set {item}: expected KEY=VALUE")
    key, text = item.split("=", 1)
    apply_value(data, key, parse_yaml(text, f"--set {key}"))


def apply_value(data, key, value, what="--set"):
    """``apply_set`` with the value given as data (a campaign's runs set theirs so)."""
    head, _, rest = key.partition(".")
    comps = data.get("components") or {}
    if head in comps and rest:
        if rest in COMPONENT_KEYS and rest != "parameters":
            comps[head][rest] = value
        else:
            comps[head].setdefault("parameters", {})[rest] = value
    elif head in TOP_KEYS:
        target = data
        parts = key.split(".")
        for p in parts[:-1]:
            target = target.setdefault(p, {})
        target[parts[-1]] = value
    else:
        raise ScenarioError(f"{what} {key}: neither a scenario key nor a component"
                            f"{close(head, TOP_KEYS + list(comps))}")


# -- resolution against the FMUs ---------------------------------------------------

@dataclass
class Connection:
    src: str
    src_var: str
    dst: str
    dst_var: str
    factor: float = 1.0
    offset: float = 0.0


@dataclass
class Resolved:
    """A scenario checked against the FMUs: everything the runner needs, scalar by scalar."""
    name: str
    file: str
    data: dict
    start_time: float
    step: float
    n_steps: int
    algorithm: str
    order: list
    fmus: dict          # component -> Path
    step_multiples: dict
    values: dict        # component -> {variable: value}
    connections: list   # [Connection]
    record: list        # [(component, variable)]
    metrics: dict       # {"actual": [(c, v)] * 6, ...}
    seed: int = None
    model_descriptions: dict = field(default_factory=dict)
    sampled: dict = field(default_factory=dict)      # component -> bool (algorithm.py)
    input_tables: dict = field(default_factory=dict) # component -> (input names, values at every tick)
    interfaces: dict = field(default_factory=dict)   # component -> co-simulation | model-exchange
    solvers: dict = field(default_factory=dict)      # component -> {tolerance, max_step} (model exchange)
    shapes: dict = field(default_factory=dict)       # component -> {FMI 3.0 array: shape}
    feedthrough: dict = field(default_factory=dict)  # component -> {output: [inputs it depends on directly]}
    runs_in: dict = field(default_factory=dict)      # component -> master | sandbox | process (orchestration/remote)


class Element:
    """One element of an FMI 3.0 array variable, seen as a scalar variable of its own name."""

    def __init__(self, variable, name, index, size):
        self.variable, self.name, self.index, self.size = variable, name, index, size

    def __getattr__(self, attribute):
        return getattr(self.variable, attribute)


class _Names:
    """Variables of one component's FMU, with vector shorthand: structured names
    ``eta[1]``.. (FMI 2.0) and the elements of FMI 3.0 arrays (fmi/arrays.py)."""

    def __init__(self, cname, md, shape_of=None):
        self.cname = cname
        self.shape_of = shape_of or {}
        self.vars, self.arrays = {}, {}
        for name, (v, i, size) in arrays.elements(md, self.shape_of).items():
            self.vars[name] = v if v.name == name else Element(v, name, i, size)
        for v in md.modelVariables:
            if v.name in self.shape_of:
                self.arrays[v.name] = arrays.element_names(v.name, self.shape_of[v.name])
        self.vectors = {}
        for v in md.modelVariables:
            m = INDEXED.match(v.name)
            if m:
                self.vectors.setdefault(m.group(1), []).append(int(m.group(2)))

    def expand(self, var):
        """['x'] for a scalar, ['eta[1]', .., 'eta[6]'] for a vector or an array, or None."""
        if var in self.arrays:
            return self.arrays[var]
        if var in self.vars:
            return [var]
        if var in self.vectors:
            return [f"{var}[{i}]" for i in sorted(self.vectors[var])]
        return None

    def base(self, name):
        """The FMU variable a name belongs to (an array for its elements)."""
        v = self.vars.get(name)
        return v.variable.name if isinstance(v, Element) else name

    def suggest(self, var):
        return close(var, list(self.vars) + list(self.vectors) + list(self.arrays), n=3)


def _signal(spec, names, where, what):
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


def resolve(scenario):
    """The scenario checked against its FMUs' model descriptions (read, never built)."""
    data, where = scenario.data, scenario.where
    start, step, n = _clock(data, where)
    fmus, mds, names, multiples, interfaces, solvers = _components(data["components"], n, where)
    values = _values(data, names, where)
    _sample_periods(data["components"], names, values, step, multiples, where)
    connections, driven = _connections(data, names, where)
    tables = _input_tables(data, names, driven, start, step, n, values, where)
    metrics = _metrics(data, names, where)
    record = _record(data, names, mds, metrics, driven, where)
    _check_size(data, n, len(record), where)
    algorithm = data.get("algorithm", "gauss-seidel")
    sampled = {c: bool(comp.get("sampled", declares_sampled(fmus[c]))) for c, comp in data["components"].items()}
    feedthrough = {c: {e: deps for out, deps in direct_inputs(md).items() for e in names[c].expand(out)}
                   for c, md in mds.items()}
    return Resolved(name=str(data["name"]), file=str(scenario.file), data=data, start_time=start, step=step,
                    n_steps=n, algorithm=algorithm,
                    order=_order(data, algorithm, connections, sampled, feedthrough, where),
                    fmus=fmus, step_multiples=multiples, values=values, connections=connections,
                    record=record, metrics=metrics,
                    seed=data.get("seed"), model_descriptions=mds, sampled=sampled, feedthrough=feedthrough,
                    input_tables=tables, interfaces=interfaces, solvers=solvers,
                    shapes={c: n.shape_of for c, n in names.items()},
                    runs_in={c: comp.get("runs_in", "master") for c, comp in data["components"].items()})


SAMPLED_TOOL = "org.tdc-cosim"  # the vendor annotation by which this project's FMUs say they are sampled


def declares_sampled(path):
    """Whether the FMU's model description says, in a <VendorAnnotations><Tool name=
    "org.tdc-cosim"><Sampled/> element (FMI 3.0: <Annotations><Annotation type=...>), that
    its outputs after doStep(t, H) are its sample of t (docs/interfaces.md). FMI has no
    attribute for it; other FMUs follow FMI."""
    import zipfile
    from xml.etree import ElementTree as ET
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    return (root.find(f"VendorAnnotations/Tool[@name='{SAMPLED_TOOL}']/Sampled") is not None
            or root.find(f"Annotations/Annotation[@type='{SAMPLED_TOOL}']/Sampled") is not None)


def direct_inputs(md):
    """{output: [the inputs it depends on directly]} from ModelStructure (FMI 2 Outputs, FMI 3
    Output). FMI 2.0.4 section 2.2.8 (fmi2VariableDependency.xsd; FMI 3.0's fmi3Unknown
    alike): an output without a 'dependencies' attribute depends on every known, one with an
    empty list on none; every listed input is a direct dependency. 'dependenciesKind' says only how (dependent: no
    particular structure; constant, fixed, tunable, discrete: a factor c * u, p * u or d * u
    whose factor is known at the named time), never whether: an output of any kind follows
    its input at the same communication point."""
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    out = {}
    for u in md.outputs:
        deps = inputs if u.dependencies is None else [d.name for d in u.dependencies if d.causality == "input"]
        if deps:
            out[u.variable.name] = deps
    return out


LIMITS = {"max_steps": 10_000_000, "max_recorded_values": 200_000_000}  # raised by a scenario's 'limits:'


def _check_size(data, n, columns, where):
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


def _clock(data, where):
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


def _components(comps, n, where):
    from fmpy import read_model_description
    fmus, mds, names, multiples, interfaces, solvers = {}, {}, {}, {}, {}, {}
    for cname, comp in comps.items():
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
            md = read_model_description(str(path))
        except Exception as e:
            raise ScenarioError(f"{w}: components.{cname}.fmu: {path} is not a readable FMU: {e}")
        interfaces[cname] = _interface(cname, comp, path, md, where)
        solvers[cname] = _solver(cname, comp, interfaces[cname], where)
        try:
            shape_of = arrays.shapes(md, comp.get("parameters") or {})
        except (TypeError, ValueError) as e:
            raise ScenarioError(f"{where('components', cname, 'parameters')}: components.{cname}: an array size "
                                f"from a structural parameter is not a whole number: {e}")
        fmus[cname], mds[cname], names[cname] = path, md, _Names(cname, md, shape_of)
        sm = comp.get("step_multiple", 1)
        w = where("components", cname, "step_multiple")
        if isinstance(sm, bool) or not isinstance(sm, int) or sm < 1:
            raise ScenarioError(f"{w}: components.{cname}.step_multiple = {sm!r}: expected a whole number >= 1")
        if n % sm:
            raise ScenarioError(f"{w}: components.{cname}.step_multiple = {sm}: the run's {n} steps are not a "
                                f"whole number of steps of this component")
        multiples[cname] = sm
    _check_once_per_process(fmus, mds, interfaces, where, comps)
    return fmus, mds, names, multiples, interfaces, solvers


INTERFACES = ("co-simulation", "model-exchange")


def interface_element(md, interface):
    """The model description's <CoSimulation> or <ModelExchange>."""
    return md.coSimulation if interface == "co-simulation" else md.modelExchange


def _interface(cname, comp, path, md, where):
    """The interface the entry asks for, else co-simulation where the FMU has it."""
    w = where("components", cname, "interface")
    interface = comp.get("interface") or ("co-simulation" if md.coSimulation is not None else "model-exchange")
    if interface not in INTERFACES:
        raise ScenarioError(f"{w}: components.{cname}.interface = {interface!r}: expected one of {list(INTERFACES)}")
    if interface_element(md, interface) is None:
        raise ScenarioError(f"{where('components', cname, 'fmu')}: components.{cname}.fmu: {path} has no "
                            f"{interface} interface")
    return interface


def _solver(cname, comp, interface, where):
    """A model-exchange component's integrator settings: tolerance and max_step."""
    given = comp.get("solver") or {}
    w = where("components", cname, "solver")
    if given and interface != "model-exchange":
        raise ScenarioError(f"{w}: components.{cname}.solver: only a model-exchange component has a solver")
    for key, value in given.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
            raise ScenarioError(f"{w}: components.{cname}.solver.{key} = {value!r}: expected a positive number")
    return {k: float(v) for k, v in given.items()}


def _values(data, names, where):
    """component -> {variable: typed value}, vector shorthand expanded; the scenario's seed
    given to every 'seed' parameter not set."""
    values = {}
    for cname, comp in data["components"].items():
        vals = {}
        for var, value in (comp.get("parameters") or {}).items():
            key = f"components.{cname}.parameters.{var}"
            w = where("components", cname, "parameters", var)
            expanded = names[cname].expand(var)
            if expanded is None:
                raise ScenarioError(f"{w}: {key}: '{cname}' has no variable '{var}'{names[cname].suggest(var)}")
            if isinstance(value, list) and value and all(isinstance(row, list) for row in value):
                shape = names[cname].shape_of.get(var)  # a 2-D array, row by row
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
                mv = names[cname].vars[v_name]
                if mv.causality not in ("parameter", "structuralParameter", "input"):
                    raise ScenarioError(f"{w}: {key}: '{v_name}' is {mv.causality} ({mv.variability}); only "
                                        f"parameters and inputs take values")
                vals[v_name] = _typed(v_value, mv, w, key)
        values[cname] = vals
    seed = data.get("seed")
    if seed is not None:
        for cname in data["components"]:
            if "seed" in names[cname].vars and "seed" not in values[cname]:
                values[cname]["seed"] = seed
    return values


SAMPLE_PERIOD_PARAMETER = "sample_period"  # what this project's sampled FMUs call it


def _sample_periods(comps, names, values, step, multiples, where):
    """lambda once: a sampled component's period is the macro step times its step multiple.
    The master sets the component's period parameter (``sample_period_parameter``, default
    'sample_period' where the FMU has one; ``false`` for none) to it; a value the scenario
    gives must agree."""
    for cname, comp in comps.items():
        explicit = "sample_period_parameter" in comp
        param = comp.get("sample_period_parameter", SAMPLE_PERIOD_PARAMETER)
        if param is False:
            continue
        w = where("components", cname, "sample_period_parameter")
        mv = names[cname].vars.get(param) if isinstance(param, str) else None
        if mv is None or mv.causality != "parameter" or not _is_real(mv):
            if explicit:
                raise ScenarioError(f"{w}: components.{cname}.sample_period_parameter = {param!r}: expected a Real "
                                    f"parameter of the FMU{names[cname].suggest(str(param))}, or false")
            continue
        period = step * multiples[cname]
        given = values[cname].get(param)
        if given is not None and abs(given - period) > 1e-9 * period:
            raise ScenarioError(f"{where('components', cname, 'parameters', param)}: components.{cname}.parameters."
                                f"{param} = {given:g} s, but the component steps every {period:g} s (step "
                                f"{step:g} s x step_multiple {multiples[cname]}); state the period once, as 'step' "
                                f"(and step_multiple), and leave {param} out")
        values[cname][param] = period if given is None else given


def _connections(data, names, where):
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
        factors = _per_element(factor, len(s_vars), w, "factor")
        offsets = _per_element(offset, len(s_vars), w, "offset")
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


def _input_tables(data, names, driven, start, step, n, values, where):
    """Each component's ``input_file`` (the FMI cross-check layout: a header of names, time
    first, then one row per time) resampled at every tick t_k: continuous Real inputs
    interpolated linearly, the others held from the last row at or before t_k (at a time
    given twice, the later row); before the first row and after the last, held. Its
    values at t_0 are also the inputs' start values."""
    tables = {}
    for cname, comp in data["components"].items():
        if "input_file" not in comp:
            continue
        key, w = f"components.{cname}.input_file", where("components", cname, "input_file")
        path = Path(comp["input_file"])
        try:
            text = read_text(path, "input")  # a regular file of a bounded size: never a FIFO or a device
        except ScenarioError as e:
            raise ScenarioError(f"{w}: {key}: {e}")
        header = next(csv.reader(io.StringIO(text)), [])
        try:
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
            mv = names[cname].vars.get(name)
            if mv is None or mv.causality != "input":
                raise ScenarioError(f"{w}: {key}: {path}: column '{name}' names no input of '{cname}'"
                                    f"{names[cname].suggest(name)}")
            if mv.type in TEXT:
                raise ScenarioError(f"{w}: {key}: {path}: column '{name}': {mv.type} inputs do not come from files")
            if (cname, name) in driven:
                raise ScenarioError(f"{w}: {key}: {path}: column '{name}': the input is driven by {driven[(cname, name)]}")
        ticks = start + np.arange(n + 1) * step
        last = np.clip(np.searchsorted(t, ticks, side="right") - 1, 0, len(t) - 1)  # the row at or before t_k
        columns = []
        for j, name in enumerate(header[1:], 1):
            held = rows[last, j]
            mv = names[cname].vars[name]
            if _is_real(mv) and mv.variability == "continuous":
                after = np.minimum(last + 1, len(t) - 1)
                span = t[after] - t[last]
                frac = np.where((span > 0) & (ticks > t[last]), (ticks - t[last]) / np.where(span > 0, span, 1.0), 0.0)
                held = held + frac * (rows[after, j] - held)
            columns.append(held)
            values[cname][name] = _typed(_number(held[0], mv), mv, w, key)
        tables[cname] = (header[1:], np.column_stack(columns))
    return tables


def _number(x, mv):
    """A table value as the variable's kind of number."""
    if mv.type == "Boolean":
        return bool(x)
    return float(x) if _is_real(mv) else int(round(x))


def _order(data, algorithm, connections, sampled, feedthrough, where):
    """The order given, or under Gauss-Seidel the one the connections imply: each component
    after the sampled components it reads and the feedthrough outputs it reads (algorithm.py)."""
    from .algorithm import OrderError, derive_order
    comps, order = data["components"], data.get("order")
    if order is None and algorithm == "gauss-seidel":
        constraints = [(c.src, c.dst, f"{c.src}.{c.src_var} -> {c.dst}.{c.dst_var}") for c in connections
                       if sampled[c.src] or c.src_var in feedthrough[c.src]]
        loops = [label for s, d, label in constraints if s == d and not sampled[s]]
        try:
            if loops:
                raise OrderError(f"the connection {loops[0]} feeds an output back into an input it depends on "
                                 f"directly: an algebraic loop")
            return derive_order(list(comps), [x for x in constraints if x[0] != x[1]])
        except OrderError as e:
            raise ScenarioError(f"{where('connections')}: {e}")
    if order is not None:
        unknown = [c for c in order if c not in comps]
        if unknown:
            raise ScenarioError(f"{where('order')}: order: no component '{unknown[0]}'{close(unknown[0], comps)}")
        if sorted(order) != sorted(comps):
            missing = [c for c in comps if c not in order]
            raise ScenarioError(f"{where('order')}: order must list every component once; missing {missing}")
    return order


def _metrics(data, names, where):
    metrics = {}
    for key, spec in (data.get("metrics") or {}).items():
        c, vs = _signal(spec, names, where("metrics", key), f"metrics.{key}")
        if len(vs) != 6:
            raise ScenarioError(f"{where('metrics', key)}: metrics.{key} = {spec}: expected a 6-vector")
        metrics[key] = [(c, v) for v in vs]
    return metrics


def _record(data, names, mds, metrics, driven, where):
    if "record" in data:
        record = []
        for i, spec in enumerate(data["record"]):
            c, vs = _signal(spec, names, where("record", i), "record")
            record += [(c, v) for v in vs]
    else:  # every output a CSV column can hold
        record = [(c, e) for c in data["components"] for v in mds[c].modelVariables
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


REALS = ("Real", "Float64", "Float32")
INTEGERS = ("Integer", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64")
TEXT = ("String", "Binary")
# FMI 2.0 and 3.0 names of one type: a connection between them needs no conversion
SAME = {"Real": "Float64", "Integer": "Int32"}
INTEGER_RANGE = {"Int8": (-2 ** 7, 2 ** 7 - 1), "UInt8": (0, 2 ** 8 - 1), "Int16": (-2 ** 15, 2 ** 15 - 1),
                 "UInt16": (0, 2 ** 16 - 1), "Int32": (-2 ** 31, 2 ** 31 - 1), "Integer": (-2 ** 31, 2 ** 31 - 1),
                 "UInt32": (0, 2 ** 32 - 1), "Int64": (-2 ** 63, 2 ** 63 - 1), "UInt64": (0, 2 ** 64 - 1),
                 "Enumeration": (-2 ** 63, 2 ** 63 - 1)}


def _is_real(v):
    return v.type in REALS


def connectable(src, dst, factor=1.0, offset=0.0):
    """None if src may drive dst (docs/scenarios.md: the same type; an integer into a Real
    or Float64, a Float32 into a Float64, converted by value), else why not."""
    s, d = SAME.get(src.type, src.type), SAME.get(dst.type, dst.type)
    if "Binary" in (s, d):
        return "Binary variables are not connected"
    if s != d and not ((src.type in INTEGERS and d == "Float64") or (s == "Float32" and d == "Float64")):
        return ("only the same type is connected, or an integer into a Real/Float64 and a Float32 into a "
                "Float64 (docs/scenarios.md)")
    if (factor != 1.0 or offset != 0.0) and d not in ("Float64", "Float32"):
        return "a factor or offset needs a Real destination"
    return None


def typed(value, mv, where, key):
    """``value`` as variable ``mv`` takes it, or a ScenarioError naming ``key``."""
    return _typed(value, mv, where, key)


def _typed(value, mv, where, key):
    if isinstance(value, (dict, list)):
        raise ScenarioError(f"{where}: {key}: expected a single value for {mv.name}, got {value!r}")
    if _is_real(mv):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ScenarioError(f"{where}: {key}: {mv.name} is Real; {value!r} is not a number")
        return float(value)
    if mv.type in INTEGER_RANGE:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ScenarioError(f"{where}: {key}: {mv.name} is {mv.type}; {value!r} is not a whole number")
        lo, hi = INTEGER_RANGE[mv.type]
        if not lo <= value <= hi:
            raise ScenarioError(f"{where}: {key}: {mv.name} is {mv.type}; {value} is outside [{lo}, {hi}]")
        return value
    if mv.type == "Boolean":
        if not isinstance(value, bool):
            raise ScenarioError(f"{where}: {key}: {mv.name} is Boolean; expected true or false")
        return value
    if mv.type == "Binary":  # hex digits ("0a ff"), or bytes (YAML !!binary)
        if isinstance(value, bytes):
            return value
        try:
            return bytes.fromhex(str(value))
        except ValueError:
            raise ScenarioError(f"{where}: {key}: {mv.name} is Binary; expected hex digits (e.g. '0a1b') or "
                                f"!!binary, not {value!r}")
    return str(value)


def _per_element(x, n, where, what):
    values = x if isinstance(x, list) else [x] * n
    if len(values) != n:
        raise ScenarioError(f"{where}: {what}: {len(values)} values for {n} connected signals")
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in values):
        raise ScenarioError(f"{where}: {what}: expected finite numbers, not {x!r}")
    return [float(v) for v in values]


def _check_once_per_process(fmus, mds, interfaces, where, components):
    seen = {}
    for cname, path in fmus.items():
        if components[cname].get("runs_in", "master") != "master":
            continue  # a process of its own
        if interface_element(mds[cname], interfaces[cname]).canBeInstantiatedOnlyOncePerProcess:
            key = path.resolve()
            if key in seen:
                raise ScenarioError(f"{where('components', cname, 'fmu')}: components.{cname}: {path.name} declares "
                                    f"canBeInstantiatedOnlyOncePerProcess, and '{seen[key]}' already uses it")
            seen[key] = cname
