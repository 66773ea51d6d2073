"""The hardened YAML reader and the one checker every configuration format of the project
shares (scenarios, campaigns, reports, vehicle files, validation maps and suites): a small
regular UTF-8 file, PyYAML's safe loader with YAML 1.2 floats, bounds on aliases, depth and
digits, a key given twice refused; then the format's JSON schema. Every problem is one line
naming the file, the line and the key. It imports nothing of the master: ``fmus/`` and
``study/`` read their files with it.

    data, lines = load_yaml(path, "campaign")     # and {key path: line number}
    check(data, SCHEMA, located(path, lines))     # the format's schema, one-line errors
    data = load_checked(path, SCHEMA, "map")      # both
"""
from __future__ import annotations

import difflib
import functools
import re
import stat
from pathlib import Path
from typing import Any, Callable, Iterable

import yaml

from .errors import BadInput, ScenarioError


def close(word: str, options: Iterable[str], n: int = 1) -> str:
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


def read_text(path: Path | str, what: str = "scenario") -> str:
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


def missing(path: Path | str) -> bool:
    """No file at ``path`` (a name too long for the file system is none either: exists()
    raises there)."""
    try:
        return not Path(path).exists()
    except OSError:
        return True


def parse_yaml(text: str, where: Path | str, text_keys: bool = True) -> Any:
    """YAML text as plain data, refusing what would hang or explode a reader."""
    return _parse(text, where, text_keys)[0]


def _parse(text: str, where: Path | str, text_keys: bool = True) -> tuple[Any, dict]:
    """(data, lines); ``text_keys``: every mapping key must be text (a scenario's: YAML
    would read an unquoted ``true:`` or ``3:`` as another type)."""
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

    def walk(n: yaml.Node, p: tuple) -> None:
        count[0] += 1
        line = n.start_mark.line + 1
        if count[0] > MAX_VALUES:
            raise ScenarioError(f"{where}:{line}: more than {MAX_VALUES} values once YAML aliases are expanded")
        if len(p) > MAX_DEPTH:
            raise ScenarioError(f"{where}:{line}: nested too deeply (at most {MAX_DEPTH} levels)")
        lines[p] = line
        if isinstance(n, yaml.MappingNode):
            for k, v in n.value:
                if not isinstance(k, yaml.ScalarNode) or text_keys and not k.tag.endswith(":str"):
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


def load_yaml(path: Path | str, what: str = "scenario") -> tuple[Any, dict]:
    """(data, lines): plain Python data and {key path tuple: line number}."""
    return _parse(read_text(path, what), path)


# -- the one checker: a JSON schema per format ------------------------------------

def located(file: Path | str, lines: dict) -> Callable[[Iterable], str]:
    """where(key path) -> 'file:line' of the deepest key of the path that the file has."""
    def where(path: Iterable) -> str:
        path = tuple(path)
        while path and path not in lines:
            path = path[:-1]
        return f"{file}:{lines[path]}" if path in lines else str(file)
    return where


def check(data: Any, schema: dict, where: Callable[[Iterable], str], error: type[BadInput] = ScenarioError) -> None:
    """``data`` against a JSON schema (draft 2020-12), the first problem one line naming the
    file, line and key: an unknown key (with the closest known one), a missing one, or a
    value that is not what the schema wants. A subschema says in ``expected`` what its
    value is in words ("a non-empty list of values"): 'key: expected <that>, not <value>'."""
    import jsonschema  # here: its start-up is paid by the commands that read configuration files
    errors = sorted(jsonschema.Draft202012Validator(schema).iter_errors(data), key=lambda e: list(e.absolute_path))
    if not errors:
        return
    e = errors[0]
    path = list(e.absolute_path)
    key = ".".join(str(p) for p in path) or "(top level)"
    if e.validator == "additionalProperties":
        known = list(e.schema.get("properties", {}))
        extra = [k for k in e.instance if k not in known]
        key = ".".join(map(str, path + extra[:1]))
        raise error(f"{where(path + extra[:1])}: unknown key '{key}'{close(str(extra[0]), known)}; "
                    f"expected one of {known}")
    expected = _expected(schema, list(e.schema_path)[:-1])
    if expected and e.validator != "required":
        raise error(f"{where(path)}: {key}: expected {expected}, not {e.instance!r}")
    raise error(f"{where(path)}: {key}: {e.message}")


# keywords that lead from a value's schema into the schema of one of its parts (a key that
# propertyNames refuses is the mapping's fault: its words stay)
_INTO_PARTS = {"properties", "patternProperties", "additionalProperties", "items", "prefixItems", "contains"}


def _expected(schema: dict, schema_path: list) -> str | None:
    """The ``expected`` words of the innermost schema along ``schema_path`` that is about
    the failing value itself (not about the mapping or list it is in)."""
    node: Any = schema
    found = node.get("expected")
    for part in schema_path:
        if part in _INTO_PARTS and isinstance(node, dict):
            found = None
        try:
            node = node[part]
            if isinstance(node, dict) and isinstance(node.get("$ref"), str):  # "#/$defs/name": what it names
                node = {**functools.reduce(lambda n, p: n[p], node["$ref"].removeprefix("#/").split("/"), schema),
                        **node}
        except (KeyError, IndexError, TypeError):
            break
        if isinstance(node, dict) and "expected" in node:
            found = node["expected"]
    return found


def load_checked(path: Path | str, schema: dict, what: str, error: type[BadInput] = ScenarioError,
                 text_keys: bool = True, empty: Any = None, shown: str | None = None) -> Any:
    """A configuration file's data, read by the hardened reader and checked against its
    format's schema; ``empty``: what a file with no content means (else it is checked as
    null); ``shown``: the file's name in messages (default: its path)."""
    shown = shown or str(path)
    try:
        data, lines = _parse(read_text(path, what), shown, text_keys)
    except ScenarioError as e:
        raise error(str(e)) from None
    data = empty if data is None and empty is not None else data
    check(data, schema, located(shown, lines), error)
    return data
