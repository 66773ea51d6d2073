"""One FMU for a whole loop (orchestrate.py export-fmu, orchestration/container.py): the
paper loop with our native FMUs packed in fmpy's container FMU, run by fmpy, by libcosim
and by our master, against our own run of the scenario as exported (Jacobi, with its
for_jacobi overrides: the container steps every component, then passes the connections);
the unconnected inputs of a component become the container's inputs; what the container
cannot hold is refused in one line."""
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from orchestration.libcosim import run_local_slaves
from orchestration.resolve import resolve
from orchestration.run import simulate
from orchestration.scenario import load
from study.cli import native_swap

ROOT = Path(__file__).resolve().parent.parent
HELIX = ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml"
STOP = 4.0


def _orchestrate(*args):
    r = subprocess.run([sys.executable, str(ROOT / "orchestrate.py"), *map(str, args)], capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr.strip()


@pytest.fixture(scope="module")
def loop(fmus, tmp_path_factory):
    """(the container FMU, our run of the scenario it was exported from: times, values, names)."""
    out = tmp_path_factory.mktemp("container") / "loop.fmu"
    code, stdout, err = _orchestrate("export-fmu", HELIX, "-o", out, "--native", "--set", f"stop_time={STOP}")
    assert code == 0, err
    assert "for_jacobi: algorithm=jacobi, controller.delay_samples=3" in err  # what it did, said
    assert "runs where its components have binaries: linux64, win64" in stdout
    r = resolve(load(HELIX, [f"stop_time={STOP}", "algorithm=jacobi", "controller.delay_samples=3"], native_swap()))
    series, error = simulate(r)
    assert error is None
    t, v = series.recorded()
    return out, t, v, [f"{c}.{n}" for c, n in r.record]


def test_the_container_passes_fmpy_validate_and_is_the_same_bytes_when_exported_again(loop, tmp_path):
    out, *_ = loop
    assert validate_fmu(str(out)) == []
    again = tmp_path / "again.fmu"
    assert _orchestrate("export-fmu", HELIX, "-o", again, "--native", "--set", f"stop_time={STOP}")[0] == 0
    assert again.read_bytes() == out.read_bytes()
    assert "Container.zip" not in zipfile.ZipFile(out).namelist()  # fmpy 0.3.32 packs its half-written archive


def test_fmpy_runs_the_container_as_our_master_runs_the_scenario_bit_for_bit(loop):
    out, t, v, names = loop
    res = simulate_fmu(str(out), stop_time=STOP, output_interval=0.01)
    assert np.array_equal(res["time"], t)  # the same rows: t = 0 and after every step
    for i, name in enumerate(names):
        assert np.array_equal(res[name], v[:, i]), name


def test_libcosim_and_our_master_run_the_container_as_the_scenario(loop, tmp_path):
    out, t, v, names = loop
    s = tmp_path / "one.yaml"
    s.write_text(f"step: 0.01\nstop_time: {STOP}\ncomponents:\n  loop: {{fmu: {out}}}\n")
    r = resolve(load(s))
    series, error = simulate(r)
    assert error is None
    ours = series.recorded()[1]
    outputs = [(c, n) for c, n in r.record]
    for i, name in enumerate(names):
        assert np.array_equal(ours[:, outputs.index(("loop", name))], v[:, i]), name
    times, values = run_local_slaves(r, [("loop", "plant.eta[1]"), ("loop", "controller.tau[6]")])
    assert np.allclose(times, t[1:], rtol=0, atol=1e-9)  # libcosim's samples: after each step, in ns
    assert np.array_equal(values[:, 0], v[1:, names.index("plant.eta[1]")])
    assert np.array_equal(values[:, 1], v[1:, names.index("controller.tau[6]")])


def test_unconnected_inputs_become_the_containers_inputs(c_fmus, tmp_path):
    s = tmp_path / "ft.yaml"
    s.write_text(f"step: 0.1\nstop_time: 1.0\ncomponents:\n  ft: {{fmu: {c_fmus['Feedthrough']}, "
                 f"parameters: {{real_param: 2.5}}}}\nrecord: [ft.real_out, ft.int_out]\n")
    out = tmp_path / "ft.fmu"
    code, _, err = _orchestrate("export-fmu", s, "-o", out)
    assert code == 0, err
    md = {v.name: v for v in read_model_description(str(out)).modelVariables}
    assert md["ft.real_in"].causality == "input" and md["ft.int_in"].causality == "input"
    assert md["ft.real_param"].causality == "parameter" and md["ft.real_param"].start == "2.5"
    assert md["ft.real_out"].causality == "output"
    signal = np.array([(0.0, 1.0, 3), (0.5, 4.0, 7)], dtype=[("time", float), ("ft.real_in", float),
                                                             ("ft.int_in", np.int32)])
    res = simulate_fmu(str(out), stop_time=1.0, output_interval=0.1, input=signal)
    late = res["time"] > 0.55
    assert np.all(res["ft.real_out"][late] == 4.0) and np.all(res["ft.int_out"][late] == 7)


@pytest.mark.parametrize("what, scenario_tail, line", [
    ("pythonfmu components", None, "is a pythonfmu FMU: it runs only where this machine's Python is"),
    ("a connection factor", "connections:\n  - {from: a.real_out, to: b.real_in, factor: 2.0}\n",
     "has a factor or an offset, which fmpy's container cannot apply"),
])
def test_what_the_container_cannot_hold_is_refused_in_one_line(c_fmus, fmus, tmp_path, what, scenario_tail, line):
    if scenario_tail is None:
        s = HELIX
    else:
        s = tmp_path / "s.yaml"
        s.write_text(f"step: 0.1\nstop_time: 1.0\ncomponents:\n  a: {{fmu: {c_fmus['Feedthrough']}}}\n"
                     f"  b: {{fmu: {c_fmus['Feedthrough']}}}\n" + scenario_tail)
    code, _, err = _orchestrate("export-fmu", s, "-o", tmp_path / "x.fmu")
    assert code == 2 and len(err.splitlines()) == 1 and line in err, err
    assert not (tmp_path / "x.fmu").exists()
