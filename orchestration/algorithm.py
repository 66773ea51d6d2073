"""Fixed-step master algorithms: how an execution's components step in a macro step.

Two kinds of component (docs/scenarios.md): a *sampled* one (docs/interfaces.md) computes
its outputs of t_k in doStep(t_k, H); any other follows FMI, its outputs after
doStep(t_k, H) being those of t_k + H, so that its outputs of t_k are known before the step,
and those that depend directly on inputs (declared feedthrough) follow the inputs of t_k.

``GaussSeidel``: at t_k, in an order in which every component comes after the sampled and
feedthrough components it reads, each sets its inputs; a sampled one steps, a feedthrough
one's outputs are read again. Then the others step from t_k. So every component steps
with its sources' values of t_k, whatever the order the components are listed in: with
docs/interfaces.md's convention this is the paper's sampled-data loop with no extra delay,
and a feedthrough chain is consistent at every communication point.
Components that feed each other directly (an algebraic loop) are solved together at each
communication point (loops.py), under Gauss-Seidel with the derived order.
``Jacobi``: every component steps with the outputs of the previous communication point,
like libcosim's fixed-step algorithm and every parallel master: one macro step of delay
on each connection that Gauss-Seidel would have passed on within the step.

An algorithm is bound to one execution (``attach``), then ``step(k)`` steps macro step k.
It also says, once per component, which of its outputs belong to a communication point
(``Component.record_after_step``); recording them is the observers' business.
"""
from __future__ import annotations

from typing import Any, Sequence

from .fmi import STOP
from .loops import Loop


class GaussSeidel:
    name = "gauss-seidel"

    def __init__(self, order: list[str] | None = None, loops: Sequence[list[str]] = (),
                 loop_settings: dict | None = None):
        self.given_order = order
        self.loop_members, self.loop_settings = list(loops), dict(loop_settings or {})

    def attach(self, execution: Any) -> None:
        self.execution = execution
        self.plain: Any = None  # the specialized step's plan, made at the first step (step)
        comps = execution.components
        self.order = [comps[n] for n in (self.given_order or list(comps))]
        self.loops = [Loop([comps[n] for n in members], self.loop_settings) for members in self.loop_members]
        self.loop_at = {loop.members[0].name: loop for loop in self.loops}  # solved where its first member comes
        self.in_loop = {c.name for loop in self.loops for c in loop.members}
        self.after = [c for c in self.order if not c.sampled]  # step from t_k once all have their inputs
        for c in self.order:
            # a row holds the values of its time t_k: a sampled component's outputs after its
            # doStep(t_k) are its sample of t_k (docs/interfaces.md), recorded after the step;
            # any other's are those of t_k + H, so it is recorded before
            c.record_after_step = c.sampled

    def step(self, k: int) -> None:
        if self.plain is None:  # decided at the first step, once the rows are settled
            self.plain = self._plain_plan()
        if self.plain:
            return self._plain_step(k)
        ex = self.execution
        t, H = ex.time(k), ex.step
        for c in self.order:
            if c.step_multiple == 1 or c.due(k):
                if c.name in self.in_loop:
                    if c.name in self.loop_at:
                        self.loop_at[c.name].solve(k, t)
                    continue
                c.gather(k)
                if c.sampled:
                    c.advance(t, H)
                elif c.feedthrough:
                    c.outputs.read()  # its outputs of t_k follow its inputs of t_k
        for c in self.after:
            if c.step_multiple == 1 or c.due(k):
                c.advance(t, H)

    def _plain_plan(self) -> tuple:
        """The loop without algebraic loops as tuples of what the step calls, for
        _plain_step; () where the general step is needed (a loop to solve)."""
        if self.loops:
            return ()
        first = [(c.pull, c.inputs.write, c.sampled, c.feedthrough, c.step_multiple, c.slave.do_step, c.outputs.read,
                  c) for c in self.order]
        then = [(c.outputs.to_row, c.row, c.step_multiple, c.slave.do_step, c.outputs.read, c) for c in self.after]
        return first, then

    def _plain_step(self, k: int, part: tuple | None = None) -> None:
        """step() without algebraic loops: the same calls in the same order, looked up once
        (about a tenth of the step loop's time with native FMUs, docs/performance.md).
        ``part``: (first, then), a tail of the plan (resume)."""
        ex = self.execution
        t, H = ex.start_time + k * ex.step, ex.step
        first, then = part or self.plain
        for pull, write, sampled, feedthrough, m, do_step, read, c in first:  # inputs in order
            if m != 1 and k % m:
                continue
            pull(k)
            write()
            if sampled:  # steps at once
                if do_step(t, m * H) is STOP:
                    c.stops.append((c.name, c.slave.stop_time))
                read()
                if not c.row_is_buffer:
                    c.outputs.to_row(c.row)
            elif feedthrough:
                read()  # its outputs of t_k follow its inputs of t_k
        for to_row, row, m, do_step, read, c in then:  # the others, from t_k once all have their inputs
            if m != 1 and k % m:
                continue
            to_row(row)
            if do_step(t, m * H) is STOP:
                c.stops.append((c.name, c.slave.stop_time))
            read()

    def resume(self, k: int, after: Any) -> None:
        """Macro step k from just after ``after``'s doStep (where the compiled core hands a
        step back, orchestration/core): its outputs read, then the rest of the plan."""
        first, then = self.plain
        after.outputs.read()
        if after.sampled:
            if not after.row_is_buffer:
                after.outputs.to_row(after.row)
            i = next(i for i, item in enumerate(first) if item[-1] is after)
            self._plain_step(k, (first[i + 1:], then))
        else:
            j = next(j for j, item in enumerate(then) if item[-1] is after)
            self._plain_step(k, ((), then[j + 1:]))

    def finish(self, k: int) -> None:
        """At the last communication point k, where nothing steps: feedthrough outputs follow
        their inputs there."""
        for c in self.order:
            if c.name in self.loop_at:
                self.loop_at[c.name].solve(k, self.execution.time(k))
            elif c.feedthrough and not c.sampled and c.name not in self.in_loop:
                c.gather(k)
                c.outputs.read()

    def report(self) -> list[dict]:
        """Each loop's figures (Loop.report), for metrics.json."""
        return [loop.report() for loop in self.loops]


class Jacobi:
    name = "jacobi"

    def __init__(self, order: list[str] | None = None, loops: Sequence[list[str]] = (),
                 loop_settings: dict | None = None):
        self.given_order = order  # no loop within a communication point: every input is of the last one

    def attach(self, execution: Any) -> None:
        self.execution = execution
        self.order = [execution.components[n] for n in (self.given_order or list(execution.components))]
        for c in self.order:  # every output used at t_k is the one held before the step
            c.record_after_step = False

    def step(self, k: int) -> None:
        ex = self.execution
        t, H = ex.time(k), ex.step
        due = [c for c in self.order if c.due(k)]
        for c in due:
            c.gather(k)
        for c in due:
            c.advance(t, H)

    def resume(self, k: int, after: Any) -> None:
        """Macro step k from just after ``after``'s doStep (where the compiled core hands a
        step back, orchestration/core): its outputs read (recorded before its step), then
        the others' steps."""
        due = [c for c in self.order if c.due(k)]
        after.outputs.read()
        for c in due[due.index(after) + 1:]:
            c.advance(self.execution.time(k), self.execution.step)

    def finish(self, k: int) -> None:
        pass

    def report(self) -> list[dict]:
        return []


ALGORITHMS = {"gauss-seidel": GaussSeidel, "jacobi": Jacobi}
