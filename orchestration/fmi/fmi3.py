"""FMI 3.0 co-simulation slave over fmpy's FMU3Slave (scalar Float64 fast path)."""
from fmpy.fmi3 import FMU3Slave, fmi3Float64, fmi3ValueReference

from . import STOP, BaseSlave, RealPort


class Fmi3Slave(BaseSlave):
    version = "3.0"

    def __init__(self, path, name, md, on_log=None):
        super().__init__(path, name, md, on_log)
        self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=self.unzipdir,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)

    def instantiate(self):
        log = lambda env, status, category, message: self._logged(status, category, message)
        self._call("fmi3InstantiateCoSimulation", self.fmu.instantiate, False, True, False, False, log)
        self.state = "instantiated"

    def enter_initialization(self, start_time, stop_time=None):
        self.time = start_time
        self._call("fmi3EnterInitializationMode", self.fmu.enterInitializationMode, None, start_time, stop_time)
        self.state = "initialization"

    def exit_initialization(self):
        self._call("fmi3ExitInitializationMode", self.fmu.exitInitializationMode)
        self.state = "initialized"

    def set_values(self, values):
        for name, value in values.items():
            v = self.variables[name]
            typ = "Int64" if v.type == "Enumeration" else v.type
            conv = float if typ.startswith("Float") else bool if typ == "Boolean" else \
                (lambda s: str(s).encode()) if typ == "String" else int
            self._call(f"fmi3Set{typ}", getattr(self.fmu, f"set{typ}"), [v.valueReference], [conv(value)])

    def real_port(self, names):
        return RealPort(self, names, fmi3ValueReference, fmi3Float64, "fmi3GetFloat64", "fmi3SetFloat64", sized=True)

    def do_step(self, t, H):
        self.time = t
        event, terminate, early, last = self._call("fmi3DoStep", self.fmu.doStep, t, H)
        if terminate:
            self.stop_time = last if early else t + H
            return STOP
        if early:  # instantiated with earlyReturnAllowed = false: a step that ended early is a failure
            self.log.append((3, f"fmi3DoStep returned early at t = {last:g} s, which the master did not allow"))
            self.check("fmi3DoStep", 3, t)
