"""FMI 2.0 co-simulation slave over fmpy's FMU2Slave, with a fast path for reals."""
import ctypes

import numpy as np
from fmpy.fmi2 import (FMU2Slave, defaultCallbacks, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE,
                       fmi2Real, fmi2ValueReference)

from . import BaseSlave


class RealPort:
    """A fixed set of Real variables read or written with one FMI call.
    ``values`` is a numpy view onto the ctypes buffer the FMU reads and writes."""

    def __init__(self, slave, names):
        self.slave, self.names = slave, list(names)
        n = len(self.names)
        self.n = n
        self._vr = (fmi2ValueReference * n)(*[slave.variables[v].valueReference for v in self.names])
        self._buf = (fmi2Real * n)()
        self.values = np.ctypeslib.as_array(self._buf) if n else np.zeros(0)
        self._get = slave.fmu._functions["fmi2GetReal"]
        self._set = slave.fmu._functions["fmi2SetReal"]
        self._c = slave.fmu.component

    def read(self):
        if self.n:
            status = self._get(self._c, self._vr, self.n, self._buf)
            if status:
                self.slave.check("fmi2GetReal", status, self.slave.time)

    def write(self):
        if self.n:
            status = self._set(self._c, self._vr, self.n, self._buf)
            if status:
                self.slave.check("fmi2SetReal", status, self.slave.time)


class Fmi2Slave(BaseSlave):
    version = "2.0"

    def __init__(self, path, name, md, on_log=None):
        super().__init__(path, name, md, on_log)
        cs = md.coSimulation
        self.can_vary_step = bool(cs.canHandleVariableCommunicationStepSize)
        self.only_once_per_process = bool(cs.canBeInstantiatedOnlyOncePerProcess)
        self.needs_execution_tool = bool(cs.needsExecutionTool)
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=self.unzipdir,
                             modelIdentifier=cs.modelIdentifier, instanceName=name)
        self._callbacks = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(
            lambda env, inst, status, cat, msg: self._logged(status, (cat or b"").decode(errors="replace"),
                                                             (msg or b"").decode(errors="replace")))
        self._callbacks.logger = self._logger
        self._callbacks.allocateMemory = defaultCallbacks.allocateMemory
        self._callbacks.freeMemory = defaultCallbacks.freeMemory
        self._instantiated = False
        self._do_step = None

    def _call(self, what, fn, *args):
        try:
            fn(*args)
        except Exception as e:  # fmpy raises FMICallException with the status
            status = getattr(e, "status", 3)
            self.check(what, status if status > 1 else 3, self.time)

    def instantiate(self):
        try:
            self.fmu.instantiate(callbacks=self._callbacks, loggingOn=True)
        except Exception:
            self.check("fmi2Instantiate", 3)
        self._instantiated = True
        self._do_step = self.fmu._functions["fmi2DoStep"]

    def enter_initialization(self, start_time, stop_time=None):
        self.time = start_time
        self._call("fmi2SetupExperiment", self.fmu.setupExperiment, None, start_time, stop_time)
        self._call("fmi2EnterInitializationMode", self.fmu.enterInitializationMode)

    def exit_initialization(self):
        self._call("fmi2ExitInitializationMode", self.fmu.exitInitializationMode)

    def set_values(self, values):
        """Set variables of any type by name (parameters, start values)."""
        by_type = {}
        for name, value in values.items():
            v = self.variables[name]
            by_type.setdefault(v.type, ([], []))
            by_type[v.type][0].append(v.valueReference)
            by_type[v.type][1].append(value)
        setters = {"Real": ("fmi2SetReal", self.fmu.setReal, float),
                   "Integer": ("fmi2SetInteger", self.fmu.setInteger, int),
                   "Enumeration": ("fmi2SetInteger", self.fmu.setInteger, int),
                   "Boolean": ("fmi2SetBoolean", self.fmu.setBoolean, bool),
                   "String": ("fmi2SetString", self.fmu.setString, lambda s: str(s).encode())}
        for typ, (vrs, vals) in by_type.items():
            call, fn, conv = setters[typ]
            self._call(call, fn, vrs, [conv(x) for x in vals])

    def get_values(self, names):
        getters = {"Real": self.fmu.getReal, "Integer": self.fmu.getInteger,
                   "Enumeration": self.fmu.getInteger, "Boolean": self.fmu.getBoolean}
        return {n: getters[self.variables[n].type]([self.variables[n].valueReference])[0] for n in names}

    def real_port(self, names):
        return RealPort(self, names)

    def do_step(self, t, H):
        self.time = t
        status = self._do_step(self.fmu.component, t, H, 1)
        if status:
            self.check("fmi2DoStep", status, t)

    def terminate_and_free(self):
        """FMI: after a fatal status no call is allowed (the library stays loaded); after an
        error, only freeing the instance."""
        if self._instantiated and self.worst < 4:
            self._instantiated = False
            try:
                if self.worst < 3:
                    self.fmu.terminate()
            finally:
                self.fmu.freeInstance()
