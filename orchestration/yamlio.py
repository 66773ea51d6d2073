"""The hardened YAML reader every configuration format of the project shares (scenarios,
campaigns, reports, vehicle files, validation maps and suites): a small regular UTF-8 file,
PyYAML's safe loader with YAML 1.2 floats, bounds on aliases, depth and digits, a key given
twice refused, and every problem a ``ScenarioError`` of one line naming the file and line.
It imports nothing of the master: ``fmus/`` and ``study/`` read their files with it.

    data = parse_yaml(read_text(path, "map"), path)
    data, lines = load_yaml(path, "campaign")     # and {key path: line number}
"""
from __future__ import annotations

import difflib
import re
import stat
from pathlib import Path
from typing import Any, Iterable

import yaml

from .errors import ScenarioError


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
