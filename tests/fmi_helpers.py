"""A minimal FMI 2 loop for tests of single FMUs, independent of the project's master:
it captures what the FMU logs and reports the status of each call."""
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException  # noqa: F401  (fmpy defines it there)
from fmpy.fmi2 import FMU2Slave, defaultCallbacks, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE


class SingleFMU:
    def __init__(self, path, unzipdir, name="fmu", parameters=None, initialize=True):
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.type = {v.name: v.type for v in self.md.modelVariables}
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
        """Real values, and Integer ones by their declared type."""
        ints = {k: v for k, v in values.items() if self.type[k] == "Integer"}
        reals = {k: v for k, v in values.items() if k not in ints}
        if ints:
            self.slave.setInteger([self.vr[k] for k in ints], list(ints.values()))
        if reals:
            self.slave.setReal([self.vr[k] for k in reals], list(reals.values()))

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


def connect(src, src_names, dst, dst_names):
    dst.set(dict(zip(dst_names, src.get(src_names))))


MEAS = ("eta", "eta_dot", "eta_ddot")
REF = ("eta_ref", "eta_ref_dot", "eta_ref_ddot")


def closed_loop(fmus, unzipped, lam, T=32.0, controller="TDCController", plant_params=None,
                controller_params=None, current=(0.0, 0.0, 0.0)):
    """Reference -> controller -> plant in Gauss-Seidel order at the sample period, written
    here with the FMI calls alone (independent of the project's master). Returns the time
    series of eta, eta_ref and tau as lists of rows."""
    from fmus.common.trajectory import helix
    eta0, _, _ = helix(0.0)
    p = {f"eta0[{i}]": v for i, v in enumerate(eta0, 1)}
    p.update(plant_params or {})
    plant = SingleFMU(fmus["UnderwaterVehicle"], unzipped(fmus["UnderwaterVehicle"]), "plant", p)
    ref = SingleFMU(fmus["HelixTrajectory"], unzipped(fmus["HelixTrajectory"]), "reference")
    ctrl = SingleFMU(fmus[controller], unzipped(fmus[controller]), "controller",
                     {"sample_period": lam, **(controller_params or {})})
    plant.set(dict(zip(vec("current", 3), current)))
    rows = []
    for k in range(int(round(T / lam))):
        t = k * lam
        ref.t = plant.t = ctrl.t = t
        ref.step(lam)
        for a, b in zip(REF, REF):
            connect(ref, vec(a), ctrl, vec(b))
        for a in MEAS:
            connect(plant, vec(a), ctrl, vec(a))
        ctrl.step(lam)
        tau = ctrl.get(vec("tau"))
        plant.set(dict(zip(vec("tau"), tau)))
        rows.append((t, plant.get(vec("eta")), ref.get(vec("eta_ref")), tau))
        plant.step(lam)
    for f in (plant, ref, ctrl):
        f.close()
    return rows


def tracking_errors(rows):
    """(max position error norm in m, max attitude error in rad, heading wrapped)."""
    import math
    pos = att = 0.0
    for _, eta, ref, _ in rows:
        pos = max(pos, math.dist(eta[:3], ref[:3]))
        e = [r - x for r, x in zip(ref[3:], eta[3:])]
        e[2] = math.remainder(e[2], 2 * math.pi)
        att = max(att, max(abs(v) for v in e))
    return pos, att
