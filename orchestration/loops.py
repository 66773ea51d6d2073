"""Algebraic loops: components whose outputs of one communication point depend directly on
each other's (a cycle of feedthrough connections), found in the connection graph and
solved at every communication point by iteration over the loop's tear variables, as
OMSimulator does (docs/scenarios.md, ``loops:``).

    order, loops = order_with_loops(names, constraints)   # at resolution (resolve.py)
    loop = Loop(members, settings); loop.solve(k, t)       # in a Gauss-Seidel macro step

A loop's members are placed together in the order, in the order the scenario lists them;
its *tear variables* are the inputs fed from a member at the same or a later place (every
other input of the loop then follows from them in one pass). One pass g(x): the tear
inputs set to x, each member in turn takes its inputs (the others from the members before
it and from outside the loop) and its outputs are read; the residual is g(x) - x, the
values the tear connections deliver minus those set. ``fixed-point``: x <- x + w (g(x) - x)
(w, the relaxation, 1 by default: x <- g(x)). ``newton``: x <- x + (I - G)^-1 (g(x) - x),
G = dg/dx by forward differences, one pass per tear variable. Converged when
max |g(x) - x| <= tolerance * max(1, max |x|); the FMUs are then left with the inputs x and
the outputs that follow from them.

No FMU steps while a loop is solved: inputs are set and outputs got again at the
communication point, as the master does for every feedthrough component (algorithm.py).
That serves FMUs that compute their outputs when they are got (the Reference FMUs'
Feedthrough, pythonfmu outputs with getters, tests/fmus), but it is more than co-simulation
promises: FMI 2.0.4 section 4.2.4 does not allow fmi2GetXXX after fmi2SetXXX in
slaveInitialized without an fmi2DoStep in between, and FMI 3.0 section 4.2.1 (Step Mode)
says the same and that iterating needs FMU state and a repeated fmi3DoStep. An FMU that
computes its outputs in its step only shows no dependence on its inputs here, and its loop
"converges" to the one-step delay it would have anyway (docs/scenarios.md says so). A loop
through a sampled component, whose outputs come from its step, is refused at resolution.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from .errors import RunFailure

SOLVERS = ("newton", "fixed-point", "refuse")
DEFAULTS = {"solver": "newton", "tolerance": 1e-10, "max_iterations": 20, "relaxation": 1.0}


class LoopError(RunFailure):
    """A loop that did not converge at a communication point: the run ends there."""


def strongly_connected(names: list[str], edges: list[tuple[str, str]]) -> list[list[str]]:
    """Tarjan's strongly connected components of the graph, each in the order of ``names``."""
    after: dict[str, list[str]] = {n: [] for n in names}
    for s, d in edges:
        after[s].append(d)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in after[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            part = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                part.append(w)
                if w == v:
                    break
            out.append(sorted(part, key=names.index))

    for n in names:
        if n not in index:
            visit(n)
    return out


def order_with_loops(names: list[str], constraints: list[tuple[str, str, str]]) -> tuple[list[str], list[list[str]]]:
    """(order, loops) for ``constraints`` [(source, destination, label)]: each component after
    the components it reads within a communication point, a loop's members together (ties
    keep the order of ``names``); ``loops``: the members of each cycle (a component that
    feeds itself is a loop of one)."""
    parts = strongly_connected(names, [(s, d) for s, d, _ in constraints])
    part_of = {n: i for i, p in enumerate(parts) for n in p}
    loops = [p for p in parts if len(p) > 1 or any(s == d == p[0] for s, d, _ in constraints)]
    order: list[str] = []
    placed: set[int] = set()
    while len(placed) < len(parts):  # the parts in topological order, ties by their first member's place
        ready = [i for i, p in enumerate(parts) if i not in placed and
                 all(part_of[s] in placed or part_of[s] == i for s, d, _ in constraints if part_of[d] == i)]
        i = min(ready, key=lambda j: names.index(parts[j][0]))
        placed.add(i)
        order += parts[i]
    return order, loops


def tears(members: list[str], constraints: list[tuple[str, str, str]]) -> list[str]:
    """The labels of the connections a loop is torn at: into a member from one at the same
    or a later place."""
    place = {n: i for i, n in enumerate(members)}
    return [label for s, d, label in constraints if s in place and d in place and place[s] >= place[d]]


class Loop:
    """One loop of an execution's components (``members``, in their order), solved by
    ``solve(k, t)``; ``iterations``: the updates of x each communication point took."""

    def __init__(self, members: list[Any], settings: dict):
        self.members, self.settings = members, {**DEFAULTS, **settings}
        place = {c.name: i for i, c in enumerate(members)}
        self.tears: list[tuple] = []  # (destination values, index, source values, index, factor, offset)
        self.labels: list[str] = []
        self.into: dict[str, list[int]] = {c.name: [] for c in members}  # member -> its tear variables
        for c in members:
            for src, sv, dv, f, o in c.incoming:
                if src.name in place and place[src.name] >= place[c.name]:
                    (sp, si), (dp, di) = src.outputs.where[sv], c.inputs.where[dv]
                    self.into[c.name].append(len(self.tears))
                    self.tears.append((dp.values, di, sp.values, si, f, o))
                    self.labels.append(f"{src.name}.{sv} -> {c.name}.{dv}")
        self.iterations: list[int] = []
        self.residual_max = 0.0

    def delivered(self, k: int, x: np.ndarray) -> np.ndarray:
        """One pass: the tear inputs set to x, every member's inputs and outputs in turn; g(x)."""
        for c in self.members:
            c.pull(k)
            for j in self.into[c.name]:
                values, i = self.tears[j][0], self.tears[j][1]
                values[i] = x[j]
            c.inputs.write()
            c.outputs.read()
        return np.array([src[si] * f + o for _, _, src, si, f, o in self.tears])

    def solve(self, k: int, t: float) -> None:
        s = self.settings
        newton, tolerance, most = s["solver"] == "newton", s["tolerance"], s["max_iterations"]
        x = np.array([values[i] for values, i, *_ in self.tears], dtype=float)  # the last point's: a guess
        n = len(x)
        for it in range(most + 1):
            g = self.delivered(k, x)
            r = g - x
            residual = float(np.max(np.abs(r))) if n else 0.0
            if residual <= tolerance * max(1.0, float(np.max(np.abs(x)))):
                self.iterations.append(it)
                self.residual_max = max(self.residual_max, residual)
                return
            if it == most or not np.isfinite(residual):
                break
            if newton:
                G = np.empty((n, n))
                for j in range(n):
                    h = 1e-7 * max(1.0, abs(x[j]))
                    xh = x.copy()
                    xh[j] += h
                    G[:, j] = (self.delivered(k, xh) - g) / h
                try:
                    x = x + np.linalg.solve(np.eye(n) - G, r)
                except np.linalg.LinAlgError:
                    raise LoopError(self._failed(t, k, residual, it, "its Jacobian I - dg/dx is singular")) from None
            else:
                x = g if s["relaxation"] == 1.0 else x + s["relaxation"] * r
        raise LoopError(self._failed(t, k, residual, it, "no convergence"))

    def _failed(self, t: float, k: int, residual: float, it: int, why: str) -> str:
        names = ", ".join(c.name for c in self.members)
        return (f"the algebraic loop of {names} (torn at {', '.join(self.labels)}): {why} at t = {t:g} s (macro "
                f"step {k}): residual {residual:.3g} after {it} {self.settings['solver']} iterations (tolerance "
                f"{self.settings['tolerance']:g}); try loops: {{solver: "
                f"{'fixed-point, relaxation: 0.5' if self.settings['solver'] == 'newton' else 'newton'}}}, or "
                f"algorithm: jacobi")

    def report(self) -> dict:
        its = self.iterations
        return {"components": [c.name for c in self.members], "torn_at": self.labels,
                "solver": self.settings["solver"], "solved": len(its), "iterations_total": int(sum(its)),
                "iterations_max": max(its, default=0), "iterations_mean": sum(its) / len(its) if its else 0.0,
                "residual_max": self.residual_max}
