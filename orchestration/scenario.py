"""The scenario format (docs/scenarios.md): YAML read by the hardened reader (yamlio.py),
checked against ``scenario_schema.json``, with ``extends:``, the FMU-swap map and
command-line ``--set`` overrides. Resolution against the FMUs is resolve.py's.

    scenario = load(path, overrides)    # a Scenario: merged data, where each key came from
    structure = resolve(scenario)       # orchestration.resolve: checked against the FMUs

Every problem is a ``ScenarioError`` (bad input): one line naming the file, the line
where it is known, the key, and what was expected.
"""
from __future__ import annotations

import copy
import json
import re
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable

from .errors import ScenarioError
from .yamlio import check, close, load_yaml, missing, parse_yaml

SCHEMA = json.loads((Path(__file__).with_name("scenario_schema.json")).read_text())
TOP_KEYS = list(SCHEMA["properties"])
COMPONENT_KEYS = list(SCHEMA["properties"]["components"]["additionalProperties"]["properties"])

NAME = re.compile(r"^[A-Za-z0-9_.+-]+$")  # a run's name: it names its folder under results/


Swap = dict  # {absolute FMU path: absolute FMU path}: FMU files swapped for others wherever a scenario names them


def load_mapping(path: Path, what: str = "scenario") -> tuple[dict, dict]:
    """(data, lines) of a YAML file that must be a mapping of keys."""
    data, lines = load_yaml(path, what)
    if not isinstance(data, dict):
        raise ScenarioError(f"{path}: a {what} is a YAML mapping of keys, not {type(data).__name__}")
    return data, lines


def _merge(base: dict, over: dict) -> dict:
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

    def __init__(self) -> None:
        self.origin: dict = {}

    def add(self, file: Path | str, lines: dict) -> None:
        for p, line in lines.items():
            self.origin[p] = (file, line)

    def where(self, path: Iterable, fallback: Path | str) -> str:
        path = tuple(path)
        while path and path not in self.origin:
            path = path[:-1]
        file, line = self.origin.get(path, (fallback, None))
        return f"{file}:{line}" if line else f"{file}"


def check_schema(data: dict, file: Path | str, source: Source) -> None:
    """The merged scenario against ``scenario_schema.json``; a key's line is where the file
    that gave it (or its ``extends`` parent) has it."""
    check(data, SCHEMA, lambda path: source.where(path, file))


def _load_merged(path: Path, seen: list, cache: dict, swap: Swap) -> tuple[dict, Source]:
    """A file merged over its ``extends`` parents, FMU paths made absolute; no checks yet
    (a parent may be a partial scenario). Each file is read and merged once (``cache``)."""
    if path in seen:
        raise ScenarioError(f"{path}: 'extends' loops back to this file")
    if path in cache:
        data, source = cache[path]
        return copy.deepcopy(data), source
    data, lines = load_mapping(path)
    data, source = _merged(data, lines, path, seen, cache, swap)
    cache[path] = (copy.deepcopy(data), source)
    return data, source


def _merged(data: dict, lines: dict, path: Path, seen: list, cache: dict, swap: Swap) -> tuple[dict, Source]:
    """``data`` (given at ``path``, its keys at ``lines``) merged over its parents."""
    comps = data.get("components")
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
        base, psource = _load_merged(ppath, seen + [path], cache, swap)
        merged = _merge_scenarios(merged, base)
        source.origin.update(psource.origin)
    merged.pop("name", None)  # a name belongs to its own file
    data = _merge_scenarios(merged, data)
    source.add(path, lines)
    return data, source


def _resolved(path: Path, where: str) -> Path:
    """``path`` made absolute, its links followed; a loop of links is a one-line error."""
    try:
        return path.resolve()
    except (OSError, RuntimeError) as e:  # Python 3.11 raises RuntimeError for a loop
        raise ScenarioError(f"{where}: {path}: cannot be followed ({e}): a loop of symbolic links?")


def _merge_scenarios(base: dict, over: dict) -> dict:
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
    source: Source
    file: Path
    workdir: str | None = None

    def __post_init__(self) -> None:
        name = str(self.data.get("name", ""))
        if not NAME.match(name) or name in (".", ".."):
            self.close()
            raise ScenarioError(f"{self.where('name')}: name = {name!r}: a run's name is a file name (letters, "
                                f"digits, '_', '-', '.', '+'), since it names the run folder")

    def where(self, *path: Any) -> str:
        return self.source.where(path, self.file)

    def close(self) -> None:
        if self.workdir:
            shutil.rmtree(self.workdir, ignore_errors=True)
            self.workdir = None

    def __enter__(self) -> Scenario:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def load(path: Path | str, overrides: Iterable[str] = (), swap: Swap | None = None) -> Scenario:
    """The merged scenario (after ``extends`` and ``--set``), checked against the schema;
    ``swap``: FMU files swapped for others wherever a file names them (``--native``)."""
    path = Path(path).resolve()
    data, source = _load_merged(path, [], {}, swap or {})
    return _finished(data, source, path, path.stem, overrides)


def load_data(data: dict, folder: Path | str, name: str, overrides: Iterable[str] = (),
              swap: Swap | None = None) -> Scenario:
    """A scenario given as data, as a file named ``name`` in ``folder`` would give it: its
    ``extends``, FMU and input-file paths relative to ``folder``."""
    if not isinstance(data, dict):
        raise ScenarioError(f"{name}: a scenario is a mapping of keys, not {type(data).__name__}")
    where = Path(folder).resolve() / f"{name}.yaml"
    merged, source = _merged(copy.deepcopy(data), {}, where, [], {}, swap or {})
    return _finished(merged, source, where, name, overrides)


def _finished(data: dict, source: Source, path: Path, name: str, overrides: Iterable[str]) -> Scenario:
    data.setdefault("name", name)
    for item in overrides:
        apply_set(data, item)
    check_schema(data, path, source)
    return Scenario(data, source, path)


def apply_set(data: dict, item: str) -> None:
    """``--set key=value``: a top-level key (``step=0.1``, ``metrics.actual=plant.eta``)
    or a component's parameter (``plant.current[1]=0.5``, ``controller.Kp=[1,2,3,4,5,6]``)."""
    if "=" not in item:
        raise ScenarioError(f"--set {item}: expected KEY=VALUE")
    key, text = item.split("=", 1)
    apply_value(data, key, parse_yaml(text, f"--set {key}"))


def apply_value(data: dict, key: str, value: Any, what: str = "--set") -> None:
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

