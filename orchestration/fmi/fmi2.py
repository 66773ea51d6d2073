"""FMI 2.0 co-simulation slave over fmpy's FMU2Slave, every type through typed ports."""
from ctypes import byref

from fmpy.fmi2 import (FMU2Slave, defaultCallbacks, fmi2Boolean, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE,
                       fmi2Integer, fmi2LastSuccessfulTime, fmi2Real, fmi2String, fmi2Terminated, fmi2ValueReference)

from . import STOP, BaseSlave, Kind


class Fmi2Slave(BaseSlave):
    version = "2.0"
    vr_type = fmi2ValueReference
    KINDS = {"Real": Kind("Real", fmi2Real, "fmi2GetReal", "fmi2SetReal"),
             "Integer": Kind("Integer", fmi2Integer, "fmi2GetInteger", "fmi2SetInteger"),
             "Boolean": Kind("Boolean", fmi2Boolean, "fmi2GetBoolean", "fmi2SetBoolean"),
             "String": Kind("String", fmi2String, "fmi2GetString", "fmi2SetString", text=True)}
    SAME_FUNCTIONS = {"Enumeration": "Integer"}

    def __init__(self, path, name, md, on_log=None):
        super().__init__(path, name, md, on_log)
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=self.unzipdir,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self._callbacks = self._make_callbacks()
        self._do_step = None

    def _make_callbacks(self):
        callbacks = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(lambda env, inst, status, cat, msg: self._logged(status, cat, msg))
        callbacks.logger = self._logger
        callbacks.allocateMemory = defaultCallbacks.allocateMemory
        callbacks.freeMemory = defaultCallbacks.freeMemory
        return callbacks

    def instantiate(self):
        self._call("fmi2Instantiate", self.fmu.instantiate, False, self._callbacks, True)
        self.state = "instantiated"
        self._do_step = self.fmu.dll.fmi2DoStep  # without fmpy's wrapper: the step loop's hot path

    def enter_initialization(self, start_time, stop_time=None):
        self.time = start_time
        self._call("fmi2SetupExperiment", self.fmu.setupExperiment, None, start_time, stop_time)
        self._call("fmi2EnterInitializationMode", self.fmu.enterInitializationMode)
        self.state = "initialization"

    def exit_initialization(self):
        self._call("fmi2ExitInitializationMode", self.fmu.exitInitializationMode)
        self.state = "initialized"

    def set_values(self, values):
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

    def do_step(self, t, H):
        self.time = t
        logged = self.errors_logged
        status = self._do_step(self.fmu.component, t, H, 1)
        if status:
            if status == 2 and self.errors_logged == logged and self._asks_to_stop():
                return STOP
            self.check("fmi2DoStep", status, t)

    def _asks_to_stop(self):
        """After a discard: fmi2Terminated says a requested stop from a failure. (A discard
        with an error logged in the same step is a failure whatever fmi2Terminated says:
        pythonfmu FMUs report fmi2Terminated after every discard.)"""
        flag, when = fmi2Boolean(), fmi2Real()
        if self.fmu.dll.fmi2GetBooleanStatus(self.fmu.component, fmi2Terminated, byref(flag)) or not flag.value:
            return False
        status = self.fmu.dll.fmi2GetRealStatus(self.fmu.component, fmi2LastSuccessfulTime, byref(when))
        self.stop_time = when.value if status == 0 else None
        return True


class _HeldInputs:
    """The solver's view of the inputs: held over the macro step (zero-order hold), so it
    has nothing to apply between communication points."""

    def apply(self, time, **_):
        pass


class Fmi2ModelExchangeSlave(Fmi2Slave):
    """An FMI 2.0 model-exchange FMU behind the same interface as a co-simulation slave:
    do_step(t, H) integrates it from t to t + H with CVode (fmpy.sundials), inputs held,
    handling state events (event indicators), time events (nextEventTime) and step events
    (completedIntegratorStep) as FMI 2.0 prescribes: event mode, newDiscreteStates until
    no new discrete states are needed, continuous-time mode, the solver restarted. Inputs
    set since the last step are an event too. ``tolerance`` is CVode's relative tolerance
    (absolute: it times the states' nominal values); ``max_step`` its largest step."""

    def __init__(self, path, name, md, on_log=None, tolerance=1e-6, max_step=None):
        BaseSlave.__init__(self, path, name, md, on_log)
        from fmpy.fmi2 import FMU2Model
        self.fmu = FMU2Model(guid=md.guid, unzipDirectory=self.unzipdir,
                             modelIdentifier=md.modelExchange.modelIdentifier, instanceName=name)
        self._callbacks = self._make_callbacks()
        self.tolerance, self.max_step = tolerance, max_step
        self.solver = None
        self.next_event = None

    def instantiate(self):
        self._call("fmi2Instantiate", self.fmu.instantiate, False, self._callbacks, True)
        self.state = "instantiated"

    def exit_initialization(self):
        super().exit_initialization()
        if self._discrete_update(self.time) is STOP:  # the initial event iteration
            self.log.append((3, "the model asked to terminate in its initial event iteration"))
            self.check("fmi2NewDiscreteStates", 3, self.time)
        self._call("fmi2EnterContinuousTimeMode", self.fmu.enterContinuousTimeMode)
        self.inputs_changed = False

    def _discrete_update(self, time):
        """newDiscreteStates until none are needed; STOP if the model asks to terminate."""
        needed = True
        while needed:
            needed, terminate, _, _, defined, next_time = self._call("fmi2NewDiscreteStates", self.fmu.newDiscreteStates)
            if terminate:
                self.stop_time = time
                return STOP
        self.next_event = next_time if defined else None
        return None

    def _event(self, time):
        self._call("fmi2EnterEventMode", self.fmu.enterEventMode)
        if self._discrete_update(time) is STOP:
            return STOP
        self._call("fmi2EnterContinuousTimeMode", self.fmu.enterContinuousTimeMode)
        self.solver.reset(time)
        return None

    def _make_solver(self, t, H):
        from fmpy.sundials import CVodeSolver
        md, fmu = self.md, self.fmu
        self.solver = CVodeSolver(nx=md.numberOfContinuousStates, nz=md.numberOfEventIndicators,
                                  get_x=fmu.getContinuousStates, set_x=fmu.setContinuousStates,
                                  get_dx=fmu.getDerivatives, get_z=fmu.getEventIndicators,
                                  get_nominals=fmu.getNominalsOfContinuousStates, set_time=fmu.setTime,
                                  input=_HeldInputs(), startTime=t, maxStep=self.max_step or H,
                                  relativeTolerance=self.tolerance)

    def do_step(self, t, H):
        self.time = t
        end = t + H
        if self.solver is None:
            self._make_solver(t, H)
        elif self.inputs_changed and self._event(t) is STOP:
            return STOP
        self.inputs_changed = False
        needs_completed = self.md.modelExchange.needsCompletedIntegratorStep
        time, eps = t, 1e-12 * max(1.0, abs(end))
        while time < end - eps:
            target = end if self.next_event is None or self.next_event >= end - eps else self.next_event
            try:
                state_event, _, time = self.solver.step(time, target)
            except RuntimeError as e:
                self.log.append((3, str(e)))
                self.check("CVode", 3, time)
            self._call("fmi2SetTime", self.fmu.setTime, time)
            step_event = terminate = False
            if needs_completed:
                step_event, terminate = self._call("fmi2CompletedIntegratorStep", self.fmu.completedIntegratorStep)
            if terminate:
                self.stop_time = time
                return STOP
            time_event = self.next_event is not None and abs(time - self.next_event) <= eps
            if (state_event or time_event or step_event) and self._event(time) is STOP:
                return STOP
        return None
