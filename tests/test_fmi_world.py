"""FMUs as other tools export them (tests/fmus/, written in C and built by gcc): the master
against fmpy.simulate_fmu on the same FMU, and against hand-written loops of FMI calls."""
import shutil
import tempfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.util import read_csv

from study import cli


def scenario(tmp_path, text, name="s.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def run(tmp_path, text, *args, code=0):
    out = tmp_path / "out"
    assert cli.main([str(scenario(tmp_path, text)), "--out", str(out), "--quiet", "--plots", "none", *args]) == code
    return read_csv(str(out / "results.csv")) if (out / "results.csv").exists() else None


class Slave:
    """An FMI 2.0 co-simulation instance driven by hand through fmpy's wrappers."""

    def __init__(self, path, name):
        self.dir = tempfile.mkdtemp()
        md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path), unzipdir=self.dir),
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def get(self, name):
        return self.fmu.getReal([self.vr[name]])[0]

    def set(self, name, value):
        self.fmu.setReal([self.vr[name]], [value])

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def test_a_single_fmu_records_what_fmpy_records(c_fmus, tmp_path):
    rows = run(tmp_path, f"step: 0.1\nstop_time: 2.0\ncomponents:\n  d: {{fmu: {c_fmus['Dahlquist']}}}\n")
    ref = simulate_fmu(str(c_fmus["Dahlquist"]), stop_time=2.0, output_interval=0.1)
    # to round-off: fmpy steps by differences of its output times, the master by H itself
    assert np.array_equal(rows["time"], ref["time"]) and rows["d.x"] == pytest.approx(ref["x"], rel=1e-13)
    assert rows["d.x"][1] == 0.9 and rows["d.x"][-1] == pytest.approx(0.9 ** 20, rel=1e-13)  # forward Euler by hand


CHAIN = """step: 0.1
stop_time: 1.0
components:
{first}
{second}
connections:
  - d.x -> ft.real_in
record: [d.x, ft.real_out]
"""


@pytest.mark.parametrize("listed", [("d", "ft"), ("ft", "d")])
def test_a_feedthrough_chain_does_not_depend_on_the_listing_order(c_fmus, tmp_path, listed):
    """Dahlquist -> Feedthrough (whose real_out depends on real_in, as its ModelStructure says):
    at every t_k the feedthrough's output is x(t_k), as a hand-written loop of FMI calls gives."""
    entries = {"d": f"  d: {{fmu: {c_fmus['Dahlquist']}}}", "ft": f"  ft: {{fmu: {c_fmus['Feedthrough']}}}"}
    rows = run(tmp_path, CHAIN.format(first=entries[listed[0]], second=entries[listed[1]]))
    d, ft = Slave(c_fmus["Dahlquist"], "d"), Slave(c_fmus["Feedthrough"], "ft")
    expected = []
    for k in range(11):
        x = d.get("x")
        ft.set("real_in", x)
        expected.append((0.1 * k, x, ft.get("real_out")))
        d.fmu.doStep(0.1 * k, 0.1)
        ft.fmu.doStep(0.1 * k, 0.1)
    d.close(), ft.close()
    assert [tuple(map(float, r)) for r in rows] == expected  # bit for bit: the same calls
    assert tuple(rows[0])[1:] == (1.0, 1.0) and tuple(rows[1])[1:] == (0.9, 0.9)


def test_an_algebraic_loop_is_refused_with_its_connections(c_fmus, tmp_path, capsys):
    text = f"""step: 0.1
stop_time: 1.0
components:
  a: {{fmu: {c_fmus['Feedthrough']}}}
  b: {{fmu: {c_fmus['Feedthrough']}}}
connections:
  - a.real_out -> b.real_in
  - b.real_out -> a.real_in
"""
    assert run(tmp_path, text, code=2) is None
    err = capsys.readouterr().err.strip()
    assert "a.real_out -> b.real_in" in err and "b.real_out -> a.real_in" in err and "algebraic loop" in err
    assert err.count("\n") == 0 and "s.yaml:" in err


def test_a_failure_in_initialization_is_reported_as_itself(c_fmus, tmp_path, capsys):
    """FailInit fails in exitInitializationMode while Dahlquist is initialized: FMI forbids
    fmi2Terminate on an instance still in initialization; the first real error is the message."""
    text = f"""step: 0.1
stop_time: 1.0
components:
  d: {{fmu: {c_fmus['Dahlquist']}}}
  pump: {{fmu: {c_fmus['FailInit']}}}
"""
    run(tmp_path, text, code=1)
    err = capsys.readouterr().err.strip()
    assert "component 'pump'" in err and "fmi2ExitInitializationMode returned error" in err, err
    assert "p0 = -1 bar must be positive" in err and "Traceback" not in err and err.count("\n") == 0, err


def test_a_controller_that_fails_in_initialization_is_reported_with_its_log(fmus, tmp_path):
    from study.validation.harness import validate
    m = tmp_path / "map.yaml"
    m.write_text("parameters: {delay_samples: 0}\n")
    report, code = validate(fmus["TDCController"], m, out=tmp_path / "out", jobs=2, log=lambda *a: None)
    assert code == 1
    for case in report["cases"]:
        assert "delay_samples = 0 must be at least 1" in case["reason"], case["reason"]
        assert "AttributeError" not in case["reason"]
    log = (tmp_path / "out" / "cases" / "helix_nominal" / "run1" / "fmu.log").read_text()
    assert "delay_samples = 0 must be at least 1" in log
