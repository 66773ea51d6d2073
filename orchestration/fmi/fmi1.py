"""FMI 1.0 slaves over fmpy's FMU1Slave and FMU1Model, behind the interface the 2.0 and 3.0
slaves have. FMI 1.0 is two standards, "FMI for Co-Simulation 1.0" and "FMI for Model
Exchange 1.0"; an FMU is one or the other (fmpy: <Implementation> makes it co-simulation).
What differs from FMI 2.0, and how it is bridged:
  - every C function carries the model identifier (``Model_fmiDoStep``);
  - no initialization mode: start values are set after instantiation, then
    fmiInitializeSlave / fmiInitialize initializes in one call (exit_initialization here);
  - fmiBoolean is a char (fmiTrue 1, fmiFalse 0);
  - no way for a co-simulation FMU to ask to end the simulation (FMI 2.0's fmi2Terminated):
    a discarded step is a failure, as fmpy has it;
  - model exchange has no event mode: fmiEventUpdate does the event iteration, and a step
    of the integrator is completed with fmiCompletedIntegratorStep (callEventUpdate);
  - no FMU state (checkpoints refuse such a component) and no ModelStructure: the outputs'
    direct dependencies are each output's <DirectDependency> (read_structure).
"""
from __future__ import annotations

import ctypes
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path
from typing import Any, Callable

from fmpy.fmi1 import (
    FMU1Model,
    FMU1Slave,
    defaultCallbacks,
    fmi1CallbackFunctions,
    fmi1CallbackLoggerTYPE,
    fmi1Integer,
    fmi1Real,
    fmi1String,
    fmi1True,
    fmi1ValueReference,
)
from fmpy.model_description import Unknown

from . import BaseSlave, Kind, raw
from .me import ModelExchange


def read_structure(md: Any, path: Path | str) -> None:
    """md.outputs filled from the FMI 1.0 model description's <DirectDependency> elements, as
    FMI 2.0's ModelStructure would list them (fmiScalarVariable.xsd of FMI 1.0: "If not
    present, the output depends on all inputs"; present, on the inputs it names, so an empty
    one on none). fmpy does not read them."""
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    by_name = {v.name: v for v in md.modelVariables}
    declared = {sv.get("name"): sv.find("DirectDependency") for sv in root.iter("ScalarVariable")}
    md.outputs = []
    for v in md.modelVariables:
        if v.causality != "output":
            continue
        element = declared.get(v.name)
        names = None if element is None else [(n.text or "").strip() for n in element.findall("Name")]
        md.outputs.append(Unknown(variable=v, dependencies=None if names is None else
                                  [by_name[n] for n in names if n in by_name]))


class Fmi1Base(BaseSlave):
    """What both FMI 1.0 interfaces share: the typed values and the logger."""

    version = "1.0"
    vr_type = fmi1ValueReference
    # fmiBoolean is a char, held as an unsigned byte (the same size) so that numpy can view it
    KINDS = {t: Kind(t, c, f"fmiGet{t}", f"fmiSet{t}", text=t == "String")
             for t, c in (("Real", fmi1Real), ("Integer", fmi1Integer), ("Boolean", ctypes.c_uint8),
                          ("String", fmi1String))}
    SAME_FUNCTIONS = {"Enumeration": "Integer"}

    def c_function(self, name: str) -> Any:
        """FMI 1.0's functions carry the model identifier: ``Model_fmiGetReal``."""
        return getattr(self.fmu.dll, f"{self.fmu.modelIdentifier}_{name}")

    def _make_callbacks(self) -> Any:
        callbacks = fmi1CallbackFunctions()
        # FMI 1.0's logger is variadic; ctypes sees the message as the FMU passed it
        self._logger = fmi1CallbackLoggerTYPE(lambda c, inst, status, cat, msg: self._logged(status, cat, msg))
        callbacks.logger = self._logger
        callbacks.allocateMemory = defaultCallbacks.allocateMemory
        callbacks.freeMemory = defaultCallbacks.freeMemory
        callbacks.stepFinished = None
        return callbacks

    def _attach(self, fmu: Any) -> None:
        self.fmu = fmu
        self._callbacks = self._make_callbacks()

    def _new_instance(self, call: str, fn: Callable, *args: Any) -> None:
        self._call(call, fn, *args)
        if not self.fmu.component:  # fmpy 0.3.32 returns quietly when the FMU gives NULL
            self.check(call, 3)

    def enter_initialization(self, start_time: float, stop_time: float | None = None) -> None:
        """FMI 1.0 has no initialization mode: what follows sets start values, and
        exit_initialization initializes (the instance stays "instantiated" until then)."""
        self.time, self._stop = start_time, stop_time

    def set_values(self, values: dict) -> None:
        """Set variables of any type by name (parameters, start values), one call per type.
        Called directly: fmpy 0.3.32's FMI 1.0 setBoolean fails on more than one value."""
        convert: dict[str, Callable[[Any], Any]] = {"Real": float, "Integer": int, "Boolean": lambda x: 1 if x else 0,
                                                    "String": lambda x: str(x).encode("utf-8")}
        by_type: dict = {}
        for name, value in values.items():
            v = self.variables[name]
            typ = self.SAME_FUNCTIONS.get(v.type, v.type)
            vrs, vals = by_type.setdefault(typ, ([], []))
            vrs.append(v.valueReference)
            vals.append(convert[typ](value))
        for typ, (vrs, vals) in by_type.items():
            kind = self.KINDS[typ]
            status = raw(self.c_function(kind.set))(ctypes.c_void_p(self.fmu.component),
                                                    (self.vr_type * len(vrs))(*vrs), ctypes.c_size_t(len(vrs)),
                                                    (kind.ctype * len(vals))(*vals))
            self.check(kind.set, status, self.time)


# fmpy 0.3.32 declares these functions of FMI for Co-Simulation 1.0 as returning fmi1String
# where the standard has fmiStatus: a failed call's status, read as a char pointer, crashes
# the process (seen: fmiDoStep returning fmiError, a segfault in strlen)
RETURN_STATUS = ("fmi1InitializeSlave", "fmi1DoStep", "fmi1CancelStep", "fmi1SetRealInputDerivatives",
                 "fmi1GetRealOutputDerivatives", "fmi1GetStatus", "fmi1GetRealStatus", "fmi1GetIntegerStatus",
                 "fmi1GetBooleanStatus", "fmi1GetStringStatus")


class Fmi1Slave(Fmi1Base):
    """An FMI for Co-Simulation 1.0 FMU."""

    _do_step: Any  # the C function fmiDoStep, set at instantiation

    def __init__(self, path: Any, name: str, md: Any, on_log: Callable | None = None):
        super().__init__(path, name, md, on_log)
        self._attach(FMU1Slave(guid=md.guid, unzipDirectory=self.unzipdir,
                               modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name))
        for f in RETURN_STATUS:
            self.fmu._functions[f].restype = ctypes.c_int

    def instantiate(self) -> None:
        self.reset_or_instantiate(lambda: self._new_instance("fmiInstantiateSlave", self.fmu.instantiate,
                                                            "application/x-fmu-sharedlibrary", 0, b"\x00", b"\x00",
                                                            self._callbacks, False))
        self.state = "instantiated"
        # the step loop's hot path: the C function, its arguments built once (fmi.raw)
        self._do_step = raw(self.c_function("fmiDoStep"))
        self._step_args = (ctypes.c_void_p(self.fmu.component), ctypes.c_double(), ctypes.c_double(),
                           ctypes.c_char(fmi1True))

    def exit_initialization(self) -> None:
        self._call("fmiInitializeSlave", self.fmu.initialize, self.time, self._stop)
        self.state = "initialized"

    def do_step(self, t: float, H: float) -> str | None:
        self.time = t
        args = self._step_args
        args[1].value, args[2].value = t, H
        status = self._do_step(*args)
        if status:
            self.check("fmiDoStep", status, t)
        self.time = t + H  # where the instance is now: a failure of the next inputs' set is there
        return None

    def _asks_to_stop(self) -> bool:
        """FMI 1.0 cannot ask to stop: a discard is a failure (the step core asks this)."""
        return False


class Fmi1ModelExchangeSlave(ModelExchange, Fmi1Base):
    """An FMI for Model Exchange 1.0 FMU stepped by the master (me.py)."""

    _initial_info: tuple | None  # fmiInitialize's event info, until the initial event iteration takes it

    def __init__(self, path: Any, name: str, md: Any, on_log: Callable | None = None, tolerance: float = 1e-6,
                 max_step: float | None = None):
        BaseSlave.__init__(self, path, name, md, on_log)
        self._attach(FMU1Model(guid=md.guid, unzipDirectory=self.unzipdir,
                               modelIdentifier=md.modelExchange.modelIdentifier, instanceName=name))
        self.init_solver(tolerance, max_step)

    def instantiate(self) -> None:
        self._new_instance("fmiInstantiateModel", self.fmu.instantiate, self._callbacks, False)
        self.state = "instantiated"

    def enter_initialization(self, start_time: float, stop_time: float | None = None) -> None:
        super().enter_initialization(start_time, stop_time)
        self._call("fmiSetTime", self.fmu.setTime, start_time)

    def exit_initialization(self) -> None:
        # fmiInitialize gives the first event info; the iteration goes on with fmiEventUpdate
        self._initial_info = self._call("fmiInitialize", self.fmu.initialize, fmi1True, self.tolerance)
        self.state = "initialized"
        self._after_initialization()

    def _new_discrete_states(self) -> tuple:
        """fmiInitialize's or fmiEventUpdate's event info as FMI 2.0's newDiscreteStates
        gives it: (needed, terminate, nominals changed, values changed, next event defined,
        next event time); fmiEventUpdate without intermediate results iterates to the end."""
        info, self._initial_info = self._initial_info, None
        if info is None:
            info = self._call("fmiEventUpdate", self.fmu.eventUpdate, False)
        converged, _, changed, terminate, upcoming, next_time = info
        return not converged, terminate, False, changed, upcoming, next_time

    def _enter_event_mode(self) -> None:
        """FMI 1.0 has no event mode."""

    def _enter_continuous_mode(self) -> None:
        """Nor a continuous-time mode."""

    def _completed_step(self) -> tuple[bool, bool]:
        return self._call("fmiCompletedIntegratorStep", self.fmu.completedIntegratorStep), False

    def _derivatives(self) -> Any:
        return self.fmu.getDerivatives

    def _nominals(self) -> Any:
        return self.fmu.getNominalContinuousStates
