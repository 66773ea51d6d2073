"""Soft real time (the scenario's ``real_time: FACTOR``): the master paced to the wall
clock, as libcosim's real-time configuration does. After macro step k the master waits
until the wall clock has run (t_{k+1} - t_0) / FACTOR since stepping began, so the
simulation is never ahead of the wall clock (FACTOR 1: as fast as real time; 2: twice as
fast). A step that ends after its time is late: counted, with the largest lateness.

On a general-purpose OS this is soft real time: the wait is a sleep that the scheduler may
end late, and nothing bounds how long a step takes; a late step is not made up for by
dropping work, the following steps start at once until the master is back on time."""
from __future__ import annotations

import time
from typing import Any, Callable

MAX_SLEEP_S = 0.05  # a wait is cut into sleeps this long, so that a stop request (Ctrl-C) ends it soon


class Pacer:
    """An observer (its ``started`` starts the clock) with ``tick(k)``, to be called once
    macro step k - 1 has brought the simulation to tick k."""

    def __init__(self, factor: float, clock: Callable[[], float] = time.perf_counter,
                 sleep: Callable[[float], None] = time.sleep):
        self.factor, self.clock, self.sleep = factor, clock, sleep
        self.late_steps, self.max_lateness = 0, 0.0
        self.wall0 = self.step = 0.0
        self.ticks = 0
        self.first: int | None = None  # the tick stepping began at (0, or a checkpoint's)
        self.stops: list = []

    def started(self, execution: Any) -> None:
        self.step, self.stops = execution.step, execution.stops
        self.wall0 = self.clock()

    def step_complete(self, k: int, t: float) -> None:
        pass

    def tick(self, k: int) -> None:
        if self.first is None:
            self.first = k - 1
        self.ticks = k - self.first
        target = self.wall0 + self.ticks * self.step / self.factor
        lateness = self.clock() - target
        if lateness > 0.0:
            self.late_steps += 1
            self.max_lateness = max(self.max_lateness, lateness)
            return
        while not self.stops:  # a stop request ends the wait
            left = target - self.clock()
            if left <= 0.0:
                break
            self.sleep(min(left, MAX_SLEEP_S))

    def metrics(self) -> dict:
        wall = self.clock() - self.wall0
        return {"target_factor": self.factor, "late_steps": self.late_steps, "max_lateness_s": self.max_lateness,
                "achieved_factor": self.ticks * self.step / wall if wall > 0 else float("inf")}


def chained(pacer: Pacer, progress: Callable[[int], None] | None) -> Callable[[int], None]:
    """The execution's per-step hook: the pacer's wait, then the caller's progress."""
    if progress is None:
        return pacer.tick

    def both(k: int) -> None:
        pacer.tick(k)
        progress(k)
    return both
