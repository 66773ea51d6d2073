"""Model exchange behind the interface of a co-simulation slave: ``do_step(t, H)``
integrates the FMU from t to t + H with CVode (fmpy.sundials), its inputs held, handling
state events (event indicators), time events (nextEventTime) and step events
(completedIntegratorStep) as FMI 2.0 and 3.0 prescribe: event mode, the discrete states
updated until none need it, continuous-time mode, the solver restarted. Inputs set since
the last step are an event too, entered before they are set: a discrete input may be set in
Event Mode only (FMI 2.0.4 section 3.2.3, FMI 3.0 section 3.2.1). A version's slave gives
``_new_discrete_states()`` (the 6-tuple of fmpy's newDiscreteStates / updateDiscreteStates)
and ``_derivatives()``; FMI 1.0 (fmi1.py), which has no event mode, gives the other hooks too.
"""
from __future__ import annotations

from typing import Any, Callable

from . import STOP, BaseSlave

# events in one macro step beyond which the model is taken to chatter (a Zeno point: a
# bouncing ball's impacts accumulate at a finite time, and the integration would never end)
MAX_EVENTS_PER_STEP = 10_000


class _HeldInputs:
    """The solver's view of the inputs: held over the macro step (zero-order hold), so it
    has nothing to apply between communication points."""

    def apply(self, time: float, **_: Any) -> None:
        pass


class ModelExchange(BaseSlave):
    """``tolerance``: CVode's relative tolerance (absolute: it times the states' nominal
    values); ``max_step``: its largest step (default the macro step)."""

    solver: Any
    next_event: float | None

    def init_solver(self, tolerance: float, max_step: float | None) -> None:
        self.tolerance, self.max_step = tolerance, max_step

    def _fresh(self) -> None:
        super()._fresh()  # and the integration's, for the next instance of a reused slave (Reuse)
        self.solver = None
        self.continuous_time = False  # in Continuous-Time Mode (else initializing, or in Event Mode)

    def before_inputs(self) -> None:
        self._to_event_mode()
        self.inputs_changed = True

    def _to_event_mode(self) -> None:
        if self.continuous_time:  # else there already, or initializing
            self._enter_event_mode()
            self.continuous_time = False

    def _new_discrete_states(self) -> tuple:
        """The version's newDiscreteStates / updateDiscreteStates: (needed, terminate, ...)."""
        raise NotImplementedError

    def _derivatives(self) -> Callable:
        """The version's function that gets the derivatives into an array."""
        raise NotImplementedError

    def _nominals(self) -> Callable:
        return self.fmu.getNominalsOfContinuousStates

    def _enter_event_mode(self) -> None:
        self._call("enterEventMode", self.fmu.enterEventMode)

    def _enter_continuous_mode(self) -> None:
        self._call("enterContinuousTimeMode", self.fmu.enterContinuousTimeMode)

    def _completed_step(self) -> tuple[bool, bool]:
        """After each of the solver's steps: (a step event, the model asks to terminate)."""
        if not self.md.modelExchange.needsCompletedIntegratorStep:
            return False, False
        return self._call("completedIntegratorStep", self.fmu.completedIntegratorStep)

    def exit_initialization(self) -> None:
        super().exit_initialization()
        self._after_initialization()

    def _after_initialization(self) -> None:
        if self._discrete_update() is STOP:  # the initial event iteration
            self.note("the model asked to terminate in its initial event iteration")
            self.check("the initial event iteration", 3, self.time)
        self._enter_continuous_mode()
        self.continuous_time = True
        self.inputs_changed = False

    def _discrete_update(self) -> str | None:
        """The discrete states updated until none need it; STOP if the model asks to terminate."""
        needed = True
        while needed:
            needed, terminate, _, _, defined, next_time = self._new_discrete_states()
            if terminate:
                return STOP
        self.next_event = next_time if defined else None
        return None

    def _event(self, time: float) -> str | None:
        self._to_event_mode()
        if self._discrete_update() is STOP:
            self.stop_time = time
            return STOP
        self._enter_continuous_mode()
        self.continuous_time = True
        if self.solver is not None:
            self.solver.reset(time)
        return None

    def _make_solver(self, t: float, H: float) -> None:
        from fmpy.sundials import CVodeSolver  # here: loads CVode's library, for model exchange only
        md, fmu = self.md, self.fmu
        self.solver = CVodeSolver(nx=md.numberOfContinuousStates, nz=md.numberOfEventIndicators,
                                  get_x=fmu.getContinuousStates, set_x=fmu.setContinuousStates,
                                  get_dx=self._derivatives(), get_z=fmu.getEventIndicators,
                                  get_nominals=self._nominals(), set_time=fmu.setTime,
                                  input=_HeldInputs(), startTime=t, maxStep=self.max_step or H,
                                  relativeTolerance=self.tolerance)

    def do_step(self, t: float, H: float) -> str | None:
        self.time = t
        end = t + H
        if self.inputs_changed and self._event(t) is STOP:
            return STOP
        self.inputs_changed = False
        if self.solver is None:
            self._make_solver(t, H)
        # times within eps of each other are one: an announced time that close to the step's
        # end is met at the end, so the step never ends with a sliver of integration
        time, eps = t, 1e-12 * max(1.0, abs(end))
        events = 0
        while time < end - eps:
            announced = self.next_event
            target = announced if announced is not None and announced < end - eps else end
            try:
                state_event, _, time = self.solver.step(time, target)
            except RuntimeError as e:
                self.note(str(e))
                self.check("CVode", 3, time)
            self._call("setTime", self.fmu.setTime, time)
            step_event, terminate = self._completed_step()
            if terminate:
                self.stop_time = time
                return STOP
            # the announced time reached, or passed (a step to the end met it within eps)
            time_event = announced is not None and time >= announced - eps
            if state_event or time_event or step_event:
                events += 1
                if events > MAX_EVENTS_PER_STEP:
                    self.note(f"more than {MAX_EVENTS_PER_STEP} events in the macro step from t = {t:g} s (the last "
                              f"at t = {time:.15g} s): the model chatters, as at a Zeno point")
                    self.check("the event iteration", 3, time)
                if self._event(time) is STOP:
                    return STOP
        return None
