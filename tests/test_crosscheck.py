"""The FMI cross-check (orchestrate.py cross-check, orchestration/crosscheck.py): a
repository that holds another tool's FMUs (ours in C, tests/fmus/, as the tool "tests-c")
with references computed here independently (the analytic exp(-t), scipy's solve_ivp,
the identity of a feedthrough), into which we export our native FMUs and import theirs.
fmpy's own checker of vendor repositories (fmpy.cross_check.validate_vendor_repo) passes
on the whole; fmpy, as an independent importer, passes our FMUs against our references;
our verdicts are the ones the FMUs call for (passed, failed in initialization, rejected for
a missing interface)."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.cross_check import validate_result
from fmpy.cross_check.validate_vendor_repo import validate_repo
from fmpy.util import read_csv
from scipy.integrate import solve_ivp
from test_fmi_world import bouncing_ball

from orchestration.crosscheck import Opt, write_csv
from orchestration.crosscheck import read_csv as read_xc_csv

ROOT = Path(__file__).resolve().parent.parent


def _table(columns):
    names = list(columns)
    out = np.empty(len(columns["time"]), dtype=[(n, float) for n in names])
    for n in names:
        out[n] = columns[n]
    return out


def _van_der_pol(t):
    sol = solve_ivp(lambda _, x: [x[1], (1 - x[0] ** 2) * x[1] - x[0]], (0, 10), [2.0, 0.0], t_eval=t,
                    rtol=1e-10, atol=1e-12)
    return sol.y


def _lay_out(repo, kind, model, fmu, opt, ref, inputs=None, fmi_version="2.0"):
    d = repo / "fmus" / fmi_version / kind / "linux64" / "tests-c" / "1.0" / model
    d.mkdir(parents=True)
    (d / f"{model}.fmu").write_bytes(Path(fmu).read_bytes())
    (d / f"{model}_ref.opt").write_text(opt.text())
    write_csv(d / f"{model}_ref.csv", _table(ref))
    if inputs is not None:
        write_csv(d / f"{model}_in.csv", _table(inputs))


EXPECTED = {("cs", "Dahlquist"): "passed", ("me", "Dahlquist"): "passed", ("me", "VanDerPol"): "passed",
            ("cs", "Feedthrough"): "passed", ("cs", "FailInit"): "failed", ("cs", "VanDerPol"): "rejected"}


@pytest.fixture(scope="module")
def repo(c_fmus, fmus, tmp_path_factory):
    repo = tmp_path_factory.mktemp("xc")
    t5, t10, t1 = np.linspace(0, 5, 501), np.linspace(0, 10, 1001), np.linspace(0, 1, 101)
    for kind in ("cs", "me"):
        _lay_out(repo, kind, "Dahlquist", c_fmus["Dahlquist"], Opt(0, 5, 0.01), {"time": t5, "x": np.exp(-t5)})
    x0, x1 = _van_der_pol(t10)
    for kind in ("me", "cs"):  # in cs/ it is an FMU without co-simulation: our master rejects it
        _lay_out(repo, kind, "VanDerPol", c_fmus["VanDerPol"], Opt(0, 10, 0.01, 1e-6), {"time": t10, "x0": x0,
                                                                                       "x1": x1})
    _lay_out(repo, "cs", "Feedthrough", c_fmus["Feedthrough"], Opt(0, 1, 0.01),
             {"time": t1, "real_out": 2 * t1}, {"time": [0.0, 1.0], "real_in": [0.0, 2.0]})
    _lay_out(repo, "cs", "FailInit", c_fmus["FailInit"], Opt(0, 1, 0.1), {"time": t1, "y": 0 * t1})
    # FMI 1.0 (fmus/1.0/): the bouncing ball's analytic height, Dahlquist's e^-t
    _lay_out(repo, "cs", "Dahlquist1", c_fmus["Dahlquist1"], Opt(0, 5, 0.01), {"time": t5, "x": np.exp(-t5)},
             fmi_version="1.0")
    t2 = np.linspace(0, 2, 201)  # before the Zeno point of its bounces (2.56 s)
    _lay_out(repo, "me", "BouncingBall1", c_fmus["BouncingBall1"], Opt(0, 2, 0.01, 1e-8),
             {"time": t2, "h": bouncing_ball(t2)}, fmi_version="1.0")
    r = subprocess.run([sys.executable, str(ROOT / "orchestrate.py"), "cross-check", "--out", str(repo)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return repo, r.stdout


def test_our_verdicts_are_the_ones_the_fmus_call_for(repo):
    repo, stdout = repo
    base = repo / "results" / "2.0"
    for (kind, model), verdict in EXPECTED.items():
        d = base / kind / "linux64" / "tdc-cosim" / "0.1.0" / "tests-c" / "1.0" / model
        assert sorted(p.name for p in d.iterdir() if p.suffix != ".md" and p.suffix != ".csv") == [verdict], d
        assert f"{verdict:<9} {kind} tests-c 1.0 {model}" in stdout
    assert "VanDerPol.fmu has no co-simulation interface" in stdout and "fmi2ExitInitializationMode" in stdout
    for kind, model in (("cs", "Dahlquist1"), ("me", "BouncingBall1")):
        d = repo / "results" / "1.0" / kind / "linux64" / "tdc-cosim" / "0.1.0" / "tests-c" / "1.0" / model
        assert (d / "passed").is_file() and f"passed    {kind} (FMI 1.0) tests-c 1.0 {model}" in stdout, stdout
    assert "8 FMUs exported; imported 8: 6 passed, 1 failed, 1 rejected" in stdout
    me = read_xc_csv(base / "me" / "linux64" / "tdc-cosim" / "0.1.0" / "tests-c" / "1.0" / "Dahlquist" /
                     "Dahlquist_out.csv")
    assert np.abs(me["x"] - np.exp(-me["time"])).max() < 1e-4  # CVode at the _ref.opt's tolerance, not just the band


def test_fmpys_checker_of_vendor_repositories_passes_on_the_whole(repo):
    """Its one problem is the one planted in the other tool's tree (the FMU we reject)."""
    fmu_count, result_count, problems = validate_repo(str(repo[0]))
    planted = repo[0] / "fmus/2.0/cs/linux64/tests-c/1.0/VanDerPol/VanDerPol.fmu"
    assert problems == [f"{planted} does not support co-simulation"]
    assert fmu_count == 8 + len(EXPECTED) + 2 and result_count == len(EXPECTED) + 2  # and the two FMI 1.0 ones


@pytest.mark.parametrize("kind, model", [("cs", "HelixTrajectory"), ("cs", "NavigationSensors"), ("cs", "TDCController"),
                                         ("cs", "UnderwaterVehicle"), ("me", "HelixTrajectory"),
                                         ("me", "UnderwaterVehicle"), ("cs", "Thrusters_rexrov"),
                                         ("me", "Thrusters_rexrov")])
def test_fmpy_as_importer_passes_our_fmus_against_our_references(repo, kind, model):
    d = repo[0] / "fmus" / "2.0" / kind / "linux64" / "tdc-cosim" / "0.1.0" / model
    opt = Opt.read(d / f"{model}_ref.opt")
    inputs = d / f"{model}_in.csv"
    reference = read_csv(str(d / f"{model}_ref.csv"))
    res = simulate_fmu(str(d / f"{model}.fmu"), start_time=opt.start, stop_time=opt.stop, output_interval=opt.step,
                       input=read_csv(str(inputs)) if inputs.exists() else None,
                       output=list(reference.dtype.names[1:]),
                       fmi_type="ModelExchange" if kind == "me" else "CoSimulation", relative_tolerance=opt.tolerance)
    assert validate_result(result=res, reference=reference, t_start=opt.start, t_stop=opt.stop) is None


def test_the_plants_model_exchange_reference_is_its_rk4_run_within_cvodes_tolerance(repo):
    """The exported model-exchange reference (our master's CVode at rtol 1e-10 on its
    constant command) against fmpy's co-simulation run of the same FMU, RK4 at h = 0.0025 s
    (seen: 1.5e-6 m apart)."""
    d = repo[0] / "fmus/2.0/me/linux64/tdc-cosim/0.1.0/UnderwaterVehicle"
    me = read_csv(str(d / "UnderwaterVehicle_ref.csv"))
    opt = Opt.read(d / "UnderwaterVehicle_ref.opt")
    assert opt.tolerance == 1e-10
    eta = [f"eta[{k}]" for k in range(1, 7)]
    cs = simulate_fmu(str(d / "UnderwaterVehicle.fmu"), stop_time=opt.stop, output_interval=opt.step, output=eta,
                      input=read_csv(str(d / "UnderwaterVehicle_in.csv")), start_values={"h": 0.0025})
    assert np.allclose(me["time"], cs["time"], rtol=0, atol=1e-9)
    assert max(np.abs(me[n] - cs[n]).max() for n in eta) < 1e-5
    assert np.ptp(me["eta[4]"]) > 0.01  # the command rolls it: the comparison is not of noise
