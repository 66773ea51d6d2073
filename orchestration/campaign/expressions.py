"""The arithmetic of a campaign file's ``derive`` values: Python syntax, evaluated over
numbers and lists without ``eval``, so a campaign file can compute but not run code.

    value("V * cos(beta)", {"V": 0.5, "beta": 1.0}, nominal)   # -> 0.2701...
    value("a * nominal('plant.D_lin')", {"a": 2.0}, nominal)  # -> [2 x each element]

Allowed: numbers, the names given (draws and grid axes), ``pi``, ``e``, + - * / ** %,
unary -, lists ``[...]``, and the functions of FUNCTIONS. A number times a list is
elementwise, as in numpy; a list result is a list of Python floats.
"""
from __future__ import annotations

import ast
import math
from typing import Any, Callable

import numpy as np

FUNCTIONS = {"sin": np.sin, "cos": np.cos, "tan": np.tan, "sqrt": np.sqrt, "exp": np.exp, "log": np.log,
             "abs": np.abs, "min": np.minimum, "max": np.maximum, "round": np.round}
CONSTANTS = {"pi": math.pi, "e": math.e}
_OPS = {ast.Add: np.add, ast.Sub: np.subtract, ast.Mult: np.multiply, ast.Div: np.divide,
        ast.Pow: np.power, ast.Mod: np.mod}


class ExpressionError(ValueError):
    pass


def names_in(text: str) -> set[str]:
    """The variable names an expression reads (for the check that every draw is used)."""
    return {n.id for n in ast.walk(_parse(text)) if isinstance(n, ast.Name)} - set(FUNCTIONS) - set(CONSTANTS) \
        - {"nominal"}


def _parse(text: str) -> ast.AST:
    try:
        return ast.parse(str(text), mode="eval")
    except SyntaxError as e:
        raise ExpressionError(f"{text!r} is not an expression ({e.msg})") from None


def value(text: str, variables: dict, nominal: Callable[[str], Any] | None = None) -> Any:
    """The expression's value: a float, an int (an integer expression stays one, for seeds),
    or a list of floats. ``nominal(key)``: a scenario key's value in the base scenario."""
    def ev(node: ast.AST) -> Any:
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) \
                and not isinstance(node.value, bool):
            return node.value
        if isinstance(node, ast.Name):
            if node.id in variables:
                return variables[node.id]
            if node.id in CONSTANTS:
                return CONSTANTS[node.id]
            raise ExpressionError(f"{text!r}: no variable {node.id!r} (the draws and grid axes are "
                                  f"{', '.join(sorted(variables)) or 'none'})")
        if isinstance(node, ast.List):
            return np.array([ev(x) for x in node.elts], dtype=float)
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            x = ev(node.operand)
            return -x if isinstance(node.op, ast.USub) else x
        if isinstance(node, ast.BinOp) and type(node.op) in _OPS:
            a, b = ev(node.left), ev(node.right)
            if isinstance(a, int) and isinstance(b, int) and type(node.op) in (ast.Add, ast.Sub, ast.Mult):
                return _OPS[type(node.op)](a, b).item()
            return _OPS[type(node.op)](np.asarray(a, float), np.asarray(b, float))
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and not node.keywords:
            if node.func.id == "nominal" and nominal and len(node.args) == 1 \
                    and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str):
                return np.asarray(nominal(node.args[0].value), dtype=float)
            if node.func.id in FUNCTIONS:
                return FUNCTIONS[node.func.id](*[np.asarray(ev(a), float) for a in node.args])  # type: ignore[operator]
            raise ExpressionError(f"{text!r}: no function {node.func.id!r} (there are "
                                  f"{', '.join(sorted(FUNCTIONS))} and nominal('component.parameter'))")
        raise ExpressionError(f"{text!r}: {ast.unparse(node)!r} is not allowed (numbers, names, + - * / ** %, "
                              f"lists and the functions {', '.join(sorted(FUNCTIONS))})")

    try:
        with np.errstate(all="raise"):
            out = ev(_parse(text))
    except (FloatingPointError, ZeroDivisionError, TypeError, ValueError) as e:
        if isinstance(e, ExpressionError):
            raise
        raise ExpressionError(f"{text!r}: {e}") from None
    if isinstance(out, int):
        return out
    out = np.asarray(out, dtype=float)
    return float(out) if out.ndim == 0 else [float(x) for x in out.ravel()]
