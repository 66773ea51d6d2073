"""Remote slaves (orchestration/remote): an FMU alone in a sandboxed process behind the
proxy gives the in-process run bit for bit, on FMUs that exercise what the FMI layer
handles (every FMI 2.0 and 3.0 type, strings along connections, feedthrough, arrays sized by
a structural parameter, a stop request, model exchange with events, input files, a failure
in initialization); and a server that breaks the protocol, dies or hangs ends its run with
one line, never a traceback or a hang of the master."""
import json
import sys
import time
from pathlib import Path

import pytest
from test_fmi_world import FEEDTHROUGH_VALUES, FMI3_VALUES

from orchestration import remote
from orchestration.remote.client import RemoteFailure
from orchestration.resolve import resolve
from orchestration.run import simulate
from orchestration.scenario import load
from study import cli

PAPER = Path(__file__).resolve().parent.parent / "scenarios" / "paper"


def _params(values):
    return "".join(f"      {k}: {v!r}\n".replace("True", "true") for k, v in values.items())


SCENARIOS = {
    "every FMI 2.0 type": lambda f: f"step: 0.1\nstop_time: 0.5\ncomponents:\n  ft:\n    fmu: {f['Feedthrough']}\n"
                                    f"    parameters:\n{_params(FEEDTHROUGH_VALUES)}",
    "integers, strings and feedthrough along connections": lambda f: f"""step: 0.5
stop_time: 3.0
components:
  n: {{fmu: {f['Counter']}}}
  a: {{fmu: {f['Feedthrough']}, parameters: {{string_in: "from a"}}}}
  b: {{fmu: {f['Feedthrough']}}}
connections:
  - n.counter -> a.real_in
  - n.counter -> a.int_in
  - a.string_out -> b.string_in
  - a.real_out -> b.real_in
record: [n.counter, a.real_out, a.int_out, b.real_out]
""",
    "a stop request": lambda f: f"step: 0.2\nstop_time: 20.0\ncomponents:\n  n: {{fmu: {f['Counter']}}}\n",
    "every FMI 3.0 type and terminateSimulation": lambda f: f"step: 0.1\nstop_time: 1.0\ncomponents:\n  ft:\n"
                                                            f"    fmu: {f['Feedthrough3']}\n    parameters:\n"
                                                            f"{_params(FMI3_VALUES)}",
    "FMI 3.0 arrays sized by a structural parameter": lambda f: f"""step: 0.1
stop_time: 1.0
components:
  ss:
    fmu: {f['StateSpace3']}
    parameters: {{n: 3, A: [[-1, 0, 0], [0, -2, 0], [0, 0, -3]], x0: [1, 1, 1]}}
""",
    "model exchange with state events": lambda f: f"step: 0.05\nstop_time: 2.0\ncomponents:\n"
                                                  f"  ball: {{fmu: {f['BouncingBall']}, interface: model-exchange}}\n",
    "model exchange past a Zeno point": lambda f: f"step: 0.05\nstop_time: 3.0\ncomponents:\n"
                                                  f"  ball: {{fmu: {f['BouncingBall']}, interface: model-exchange}}\n",
    "FMI 1.0 co-simulation and model exchange": lambda f: f"step: 0.05\nstop_time: 2.0\ncomponents:\n"
                                                          f"  d: {{fmu: {f['Dahlquist1']}}}\n"
                                                          f"  ball: {{fmu: {f['BouncingBall1']}}}\n",
    "a failure in initialization": lambda f: f"step: 0.1\nstop_time: 1.0\ncomponents:\n  bad: {{fmu: {f['FailInit']}}}\n",
}


@pytest.mark.parametrize("name", list(SCENARIOS))
def test_remote_slaves_give_the_in_process_run_bit_for_bit(c_fmus, tmp_path, capsys, name):
    """--isolate: every FMU a remote slave in its own sandbox; the same exit code, the same
    results.csv bytes, the same metrics but for the wall time, the same error line."""
    s = tmp_path / "s.yaml"
    s.write_text(SCENARIOS[name](c_fmus))
    got = {}
    for isolate in (False, True):
        out = tmp_path / f"out{isolate}"
        code = cli.main([str(s), "--out", str(out), "--quiet", "--plots", "none"] + (["--isolate"] * isolate))
        err = capsys.readouterr().err.replace(str(out), "OUT")
        results = (out / "results.csv").read_bytes() if (out / "results.csv").exists() else None
        metrics = json.loads((out / "metrics.json").read_text()) if (out / "metrics.json").exists() else {}
        metrics = {k: v for k, v in metrics.items() if k not in ("wall_time_s", "real_time_factor", "core")}
        got[isolate] = (code, results, metrics, err)
    assert got[True] == got[False]


def test_the_paper_loop_with_a_remote_controller_is_the_in_process_loop(fmus, tmp_path):
    r = resolve(load(PAPER / "helix_lambda0.01.yaml", ["stop_time=2"]))
    a, e1 = simulate(r)
    host = remote.Host()
    r.components["controller"].runs_in = "sandbox"
    b, e2 = simulate(r, hosts={"sandbox": host})
    assert e1 is None and e2 is None
    ta, va = a.recorded()
    tb, vb = b.recorded()
    assert (ta == tb).all() and (va == vb).all()
    used = host.stats["controller"]
    assert used["layer"] == "bwrap" and used["calls"] >= r.n_steps and used["cpu_s"] > 0


BAD_SERVERS = {  # what the server does instead of a step, and what the master says
    "a frame larger than the limit": ("self.channel.send(struct.pack('<I', 1 << 30))",
                                      "its process sent a malformed message (a frame of 1073741824 bytes)"),
    "values cut short": ("return wire.STEPPED_HEAD.pack(0, 0.0) + bytes(3)", "its process sent malformed values"),
    "values too long": ("return super().step(body) + bytes(8)", "its process sent malformed values"),
    "an unknown message": ("self.channel.send(wire.frame(99)); self.channel.send = lambda data: None",
                           "answered with message 99"),
    "not JSON": ("self.channel.send(wire.frame(wire.FAILED, b'{not json')); self.channel.send = lambda data: None",
                 "a message that is not JSON"),
    "death mid-step": ("os._exit(7)", "its process ended (exit code 7)"),
    "a hang": ("time.sleep(600)", "asleep or blocked: it hangs?"),
}

FAKE = """import os, struct, sys, time
from orchestration.remote import server, wire


class Bad(server.Server):
    def step(self, body):  # (a misbehaviour that answers itself silences the real answer)
        {misbehaviour}
        return b""


server.Server = Bad
server.main(sys.argv[1:])
"""


@pytest.mark.parametrize("name", list(BAD_SERVERS))
def test_a_server_that_breaks_the_protocol_ends_its_run_in_one_line(c_fmus, tmp_path, name):
    """The master trusts nothing the server sends: a huge frame, values cut short, an unknown
    message, bad JSON, a death or a hang mid-step end the run with an FMU error naming the
    component and what went wrong (the fake server is this test's; the hang is found by the
    blocked-time budget, 5 s here)."""
    code, words = BAD_SERVERS[name]
    server = tmp_path / "server.py"
    server.write_text(FAKE.format(misbehaviour=code))
    host = remote.Host(budget=remote.Budget(blocked_s=5.0), server=[sys.executable, str(server)], readable=[server])
    s = tmp_path / "s.yaml"
    s.write_text(f"step: 0.1\nstop_time: 1.0\ncomponents:\n  d: {{fmu: {c_fmus['Dahlquist']}, runs_in: sandbox}}\n")
    r = resolve(load(s))
    t0 = time.perf_counter()
    try:
        series, error = simulate(r, hosts={"sandbox": host})
    except RemoteFailure as e:  # a failure while loading or initializing
        error = str(e)
    assert error and words in error and "component 'd'" in error, error
    assert "\n" not in error and time.perf_counter() - t0 < 60
