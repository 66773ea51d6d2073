"""The native FMUs' allowed-state checks against the standard's own tables: each FMI
function called in each state the FMU can reach, through the raw C functions, and refused
(status error, "not allowed in state ...") exactly where the standard does not allow it.

The tables below are transcribed from the standard, not from our C: FMI 2.0.4 section
4.2.4 (the table "FMI 2.0 for Co-Simulation", the columns this FMU reaches; a number in
the standard's cell, a condition on single variables, counts as allowed: the calls here
name no variable), and FMI 3.0 sections 2.3 and 4.2 (each state's "Allowed Function
Calls"; FMU State Settable's calls in every state; Model Exchange, Event Mode and
Configuration Mode functions in none of a co-simulation FMU without events)."""
import ctypes

import pytest
from fmpy import extract, read_model_description

from fmus.native import build as native

FMI2_STATES = ["instantiated", "initialization mode", "step mode (step complete)", "step failed", "terminated",
               "error"]
# FMI 2.0.4 section 4.2.4: instantiated, Initialization Mode, stepComplete, stepFailed, terminated, error
FMI2_TABLE = """
SetDebugLogging            x x x x x x
SetupExperiment            x . . . . .
EnterInitializationMode    x . . . . .
ExitInitializationMode     . x . . . .
Terminate                  . . x x . .
Reset                      x x x x x x
GetReal                    . 2 x 8 x 7
GetInteger                 . 2 x 8 x 7
GetBoolean                 . 2 x 8 x 7
GetString                  . 2 x 8 x 7
SetReal                    1 3 6 . . .
SetInteger                 1 3 6 . . .
SetBoolean                 1 3 6 . . .
SetString                  1 3 6 . . .
GetFMUstate                x x x 8 x 7
SetFMUstate                x x x x x x
FreeFMUstate               x x x x x x
SerializedFMUstateSize     x x x x x x
SerializeFMUstate          x x x x x x
DeSerializeFMUstate        x x x x x x
GetDirectionalDerivative   . x x 8 x 7
SetRealInputDerivatives    x x x . . .
GetRealOutputDerivatives   . . x 8 x 7
DoStep                     . . x . . .
CancelStep                 . . . . . .
GetStatus                  . . x x x .
GetRealStatus              . . x x x .
GetIntegerStatus           . . x x x .
GetBooleanStatus           . . x x x .
GetStringStatus            . . x x x .
"""
# the arguments after the instance: p a zeroed buffer, n a count of 0, i an int, d a double
FMI2_ARGS = {
    "SetDebugLogging": "inp", "SetupExperiment": "iddid", "GetFMUstate": "p", "SetFMUstate": "p",
    "FreeFMUstate": "p", "SerializedFMUstateSize": "pp", "SerializeFMUstate": "ppn", "DeSerializeFMUstate": "pnp",
    "GetDirectionalDerivative": "pnpnpp", "SetRealInputDerivatives": "pnpp", "GetRealOutputDerivatives": "pnpp",
    "DoStep": "step", "GetStatus": "ip", "GetRealStatus": "ip", "GetIntegerStatus": "ip", "GetBooleanStatus": "ip",
    "GetStringStatus": "ip"}

FMI3_STATES = ["instantiated", "initialization mode", "step mode (step complete)", "terminated"]
ALL, NONE = "x x x x", ". . . ."
# FMI 3.0: Instantiated, Initialization Mode, Step Mode, Terminated
FMI3_TABLE = f"""
SetDebugLogging                {ALL}
Reset                          {ALL}
GetFMUState                    {ALL}
SetFMUState                    {ALL}
FreeFMUState                   {ALL}
SerializedFMUStateSize         {ALL}
SerializeFMUState              {ALL}
DeserializeFMUState            {ALL}
GetNumberOfVariableDependencies {ALL}
GetVariableDependencies        {ALL}
EnterInitializationMode        x . . .
ExitInitializationMode         . x . .
Terminate                      . . x .
DoStep                         . . x .
EnterEventMode                 . . x .
EnterConfigurationMode         x . x .
GetDirectionalDerivative       . x x x
GetAdjointDerivative           . x x x
GetOutputDerivatives           . . x x
GetIntervalDecimal             . x . .
GetIntervalFraction            . x . .
GetShiftDecimal                . x . .
GetShiftFraction               . x . .
SetIntervalDecimal             . x . .
SetIntervalFraction            . x . .
SetShiftDecimal                . x . .
SetShiftFraction               . x . .
ExitConfigurationMode          {NONE}
EnterStepMode                  {NONE}
GetClock                       {NONE}
SetClock                       {NONE}
EvaluateDiscreteStates         {NONE}
UpdateDiscreteStates           {NONE}
ActivateModelPartition         {NONE}
EnterContinuousTimeMode        {NONE}
CompletedIntegratorStep        {NONE}
SetTime                        {NONE}
SetContinuousStates            {NONE}
GetContinuousStateDerivatives  {NONE}
GetEventIndicators             {NONE}
GetContinuousStates            {NONE}
GetNominalsOfContinuousStates  {NONE}
GetNumberOfEventIndicators     {NONE}
GetNumberOfContinuousStates    {NONE}
""" + "".join(f"Get{t} . x x x\nSet{t} x x x .\n" for t in (
    "Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64", "Boolean",
    "String", "Binary"))
# GetNumberOfVariableDependencies and GetVariableDependencies: section 2.2.10 answers before
# and after fmi3ExitInitializationMode, in no state restricted
FMI3_ARGS = {
    "SetDebugLogging": "bnp", "EnterInitializationMode": "bddbd", "DoStep": "step",
    "GetFMUState": "p", "SetFMUState": "p", "FreeFMUState": "p", "SerializedFMUStateSize": "pp",
    "SerializeFMUState": "ppn", "DeserializeFMUState": "pnp", "GetNumberOfVariableDependencies": "ip",
    "GetVariableDependencies": "ippppn", "GetDirectionalDerivative": "pnpnpnpn", "GetAdjointDerivative": "pnpnpnpn",
    "GetOutputDerivatives": "pnppn", "GetIntervalDecimal": "pnpp", "GetIntervalFraction": "pnppp",
    "GetShiftDecimal": "pnp", "GetShiftFraction": "pnpp", "SetIntervalDecimal": "pnp", "SetIntervalFraction": "pnpp",
    "SetShiftDecimal": "pnp", "SetShiftFraction": "pnpp", "GetClock": "pnp", "SetClock": "pnp",
    "UpdateDiscreteStates": "pppppp", "ActivateModelPartition": "id", "CompletedIntegratorStep": "bpp",
    "SetTime": "d", "SetContinuousStates": "pn", "GetContinuousStateDerivatives": "pn", "GetEventIndicators": "pn",
    "GetContinuousStates": "pn", "GetNominalsOfContinuousStates": "pn", "GetNumberOfEventIndicators": "p",
    "GetNumberOfContinuousStates": "p", "GetBinary": "pnppn", "SetBinary": "pnppn"}


def table(text):
    rows = {}
    for line in text.strip().splitlines():
        name, *cells = line.split()
        rows[name] = [c != "." for c in cells]
    return rows


LOGGED = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)
LOGGED3 = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)


class CallbackFunctions(ctypes.Structure):  # fmi2CallbackFunctions, FMI 2.0.4 section 2.1.5
    _fields_ = [("logger", LOGGED), ("allocateMemory", ctypes.c_void_p), ("freeMemory", ctypes.c_void_p),
                ("stepFinished", ctypes.c_void_p), ("componentEnvironment", ctypes.c_void_p)]


def arguments(codes, sample_period, buffers):
    if codes == "step":
        return [ctypes.c_double(0.0), ctypes.c_double(sample_period), ctypes.c_int(1)]
    out = []
    for code in codes:
        if code == "p":
            buffers.append(ctypes.create_string_buffer(64))
            out.append(buffers[-1])
        else:
            out.append({"n": ctypes.c_size_t(0), "i": ctypes.c_int(0), "b": ctypes.c_bool(False),
                        "d": ctypes.c_double(0.0)}[code])
    return out


@pytest.fixture(scope="module")
def tdc(tmp_path_factory):
    """The native TDCController, FMI 2.0 and 3.0, unpacked: (folder, guid, sample period)."""
    native.build(["TDCController"])
    out = {}
    for fmi in (2, 3):
        path = native.fmu_path("TDCController", fmi=fmi)
        md = read_model_description(str(path))
        period = next(float(v.start) for v in md.modelVariables if v.name == "sample_period")
        out[fmi] = (extract(str(path), unzipdir=tmp_path_factory.mktemp(f"fmi{fmi}")), md.guid, period)
    return out


class Fmi2:
    def __init__(self, folder, guid, period):
        self.dll = ctypes.CDLL(f"{folder}/binaries/linux64/TDCController.so")
        self.guid, self.period, self.log = guid.encode(), period, []
        self.logger = LOGGED(lambda env, name, status, cat, msg: self.log.append((status, msg.decode())))
        self.dll.fmi2Instantiate.restype = ctypes.c_void_p
        self.dll.fmi2Instantiate.argtypes = [ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p,
                                             ctypes.POINTER(CallbackFunctions), ctypes.c_int, ctypes.c_int]

    def reach(self, state):
        """A new instance in ``state``, by calls the standard allows."""
        self.callbacks = CallbackFunctions(self.logger, None, None, None, None)
        c = self.c = ctypes.c_void_p(self.dll.fmi2Instantiate(b"states", 1, self.guid, b"", self.callbacks, 0, 1))
        assert c.value
        if state == "error":
            assert self.dll.fmi2SetReal(c, (ctypes.c_uint * 1)(10 ** 6), ctypes.c_size_t(1),
                                        (ctypes.c_double * 1)(0.0)) == 3
        if state in FMI2_STATES[1:5]:
            assert self.dll.fmi2SetupExperiment(c, 0, ctypes.c_double(0), ctypes.c_double(0), 0,
                                                ctypes.c_double(0)) == 0
            assert self.dll.fmi2EnterInitializationMode(c) == 0
        if state in FMI2_STATES[2:5]:
            assert self.dll.fmi2ExitInitializationMode(c) == 0
        if state == "step failed":  # a step that is not the sample period: discarded
            assert self.dll.fmi2DoStep(c, ctypes.c_double(0), ctypes.c_double(2 * self.period), 1) == 2
        if state == "terminated":
            assert self.dll.fmi2Terminate(c) == 0
        del self.log[:]

    def call(self, name, codes):
        buffers = []
        return getattr(self.dll, f"fmi2{name}")(self.c, *arguments(codes, self.period, buffers))

    def free(self):
        self.dll.fmi2FreeInstance(self.c)


class Fmi3:
    def __init__(self, folder, guid, period):
        self.dll = ctypes.CDLL(f"{folder}/binaries/x86_64-linux/TDCController.so")
        self.guid, self.period, self.log = guid.encode(), period, []
        self.logger = LOGGED3(lambda env, status, cat, msg: self.log.append((status, msg.decode())))
        f = self.dll.fmi3InstantiateCoSimulation
        f.restype = ctypes.c_void_p
        f.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_bool, ctypes.c_bool, ctypes.c_bool,
                      ctypes.c_bool, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p, LOGGED3, ctypes.c_void_p]

    def reach(self, state):
        c = self.c = ctypes.c_void_p(self.dll.fmi3InstantiateCoSimulation(
            b"states", self.guid, b"", False, True, False, False, None, 0, None, self.logger, None))
        assert c.value
        if state != "instantiated":
            assert self.dll.fmi3EnterInitializationMode(c, ctypes.c_bool(False), ctypes.c_double(0),
                                                        ctypes.c_double(0), ctypes.c_bool(False),
                                                        ctypes.c_double(0)) == 0
        if state in FMI3_STATES[2:]:
            assert self.dll.fmi3ExitInitializationMode(c) == 0
        if state == "terminated":
            assert self.dll.fmi3Terminate(c) == 0
        del self.log[:]

    def call(self, name, codes):
        buffers = []
        args = arguments(codes, self.period, buffers)
        if codes == "step":
            args = [*args[:2], ctypes.c_bool(True), *[ctypes.byref(ctypes.c_bool()) for _ in range(3)],
                    ctypes.byref(ctypes.c_double())]
        return getattr(self.dll, f"fmi3{name}")(self.c, *args)

    def free(self):
        self.dll.fmi3FreeInstance(self.c)


def refused(log, name):
    return [m for s, m in log if "is not allowed in state" in m and name in m]


@pytest.mark.parametrize("fmi", [2, 3])
def test_each_function_is_refused_exactly_where_the_standard_does_not_allow_it(tdc, fmi):
    fmu = (Fmi2 if fmi == 2 else Fmi3)(*tdc[fmi])
    states, rows, args = (FMI2_STATES, table(FMI2_TABLE), FMI2_ARGS) if fmi == 2 else \
        (FMI3_STATES, table(FMI3_TABLE), FMI3_ARGS)
    wrong = []
    for name, allowed in rows.items():
        codes = args.get(name, "" if name.startswith(("Enter", "Exit", "Terminate", "Reset", "Cancel", "Evaluate"))
                         else "pnpn" if fmi == 3 else "pnp")
        for state, ok in zip(states, allowed):
            fmu.reach(state)
            status = fmu.call(name, codes)
            said = refused(fmu.log, f"fmi{fmi}{name}")
            if ok == bool(said) or (not ok and status != 3):
                wrong.append(f"fmi{fmi}{name} in {state}: status {status}, log {fmu.log}")
            if not ok:
                assert said == [f"TDCController 'states': fmi{fmi}{name} is not allowed in state {state}"]
            fmu.free()
    assert not wrong, "\n".join(wrong)


def test_after_a_refused_call_only_what_the_error_state_allows(tdc):
    """FMI 2.0.4 section 2.1.3: after fmi2Error, fmi2Reset (and the getters) and nothing
    else; fmi2Reset brings the instance back to instantiated (section 2.1.6)."""
    fmu = Fmi2(*tdc[2])
    fmu.reach("step mode (step complete)")
    assert fmu.call("SetupExperiment", "iddid") == 3  # not in stepComplete
    assert fmu.call("DoStep", "step") == 3  # the instance is in state error now
    assert refused(fmu.log, "fmi2DoStep") == ["TDCController 'states': fmi2DoStep is not allowed in state error"]
    assert fmu.call("Reset", "") == 0
    assert fmu.call("SetupExperiment", "iddid") == 0
    fmu.free()


def test_fmi3_an_error_leaves_the_instance_terminated_and_a_discard_in_step_mode(tdc):
    """FMI 3.0 section 2.3.1: an fmi3Error in FMU State Settable enters Terminated; section
    2.2.3: after fmi3Discard "the FMU is in the same state as before the call", so its
    internal time, lastSuccessfulTime (section 4.2.1: "the internal time of the FMU when
    fmi3DoStep returns"), is still the step's start; a step that succeeds ends at t + h."""
    fmu = Fmi3(*tdc[3])
    fmu.reach("step mode (step complete)")
    t, h = ctypes.c_double(0.0), ctypes.c_double(2 * fmu.period)  # not the sample period: discarded
    flags = [ctypes.byref(ctypes.c_bool()) for _ in range(3)]
    reached = ctypes.c_double(-1.0)
    assert fmu.dll.fmi3DoStep(fmu.c, t, h, ctypes.c_bool(True), *flags, ctypes.byref(reached)) == 2
    assert reached.value == 0.0
    ok = ctypes.c_double(fmu.period)
    assert fmu.dll.fmi3DoStep(fmu.c, t, ok, ctypes.c_bool(True), *flags, ctypes.byref(reached)) == 0
    assert reached.value == fmu.period  # still in Step Mode, and stepped
    bad = (ctypes.c_uint * 1)(10 ** 6)
    assert fmu.dll.fmi3SetFloat64(fmu.c, bad, ctypes.c_size_t(1), (ctypes.c_double * 1)(0.0), ctypes.c_size_t(1)) == 3
    assert fmu.call("DoStep", "step") == 3
    assert refused(fmu.log, "fmi3DoStep") == ["TDCController 'states': fmi3DoStep is not allowed in state terminated"]
    assert fmu.call("GetFloat64", "pnpn") == 0  # Terminated allows the getters
    fmu.free()
