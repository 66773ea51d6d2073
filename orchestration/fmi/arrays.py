"""FMI 3.0 array variables (<Dimension>) seen element by element, named 1-based and
row-major as this project names its vectors: ``y[1]`` .. ``y[n]``, ``A[1,1]``, ``A[1,2]``.

    shape_of = shapes(md, given)        # {array: shape}, from fixed sizes and structural parameters
    table = elements(md, shape_of)      # {element or scalar name: (variable, flat index, size)}
"""
from __future__ import annotations

import itertools
import math
from typing import Any


def shapes(md: Any, given: dict | None = None) -> dict[str, tuple[int, ...]]:
    """{array variable name: shape}: each <Dimension> is its fixed ``start`` or the value of
    the structural parameter it names, as ``given`` sets it ({name: value}) or its start."""
    given = given or {}
    by_vr = {v.valueReference: v for v in md.modelVariables}
    out = {}
    for v in md.modelVariables:
        dims = getattr(v, "dimensions", None) or []
        if dims:
            shape = []
            for d in dims:
                if d.start is not None:
                    shape.append(int(d.start))
                else:
                    p = by_vr[d.valueReference]
                    shape.append(int(given.get(p.name, p.start)))
            out[v.name] = tuple(shape)
    return out


def element_names(name: str, shape: tuple[int, ...]) -> list[str]:
    return [f"{name}[{','.join(str(i + 1) for i in idx)}]" for idx in itertools.product(*[range(n) for n in shape])]


def elements(md: Any, shape_of: dict) -> dict[str, tuple[Any, int, int]]:
    """{name: (variable, flat index, number of elements of the variable)} for every scalar
    variable and every element of every array."""
    out = {}
    for v in md.modelVariables:
        shape = shape_of.get(v.name)
        if shape is None:
            out[v.name] = (v, 0, 1)
        else:
            size = math.prod(shape)
            out.update({e: (v, i, size) for i, e in enumerate(element_names(v.name, shape))})
    return out


def start_values(variable: Any, size: int) -> list:
    """An array's start values as a list (its ``start`` attribute, space-separated)."""
    text = variable.start
    words = str(text).split() if text is not None else []
    items: list
    if variable.type.startswith("Float"):
        items = [float(x) for x in words]
    elif variable.type == "Boolean":
        items = [x.lower() in ("true", "1") for x in words]
    else:
        items = [int(x) for x in words]
    if len(items) == 1 and size > 1:  # one start value for every element
        items *= size
    return items[:size] + [items[-1] if items else 0] * (size - len(items))
