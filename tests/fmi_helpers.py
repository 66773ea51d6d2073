"""A minimal FMI 2 loop for tests of single FMUs, independent of the project's master:
it captures what the FMU logs and reports the status of each call."""
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException  # noqa: F401  (fmpy defines it there)
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, defaultCallbacks


class SingleFMU:
    def __init__(self, path, unzipdir, name="fmu", parameters=None, initialize=True):
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.log = []
        cb = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(
            lambda env, inst, status, cat, msg: self.log.append((status, msg.decode())))
        cb.logger = self._logger
        cb.allocateMemory, cb.freeMemory = defaultCallbacks.allocateMemory, defaultCallbacks.freeMemory
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=unzipdir,
                               modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.slave.instantiate(callbacks=cb, loggingOn=True)
        self.t = 0.0
        if initialize:
            self.initialize(parameters)

    def initialize(self, parameters=None):
        self.slave.setupExperiment(startTime=0.0)
        self.slave.enterInitializationMode()
        if parameters:
            self.set(parameters)
        self.slave.exitInitializationMode()

    def set(self, values):
        self.slave.setReal([self.vr[k] for k in values], list(values.values()))

    def get(self, names):
        return self.slave.getReal([self.vr[n] for n in names])

    def step(self, H):
        self.slave.doStep(self.t, H)
        self.t += H

    def messages(self):
        return " | ".join(m for _, m in self.log)

    def close(self):
        self.slave.terminate()
        self.slave.freeInstance()


def vec(name, n=6):
    return [f"{name}[{i}]" for i in range(1, n + 1)]
