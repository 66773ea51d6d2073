"""What the native FMUs' shells (fmus/native/fmi2_shell.c, fmi3_shell.c, shell_common.c)
say when a call is wrong, through the raw C functions: each error names the FMU, the
instance as the host named it, the call and what was wrong, with the numbers the host
gave, and goes to the logger under a category the model description declares (FMI 2.0.4
section 2.1.5, "category ... of the LogCategories"; FMI 3.0 section 2.3.1). The words and
numbers are the test's own, written from what each call was given, not read from the C.

Also what valgrind's memcheck sees of two C hosts' runs: no read of memory the shell did
not write (ASan, in the other tests, does not see those). And: the calls the standard allows with no values (a count of 0 and no array, FMI 2.0.4
section 3.2.2: "nx = 0 and nz = 0 ... the functions may be called with NULL pointers")
on an FMU without states or event indicators, and an FMU state whose header is of
another size (the GUID alike) or a buffer of the wrong size for a serialization."""
import ctypes
import struct
import subprocess

import c_build
import pytest
from fmpy import extract, read_model_description

from fmus.native import build as native

LOGGED2 = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)
LOGGED3 = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)
ERROR = 3
# FMI 2.0.4 section 2.2.4 and FMI 3.0 section 2.4.5: the standard's category of each status
CATEGORY = {1: "logStatusWarning", 2: "logStatusDiscard", 3: "logStatusError", 4: "logStatusFatal"}
NAME = "host's %s %% name"  # printf directives in it: a name used as a format would lose them


def printf(message):
    """An FMI 2.0 message as the host prints it: a format string (FMI 2.0.4 section 2.1.5,
    "message ... with the same syntax as printf") given no arguments, so with no directive
    but "%%"."""
    text = message.replace("%%", "")
    assert "%" not in text, f"a printf directive in an FMI 2.0 message given no arguments: {message!r}"
    return message.replace("%%", "%")


class EventInfo(ctypes.Structure):  # fmi2EventInfo, FMI 2.0.4 section 3.2.2
    _fields_ = [("newDiscreteStatesNeeded", ctypes.c_int), ("terminateSimulation", ctypes.c_int),
                ("nominalsOfContinuousStatesChanged", ctypes.c_int), ("valuesOfContinuousStatesChanged", ctypes.c_int),
                ("nextEventTimeDefined", ctypes.c_int), ("nextEventTime", ctypes.c_double)]


class CallbackFunctions(ctypes.Structure):  # fmi2CallbackFunctions, FMI 2.0.4 section 2.1.5
    _fields_ = [("logger", LOGGED2), ("allocateMemory", ctypes.c_void_p), ("freeMemory", ctypes.c_void_p),
                ("stepFinished", ctypes.c_void_p), ("componentEnvironment", ctypes.c_void_p)]


def uints(*v):
    return (ctypes.c_uint * len(v))(*v)


def doubles(*v):
    return (ctypes.c_double * len(v))(*v)


class Binary:
    """One native FMU's binary, FMI 2.0 or 3.0, unpacked; what it logged: (status, category, text)."""

    def __init__(self, name, fmi, tmp):
        path = native.fmu_path(name, fmi=fmi)
        self.md = read_model_description(str(path))
        self.name, self.fmi, self.log = name, fmi, []
        self.categories = {c.name for c in self.md.logCategories}
        platform = "linux64" if fmi == 2 else "x86_64-linux"
        self.dll = ctypes.CDLL(f"{extract(str(path), unzipdir=tmp)}/binaries/{platform}/{name}.so")
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        if fmi == 2:
            self.logger = LOGGED2(lambda env, inst, status, cat, msg:
                                  self.log.append((status, cat.decode(), printf(msg.decode()))))
            self.callbacks = CallbackFunctions(self.logger, None, None, None, None)
            f = self.dll.fmi2Instantiate
            f.restype = ctypes.c_void_p
            f.argtypes = [ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p,
                          ctypes.POINTER(CallbackFunctions), ctypes.c_int, ctypes.c_int]
        else:
            self.logger = LOGGED3(lambda env, status, cat, msg: self.log.append((status, cat.decode(), msg.decode())))
            for f in (self.dll.fmi3InstantiateModelExchange, self.dll.fmi3InstantiateCoSimulation):
                f.restype = ctypes.c_void_p
            self.dll.fmi3InstantiateModelExchange.argtypes = [
                ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_bool, ctypes.c_bool, ctypes.c_void_p,
                LOGGED3]
            self.dll.fmi3InstantiateCoSimulation.argtypes = [
                ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_bool, ctypes.c_bool, ctypes.c_bool,
                ctypes.c_bool, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p, LOGGED3, ctypes.c_void_p]

    def instantiate(self, kind="cs", token=None, name=NAME, event_mode=False):
        """An instance (None if refused); ``kind``: cs, me, or an fmi2Type number;
        ``event_mode``: FMI 3.0 co-simulation's eventModeUsed."""
        token = (token or self.md.guid).encode()
        if self.fmi == 2:
            t = {"me": 0, "cs": 1}.get(kind, kind)
            c = self.dll.fmi2Instantiate(name.encode(), t, token, b"", self.callbacks, 0, 1)
        elif kind == "me":
            c = self.dll.fmi3InstantiateModelExchange(name.encode(), token, b"", False, True, None, self.logger)
        else:
            c = self.dll.fmi3InstantiateCoSimulation(name.encode(), token, b"", False, True, event_mode, False, None,
                                                     0, None, self.logger, None)
        self.c = ctypes.c_void_p(c) if c else None
        return self.c

    def initialize(self):
        """Through initialization; a model-exchange instance on into Continuous-Time Mode."""
        d = self.dll
        if self.fmi == 2:
            assert d.fmi2SetupExperiment(self.c, 0, ctypes.c_double(0), ctypes.c_double(0), 0, ctypes.c_double(0)) == 0
            assert d.fmi2EnterInitializationMode(self.c) == 0
            assert d.fmi2ExitInitializationMode(self.c) == 0
        else:
            assert d.fmi3EnterInitializationMode(self.c, ctypes.c_bool(False), ctypes.c_double(0), ctypes.c_double(0),
                                                 ctypes.c_bool(False), ctypes.c_double(0)) == 0
            assert d.fmi3ExitInitializationMode(self.c) == 0

    def continuous_time(self):
        """From Event Mode after initialization into Continuous-Time Mode, in one event
        iteration; what it said: (new discrete states needed, terminate, nominals changed,
        states changed, next event time defined, next event time)."""
        d = self.dll
        if self.fmi == 2:
            info = EventInfo(1, 1, 1, 1, 1, -1.0)  # what the FMU does not write stays wrong
            assert d.fmi2NewDiscreteStates(self.c, ctypes.byref(info)) == 0
            said = tuple(getattr(info, name) for name, _ in EventInfo._fields_)
            assert d.fmi2EnterContinuousTimeMode(self.c) == 0
        else:
            flags = [ctypes.c_bool(True) for _ in range(5)]
            when = ctypes.c_double(-1.0)
            assert d.fmi3UpdateDiscreteStates(self.c, *map(ctypes.byref, flags), ctypes.byref(when)) == 0
            # FMI 3.0: discreteStatesNeedUpdate, terminateSimulation, nominalsChanged, valuesChanged, defined
            said = (*(int(f.value) for f in flags), when.value)
            assert d.fmi3EnterContinuousTimeMode(self.c) == 0
        return said

    def errors(self):
        """The texts logged at status error; each message's category the standard's for its
        status, and declared."""
        for status, cat, _ in self.log:
            assert cat == CATEGORY.get(status, "logAll") and cat in self.categories, (self.log, self.categories)
        return [text for status, _, text in self.log if status >= ERROR]

    def free(self):
        getattr(self.dll, f"fmi{self.fmi}FreeInstance")(self.c)


# each native component's C file once (Thrusters by one vehicle's variant)
EVERY = ["ComputedTorqueController", "HelixTrajectory", "NavigationSensors", "PDController", "StepTrajectory",
         "TDCController", "Thrusters_rexrov", "UnderwaterVehicle"]


@pytest.fixture(scope="module")
def binaries(tmp_path_factory):
    native.build(EVERY)

    def make(name, fmi):
        return Binary(name, fmi, tmp_path_factory.mktemp(f"{name}{fmi}"))
    return make


def test_fmi2_instantiate_with_an_unknown_type_is_refused_and_named(binaries):
    b = binaries("TDCController", 2)
    for kind in (7, -1, 2):  # fmi2ModelExchange is 0, fmi2CoSimulation 1 (fmi2TypesPlatform.h)
        assert b.instantiate(kind=kind) is None
        assert b.errors()[-1] == f"TDCController: fmi2Instantiate with an unknown fmi2Type {kind}"
    assert b.instantiate(kind="me") is None  # a co-simulation FMU only
    assert b.errors()[-1] == "TDCController is a co-simulation FMU; it has no model-exchange interface"


def test_fmi3_a_co_simulation_instance_that_would_use_event_mode_is_refused(binaries):
    """FMI 3.0 section 4.2.1: eventModeUsed only where hasEventMode; our FMUs have none."""
    b = binaries("TDCController", 3)
    assert b.instantiate(event_mode=True) is None
    assert b.errors() == ["TDCController has no event mode"]


@pytest.mark.parametrize("kind", ["cs", "me"])
@pytest.mark.parametrize("fmi", [2, 3])
def test_an_instance_of_another_guid_is_refused_and_both_are_named(binaries, fmi, kind):
    b = binaries("UnderwaterVehicle", fmi)
    what = "GUID" if fmi == 2 else "instantiation token"
    for token in ("{not-this-one}", "0", b.md.guid[:-1]):  # after it, before it, a prefix of it
        assert b.instantiate(kind=kind, token=token) is None
        assert b.errors()[-1] == f"{what} {token} does not match this binary's {b.md.guid}"


@pytest.mark.parametrize("fmi", [2, 3])
def test_the_instance_name_is_the_hosts_verbatim_in_every_message(binaries, fmi):
    b = binaries("UnderwaterVehicle", fmi)
    assert b.instantiate(kind="me")
    b.initialize()
    x = ctypes.c_double * 5
    get = b.dll.fmi2GetContinuousStates if fmi == 2 else b.dll.fmi3GetContinuousStates
    assert get(b.c, x(), ctypes.c_size_t(5)) == ERROR
    call, count = ("fmi2GetContinuousStates", "nx = 5") if fmi == 2 else ("fmi3GetContinuousStates", "5 values")
    assert b.errors() == [f"UnderwaterVehicle '{NAME}': {call} with {count}; it has 12 continuous states"]
    b.free()


@pytest.mark.parametrize("kind", ["cs", "me"])
@pytest.mark.parametrize("fmi", [2, 3])
def test_a_value_reference_not_of_the_type_is_named_with_the_instance(binaries, fmi, kind):
    b = binaries("UnderwaterVehicle", fmi)
    assert b.instantiate(kind=kind)
    set_ = b.dll.fmi2SetReal if fmi == 2 else b.dll.fmi3SetFloat64
    extra = [] if fmi == 2 else [ctypes.c_size_t(1)]  # FMI 3.0's count of values
    assert set_(b.c, uints(10 ** 6), ctypes.c_size_t(1), doubles(0.0), *extra) == ERROR
    type_name = "a Real" if fmi == 2 else "a Float64"
    assert b.errors() == [f"UnderwaterVehicle '{NAME}': value reference 1000000 is not {type_name} variable of "
                          "UnderwaterVehicle"]
    b.free()


@pytest.mark.parametrize("fmi", [2, 3])
def test_after_a_fatal_initialization_only_freeing_is_allowed(binaries, fmi):
    """A setup that fails ends the instance with fmi2Fatal / fmi3Fatal (as pythonfmu ends its
    twin); then "the model computations are irreparably corrupted for all FMU instances"
    (FMI 2.0.4 section 2.1.3, FMI 3.0 section 2.2.4): a reset is refused, naming the state."""
    b = binaries("TDCController", fmi)
    assert b.instantiate()
    d = b.dll
    if fmi == 2:
        assert d.fmi2SetupExperiment(b.c, 0, ctypes.c_double(0), ctypes.c_double(0), 0, ctypes.c_double(0)) == 0
        assert d.fmi2EnterInitializationMode(b.c) == 0
    else:
        assert d.fmi3EnterInitializationMode(b.c, ctypes.c_bool(False), ctypes.c_double(0), ctypes.c_double(0),
                                             ctypes.c_bool(False), ctypes.c_double(0)) == 0
    set_ = d.fmi2SetReal if fmi == 2 else d.fmi3SetFloat64
    extra = [] if fmi == 2 else [ctypes.c_size_t(1)]
    assert set_(b.c, uints(b.vr["sample_period"]), ctypes.c_size_t(1), doubles(-1.0), *extra) == 0
    assert getattr(d, f"fmi{fmi}ExitInitializationMode")(b.c) == 4
    assert getattr(d, f"fmi{fmi}Reset")(b.c) == ERROR
    assert b.errors()[-1] == f"TDCController '{NAME}': fmi{fmi}Reset is not allowed in state fatal"
    b.free()


@pytest.mark.parametrize("fmi", [2, 3])
def test_an_instance_without_a_logger_fails_its_calls_in_silence(binaries, fmi):
    """FMI 3.0 section 2.3.1: "error logging is always enabled unless the logMessage callback
    function pointer is NULL"; FMI 2.0 hosts pass a logger, but one that passes NULL (or no
    callbacks at all) gets the statuses without a crash."""
    b = binaries("TDCController", fmi)
    if fmi == 2:
        no_logger = CallbackFunctions(ctypes.cast(None, LOGGED2), None, None, None, None)
        instances = [b.dll.fmi2Instantiate(b"quiet", 1, b.md.guid.encode(), b"", no_logger, 0, 1),
                     b.dll.fmi2Instantiate(b"quiet", 1, b.md.guid.encode(), b"", None, 0, 1)]
    else:
        instances = [b.dll.fmi3InstantiateCoSimulation(b"quiet", b.md.guid.encode(), b"", False, True, False, False,
                                                       None, 0, None, ctypes.cast(None, LOGGED3), None)]
    for c in instances:
        assert c
        c = ctypes.c_void_p(c)
        set_ = b.dll.fmi2SetReal if fmi == 2 else b.dll.fmi3SetFloat64
        extra = [] if fmi == 2 else [ctypes.c_size_t(1)]
        assert set_(c, uints(10 ** 6), ctypes.c_size_t(1), doubles(0.0), *extra) == ERROR
        getattr(b.dll, f"fmi{fmi}FreeInstance")(c)
    assert b.log == []


FMI2_TYPES = ["Real", "Integer", "Boolean", "String"]
FMI3_TYPES = ["Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64",
              "Boolean", "String", "Binary"]


@pytest.mark.parametrize("fmi", [2, 3])
def test_nothing_asked_of_any_type_is_no_error(binaries, fmi):
    """Every getter and setter with no value reference and NULL arrays (what a generic host
    sends for a type its FMU lacks): fmi2OK, fmi3OK, nothing logged; one value reference of
    a type the TDC has none of: an error naming the type."""
    b = binaries("TDCController", fmi)
    assert b.instantiate()
    b.initialize()
    null, zero = ctypes.c_void_p(None), ctypes.c_size_t(0)
    for t in FMI2_TYPES if fmi == 2 else FMI3_TYPES:
        for way in ("Get", "Set"):
            if fmi == 2:
                args = [null, zero, null]  # vr, nvr, values
            elif t == "Binary":
                args = [null, zero, null, null, zero]  # vr, nvr, sizes, values, nValues
            else:
                args = [null, zero, null, zero]  # vr, nvr, values, nValues
            assert getattr(b.dll, f"fmi{fmi}{way}{t}")(b.c, *args) == 0, (way, t, b.log)
    assert b.log == []
    if fmi == 3:  # the TDC has Float64 and Int32 variables only
        one = ctypes.c_size_t(1)
        assert b.dll.fmi3GetUInt16(b.c, uints(0), one, (ctypes.c_uint16 * 1)(), one) == ERROR
        assert b.errors() == [f"TDCController '{NAME}': fmi3GetUInt16 (no UInt16 variables) is not supported"]
    b.free()


@pytest.mark.parametrize("fmi", [2, 3])
def test_an_integer_value_reference_not_of_the_type_is_named(binaries, fmi):
    b = binaries("TDCController", fmi)
    assert b.instantiate()
    b.initialize()
    get = b.dll.fmi2GetInteger if fmi == 2 else b.dll.fmi3GetInt32
    extra = [] if fmi == 2 else [ctypes.c_size_t(1)]
    real = next(v.valueReference for v in b.md.modelVariables if v.type in ("Real", "Float64"))
    assert get(b.c, uints(real), ctypes.c_size_t(1), (ctypes.c_int * 1)(), *extra) == ERROR
    type_name = "an Integer" if fmi == 2 else "an Int32"
    assert b.errors() == [f"TDCController '{NAME}': value reference {real} is not {type_name} variable of "
                          "TDCController"]
    b.free()


@pytest.mark.parametrize("call", ["fmi2SetBoolean", "fmi2GetBoolean"])
def test_fmi2_booleans_name_the_first_value_reference_they_cannot_take(binaries, call):
    """The TDC has no Boolean: the first value reference is the one named."""
    b = binaries("TDCController", 2)
    assert b.instantiate()
    b.initialize()
    first, second = next(v.valueReference for v in b.md.modelVariables if v.type == "Real"), 10 ** 6
    assert getattr(b.dll, call)(b.c, uints(first, second), ctypes.c_size_t(2), (ctypes.c_int * 2)(1, 0)) == ERROR
    assert b.errors() == [f"TDCController '{NAME}': value reference {first} is not a Boolean variable of "
                          "TDCController"]
    b.free()


@pytest.mark.parametrize("fmi", [2, 3])
def test_a_state_not_finite_is_refused_by_set_continuous_states_and_named(binaries, fmi):
    b = binaries("Thrusters_rexrov", fmi)
    n = b.md.numberOfContinuousStates
    assert b.instantiate(kind="me")
    b.initialize()
    b.continuous_time()
    x = doubles(float("nan"), *([0.0] * (n - 1)))
    set_ = b.dll.fmi2SetContinuousStates if fmi == 2 else b.dll.fmi3SetContinuousStates
    assert set_(b.c, x, ctypes.c_size_t(n)) == ERROR
    assert b.errors() == [f"Thrusters_rexrov '{NAME}', setContinuousStates: state thrust[1] = nan is not finite"]
    b.free()


@pytest.mark.parametrize("fmi", [2, 3])
def test_no_states_and_no_indicators_are_asked_for_with_null_arrays(binaries, fmi):
    """FMI 2.0.4 section 3.2.2 (and FMI 3.0 section 3.2.1): with nx = 0 and nz = 0 the
    arrays may be NULL; the helix has neither."""
    b = binaries("HelixTrajectory", fmi)
    assert b.instantiate(kind="me")
    b.initialize()
    said = b.continuous_time()
    assert said[:5] == (0, 0, 0, 0, 0)  # no event to come: nextEventTimeDefined false
    d, null, zero = b.dll, ctypes.c_void_p(None), ctypes.c_size_t(0)
    calls = ["fmi2GetContinuousStates", "fmi2GetDerivatives", "fmi2GetEventIndicators",
             "fmi2GetNominalsOfContinuousStates", "fmi2SetContinuousStates"] if fmi == 2 else \
        ["fmi3GetContinuousStates", "fmi3GetContinuousStateDerivatives", "fmi3GetEventIndicators",
                 "fmi3GetNominalsOfContinuousStates", "fmi3SetContinuousStates"]
    for call in calls:
        assert getattr(d, call)(b.c, null, zero) == 0, (call, b.log)
    assert b.errors() == []
    one = ctypes.c_size_t(1)
    assert getattr(d, f"fmi{fmi}GetEventIndicators")(b.c, doubles(0.0), one) == ERROR
    count = "nz = 1" if fmi == 2 else "1 values"  # each version's argument: nz, nEventIndicators
    assert b.errors() == [f"HelixTrajectory '{NAME}': fmi{fmi}GetEventIndicators with {count}; it has none"]
    b.free()


# -- FMU state: the header of shell_common.c (its layout is the C's struct StateHeader: the
# format's magic text with its NUL, the GUID in 64 bytes, then size_t nv, state_size, heap_size)
MAGIC = b"tdc-cosim native FMU state, format 1\0"
NV_AT = (len(MAGIC) + 64 + 7) // 8 * 8  # size_t's alignment on x86_64


def _state(b):
    """The instance's serialized state, and its FMU state pointer."""
    d = b.dll
    s = ctypes.c_void_p()
    assert d.fmi2GetFMUstate(b.c, ctypes.byref(s)) == 0
    size = ctypes.c_size_t()
    assert d.fmi2SerializedFMUstateSize(b.c, s, ctypes.byref(size)) == 0
    buf = (ctypes.c_char * size.value)()
    assert d.fmi2SerializeFMUstate(b.c, s, buf, size) == 0
    return bytes(buf), s


@pytest.mark.parametrize("into", ["cs", "me"])
@pytest.mark.parametrize("field", [0, 1], ids=["nv", "state_size"])
def test_a_state_of_this_guid_whose_header_says_another_size_is_refused(binaries, field, into):
    """A state of the same GUID from a binary whose value count or State size differs (an
    edited or miscompiled state): refused before it is read, the instance as it was; the
    size is what is said, whatever kind of instance it is given to."""
    b = binaries("UnderwaterVehicle", 2)
    assert b.instantiate()
    b.initialize()
    blob, _ = _state(b)
    b.free()
    assert b.instantiate(kind=into)
    assert blob.startswith(MAGIC) and b.md.guid.encode() in blob[len(MAGIC):NV_AT]
    at = NV_AT + 8 * field
    (value,) = struct.unpack_from("<Q", blob, at)
    edited = bytearray(blob)
    struct.pack_into("<Q", edited, at, value + 1)
    s = ctypes.c_void_p()
    data = (ctypes.c_char * len(edited)).from_buffer(edited)
    assert b.dll.fmi2DeSerializeFMUstate(b.c, data, ctypes.c_size_t(len(edited)), ctypes.byref(s)) == ERROR
    (error,) = b.errors()
    assert f"the FMU state ({len(blob)} bytes, GUID {b.md.guid}) has the wrong size" in error, error
    b.free()


@pytest.mark.parametrize("fmi", [2, 3])
def test_a_reset_instance_runs_as_a_fresh_one(binaries, fmi):
    """FMI 2.0.4 section 2.1.6 (FMI 3.0 section 2.3.1): after fmi2Reset the instance is as
    instantiated; the TDC's State (its delayed commands, its last rate) zeroed with it, so a
    second run is the first bit for bit."""
    b = binaries("TDCController", fmi)
    assert b.instantiate()
    d = b.dll
    ins = [v.valueReference for v in b.md.modelVariables if v.causality == "input"]
    outs = [v.valueReference for v in b.md.modelVariables if v.causality == "output"
            and v.type in ("Real", "Float64")]
    period = next(float(v.start) for v in b.md.modelVariables if v.name == "sample_period")
    set_, get = (d.fmi2SetReal, d.fmi2GetReal) if fmi == 2 else (d.fmi3SetFloat64, d.fmi3GetFloat64)

    def run():
        b.initialize()
        rows = []
        for k in range(12):
            values = doubles(*[0.1 * ((k * 7 + j * 3) % 11 - 5) for j in range(len(ins))])
            n = [ctypes.c_size_t(len(ins))] * (1 if fmi == 2 else 2)
            assert set_(b.c, uints(*ins), n[0], values, *n[1:]) == 0
            if fmi == 2:
                assert d.fmi2DoStep(b.c, ctypes.c_double(k * period), ctypes.c_double(period), 1) == 0
            else:
                flags = [ctypes.byref(ctypes.c_bool()) for _ in range(3)]
                assert d.fmi3DoStep(b.c, ctypes.c_double(k * period), ctypes.c_double(period), ctypes.c_bool(True),
                                    *flags, ctypes.byref(ctypes.c_double())) == 0
            out = (ctypes.c_double * len(outs))()
            m = [ctypes.c_size_t(len(outs))] * (1 if fmi == 2 else 2)
            assert get(b.c, uints(*outs), m[0], out, *m[1:]) == 0
            rows.append(list(out))
        return rows
    first = run()
    assert getattr(d, f"fmi{fmi}Reset")(b.c) == 0
    assert run() == first and first[0] != first[-1]
    b.free()


def _serialized(b):
    """The instance's FMU state, serialized (FMI 2.0.4 section 2.1.8, FMI 3.0 section 2.2.7.4)."""
    d, s, size = b.dll, ctypes.c_void_p(), ctypes.c_size_t()
    f = "fmi2" if b.fmi == 2 else "fmi3"
    state = "FMUstate" if b.fmi == 2 else "FMUState"
    assert getattr(d, f"{f}Get{state}")(b.c, ctypes.byref(s)) == 0
    assert getattr(d, f"{f}Serialized{state}Size")(b.c, s, ctypes.byref(size)) == 0
    buf = (ctypes.c_char * size.value)()
    assert getattr(d, f"{f}Serialize{state}")(b.c, s, buf, size) == 0
    assert getattr(d, f"{f}Free{state}")(b.c, ctypes.byref(s)) == 0
    return bytes(buf)


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("name", EVERY)
def test_a_reset_instance_is_a_fresh_one_byte_for_byte(binaries, name, fmi):
    """FMI 2.0.4 section 4.2.4 (fmi2Reset: "the FMU is in the same state as after calling
    fmi2Instantiate"; FMI 3.0 section 2.3.1, fmi3Reset): every component, run for a few
    steps with inputs that are not zero, then reset, serializes to the bytes of a fresh
    instance (its State zeroed, its values their start values, its times 0), so that no
    stale field of a run can reach the next, whatever its setup writes."""
    b = binaries(name, fmi)
    assert b.instantiate()
    fresh = _serialized(b)
    d = b.dll
    period = next((float(v.start) for v in b.md.modelVariables if v.name == "sample_period"), 0.05)
    ins = [v.valueReference for v in b.md.modelVariables if v.causality == "input"]
    set_ = d.fmi2SetReal if fmi == 2 else d.fmi3SetFloat64
    b.initialize()
    for k in range(3):
        values = doubles(*[0.1 * ((k * 7 + j * 3) % 11 - 5) for j in range(len(ins))])
        n = [ctypes.c_size_t(len(ins))] * (1 if fmi == 2 else 2)
        assert set_(b.c, uints(*ins), n[0], values, *n[1:]) == 0
        if fmi == 2:
            assert d.fmi2DoStep(b.c, ctypes.c_double(k * period), ctypes.c_double(period), 1) == 0, b.log
        else:
            flags = [ctypes.byref(ctypes.c_bool()) for _ in range(3)]
            assert d.fmi3DoStep(b.c, ctypes.c_double(k * period), ctypes.c_double(period), ctypes.c_bool(True),
                                *flags, ctypes.byref(ctypes.c_double())) == 0, b.log
    assert _serialized(b) != fresh
    assert getattr(d, f"fmi{fmi}Reset")(b.c) == 0
    assert _serialized(b) == fresh
    b.free()


@pytest.mark.parametrize("made, into", [("me", "cs"), ("cs", "me")])
def test_a_state_of_the_other_interface_is_refused(binaries, made, into):
    """The plant's state of a model-exchange instance (Event Mode, the integrator's states)
    is not one of a co-simulation instance (its RK4 and step counter), nor the reverse."""
    b = binaries("UnderwaterVehicle", 2)
    assert b.instantiate(kind=made)
    b.initialize()
    blob, _ = _state(b)
    b.free()
    assert b.instantiate(kind=into)
    s = ctypes.c_void_p()
    data = (ctypes.c_char * len(blob)).from_buffer_copy(blob)
    assert b.dll.fmi2DeSerializeFMUstate(b.c, data, ctypes.c_size_t(len(blob)), ctypes.byref(s)) == ERROR
    kind = "model-exchange" if made == "me" else "co-simulation"
    assert b.errors()[-1].endswith(f") is of a {kind} instance; this FMU's GUID is {b.md.guid}")
    b.free()


@pytest.mark.parametrize("fmi", [2, 3])
def test_setting_no_state_is_refused(binaries, fmi):
    b = binaries("TDCController", fmi)
    assert b.instantiate()
    call = "fmi2SetFMUstate" if fmi == 2 else "fmi3SetFMUState"
    assert getattr(b.dll, call)(b.c, ctypes.c_void_p(None)) == ERROR
    assert b.errors() == [f"TDCController '{NAME}': no FMU state given (NULL)"]
    b.free()


@pytest.mark.parametrize("delta", [-1, 1])
def test_a_serialization_into_a_buffer_of_another_size_is_refused(binaries, delta):
    """FMI 2.0.4 section 2.1.8: the buffer has the size fmi2SerializedFMUstateSize gave."""
    b = binaries("TDCController", 2)
    assert b.instantiate()
    b.initialize()
    blob, s = _state(b)
    buf = (ctypes.c_char * (len(blob) + 1))()
    n = len(blob) + delta
    assert b.dll.fmi2SerializeFMUstate(b.c, s, buf, ctypes.c_size_t(n)) == ERROR
    assert b.errors() == [f"TDCController '{NAME}': a buffer of {n} bytes for a serialized FMU state of {len(blob)}"]
    assert b.dll.fmi2Reset(b.c) == 0  # out of the error state
    assert b.dll.fmi2SerializeFMUstate(b.c, ctypes.c_void_p(None), buf, ctypes.c_size_t(n)) == ERROR  # no state
    assert b.errors()[-1] == f"TDCController '{NAME}': a buffer of {n} bytes for a serialized FMU state of 0"
    b.free()


# -- memory: what valgrind's memcheck sees (ASan, in the other tests, does not see a read of
# memory never written)

def _memcheck(exe, args):
    """(stdout, stderr) of ``exe`` under memcheck, which reported nothing (its reports begin
    with ==pid==)."""
    run = subprocess.run(["valgrind", "--error-exitcode=99", "-q", "--track-origins=yes", str(exe), *args],
                         capture_output=True, text=True, env=c_build.SANITIZED_ENV, timeout=600)
    assert run.returncode == 0 and "==" not in run.stderr, run.stderr[-4000:]
    return run.stdout, run.stderr


@pytest.mark.parametrize("checker", ["memcheck", "asan-ubsan"])
def test_a_model_exchange_host_reads_nothing_the_shell_left_unwritten(binaries, tmp_path, checker):
    """tests/c_host/fmi2_me_host.c over the plant from its sources/, under valgrind's
    memcheck or with both compiled under ASan and UBSan: a set the FMU refuses (so a
    message is made and logged), a reset, inputs set in Instantiated (the shell reads its
    own flags there), the event iteration, 20 RK4 steps. Nothing reported, the message the
    standard's, and the states the plain run's."""
    flags = ["-g"] if checker == "memcheck" else c_build.SANITIZE
    plant = native.fmu_path("UnderwaterVehicle")
    folder = c_build.unpack_from_sources(plant, tmp_path / "fmu", "ModelExchange", flags)
    exe = c_build.host("fmi2_me_host", tmp_path, flags)
    md = read_model_description(str(plant))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    args = [str(folder), md.modelExchange.modelIdentifier, md.guid, "12", "0.01", "20", "1000000!1.0",
            f"{vr['tau[1]']}=100.0", f"{vr['tau[6]']}=-5.0"]
    said = "[me 3] UnderwaterVehicle 'me': value reference 1000000 is not a Real variable of UnderwaterVehicle\n"
    plain = subprocess.run([str(exe), *args], capture_output=True, text=True, env=c_build.SANITIZED_ENV, timeout=300)
    assert c_build.clean(plain) and plain.stderr == said, plain.stderr[-3000:]
    assert len(plain.stdout.split()) == 12
    if checker == "memcheck":
        assert _memcheck(exe, args) == (plain.stdout, said)


def test_a_state_host_reads_nothing_the_shell_left_unwritten(binaries, tmp_path):
    """tests/c_host/fmi2_state_host.c under memcheck over the TDC from its sources/: 20
    steps, a state serialized, 15 steps, a fresh instance from the bytes, the same 15."""
    tdc = native.fmu_path("TDCController")
    folder = c_build.unpack_from_sources(tdc, tmp_path / "fmu", "CoSimulation", ["-g"])
    exe = c_build.host("fmi2_state_host", tmp_path, ["-g"])
    md = read_model_description(str(tdc))
    real = ("Real", "Float64")
    ins = [v.valueReference for v in md.modelVariables if v.causality == "input" and v.type in real]
    outs = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type in real]
    delay = [f"{v.valueReference}=3" for v in md.modelVariables if v.name == "delay_samples"]
    out, _ = _memcheck(exe, [str(folder), md.coSimulation.modelIdentifier, md.guid, "0.01", "20", "15",
                             ",".join(map(str, ins)), ",".join(map(str, outs)), *delay])
    first, again = out.split("\n")[:2]
    assert first == again and len(first.split()) == len(outs)


@pytest.mark.parametrize("name", ["UnderwaterVehicle", "HelixTrajectory"])
def test_fmi3_model_exchange_counts_are_the_model_descriptions(binaries, name):
    """FMI 3.0 section 3.2.1: fmi3GetNumberOfContinuousStates and
    fmi3GetNumberOfEventIndicators give what the description declares (as no structural
    parameter changed): its ContinuousStateDerivatives and its EventIndicators."""
    b = binaries(name, 3)
    assert b.instantiate(kind="me")
    states, indicators = ctypes.c_size_t(99), ctypes.c_size_t(99)
    assert b.dll.fmi3GetNumberOfContinuousStates(b.c, ctypes.byref(states)) == 0
    assert b.dll.fmi3GetNumberOfEventIndicators(b.c, ctypes.byref(indicators)) == 0
    assert states.value == len(b.md.derivatives) and indicators.value == len(b.md.eventIndicators)
    b.free()


@pytest.mark.parametrize("fmi, call", [(2, "setReal"), (3, "setFloat64")])
def test_an_input_set_before_the_first_step_that_the_plant_refuses_is_logged_with_the_call(binaries, fmi, call):
    """The plant reads its inputs when they are set before its first step (its outputs follow
    the initial command, as its twin's do): a tau that is not finite is logged as an error
    naming the call, "before the first step", and the twin's words."""
    b = binaries("UnderwaterVehicle", fmi)
    assert b.instantiate()
    b.initialize()
    vr = uints(b.vr["tau[1]"])
    if fmi == 2:
        b.dll.fmi2SetReal(b.c, vr, ctypes.c_size_t(1), doubles(float("nan")))
    else:
        b.dll.fmi3SetFloat64(b.c, vr, ctypes.c_size_t(1), doubles(float("nan")), ctypes.c_size_t(1))
    assert b.errors() == [f"UnderwaterVehicle '{NAME}', {call} before the first step: tau[1] = nan is not "
                          "finite"], b.log
    b.free()
