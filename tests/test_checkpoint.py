"""Checkpoints of a whole run (orchestration/checkpoint.py; --checkpoint-at, --from-checkpoint):
a run continued from a checkpoint is the run without a break, bit for bit (results.csv's
bytes, metrics.json but for the wall time), for our pythonfmu FMUs, their native twins (FMI
2.0 and 3.0), and C test FMUs of another tool's kind (tests/fmus: integers, enumerations,
booleans and strings along connections, feedthrough), under Gauss-Seidel and Jacobi and with
a step multiple; from a fresh process; past the stop time it was taken with. Refused in one
line, before anything runs or is written: a time that is not a communication point; FMUs
whose state cannot be saved (named, with why); a --set of a value the FMU state holds; a
checkpoint of another scenario; a damaged file."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from fmus.native import build as native
from orchestration import checkpoint
from orchestration.errors import BadInput
from orchestration.resolve import resolve
from orchestration.run import run
from orchestration.scenario import load

ROOT = Path(__file__).resolve().parent.parent
HELIX = ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml"
NATIVE = ["UnderwaterVehicle", "TDCController", "HelixTrajectory", "NavigationSensors"]
WALL = ("wall_time_s", "real_time_factor", "core")  # and which step loop ran: a run with a checkpoint steps in Python

TEST_FMUS = """step: 0.5
stop_time: 4.0
algorithm: {algorithm}
components:
  n: {{fmu: {Counter}}}
  a: {{fmu: {Feedthrough}, parameters: {{string_in: "from a", int_param: 3, bool_param: true}}}}
  b: {{fmu: {Feedthrough}, step_multiple: {multiple}}}
connections:
  - n.counter -> a.real_in
  - n.counter -> a.int_in
  - a.string_out -> b.string_in
  - a.real_out -> b.real_in
  - a.bool_out -> b.bool_in
  - a.enum_out -> b.enum_in
record: [n.counter, a.real_out, a.int_out, a.enum_out, b.real_out, b.bool_out, b.enum_out]
"""


def _files(out):
    metrics = json.loads((out / "metrics.json").read_text())
    return (out / "results.csv").read_bytes(), {k: v for k, v in metrics.items() if k not in WALL}


def _resolved(path, overrides=(), swap=None):
    return resolve(load(path, list(overrides), swap))


def _same_with_and_without_a_break(tmp_path, path, times, overrides=(), swap=None):
    """The run with checkpoints at ``times``, then from each: every run's files equal."""
    whole = run(_resolved(path, overrides, swap), tmp_path / "whole", plots="none", checkpoint_at=times)
    assert whole.error is None and len(whole.checkpoints) == len(times), whole.error
    expected = _files(tmp_path / "whole")
    assert expected[0].count(b"\n") == whole.series.rows + 1  # the header and every row
    resolved = _resolved(path, overrides, swap)
    for i, t in enumerate(times):
        cp = tmp_path / "whole" / checkpoint.file_name(resolved, checkpoint.tick_at(resolved, t))
        assert cp in whole.checkpoints and cp.exists()
        out = tmp_path / f"from{i}"
        again = run(_resolved(path, overrides, swap), out, plots="none", from_checkpoint=cp)
        assert again.error is None, again.error
        assert _files(out) == expected, t


def test_the_paper_loop_of_pythonfmu_fmus_continued_is_the_run_without_a_break(fmus, tmp_path):
    _same_with_and_without_a_break(tmp_path, HELIX, [0.5, 2.37], ["stop_time=3"])


@pytest.mark.parametrize("fmi", [2, 3])
def test_the_native_paper_loop_continued_is_the_run_without_a_break(fmus, tmp_path, fmi):
    native.build(NATIVE)
    swap = {str(fmus[n].resolve()): str(native.fmu_path(n, fmi=fmi)) for n in NATIVE}
    _same_with_and_without_a_break(tmp_path, HELIX, [0.01, 1.5, 2.99], ["stop_time=3"], swap)


@pytest.mark.parametrize("algorithm, multiple", [("gauss-seidel", 1), ("jacobi", 1), ("gauss-seidel", 2)])
def test_c_fmus_of_every_fmi2_type_continued_are_the_run_without_a_break(c_fmus, tmp_path, algorithm, multiple):
    path = tmp_path / "s.yaml"
    path.write_text(TEST_FMUS.format(algorithm=algorithm, multiple=multiple, **c_fmus))
    _same_with_and_without_a_break(tmp_path, path, [1.0, 2.5, 3.5])  # 2.5: between two steps of b at multiple 2


def test_a_run_with_an_algebraic_loop_continued_is_the_run_without_a_break(c_fmus, tmp_path):
    """The loop's figures in metrics.json (iterations, residual) go on from the checkpoint too."""
    path = tmp_path / "s.yaml"
    path.write_text(f"""step: 0.1
stop_time: 2.0
components:
  a: {{fmu: {c_fmus['Affine']}, parameters: {{k: 0.5, b: 1.0, slope: 2.0}}}}
  b: {{fmu: {c_fmus['Affine']}, parameters: {{k: -0.8, c3: -0.1}}}}
connections: [a.y -> b.u, b.y -> a.u]
""")
    _same_with_and_without_a_break(tmp_path, path, [0.7, 1.9])


def test_a_fresh_process_continues_the_main_job_from_its_checkpoint(fmus, tmp_path):
    """The command line, each run its own process: the FMUs' states cross processes."""
    def cli(*args):
        r = subprocess.run([sys.executable, str(ROOT / "orchestrate.py"), str(HELIX), "--set", "stop_time=2",
                            "--plots", "none", *args], capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr
        return r
    first = cli("--out", str(tmp_path / "a"), "--checkpoint-at", "1.2")
    assert f"checkpoints written: {tmp_path / 'a' / 'checkpoint-1.2.bin'}" in first.stderr
    cli("--out", str(tmp_path / "b"), "--from-checkpoint", str(tmp_path / "a" / "checkpoint-1.2.bin"))
    assert _files(tmp_path / "b") == _files(tmp_path / "a")
    provenance = (tmp_path / "b" / "scenario.resolved.yaml").read_text()
    assert "from_checkpoint:" in provenance and "checkpoint-1.2.bin" in provenance


def test_a_checkpoint_at_the_stop_time_goes_on_to_a_later_one(c_fmus, tmp_path):
    """The stop time is not part of what a checkpoint belongs to: the run to 2 s checkpointed
    at its end, continued to 4 s, is the run to 4 s."""
    path = tmp_path / "s.yaml"
    path.write_text(TEST_FMUS.format(algorithm="gauss-seidel", multiple=1, **c_fmus))
    run(_resolved(path, ["stop_time=2"]), tmp_path / "short", plots="none", checkpoint_at=[2.0])
    run(_resolved(path), tmp_path / "long", plots="none")
    r = run(_resolved(path), tmp_path / "on", plots="none", from_checkpoint=tmp_path / "short" / "checkpoint-2.bin")
    assert r.error is None and _files(tmp_path / "on") == _files(tmp_path / "long")


def test_the_api_goes_on_from_a_checkpoint_without_a_run_folder(c_fmus, tmp_path):
    from orchestration import api
    path = tmp_path / "s.yaml"
    path.write_text(TEST_FMUS.format(algorithm="gauss-seidel", multiple=1, **c_fmus))
    whole = api.simulate(path, out=tmp_path / "a", checkpoint_at=[1.5])
    on = api.simulate(path, from_checkpoint=tmp_path / "a" / "checkpoint-1.5.bin")
    assert on.error is None and on.results.tobytes() == whole.results.tobytes()
    assert "out as well" in _refused(lambda: api.simulate(path, checkpoint_at=[1.5]))


# -- what is refused, in one line, before anything runs -----------------------------------

def _refused(call):
    with pytest.raises(BadInput) as e:
        call()
    message = str(e.value)
    assert "\n" not in message
    return message


@pytest.mark.parametrize("t", [1.25, 0.0, -0.5, 4.5, float("nan")])
def test_a_time_that_is_not_a_communication_point_is_refused(c_fmus, tmp_path, t):
    path = tmp_path / "s.yaml"
    path.write_text(TEST_FMUS.format(algorithm="gauss-seidel", multiple=1, **c_fmus))
    message = _refused(lambda: run(_resolved(path), tmp_path / "out", plots="none", checkpoint_at=[t]))
    assert f"--checkpoint-at {t:g}" in message and "steps of 0.5 s from 0 s to 4 s" in message
    assert not (tmp_path / "out").exists()


def test_fmus_whose_state_cannot_be_saved_are_named_with_why(c_fmus, tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(f"step: 0.05\nstop_time: 1.0\ncomponents:\n  n: {{fmu: {c_fmus['Counter']}}}\n"
                    f"  slow: {{fmu: {c_fmus['Slow']}}}\n"
                    f"  ball: {{fmu: {c_fmus['BouncingBall']}, interface: model-exchange}}\n")
    message = _refused(lambda: run(_resolved(path), tmp_path / "out", plots="none", checkpoint_at=[0.5]))
    assert "slow (its FMU declares canGetAndSetFMUstate or canSerializeFMUstate false)" in message
    assert "ball (model exchange" in message and " n (" not in message
    resolved = _resolved(path)
    for c in resolved.components.values():
        c.runs_in = "sandbox"  # --isolate
    message = _refused(lambda: run(resolved, tmp_path / "out", plots="none", checkpoint_at=[0.5]))
    assert "n (runs in a process of its own" in message
    assert not (tmp_path / "out").exists()


@pytest.fixture
def taken(c_fmus, tmp_path):
    """A scenario of the test FMUs and its checkpoint at 2 s."""
    path = tmp_path / "s.yaml"
    path.write_text(TEST_FMUS.format(algorithm="gauss-seidel", multiple=1, **c_fmus))
    run(_resolved(path), tmp_path / "a", plots="none", checkpoint_at=[2.0])
    return path, tmp_path / "a" / "checkpoint-2.bin"


def test_a_set_of_a_value_the_fmu_state_holds_is_refused_with_the_reason(taken, tmp_path):
    path, cp = taken
    message = _refused(lambda: run(_resolved(path, ["components.a.parameters.int_param=4"]), tmp_path / "b",
                                   plots="none", from_checkpoint=cp))
    assert "a.int_param = 4 here, 3 in the checkpoint" in message and "would override" in message
    assert not (tmp_path / "b").exists()


@pytest.mark.parametrize("override, differs", [("step=0.25", "the step"), ("algorithm=jacobi", "the algorithm"),
                                               ("record=[n.counter]", "the recorded signals")])
def test_a_checkpoint_of_another_scenario_is_refused(taken, tmp_path, override, differs):
    path, cp = taken
    message = _refused(lambda: run(_resolved(path, [override]), tmp_path / "b", plots="none", from_checkpoint=cp))
    assert "of another scenario" in message and differs in message


def test_a_checkpoint_after_the_stop_time_is_refused(taken, tmp_path):
    path, cp = taken
    message = _refused(lambda: run(_resolved(path, ["stop_time=1"]), tmp_path / "b", plots="none",
                                   from_checkpoint=cp))
    assert "taken at 2 s, not before this run's stop time 1 s" in message


@pytest.mark.parametrize("damage, says", [(lambda b: b[:-7], "damaged checkpoint (cut short)"),
                                          (lambda b: b"PK\x03\x04" + b[4:], "not a checkpoint of this tool"),
                                          (lambda b: b[:40], "damaged checkpoint")])
def test_a_damaged_checkpoint_is_one_line(taken, tmp_path, damage, says):
    path, cp = taken
    bad = tmp_path / "bad.bin"
    bad.write_bytes(damage(cp.read_bytes()))
    message = _refused(lambda: run(_resolved(path), tmp_path / "b", plots="none", from_checkpoint=bad))
    assert str(bad) in message and says in message


def test_a_state_the_fmu_refuses_ends_the_run_with_its_reason(taken, tmp_path):
    """A checkpoint whose FMU state was altered: the FMU's own check (tests/fmus/fmi2_shell.c)
    refuses it, and the run ends in one line naming the component."""
    path, cp = taken
    data = cp.read_bytes()
    at = data.index(b"tests shell state 1")
    bad = tmp_path / "bad.bin"
    bad.write_bytes(data[:at] + b"X" + data[at + 1:])
    r = run(_resolved(path), tmp_path / "b", plots="none", from_checkpoint=bad)
    assert r.error and "component 'n'" in r.error and "not a state of this FMU" in r.error
