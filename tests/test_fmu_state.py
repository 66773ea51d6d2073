"""FMU state in every FMU we ship: the native ones (shell.h's FmuState; FMI 2.0.4 section
2.1.8, FMI 3.0 section 2.2.7.4) and the pythonfmu ones (slavebase.py), through fmpy's own
state functions. For each FMU, its FMI version and kind: step N,
save, step M, restore, step the same M again: the same bits; the state serialized and
deserialized into a fresh instance steps on with the same bits; a state of another FMU,
of another format or cut short is refused with one line, the instance left as it was
before the call's error."""
import random
import subprocess
import zlib

import c_build
import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, defaultCallbacks, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.fmi3 import FMU3Slave

from fmus import build as python_build
from fmus.native import build as native

NAMES = ["UnderwaterVehicle", "TDCController", "ComputedTorqueController", "PDController", "HelixTrajectory",
         "StepTrajectory", "NavigationSensors"]
H = 0.01  # every component's sample period or a whole number of its RK4 steps
SCALE = {"m": 5.0, "rad": 0.5, "m/s": 1.0, "rad/s": 0.3, "m/s2": 0.5, "rad/s2": 0.2, "N": 100.0, "N.m": 20.0}


class Fmu:
    """One native FMU, FMI 2.0 or 3.0, through fmpy's wrappers (which raise on an error)."""

    def __init__(self, name, fmi, tmp, instance="s"):
        path = python_build.fmu_path(name) if fmi == "py" else native.fmu_path(name, fmi=fmi)
        fmi = 2 if fmi == "py" else fmi
        self.md = read_model_description(str(path))
        self.fmi = fmi
        self.inputs = [v for v in self.md.modelVariables if v.causality == "input" and v.type in ("Real", "Float64")]
        self.outputs = [v.valueReference for v in self.md.modelVariables if v.causality == "output"
                        and v.type in ("Real", "Float64")]
        cls = FMU2Slave if fmi == 2 else FMU3Slave
        self.log = []  # (status, message)
        self.fmu = cls(guid=self.md.guid, unzipDirectory=extract(str(path), unzipdir=tmp),
                       modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=instance)
        if fmi == 2:
            cb = fmi2CallbackFunctions()
            self._logger = fmi2CallbackLoggerTYPE(lambda env, inst, status, cat, msg:
                                                  self.log.append((status, msg.decode())))
            cb.logger, cb.allocateMemory = self._logger, defaultCallbacks.allocateMemory
            cb.freeMemory = defaultCallbacks.freeMemory
            self.fmu.instantiate(callbacks=cb, loggingOn=True)
        else:
            self.fmu.instantiate(loggingOn=True, logMessage=lambda env, status, cat, msg:
                                 self.log.append((status, msg.decode())))
        self.t = 0.0

    def initialize(self):
        if self.fmi == 2:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
        else:
            self.fmu.enterInitializationMode(startTime=0.0)
        delay = [v.valueReference for v in self.md.modelVariables if v.name == "delay_samples"]
        if delay:  # the TDC's ring of delayed commands, the memory its State points to: 3 of them
            (self.fmu.setInteger if self.fmi == 2 else self.fmu.setInt32)(delay, [3])
        self.fmu.exitInitializationMode()

    def read(self):
        get = self.fmu.getReal if self.fmi == 2 else self.fmu.getFloat64
        return np.array(get(self.outputs))

    def integers(self):
        """Every Integer (FMI 3.0 Int32) a Get may read: parameters and outputs."""
        vrs = [v.valueReference for v in self.md.modelVariables
               if v.type in ("Integer", "Int32") and v.causality in ("parameter", "output")]
        return list((self.fmu.getInteger if self.fmi == 2 else self.fmu.getInt32)(vrs)) if vrs else []

    def steps(self, rng_seed, n):
        """n steps on inputs drawn from rng_seed: the outputs after each."""
        rng = random.Random(rng_seed)
        set_ = self.fmu.setReal if self.fmi == 2 else self.fmu.setFloat64
        rows = []
        for _ in range(n):
            if self.inputs:
                set_([v.valueReference for v in self.inputs],
                     [rng.uniform(-1, 1) * SCALE.get(v.unit, 0.5) for v in self.inputs])
            self.fmu.doStep(currentCommunicationPoint=self.t, communicationStepSize=H)
            self.t = round(self.t + H, 12)
            rows.append(self.read())
        return np.array(rows)

    def get_state(self):
        return self.fmu.getFMUstate() if self.fmi == 2 else self.fmu.getFMUState()

    def set_state(self, s):
        return self.fmu.setFMUstate(s) if self.fmi == 2 else self.fmu.setFMUState(s)

    def serialize(self, s):
        return self.fmu.serializeFMUstate(s) if self.fmi == 2 else self.fmu.serializeFMUState(s)

    def deserialize(self, b):
        return self.fmu.deSerializeFMUstate(b) if self.fmi == 2 else self.fmu.deserializeFMUState(b)


KINDS = [2, 3, "py"]  # the native FMI 2.0 and 3.0 FMUs, the pythonfmu ones (FMI 2.0)
THRUSTERS = "Thrusters_rexrov"  # built per vehicle file with thrusters: the one with a lag state
CASES = [(n, k) for n in NAMES + [THRUSTERS] for k in KINDS]


@pytest.fixture(scope="module")
def built(fmus):
    native.build(NAMES + [THRUSTERS])
    python_build.build(NAMES + [THRUSTERS])


@pytest.mark.parametrize("name, fmi", CASES)
def test_restoring_a_state_repeats_the_same_steps_bit_for_bit(built, tmp_path, name, fmi):
    seed = zlib.crc32(f"{name} {fmi}".encode())
    f = Fmu(name, fmi, tmp_path)
    f.initialize()
    f.steps(seed, 20)
    ints = f.integers()
    s, t, at_save = f.get_state(), f.t, f.read()
    assert f.integers() == ints  # taking a state changes no variable
    first = f.steps(seed + 1, 15)
    for _ in range(2):  # a state set twice: setting it, and stepping on, leaves it as it was
        f.set_state(s)
        f.t = t
        assert np.array_equal(f.read(), at_save)  # the variables too: what a master reads at once
        assert f.integers() == ints
        assert np.array_equal(f.steps(seed + 1, 15), first)
    if f.inputs:  # the comparison has teeth: other inputs from the same state, other outputs
        f.set_state(s)
        f.t = t
        assert not np.array_equal(f.steps(seed + 2, 15), first)


@pytest.mark.parametrize("name, fmi", CASES)
def test_a_serialized_state_continues_in_a_fresh_instance_bit_for_bit(built, tmp_path, name, fmi):
    seed = zlib.crc32(f"{name} {fmi} serialized".encode())
    f = Fmu(name, fmi, tmp_path / "a")
    f.initialize()
    f.steps(seed, 25)
    blob = bytes(f.serialize(f.get_state()))
    expected = f.steps(seed + 1, 10)
    g = Fmu(name, fmi, tmp_path / "b", instance="fresh")  # only instantiated
    g.set_state(g.deserialize(blob))
    g.t = 0.25
    assert np.array_equal(g.steps(seed + 1, 10), expected)


def test_the_model_descriptions_say_they_can(built):
    for name in NAMES:
        md2 = read_model_description(str(native.fmu_path(name)))
        md3 = read_model_description(str(native.fmu_path(name, fmi=3)))
        py = read_model_description(str(python_build.fmu_path(name)))
        for interface in (md2.coSimulation, md2.modelExchange, md3.coSimulation, md3.modelExchange, py.coSimulation):
            if interface is not None:
                assert interface.canGetAndSetFMUstate and interface.canSerializeFMUstate, (name, interface)


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("case", ["another FMU", "another FMU the other way", "another format", "cut short"])
def test_a_state_of_another_fmu_or_format_or_cut_short_is_refused_in_one_line(built, tmp_path, fmi, case):
    made = "UnderwaterVehicle" if case == "another FMU the other way" else "TDCController"
    tdc = Fmu(made, fmi, tmp_path / "tdc")  # GUIDs that sort before and after the receiver's
    tdc.initialize()
    tdc.steps(1, 3)
    blob = bytes(tdc.serialize(tdc.get_state()))
    name, data, words = {
        "another FMU": ("UnderwaterVehicle", blob, "is a state of another FMU or version"),
        "another FMU the other way": ("TDCController", blob, "is a state of another FMU or version"),
        "another format": ("TDCController", b"X" + blob[1:], "is not a state of a tdc-cosim native FMU"),
        "cut short": ("TDCController", blob[:-8], "has the wrong size"),
    }[case]
    f = Fmu(name, fmi, tmp_path / "f")
    f.initialize()
    with pytest.raises(Exception):
        f.deserialize(data)
    errors = [m for status, m in f.log if status >= 3]
    assert len(errors) == 1 and words in errors[0] and f.md.guid in errors[0], errors
    if case.startswith("another FMU"):
        assert tdc.md.guid in errors[0]  # both named


@pytest.mark.parametrize("name", NAMES)
def test_a_c_host_continues_from_a_serialized_state_clean_under_asan_and_ubsan(built, tmp_path, name):
    """tests/c_host/fmi2_state_host.c: N = 20 steps, the state taken and serialized, M = 15
    steps, the instance freed, a fresh one from the serialized state over the same 15: the
    same bits (the host compares every step), and the FMU compiled from its sources/ with
    the host under -fsanitize=address,undefined reports nothing."""
    path = native.fmu_path(name)
    folder = c_build.unpack_from_sources(path, tmp_path / "fmu", "CoSimulation", c_build.SANITIZE)
    exe = c_build.host("fmi2_state_host", tmp_path, c_build.SANITIZE)
    md = read_model_description(str(path))
    real = ("Real", "Float64")
    ins = [v.valueReference for v in md.modelVariables if v.causality == "input" and v.type in real]
    outs = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type in real]
    delay = [f"{v.valueReference}=3" for v in md.modelVariables if v.name == "delay_samples"]
    run = subprocess.run([str(exe), str(folder), md.coSimulation.modelIdentifier, md.guid, repr(H), "20", "15",
                          ",".join(map(str, ins)) or "-", ",".join(map(str, outs)), *delay],
                         capture_output=True, text=True, env=c_build.SANITIZED_ENV, timeout=300)
    assert c_build.clean(run), run.stdout + run.stderr[-3000:]
    first, again = run.stdout.split("\n")[:2]
    assert first == again and len(first.split()) == len(outs)


@pytest.mark.parametrize("case", ["another FMU", "another format", "cut short"])
def test_a_pythonfmu_fmu_refuses_a_state_not_its_own_in_one_line(built, tmp_path, case):
    """pythonfmu reports an exception in its state functions as fmi2Fatal; the one line is
    slavebase.py's reason."""
    tdc = Fmu("TDCController", "py", tmp_path / "tdc")
    tdc.initialize()
    tdc.steps(1, 3)
    blob = bytes(tdc.serialize(tdc.get_state()))
    name, data, words = {
        "another FMU": ("UnderwaterVehicle", blob, "the FMU state is one of TDCController of _TDCController_"),
        "another format": ("TDCController", b"X" + blob[1:], "the bytes are not a serialized state of this format"),
        "cut short": ("TDCController", blob[:-8], "the serialized FMU state cannot be read"),
    }[case]
    f = Fmu(name, "py", tmp_path / "f")
    f.initialize()
    with pytest.raises(Exception):
        f.set_state(f.deserialize(data))
    errors = [m for status, m in f.log if status >= 3]
    assert len(errors) == 1 and words in errors[0], errors
