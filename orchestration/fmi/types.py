"""FMI variables' types as the master exchanges them: what may drive what along a
connection, how a scenario's value is typed for a variable, and what a model description's
structure says of direct feedthrough. FMI 2.0 and 3.0 names of one type are the same here."""
from __future__ import annotations

from typing import Any

from ..errors import ScenarioError

REALS = ("Real", "Float64", "Float32")
INTEGERS = ("Integer", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64")
TEXT = ("String", "Binary")
# FMI 2.0 and 3.0 names of one type: a connection between them needs no conversion
SAME = {"Real": "Float64", "Integer": "Int32"}
INTEGER_RANGE = {"Int8": (-2 ** 7, 2 ** 7 - 1), "UInt8": (0, 2 ** 8 - 1), "Int16": (-2 ** 15, 2 ** 15 - 1),
                 "UInt16": (0, 2 ** 16 - 1), "Int32": (-2 ** 31, 2 ** 31 - 1), "Integer": (-2 ** 31, 2 ** 31 - 1),
                 "UInt32": (0, 2 ** 32 - 1), "Int64": (-2 ** 63, 2 ** 63 - 1), "UInt64": (0, 2 ** 64 - 1),
                 "Enumeration": (-2 ** 63, 2 ** 63 - 1)}


def is_real(v: Any) -> bool:
    return v.type in REALS


def connectable(src: Any, dst: Any, factor: float = 1.0, offset: float = 0.0) -> str | None:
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


def typed(value: Any, mv: Any, where: str, key: str) -> Any:
    """``value`` as variable ``mv`` takes it, or a ScenarioError naming ``key``."""
    if isinstance(value, (dict, list)):
        raise ScenarioError(f"{where}: {key}: expected a single value for {mv.name}, got {value!r}")
    if is_real(mv):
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


def interface_element(md: Any, interface: str) -> Any:
    """The model description's <CoSimulation> or <ModelExchange>."""
    return md.coSimulation if interface == "co-simulation" else md.modelExchange


def direct_inputs(md: Any) -> dict[str, list[str]]:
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


