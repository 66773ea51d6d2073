"""The native FMUs (fmus/native, issue 11) against their pythonfmu twins and against hosts
that have no Python: the same bits in every paper scenario, the same outputs alone over
random inputs and parameters, the same messages and statuses for bad parameters; a C host
with nothing but PATH; the FMU's sources/ alone compiled, also under AddressSanitizer and
UndefinedBehaviorSanitizer; two instances in one process; libcosim."""
import math
import random
import shutil
import subprocess
import sys
import zipfile
import zlib
from pathlib import Path
from xml.etree import ElementTree as ET

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, defaultCallbacks, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

from fmus.native import build as native
from fmus.native.toolchain import MATHS
from orchestration.resolve import resolve
from orchestration.run import simulate
from orchestration.scenario import load

ROOT = Path(__file__).resolve().parent.parent
PAPER = sorted(p for p in (ROOT / "scenarios" / "paper").glob("*.yaml") if not p.name.startswith("_"))
NAMES = ["UnderwaterVehicle", "TDCController", "ComputedTorqueController", "PDController", "HelixTrajectory",
         "StepTrajectory", "NavigationSensors", "Thrusters_rexrov", "Thrusters_bluerov2_heavy"]


@pytest.fixture(scope="session")
def twins(fmus):
    """name -> (pythonfmu FMU, native FMU)."""
    built = native.build()
    from fmus import vehicles  # and each vehicle file's plant (tests/test_vehicles.py runs those)
    with_thrusters = [v for v in vehicles.names() if vehicles.load(v).thrusters is not None]
    assert with_thrusters == ["bluerov2_heavy", "rexrov"]  # as the vehicle files say
    assert sorted(built) == sorted(NAMES[:-2] + [f"{n}_{v}" for n in ("UnderwaterVehicle", "ComputedTorqueController")
                                                for v in vehicles.names()] + [f"Thrusters_{v}" for v in with_thrusters])
    return {n: (fmus[n], built[n]) for n in NAMES}


@pytest.fixture
def native_swap(twins):
    """The FMU-swap map of --native: each of our FMUs to its native twin."""
    return {str(p.resolve()): str(n) for p, n in twins.values()}


def _run(path, swap=None):
    series, error = simulate(resolve(load(path, (), swap)))
    assert error is None, error
    return series


@pytest.mark.parametrize("scenario", PAPER, ids=lambda p: p.stem)
def test_each_paper_scenario_is_the_same_bit_for_bit(native_swap, scenario):
    python = _run(scenario)
    c = _run(scenario, native_swap)
    assert c.names == python.names and c.rows == python.rows
    assert np.array_equal(c.data[:c.rows], python.data[:python.rows])  # every recorded signal, every row


# -- one FMU alone ------------------------------------------------------------------------

class Alone:
    """One FMU through fmpy's FMI 2.0 calls, its log kept."""

    def __init__(self, path, tmp):
        self.md = read_model_description(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.log = []
        cb = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(lambda env, inst, status, cat, msg: self.log.append((status, msg.decode())))
        cb.logger, cb.allocateMemory, cb.freeMemory = self._logger, defaultCallbacks.allocateMemory, defaultCallbacks.freeMemory
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=extract(str(path), unzipdir=tmp),
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName="alone")
        self.fmu.instantiate(callbacks=cb, loggingOn=True)
        self.dll, self.c = self.fmu.dll, self.fmu.component

    def set(self, values):
        import ctypes
        for name, v in values.items():
            var = self.vars[name]
            vr = (ctypes.c_uint * 1)(var.valueReference)
            if var.type == "Integer":
                assert self.dll.fmi2SetInteger(self.c, vr, 1, (ctypes.c_int * 1)(v)) == 0
            else:
                assert self.dll.fmi2SetReal(self.c, vr, 1, (ctypes.c_double * 1)(v)) == 0

    def initialize(self, values, start=0.0):
        self.dll.fmi2SetupExperiment(self.c, 0, 0.0, start, 0, 0.0)
        self.dll.fmi2EnterInitializationMode(self.c)
        self.set(values)
        return self.dll.fmi2ExitInitializationMode(self.c)

    def outputs(self):
        """The Real outputs, then the Integer ones."""
        vrs = {t: [v.valueReference for v in self.vars.values() if v.causality == "output" and v.type == t]
               for t in ("Real", "Integer")}
        return np.array(self.fmu.getReal(vrs["Real"]) + (self.fmu.getInteger(vrs["Integer"]) if vrs["Integer"] else []))

    def step(self, t, h):
        return self.dll.fmi2DoStep(self.c, t, h, 1)


SCALE = {"m": 5.0, "rad": 0.5, "m/s": 1.0, "rad/s": 0.3, "m/s2": 0.5, "rad/s2": 0.2, "N": 100.0, "N.m": 20.0}


def random_parameters(name, md, rng):
    """Parameters drawn around the defaults, inside what each component accepts."""
    out = {}
    for v in md.modelVariables:
        if v.causality != "parameter":
            continue
        start = float(v.start)
        if v.type == "Integer":
            out[v.name] = {"seed": rng.randrange(-2 ** 31, 2 ** 31), "delay_samples": rng.randint(1, 4),
                           "acceleration_source": rng.randint(0, 1), "applied_feedback": rng.randint(0, 1),
                           "saturation": rng.randint(0, 1)}[v.name]
        elif v.name == "sample_period" or v.name == "h":
            continue  # the step size is the test's
        elif v.name.startswith("tau_max"):
            out[v.name] = rng.choice([0.0, rng.uniform(20.0, 200.0)])
        elif v.name.startswith(("center", "initial", "amplitude", "eta0", "nu0", "tau_initial")):
            out[v.name] = start + rng.uniform(-0.1, 0.1)  # signed
        elif v.name.startswith("sigma_"):
            out[v.name] = rng.uniform(0.0, 0.05)
        elif start == 0.0:
            continue  # r_g, r_b, a zero added mass or gain: kept
        elif v.name == "b":
            out[v.name] = rng.uniform(-0.5, 0.5)
        else:
            out[v.name] = start * rng.uniform(0.8, 1.2)
    return out


@pytest.mark.parametrize("name", NAMES)
def test_each_fmu_alone_equals_its_twin_over_random_inputs_and_parameters(twins, tmp_path, name):
    rng = random.Random(zlib.crc32(name.encode()))
    py, c = (Alone(p, tmp_path / k) for k, p in zip(("py", "c"), twins[name]))
    for trial in range(3):
        if trial:
            for f in (py, c):
                assert f.dll.fmi2Reset(f.c) == 0
        params = random_parameters(name, py.md, rng)
        assert py.initialize(params) == c.initialize(params) == 0
        assert np.array_equal(py.outputs(), c.outputs())
        inputs = [n for n, v in py.vars.items() if v.causality == "input"]
        t, h = 0.0, 0.01
        for k in range(40):
            values = {n: rng.uniform(-1, 1) * SCALE.get(py.vars[n].unit, 0.5) for n in inputs}
            for f in (py, c):
                f.set(values)
            assert py.step(t, h) == c.step(t, h) == 0
            t += h
            assert np.array_equal(py.outputs(), c.outputs()), f"trial {trial}, step {k}"


def _off_diagonal(name, rng, scale, symmetric=False):
    """A random 6 x 6 ``name`` with a zero diagonal, as FMU parameters ``name[i,j]``."""
    out = {}
    for i in range(1, 7):
        for j in range(1, 7):
            if i != j and (not symmetric or i < j):
                out[f"{name}[{i},{j}]"] = rng.uniform(-1.0, 1.0) * scale
                if symmetric:
                    out[f"{name}[{j},{i}]"] = out[f"{name}[{i},{j}]"]
    return out


# Each branch of the native plant's maths that the shipped vehicles leave off, switched on
# alone by a random vehicle (docs/plant.md: the general vehicle)
BRANCHES = {
    "linear damping coupling only": lambda rng: _off_diagonal("D_lin_coupling", rng, 2.0),
    "quadratic damping coupling only": lambda rng: _off_diagonal("D_quad_coupling", rng, 5.0),
    "added-mass coupling": lambda rng: _off_diagonal("added_mass_coupling", rng, 0.5, symmetric=True),
    "products of inertia": lambda rng: {f"I_prod[{k}]": rng.uniform(-0.2, 0.2) for k in range(1, 4)},
    "CG and CB offsets": lambda rng: {**{f"r_g[{k}]": rng.uniform(-0.05, 0.05) for k in range(1, 4)},
                                     **{f"r_b[{k}]": rng.uniform(-0.05, 0.05) for k in range(1, 4)}},
    "W different from B": lambda rng: {"W": 2632.4582941673975 * rng.uniform(0.9, 1.1)},
}


@pytest.mark.parametrize("H, h", [(0.01, 0.01), (0.3, 0.1), (0.05, 0.02)], ids=["H=h", "H=3h", "H=2.5h"])
@pytest.mark.parametrize("branch", list(BRANCHES))
def test_the_plant_equals_its_twin_on_random_vehicles_that_switch_on_each_branch(twins, tmp_path, branch, H, h):
    """Bit for bit, 30 steps of random commands and currents. H = 0.3 s with h = 0.1 s: H/h is
    2.9999999999999996 in binary, three RK4 steps as integrators.substeps counts them (within
    1e-9 of an integer), not two and a remainder; H = 0.05 s with h = 0.02 s: two steps and
    a remainder of 0.01 s."""
    rng = random.Random(zlib.crc32(f"{branch} {H} {h}".encode()))
    py, c = (Alone(p, tmp_path / k) for k, p in zip(("py", "c"), twins["UnderwaterVehicle"]))
    params = {**BRANCHES[branch](rng), "h": h}
    assert py.initialize(params) == c.initialize(params) == 0, py.log[-3:]
    t = 0.0
    for k in range(30):
        values = {**{f"tau[{j}]": rng.uniform(-1, 1) * (100.0 if j <= 3 else 20.0) for j in range(1, 7)},
                  **{f"current[{j}]": rng.uniform(-0.3, 0.3) for j in range(1, 4)}}
        for f in (py, c):
            f.set(values)
        assert py.step(t, H) == c.step(t, H) == 0
        t += H
        assert np.array_equal(py.outputs(), c.outputs()), f"{branch}, step {k}"
    assert np.abs(py.outputs()).max() > 0.1  # it moved


def random_thruster_layout(rng, lag, mode, n=8):
    """A layout of n thrusters that reaches all six degrees of freedom (a random one almost
    surely does; the FMU refuses one that does not): positions within 1 m, unit directions,
    limits of 50 to 500 N forward and reverse; with ``lag`` a time constant of 0.01 to 0.2 s
    (else none); ``mode``: clip (0) or scale (1)."""
    out = {}
    for k in range(1, n + 1):
        d = [rng.gauss(0.0, 1.0) for _ in range(3)]
        norm = math.sqrt(sum(x * x for x in d))
        for j in range(3):
            out[f"position[{k},{j + 1}]"] = rng.uniform(-1.0, 1.0)
            out[f"direction[{k},{j + 1}]"] = d[j] / norm
        out[f"u_max[{k}]"], out[f"u_min[{k}]"] = rng.uniform(50.0, 500.0), -rng.uniform(50.0, 500.0)
    out["time_constant"] = rng.uniform(0.01, 0.2) if lag else 0.0
    out["saturation"] = mode
    return out


@pytest.mark.parametrize("trial", range(6))
def test_the_thrusters_equal_their_twin_on_random_layouts_limits_and_lags(twins, tmp_path, trial):
    """Bit for bit over 30 steps of random commands, some beyond the limits and some within,
    at a random step size: each branch of thrusters.c (clip or scale, lag or none), each
    combination in two layouts."""
    rng = random.Random(zlib.crc32(f"thrusters {trial}".encode()))
    py, c = (Alone(p, tmp_path / k) for k, p in zip(("py", "c"), twins["Thrusters_rexrov"]))
    params = random_thruster_layout(rng, lag=trial % 2, mode=trial // 2 % 2)
    assert py.initialize(params) == c.initialize(params) == 0, py.log[-3:]
    assert np.array_equal(py.outputs(), c.outputs())
    H, t, saturated = rng.choice([0.01, 0.05, 0.1]), 0.0, []
    for k in range(30):
        scale = rng.choice([100.0, 2000.0])  # within reach, or beyond
        values = {f"tau_c[{j}]": rng.uniform(-1, 1) * (scale if j <= 3 else scale / 5) for j in range(1, 7)}
        for f in (py, c):
            f.set(values)
        assert py.step(t, H) == c.step(t, H) == 0
        t += H
        out = c.outputs()
        assert np.array_equal(py.outputs(), out), f"trial {trial}, step {k}"
        saturated.append(out[-1])
    assert 0 in saturated and max(saturated) > 0  # both sides of the limits were met


_rng = random.Random(1)
NEARLY_PARALLEL = {f"direction[{k},{j}]": 1.0 if j == 1 else 1e-10 * _rng.uniform(-1.0, 1.0)
                   for k in range(1, 9) for j in range(1, 4)}
# thrusters that barely push in surge (x components of 1e-11): T T^T is nearly singular in its
# first row and column only, so that only column 1 of A inv is off I (the check must read it)
SURGE_WEAK = {f"direction[{k},{j}]": 1e-11 * _rng.uniform(-1.0, 1.0) if j == 1 else _rng.uniform(-1.0, 1.0)
              for k in range(1, 9) for j in range(1, 4)}

BAD = [
    ("UnderwaterVehicle", {"h": 0.0}, "h = 0.0 s: the RK4 step must be at least 1e-06 s"),
    ("UnderwaterVehicle", {"added_mass_coupling[6,6]": 1.0}, "added_mass_coupling[6,6] = 1.0 must be 0: the "
                                                              "diagonal is in added_mass"),
    ("UnderwaterVehicle", {"D_lin_coupling[1,1]": 2.0}, "D_lin_coupling[1,1] = 2.0 must be 0"),
    ("UnderwaterVehicle", {"D_quad_coupling[3,3]": -1.0}, "D_quad_coupling[3,3] = -1.0 must be 0"),
    ("UnderwaterVehicle", {"D_quad_coupling[6,5]": float("inf")}, "D_quad_coupling[6,5] = inf is not finite"),
    ("UnderwaterVehicle", {"m": -1.0}, "m = -1.0 must be positive"),
    ("UnderwaterVehicle", {"D_lin[2]": -3.5}, "D_lin[2] = -3.5 must not be negative"),
    ("UnderwaterVehicle", {"added_mass[4]": -0.5}, "added_mass[4] = -0.5 must not be negative"),
    ("UnderwaterVehicle", {"eta0[5]": float("nan")}, "eta0[5] = nan is not finite"),
    ("UnderwaterVehicle", {"B": float("nan")}, "is not finite"),  # a scalar parameter's check, the twin's words
    ("UnderwaterVehicle", {"I[1]": -1.0}, "I[1] = -1.0 must be positive"),
    # |Ixy| > sqrt(Ix Iy): the inertia tensor, and so M, is not positive definite (Sylvester)
    ("UnderwaterVehicle", {"I_prod[1]": 1e6}, "M = M_RB + M_A is not positive definite (check I, I_prod, r_g and the "
                                              "added mass)"),
    ("TDCController", {"delay_samples": 0}, "delay_samples = 0 must be from 1 to 100000"),
    ("TDCController", {"sample_period": 0.0}, "sample_period = 0.0 s must be positive"),
    ("TDCController", {"applied_feedback": 2}, "applied_feedback = 2 must be 0 or 1"),
    ("TDCController", {"M_bar[3]": 0.0}, "must be positive"),
    ("TDCController", {"Kd[1]": -1.0}, "Kd = [-1.0, 3.0, 3.0, 3.0, 3.0, 3.0] must not be negative"),
    ("PDController", {"Ki[4]": float("inf")}, "input Ki[4] = inf is not finite"),
    ("ComputedTorqueController", {"I[2]": 0.0}, "I[2] = 0.0 must be positive"),
    ("HelixTrajectory", {"b": 1.0}, "b = 1.0 must satisfy |b| < 1"),
    ("HelixTrajectory", {"r": -2.0}, "r = -2.0 m must be positive"),
    ("NavigationSensors", {"sigma_eta_dot[6]": -0.01}, "sigma_eta_dot[6] = -0.01 must not be negative"),
    ("StepTrajectory", {"amplitude[1]": float("nan")}, "input amplitude[1] = nan is not finite"),
    ("Thrusters_rexrov", {"time_constant": -0.1}, "time_constant = -0.1 s must not be negative"),
    ("Thrusters_rexrov", {"u_max[8]": float("inf")}, "u_max[8] = inf is not finite"),
    ("Thrusters_rexrov", {"saturation": 2}, "saturation = 2: expected 0 (clip) or 1 (scale)"),
    ("Thrusters_rexrov", {"u_min[3]": 5.0}, "u_min[3] = 5.0, u_max[3] = 2000.0: expected u_min <= 0 <= u_max"),
    ("Thrusters_rexrov", {"direction[2,1]": float("nan")}, "direction[2,1] = nan is not finite"),
    ("Thrusters_rexrov", {f"direction[{k},{j}]": float(j == 1) for k in range(1, 9) for j in range(1, 4)},
     "the thrusters do not reach all six degrees of freedom (T T^T is singular)"),
    ("Thrusters_bluerov2_heavy", {"tau_c[4]": float("inf")}, "input tau_c[4] = inf is not finite"),
    # nearly parallel, 1e-10 off the x axis: T T^T inverts to finite values that are not its
    # inverse (A inv is 1e-6 or more from I), so only that check refuses it
    ("Thrusters_rexrov", NEARLY_PARALLEL, "the thrusters do not reach all six degrees of freedom (T T^T is singular)"),
    ("Thrusters_rexrov", SURGE_WEAK, "the thrusters do not reach all six degrees of freedom (T T^T is singular)"),
    # every thruster at the origin: no moment at all, T T^T's moment rows exactly zero (a zero pivot)
    ("Thrusters_rexrov", {f"position[{k},{j}]": 0.0 for k in range(1, 9) for j in range(1, 4)},
     "the thrusters do not reach all six degrees of freedom (T T^T is singular)"),
]


@pytest.mark.parametrize("name, values, words", BAD, ids=[f"{n}-{list(v)[0]}" for n, v, _ in BAD])
def test_bad_parameters_give_the_twins_message_and_status(twins, tmp_path, name, values, words):
    py, c = (Alone(p, tmp_path / k) for k, p in zip(("py", "c"), twins[name]))
    statuses = [f.initialize(values) for f in (py, c)]
    assert statuses[0] == statuses[1] == 4  # fmi2Fatal: as pythonfmu ends an instance whose setup raised
    first = [next(m for s, m in f.log if s >= 3) for f in (py, c)]
    assert first[0] == first[1] and words in first[1], first


def test_a_failing_step_gives_the_twins_message_and_discard(twins, tmp_path):
    """A NaN input, then a step size that is not the sample period: fmi2Discard and the
    twin's words. After a discard the slave is in state stepFailed, where FMI 2.0.4 section
    4.2.4 allows no fmi2DoStep: the native FMU refuses one (pythonfmu checks no state)."""
    py, c = (Alone(p, tmp_path / k) for k, p in zip(("py", "c"), twins["TDCController"]))
    for values, h in (({"eta_dot[4]": float("nan")}, 0.01), ({}, 0.05)):
        for f in (py, c):
            assert f.dll.fmi2Reset(f.c) == 0
            assert f.initialize({}) == 0
            f.set(values)
        assert py.step(0.0, h) == c.step(0.0, h) == 2
    assert [m for s, m in py.log if s >= 3] == [m for s, m in c.log if s >= 3]
    assert c.step(0.0, 0.01) == 3
    assert c.log[-1] == (3, "TDCController 'alone': fmi2DoStep is not allowed in state step failed")


@pytest.mark.parametrize("params, tau, words", [
    ({"eta0[5]": 1.5, "nu0[5]": 2.0}, 0.0, "pitch theta = 89."),  # climbing through 89 deg
    ({}, 1e13, "the state blew up: eta = ["),                    # a surge force no vehicle survives
], ids=["pitch limit", "blow-up"])
def test_a_plant_step_that_fails_gives_the_twins_message_and_discard(twins, tmp_path, params, tau, words):
    """The plant's own failures in a step (docs/plant.md): each twin discards the same step
    with the same words, the states in them included."""
    py, c = (Alone(p, tmp_path / k) for k, p in zip(("py", "c"), twins["UnderwaterVehicle"]))
    assert py.initialize(params) == c.initialize(params) == 0
    for f in (py, c):
        f.set({"tau[1]": tau})
    for k in range(400):
        status = py.step(0.01 * k, 0.01)
        assert c.step(0.01 * k, 0.01) == status
        if status:
            break
    assert status == 2  # fmi2Discard, after steps that went well
    first = [next(m for s, m in f.log if s >= 2) for f in (py, c)]
    assert first[0] == first[1] and words in first[1], first


@pytest.mark.parametrize("fmi", [2, 3])
def test_a_host_with_another_guid_gets_no_instance_and_is_told_why(twins, tmp_path, fmi):
    """FMI 2.0.4 section 2.1.5 (fmi2Instantiate's fmuGUID), FMI 3.0 section 2.3.1
    (instantiationToken): a binary given another model description's GUID returns NULL."""
    import ctypes

    from fmpy.fmi3 import FMU3Slave
    path = native.fmu_path("PDController", fmi=fmi)
    md = read_model_description(str(path))
    folder = extract(str(path), unzipdir=tmp_path / "pd")
    log = []
    if fmi == 2:
        fmu = FMU2Slave(guid="{not-this-one}", unzipDirectory=folder, modelIdentifier="PDController")
        cb = fmi2CallbackFunctions()
        logger = fmi2CallbackLoggerTYPE(lambda env, inst, status, cat, msg: log.append(msg.decode()))
        cb.logger, cb.allocateMemory, cb.freeMemory = logger, defaultCallbacks.allocateMemory, \
            defaultCallbacks.freeMemory
        with pytest.raises(Exception):
            fmu.instantiate(callbacks=cb, loggingOn=True)
    else:
        fmu = FMU3Slave(guid="{not-this-one}", unzipDirectory=folder, modelIdentifier="PDController")
        with pytest.raises(Exception):
            fmu.instantiate(loggingOn=True, logMessage=lambda env, status, cat, msg: log.append(msg.decode()))
    assert fmu.component is None or not ctypes.c_void_p(fmu.component).value
    assert any("{not-this-one} does not match this binary's" in m and md.guid in m for m in log), log


def test_two_instances_in_one_process_do_not_disturb_each_other(twins, tmp_path):
    """canBeInstantiatedOnlyOncePerProcess="false", and true to it: no global state."""
    path = twins["UnderwaterVehicle"][1]
    alone, a, b = (Alone(path, tmp_path / k) for k in ("alone", "a", "b"))
    for f in (alone, a, b):
        assert f.initialize({}) == 0
    for k in range(100):
        tau = {f"tau[{i}]": 10.0 * i for i in range(1, 7)}
        for f in (alone, a):
            f.set(tau)
        b.set({f"tau[{i}]": -50.0 for i in range(1, 7)})
        for f in (a, b, alone):
            assert f.step(0.01 * k, 0.01) == 0
    assert np.array_equal(a.outputs(), alone.outputs()) and not np.array_equal(a.outputs(), b.outputs())


# -- the FMUs as a tool without Python sees them -----------------------------------------

def test_the_native_fmus_describe_their_twins_and_pass_fmpy_validate(twins):
    from fmpy.validation import validate_fmu
    for name, (py, c) in twins.items():
        mp, mc = read_model_description(str(py)), read_model_description(str(c))
        assert mc.coSimulation.needsExecutionTool is False and mp.coSimulation.needsExecutionTool is True
        assert not mc.coSimulation.canBeInstantiatedOnlyOncePerProcess
        strip = lambda v: (v.name, v.valueReference, v.type, v.causality, v.initial, v.unit, v.description, v.start)
        assert [strip(v) for v in mc.modelVariables] == [strip(v) for v in mp.modelVariables]
        # what the sampled twin holds between communication points varies between events in
        # model exchange: "continuous" there (FMI 2.0.4 section 2.2.7), the rest as the twin's
        twin_variability = {v.name: v.variability for v in mp.modelVariables}
        varying = {v.name for v in mc.modelVariables if v.variability != twin_variability[v.name]}
        assert varying == CONTINUOUS_IN_ME.get(name.split("_")[0], set()), name
        assert all(v.variability == "continuous" for v in mc.modelVariables if v.name in varying)
        assert [(u.variable.name, [d.name for d in u.dependencies or []]) for u in mc.initialUnknowns] == \
            [(u.variable.name, [d.name for d in u.dependencies or []]) for u in mp.initialUnknowns]
        assert validate_fmu(str(c)) == [], name
        with zipfile.ZipFile(c) as z:
            assert f"binaries/linux64/{name}.so" in z.namelist()
        ldd = _ldd(c, name)
        assert "python" not in ldd.lower() and "libm" in ldd, ldd


def _vectors(*names, n=6):
    return {f"{name}[{k}]" for name in names for k in range(1, n + 1)}


# the outputs of a native FMU that change between events in its model exchange: the
# helix's of time, the thrusters' of their lag state (both vehicles have eight)
CONTINUOUS_IN_ME = {"HelixTrajectory": _vectors("eta_ref", "eta_ref_dot", "eta_ref_ddot"),
                    "Thrusters": _vectors("tau") | _vectors("u", "thrust", "thrust_rate", n=8)}


def _unzip(path, to=None):
    import tempfile
    to = Path(to or tempfile.mkdtemp(prefix="native_"))
    with zipfile.ZipFile(path) as z:
        z.extractall(to)
    return to


def _ldd(fmu, name):
    folder = _unzip(fmu)
    try:
        return subprocess.run(["ldd", str(folder / "binaries" / "linux64" / f"{name}.so")], capture_output=True,
                              text=True, check=True).stdout
    finally:
        shutil.rmtree(folder, ignore_errors=True)


LOOP = ["HelixTrajectory", "TDCController", "UnderwaterVehicle"]


def _c_host_plan(twins, tmp_path, folders):
    """The paper loop (lambda = 0.01 s, 32 s) for tests/c_host/fmi2_host.c, and what the
    Python master gives for it: (plan file, final eta and nu)."""
    from test_interop import plan_for_c_host
    return plan_for_c_host(tmp_path, {n: twins[n][1] for n in LOOP}, folders)


def _host(tmp_path, flags=()):
    host = tmp_path / "fmi2_host"
    subprocess.run(["gcc", "-O1", "-Wall", "-Werror", *flags, "-o", str(host),
                    str(ROOT / "tests" / "c_host" / "fmi2_host.c"), "-ldl"], check=True)
    return host


def test_a_c_host_with_only_path_runs_the_paper_loop(twins, tmp_path):
    """No LD_PRELOAD, no PYTHONHOME, no PYTHONPATH: the environment holds PATH alone."""
    folders = {n: _unzip(twins[n][1], tmp_path / n) for n in LOOP}
    plan, python_final = _c_host_plan(twins, tmp_path, folders)
    run = subprocess.run([str(_host(tmp_path)), str(plan)], capture_output=True, text=True,
                         env={"PATH": "/usr/bin:/bin"}, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    assert np.array_equal(np.array([float(x) for x in run.stdout.split()]), python_final)


@pytest.mark.parametrize("sanitize", [False, True], ids=["plain", "asan-ubsan"])
def test_the_sources_alone_compile_into_the_same_fmu(twins, tmp_path, sanitize):
    """gcc of exactly the files <SourceFiles> lists, from the FMU's sources/; with
    -fsanitize=address,undefined (and the host built so too) the loop reports nothing."""
    flags = ["-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-g"] if sanitize else []
    folders = {}
    for name in LOOP:
        folder = folders[name] = _unzip(twins[name][1], tmp_path / name)
        root = ET.parse(folder / "modelDescription.xml").getroot()
        units = [f.get("name") for f in root.find("CoSimulation").iter("File")]
        me = root.find("ModelExchange")  # the plant's: the same binary, so the same units
        assert me is None or [f.get("name") for f in me.iter("File")] == units
        assert units == [f"{name}.c", *MATHS, "shell_common.c", "fmi2_shell.c"]
        so = folder / "binaries" / "linux64" / f"{name}.so"
        so.unlink()
        subprocess.run(["gcc", "-std=c99", "-O2", "-ffp-contract=off", "-Wall", "-Wextra", "-Werror", "-fPIC",
                        "-shared", *flags, *[str(folder / "sources" / u) for u in units], "-o", str(so), "-lm"],
                       check=True, cwd=folder / "sources")
    plan, python_final = _c_host_plan(twins, tmp_path, folders)
    env = {"PATH": "/usr/bin:/bin", "ASAN_OPTIONS": "detect_leaks=1:abort_on_error=0",
           "UBSAN_OPTIONS": "print_stacktrace=1"}
    run = subprocess.run([str(_host(tmp_path, flags)), str(plan)], capture_output=True, text=True, env=env, timeout=300)
    assert run.returncode == 0 and "ERROR" not in run.stderr and "runtime error" not in run.stderr, run.stderr[-3000:]
    assert np.array_equal(np.array([float(x) for x in run.stdout.split()]), python_final)


def test_libcosim_runs_the_exported_ssp_of_a_native_scenario(native_swap, tmp_path):
    from test_interop import ETA, JACOBI, resolved

    from orchestration import libcosim, ssp
    r = resolved(sets=JACOBI + ["record=[plant.eta]"], swap=native_swap)
    assert all("fmus-native" in str(c.fmu) for c in r.components.values())
    series, error = simulate(r)
    assert error is None
    ours = np.column_stack([series.column(f"plant.{v}") for _, v in ETA])
    times, theirs = libcosim.run_ssp(ssp.export(r, tmp_path / "native.ssp"), ETA, r.n_steps)
    assert len(times) == 3200 and np.max(np.abs(theirs - ours[1:])) < 1e-9


def test_orchestrate_native_runs_the_native_twins_and_says_so(twins, tmp_path):
    done = subprocess.run([sys.executable, str(ROOT / "orchestrate.py"), str(PAPER[0]), "--native", "--out",
                           str(tmp_path / "out"), "--plots", "none"], capture_output=True, text=True, timeout=300,
                          )
    assert done.returncode == 0, done.stderr
    assert "needsExecutionTool" not in done.stderr  # no component needs Python
    resolved_text = (tmp_path / "out" / "scenario.resolved.yaml").read_text()
    assert resolved_text.count("build/fmus-native/") == 2 * 4 and "build/fmus/" not in resolved_text  # fmu, provenance


# -- the FMI 3.0 variants ----------------------------------------------------------------

@pytest.fixture(scope="session")
def fmi3(twins):
    return {n: native.fmu_path(n, fmi=3) for n in NAMES}


def test_the_fmi3_variants_have_the_same_ports_and_pass_fmpy_validate(twins, fmi3):
    from fmpy.validation import validate_fmu
    for name, path in fmi3.items():
        md2, md3 = read_model_description(str(twins[name][0])), read_model_description(str(path))
        assert md3.fmiVersion == "3.0" and md3.instantiationToken == md2.guid
        ports = lambda md: [(v.name, v.valueReference, v.causality, v.unit, v.start) for v in md.modelVariables
                            if v.causality != "independent"]
        assert ports(md3) == ports(md2)
        assert validate_fmu(str(path)) == [], name
        with zipfile.ZipFile(path) as z:
            assert f"binaries/x86_64-linux/{name}.so" in z.namelist() and "sources/buildDescription.xml" in z.namelist()


@pytest.mark.parametrize("scenario", [PAPER[0], PAPER[2], PAPER[6]], ids=lambda p: p.stem)
def test_a_paper_scenario_with_fmi3_variants_is_the_same_bit_for_bit(twins, fmi3, scenario):
    python = _run(scenario)
    r = resolve(load(scenario, (), {str(twins[n][0].resolve()): str(p) for n, p in fmi3.items()}))
    assert {c.model_description.fmiVersion for c in r.components.values()} == {"3.0"}
    series, error = simulate(r)
    assert error is None and np.array_equal(series.data[:series.rows], python.data[:python.rows])


# -- Windows: the win64 DLLs, cross-compiled, run by a Windows host under wine ------------

def test_the_windows_tools_are_on_this_machine():
    """Not a skip: .ci/run installs them (apt-get install gcc-mingw-w64-x86-64 wine64)."""
    assert shutil.which("x86_64-w64-mingw32-gcc") and shutil.which("wine"), \
        "install gcc-mingw-w64-x86-64 and wine64 for the win64 build and its test"
    assert "win64" in native.platforms()


def test_a_windows_host_under_wine_runs_the_paper_loop_on_the_win64_dlls(twins, tmp_path):
    """tests/c_host/fmi2_host.c cross-compiled for Windows loads binaries/win64/<id>.dll,
    which import nothing but KERNEL32.dll and msvcrt.dll; under wine it runs the 32 s loop
    to the Python master's final state within 1e-9 (another C library's sin and cos: not
    the same bits)."""
    folders = {n: _unzip(twins[n][1], tmp_path / n) for n in LOOP}
    for name in LOOP:
        dll = folders[name] / "binaries" / "win64" / f"{name}.dll"
        imports = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)], capture_output=True, text=True,
                                 check=True).stdout
        assert sorted(l.split()[-1] for l in imports.splitlines() if "DLL Name" in l) == ["KERNEL32.dll", "msvcrt.dll"]
    plan, python_final = _c_host_plan(twins, tmp_path, folders)
    host = tmp_path / "fmi2_host.exe"
    subprocess.run(["x86_64-w64-mingw32-gcc", "-O1", "-Wall", "-Werror", "-o", str(host),
                    str(ROOT / "tests" / "c_host" / "fmi2_host.c")], check=True)
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path), "WINEPREFIX": str(tmp_path / "wine"), "WINEDEBUG": "-all"}
    run = subprocess.run(["wine", str(host), str(plan)], capture_output=True, text=True, env=env, timeout=600)
    assert run.returncode == 0, run.stderr[-2000:]
    c_final = np.array([float(x) for x in run.stdout.split()])
    assert np.max(np.abs(c_final - python_final)) < 1e-9 and abs(c_final[0] - 10.0) > 1.0


def test_validate_native_runs_the_reference_plants_native(twins, tmp_path):
    """validate --native: the suite's plants, references and sensors are the native twins in
    every case (the sandboxed case processes inherit the swap); our TDC passes."""
    from test_validation import MISBEHAVING_SUITE, VALIDATION
    (tmp_path / "suite.yaml").write_text(MISBEHAVING_SUITE.replace("VALIDATION", str(VALIDATION)))
    done = subprocess.run([sys.executable, str(ROOT / "orchestrate.py"), "validate", str(twins["TDCController"][0]),
                           "--suite", str(tmp_path / "suite.yaml"), "--out", str(tmp_path / "out"), "--native",
                           "--quiet"], capture_output=True, text=True, timeout=600,
                          )
    assert done.returncode == 0, done.stdout + done.stderr
    for case in ("helix_short", "step_x_short"):
        resolved = (tmp_path / "out" / "cases" / case / "run1" / "scenario.resolved.yaml").read_text()
        assert "fmus-native/UnderwaterVehicle.fmu" in resolved and "build/fmus/TDCController.fmu" in resolved
