"""FMI 2.0 co-simulation slave over fmpy's FMU2Slave, every type through typed ports."""
from __future__ import annotations

import ctypes
from ctypes import byref
from typing import Any, Callable

from fmpy.fmi2 import (
    FMU2Model,
    FMU2Slave,
    defaultCallbacks,
    fmi2Boolean,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2Integer,
    fmi2LastSuccessfulTime,
    fmi2Real,
    fmi2String,
    fmi2Terminated,
    fmi2ValueReference,
)

from . import STOP, BaseSlave, Kind, raw
from .me import ModelExchange


class Fmi2Slave(BaseSlave):
    version = "2.0"
    vr_type = fmi2ValueReference
    KINDS = {"Real": Kind("Real", fmi2Real, "fmi2GetReal", "fmi2SetReal"),
             "Integer": Kind("Integer", fmi2Integer, "fmi2GetInteger", "fmi2SetInteger"),
             "Boolean": Kind("Boolean", fmi2Boolean, "fmi2GetBoolean", "fmi2SetBoolean"),
             "String": Kind("String", fmi2String, "fmi2GetString", "fmi2SetString", text=True)}
    SAME_FUNCTIONS = {"Enumeration": "Integer"}
    STATE_CALLS = ("getFMUstate", "setFMUstate", "freeFMUstate", "serializeFMUstate", "deSerializeFMUstate")

    def __init__(self, path: Any, name: str, md: Any, on_log: Callable | None = None):
        super().__init__(path, name, md, on_log)
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=self.unzipdir,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self._callbacks = self._make_callbacks()
        self._do_step: Any = None

    def _make_callbacks(self) -> Any:
        callbacks = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(lambda env, inst, status, cat, msg: self._logged(status, cat, msg))
        callbacks.logger = self._logger
        callbacks.allocateMemory = defaultCallbacks.allocateMemory
        callbacks.freeMemory = defaultCallbacks.freeMemory
        return callbacks

    def instantiate(self) -> None:
        self.reset_or_instantiate(lambda: self._call("fmi2Instantiate", self.fmu.instantiate, False,
                                                     self._callbacks, True))
        self.state = "instantiated"
        # the step loop's hot path: the C function, its arguments built once (fmi.raw)
        self._do_step = raw(self.fmu.dll.fmi2DoStep)
        self._step_args = (ctypes.c_void_p(self.fmu.component), ctypes.c_double(), ctypes.c_double(), ctypes.c_int(1))

    def enter_initialization(self, start_time: float, stop_time: float | None = None) -> None:
        self.time = start_time
        self._call("fmi2SetupExperiment", self.fmu.setupExperiment, None, start_time, stop_time)
        self._call("fmi2EnterInitializationMode", self.fmu.enterInitializationMode)
        self.state = "initialization"

    def exit_initialization(self) -> None:
        self._call("fmi2ExitInitializationMode", self.fmu.exitInitializationMode)
        self.state = "initialized"

    def set_values(self, values: dict) -> None:
        """Set variables of any type by name (parameters, start values)."""
        by_type = {}
        for name, value in values.items():
            v = self.variables[name]
            vrs, vals = by_type.setdefault(v.type, ([], []))
            vrs.append(v.valueReference)
            vals.append(value)
        f = self.fmu
        setters = {"Real": ("fmi2SetReal", f.setReal, float), "Integer": ("fmi2SetInteger", f.setInteger, int),
                   "Enumeration": ("fmi2SetInteger", f.setInteger, int),
                   "Boolean": ("fmi2SetBoolean", f.setBoolean, bool),
                   "String": ("fmi2SetString", f.setString, str)}  # fmpy encodes the text
        for typ, (vrs, vals) in by_type.items():
            call, fn, conv = setters[typ]
            self._call(call, fn, vrs, [conv(x) for x in vals])

    def do_step(self, t: float, H: float) -> str | None:
        self.time = t
        logged = self.errors_logged
        args = self._step_args
        args[1].value, args[2].value = t, H
        status = self._do_step(*args)
        if status:
            if status == 2 and self.errors_logged == logged and self._asks_to_stop():
                return STOP
            self.check("fmi2DoStep", status, t)
        self.time = t + H  # where the instance is now: a failure of the next inputs' set is there
        return None

    def _asks_to_stop(self) -> bool:
        """After a discard: fmi2Terminated says a requested stop from a failure. (A discard
        with an error logged in the same step is a failure whatever fmi2Terminated says:
        pythonfmu FMUs report fmi2Terminated after every discard.)"""
        flag, when = fmi2Boolean(), fmi2Real()
        if self.fmu.dll.fmi2GetBooleanStatus(self.fmu.component, fmi2Terminated, byref(flag)) or not flag.value:
            return False
        status = self.fmu.dll.fmi2GetRealStatus(self.fmu.component, fmi2LastSuccessfulTime, byref(when))
        self.stop_time = when.value if status == 0 else None
        return True



class Fmi2ModelExchangeSlave(ModelExchange, Fmi2Slave):
    """An FMI 2.0 model-exchange FMU stepped by the master (me.py)."""

    def __init__(self, path: Any, name: str, md: Any, on_log: Callable | None = None, tolerance: float = 1e-6,
                 max_step: float | None = None):
        BaseSlave.__init__(self, path, name, md, on_log)
        self.fmu = FMU2Model(guid=md.guid, unzipDirectory=self.unzipdir,
                             modelIdentifier=md.modelExchange.modelIdentifier, instanceName=name)
        self._callbacks = self._make_callbacks()
        self.init_solver(tolerance, max_step)

    def instantiate(self) -> None:
        self.reset_or_instantiate(lambda: self._call("fmi2Instantiate", self.fmu.instantiate, False,
                                                     self._callbacks, True))
        self.state = "instantiated"

    def _new_discrete_states(self) -> Any:
        return self._call("fmi2NewDiscreteStates", self.fmu.newDiscreteStates)

    def _derivatives(self) -> Any:
        return self.fmu.getDerivatives
