"""FMI 3.0 co-simulation slave over fmpy's FMU3Slave, every type through typed ports."""
from __future__ import annotations

from typing import Any, Callable

from fmpy import fmi3
from fmpy.fmi3 import FMU3Model, FMU3Slave, fmi3ValueReference

from . import STOP, BaseSlave, Kind, arrays
from .me import ModelExchange

NUMBERS = ["Float64", "Float32", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64", "Boolean"]


class Fmi3Slave(BaseSlave):
    version = "3.0"
    vr_type = fmi3ValueReference
    KINDS = {**{t: Kind(t, getattr(fmi3, f"fmi3{t}"), f"fmi3Get{t}", f"fmi3Set{t}", sized=True) for t in NUMBERS},
             "String": Kind("String", fmi3.fmi3String, "fmi3GetString", "fmi3SetString", sized=True, text=True)}
    SAME_FUNCTIONS = {"Enumeration": "Int64"}
    STATE_CALLS = ("getFMUState", "setFMUState", "freeFMUState", "serializeFMUState", "deserializeFMUState")

    def __init__(self, path: Any, name: str, md: Any, on_log: Callable | None = None, shapes: dict | None = None):
        super().__init__(path, name, md, on_log, shapes)
        self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=self.unzipdir,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)

    def instantiate(self) -> None:
        log = lambda env, status, category, message: self._logged(status, category, message)
        self.reset_or_instantiate(lambda: self._call("fmi3InstantiateCoSimulation", self.fmu.instantiate, False,
                                                     True, False, False, log))
        self.state = "instantiated"

    def enter_initialization(self, start_time: float, stop_time: float | None = None) -> None:
        self.time = start_time
        self._call("fmi3EnterInitializationMode", self.fmu.enterInitializationMode, None, start_time, stop_time)
        self.state = "initialization"

    def exit_initialization(self) -> None:
        self._call("fmi3ExitInitializationMode", self.fmu.exitInitializationMode)
        self.state = "initialized"

    def configure(self, values: dict) -> None:
        """Structural parameters in configuration mode, before initialization (FMI 3.0)."""
        structural = {n: x for n, x in values.items() if self.elements[n][0].causality == "structuralParameter"}
        if structural:
            self._call("fmi3EnterConfigurationMode", self.fmu.enterConfigurationMode)
            self._set(structural)
            self._call("fmi3ExitConfigurationMode", self.fmu.exitConfigurationMode)

    def set_values(self, values: dict) -> None:
        """Parameters and start values by name (array elements too), typed as resolve()
        typed them (Binary: bytes); an array is set whole, its other elements at their start."""
        self._set({n: x for n, x in values.items() if self.elements[n][0].causality != "structuralParameter"})

    def _set(self, values: dict) -> None:
        whole = {}
        for name, value in values.items():
            v, i, size = self.elements[name]
            if v.name not in whole:
                whole[v.name] = (v, arrays.start_values(v, size) if v.name in self.shape_of else [None])
            whole[v.name][1][i] = value
        for v, items in whole.values():
            typ = self.SAME_FUNCTIONS.get(v.type, v.type)
            conv = {"Float64": float, "Float32": float, "Boolean": bool, "String": str, "Binary": bytes}.get(typ, int)
            self._call(f"fmi3Set{typ}", getattr(self.fmu, f"set{typ}"), [v.valueReference], [conv(x) for x in items])

    def do_step(self, t: float, H: float) -> str | None:
        self.time = t
        event, terminate, early, last = self._call("fmi3DoStep", self.fmu.doStep, t, H)
        if terminate:
            self.stop_time = last if early else t + H
            return STOP
        if early:  # instantiated with earlyReturnAllowed = false: a step that ended early is a failure
            self.note(f"fmi3DoStep returned early at t = {last:g} s, which the master did not allow")
            self.check("fmi3DoStep", 3, t)
        self.time = t + H  # where the instance is now: a failure of the next inputs' set is there
        return None


class Fmi3ModelExchangeSlave(ModelExchange, Fmi3Slave):
    """An FMI 3.0 model-exchange FMU stepped by the master (me.py)."""

    def __init__(self, path: Any, name: str, md: Any, on_log: Callable | None = None, shapes: dict | None = None,
                 tolerance: float = 1e-6, max_step: float | None = None):
        BaseSlave.__init__(self, path, name, md, on_log, shapes)
        self.fmu = FMU3Model(guid=md.guid, unzipDirectory=self.unzipdir,
                             modelIdentifier=md.modelExchange.modelIdentifier, instanceName=name)
        self.init_solver(tolerance, max_step)

    def instantiate(self) -> None:
        log = lambda env, status, category, message: self._logged(status, category, message)
        self._call("fmi3InstantiateModelExchange", self.fmu.instantiate, False, True, log)
        self.state = "instantiated"

    def _new_discrete_states(self) -> Any:
        return self._call("fmi3UpdateDiscreteStates", self.fmu.updateDiscreteStates)

    def _derivatives(self) -> Any:
        return self.fmu.getContinuousStateDerivatives
