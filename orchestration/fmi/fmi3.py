"""FMI 3.0 co-simulation slave over fmpy's FMU3Slave (Float64 fast path)."""
import numpy as np
from fmpy.fmi3 import FMU3Slave, fmi3Float64, fmi3ValueReference

from . import BaseSlave


class RealPort:
    def __init__(self, slave, names):
        self.slave, self.names = slave, list(names)
        self.n = n = len(self.names)
        self._vr = (fmi3ValueReference * n)(*[slave.variables[v].valueReference for v in self.names])
        self._buf = (fmi3Float64 * n)()
        self.values = np.ctypeslib.as_array(self._buf) if n else np.zeros(0)
        self._get = slave.fmu._functions["fmi3GetFloat64"]
        self._set = slave.fmu._functions["fmi3SetFloat64"]

    def read(self):
        if self.n:
            status = self._get(self.slave.fmu.component, self._vr, self.n, self._buf, self.n)
            if status:
                self.slave.check("fmi3GetFloat64", status, self.slave.time)

    def write(self):
        if self.n:
            status = self._set(self.slave.fmu.component, self._vr, self.n, self._buf, self.n)
            if status:
                self.slave.check("fmi3SetFloat64", status, self.slave.time)


class Fmi3Slave(BaseSlave):
    version = "3.0"

    def __init__(self, path, name, md, on_log=None):
        super().__init__(path, name, md, on_log)
        cs = md.coSimulation
        self.can_vary_step = bool(cs.canHandleVariableCommunicationStepSize)
        self.only_once_per_process = bool(cs.canBeInstantiatedOnlyOncePerProcess)
        self.needs_execution_tool = bool(cs.needsExecutionTool)
        self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=self.unzipdir,
                             modelIdentifier=cs.modelIdentifier, instanceName=name)
        self._instantiated = False

    def _call(self, what, fn, *args):
        try:
            return fn(*args)
        except Exception as e:
            status = getattr(e, "status", 3)
            self.check(what, status if status > 1 else 3, self.time)

    def instantiate(self):
        def log_message(env, status, category, message):
            self._logged(status, (category or b"").decode(errors="replace"), (message or b"").decode(errors="replace"))
        self._call("fmi3InstantiateCoSimulation", self.fmu.instantiate, False, True, False, False, log_message)
        self._instantiated = True

    def enter_initialization(self, start_time, stop_time=None):
        self.time = start_time
        self._call("fmi3EnterInitializationMode", self.fmu.enterInitializationMode, None, start_time, stop_time)

    def exit_initialization(self):
        self._call("fmi3ExitInitializationMode", self.fmu.exitInitializationMode)

    def set_values(self, values):
        f = self.fmu
        setters = {"Float64": f.setFloat64, "Float32": f.setFloat32, "Int32": f.setInt32, "Int64": f.setInt64,
                   "UInt32": f.setUInt32, "Int8": f.setInt8, "Int16": f.setInt16, "UInt8": f.setUInt8,
                   "UInt16": f.setUInt16, "UInt64": f.setUInt64, "Boolean": f.setBoolean,
                   "Enumeration": f.setInt64, "String": f.setString}
        for name, value in values.items():
            v = self.variables[name]
            conv = float if v.type.startswith("Float") else bool if v.type == "Boolean" else \
                (lambda s: str(s).encode()) if v.type == "String" else int
            self._call(f"fmi3Set{v.type}", setters[v.type], [v.valueReference], [conv(value)])

    def get_values(self, names):
        f = self.fmu
        getters = {"Float64": f.getFloat64, "Float32": f.getFloat32, "Int32": f.getInt32, "Int64": f.getInt64,
                   "Boolean": f.getBoolean, "Enumeration": f.getInt64}
        return {n: getters[self.variables[n].type]([self.variables[n].valueReference])[0] for n in names}

    def real_port(self, names):
        return RealPort(self, names)

    def do_step(self, t, H):
        self.time = t
        self._call("fmi3DoStep", self.fmu.doStep, t, H)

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
