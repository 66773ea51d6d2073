"""Soft real time (orchestration/realtime.py, the scenario's ``real_time``): the pacer's
waits and its late steps against a clock of the test's, by hand; a paced run of 2 s of
simulated time takes at least 2 s of wall time, and gives the unpaced run's bits; a
component slower than the wall clock (tests/fmus/Slow.c, a busy wait per step) makes every
step late, counted in metrics.json and said in the one-line summary."""
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from orchestration.errors import BadInput
from orchestration.realtime import Pacer
from orchestration.resolve import resolve
from orchestration.run import simulate
from orchestration.scenario import load

ROOT = Path(__file__).resolve().parent.parent


class FakeClock:
    """A wall clock the test moves: each step takes the next of ``durations``; sleep moves it."""

    def __init__(self):
        self.now, self.slept = 100.0, []

    def __call__(self):
        return self.now

    def sleep(self, s):
        self.slept.append(s)
        self.now += s


class FakeExecution:
    step, stops = 0.01, []


def test_the_pacer_waits_for_the_wall_clock_and_counts_the_steps_that_end_after_their_time():
    clock = FakeClock()
    pacer = Pacer(1.0, clock=clock, sleep=clock.sleep)
    pacer.started(FakeExecution())
    work = [0.004, 0.013, 0.002, 0.001]  # the second step overruns its 10 ms; the third catches up in part
    for k, w in enumerate(work, 1):
        clock.now += w
        pacer.tick(k)
    # by hand, in ms from the start: step 1 ends at 4, waits 6 (to 10); step 2 ends at 23, past
    # its 20: 3 late, no wait; step 3 ends at 25, waits 5 (to 30); step 4 ends at 31, waits 9
    assert clock.now - 100.0 == pytest.approx(0.040)
    assert sum(clock.slept) == pytest.approx(0.006 + 0.005 + 0.009)
    assert pacer.late_steps == 1 and pacer.max_lateness == pytest.approx(0.003)
    assert pacer.metrics()["achieved_factor"] == pytest.approx(1.0)


def test_a_factor_of_two_runs_twice_as_fast_as_the_wall_clock():
    clock = FakeClock()
    pacer = Pacer(2.0, clock=clock, sleep=clock.sleep)
    pacer.started(FakeExecution())
    for k in range(1, 101):
        pacer.tick(k)  # no work at all: every wait is the step's 5 ms
    assert clock.now - 100.0 == pytest.approx(0.5) and pacer.late_steps == 0
    assert pacer.metrics()["achieved_factor"] == pytest.approx(2.0)


def test_a_stop_request_ends_the_wait():
    clock = FakeClock()
    execution = FakeExecution()
    execution.stops = [(None, None)]  # Ctrl-C came during the step
    pacer = Pacer(0.001, clock=clock, sleep=clock.sleep)  # 10 s of wall time per step
    pacer.started(execution)
    pacer.tick(1)
    assert clock.slept == []


def _scenario(tmp_path, c_fmus, **top):
    data = {"name": "paced", "step": 0.01, "stop_time": 2.0, "components": {"slow": {"fmu": str(c_fmus["Slow"])}},
            "record": ["slow.y"], **top}
    path = tmp_path / f"{len(list(tmp_path.iterdir()))}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_a_paced_run_takes_at_least_its_simulated_time_and_gives_the_same_bits(c_fmus, tmp_path):
    free, _ = simulate(resolve(load(_scenario(tmp_path, c_fmus))))
    t0 = time.perf_counter()
    paced, error = simulate(resolve(load(_scenario(tmp_path, c_fmus, real_time=1.0))))
    wall = time.perf_counter() - t0
    assert error is None and wall >= 2.0  # the last step waited for t = 2 s on the wall clock
    assert np.array_equal(free.recorded()[1], paced.recorded()[1])


def test_a_component_slower_than_the_wall_clock_makes_every_step_late(c_fmus, tmp_path):
    """A step of 10 ms that takes 20 ms: each of the 50 steps ends after its time, the last
    by about 0.5 s; metrics.json and the summary say so."""
    path = _scenario(tmp_path, c_fmus, real_time=1.0, stop_time=0.5)
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, str(ROOT / "orchestrate.py"), str(path), "--out", str(out),
                        "--set", "components.slow.parameters={busy: 0.02}", "--plots", "none"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    paced = json.loads((out / "metrics.json").read_text())["real_time"]
    assert paced["late_steps"] == 50 and paced["target_factor"] == 1.0
    assert paced["max_lateness_s"] >= 0.5 - 1e-3  # 50 steps of 10 ms behind, at least
    assert paced["achieved_factor"] <= 0.5 + 1e-3
    assert "paced at 1: " in r.stdout and "50 late steps" in r.stdout


@pytest.mark.parametrize("value", [0, -1.0, "fast", float("inf")])
def test_a_factor_that_is_not_positive_is_one_line(c_fmus, tmp_path, value):
    with pytest.raises(BadInput) as e:
        resolve(load(_scenario(tmp_path, c_fmus, real_time=value)))
    assert "real_time" in str(e.value) and "\n" not in str(e.value)
