"""Fixed-step master algorithms: how an execution's components step in a macro step.

``GaussSeidel``: components step one after another, each with the newest outputs of
those before it. With docs/interfaces.md's convention (sampled components before the
continuous plant) this is the paper's sampled-data loop with no extra delay.
``Jacobi``: every component steps with the outputs of the previous communication point,
like libcosim's fixed-step algorithm and every parallel master: one macro step of delay
on each connection that Gauss-Seidel would have passed on within the step.

An algorithm is bound to one execution (``attach``), then ``step(k)`` steps macro step k.
It also says, once per component, which of its outputs belong to a communication point
(``Component.record_after_step``); recording them is the observers' business.
"""
from .errors import BadInput


class OrderError(BadInput):
    pass


def derive_order(names, connections, continuous):
    """Topological order of the connections ((source, destination) pairs), each component
    after its sources; edges out of ``continuous`` components (whose outputs are all
    continuous: plants) are delays, cut first. Ties keep the order of ``names``."""
    edges = {(s, d) for s, d in connections if s != d and s not in continuous}
    order, placed = [], set()
    while len(order) < len(names):
        ready = [n for n in names if n not in placed and all(s in placed for s, d in edges if d == n)]
        if not ready:
            left = [n for n in names if n not in placed]
            raise OrderError(f"the connections between {left} form a loop with no continuous component "
                             f"to break it; give the execution order with 'order:'")
        order.append(ready[0])
        placed.add(ready[0])
    return order


def outputs_continuous(variables):
    """Whether a model's outputs are all continuous (its outputs after doStep(t, H) are those of t + H)."""
    outs = [v for v in variables if v.causality == "output"]
    return bool(outs) and all(v.variability == "continuous" for v in outs)


def _continuous(component):
    return outputs_continuous(component.slave.variables.values())


class GaussSeidel:
    name = "gauss-seidel"

    def __init__(self, order=None):
        self.given_order = order

    def attach(self, execution):
        self.execution = execution
        comps = execution.components
        names = self.given_order or derive_order(list(comps), [(s, d) for s, _, d, *_ in execution.connections],
                                                 {n for n, c in comps.items() if _continuous(c)})
        self.order = [comps[n] for n in names]
        for c in self.order:
            # a row holds the values of its time t_k: a continuous component's outputs after
            # doStep(t_k, H) are those of t_k + H, so it is recorded before its step; a sampled
            # one's are its sample of t_k (docs/interfaces.md), recorded after
            c.record_after_step = not _continuous(c)

    def step(self, k):
        ex = self.execution
        t, H = ex.time(k), ex.step
        for c in self.order:
            if c.due(k):
                c.gather()
                c.advance(t, H)


class Jacobi:
    name = "jacobi"

    def __init__(self, order=None):
        self.given_order = order

    def attach(self, execution):
        self.execution = execution
        self.order = [execution.components[n] for n in (self.given_order or list(execution.components))]
        for c in self.order:  # every output used at t_k is the one held before the step
            c.record_after_step = False

    def step(self, k):
        ex = self.execution
        t, H = ex.time(k), ex.step
        due = [c for c in self.order if c.due(k)]
        for c in due:
            c.gather()
        for c in due:
            c.advance(t, H)


ALGORITHMS = {"gauss-seidel": GaussSeidel, "jacobi": Jacobi}
