"""Model exchange behind the interface of a co-simulation slave: ``do_step(t, H)``
integrates the FMU from t to t + H with CVode (fmpy.sundials), its inputs held, handling
state events (event indicators), time events (nextEventTime) and step events
(completedIntegratorStep) as FMI 2.0 and 3.0 prescribe: event mode, the discrete states
updated until none need it, continuous-time mode, the solver restarted. Inputs set since
the last step are an event too. A version's slave gives ``_new_discrete_states()`` (the
6-tuple of fmpy's newDiscreteStates / updateDiscreteStates) and ``_derivatives()``.
"""
from __future__ import annotations

from typing import Any, Callable

from . import STOP, BaseSlave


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

    def init_solver(self, tolerance: float = 1e-6, max_step: float | None = None) -> None:
        self.tolerance, self.max_step = tolerance, max_step
        self.solver = None
        self.next_event = None

    def _new_discrete_states(self) -> tuple:
        """The version's newDiscreteStates / updateDiscreteStates: (needed, terminate, ...)."""
        raise NotImplementedError

    def _derivatives(self) -> Callable:
        """The version's function that gets the derivatives into an array."""
        raise NotImplementedError

    def exit_initialization(self) -> None:
        super().exit_initialization()
        if self._discrete_update(self.time) is STOP:  # the initial event iteration
            self.log.append((3, "the model asked to terminate in its initial event iteration"))
            self.check("the initial event iteration", 3, self.time)
        self._call("enterContinuousTimeMode", self.fmu.enterContinuousTimeMode)
        self.inputs_changed = False

    def _discrete_update(self, time: float | None) -> str | None:
        """The discrete states updated until none need it; STOP if the model asks to terminate."""
        needed = True
        while needed:
            needed, terminate, _, _, defined, next_time = self._new_discrete_states()
            if terminate:
                self.stop_time = time
                return STOP
        self.next_event = next_time if defined else None
        return None

    def _event(self, time: float) -> str | None:
        self._call("enterEventMode", self.fmu.enterEventMode)
        if self._discrete_update(time) is STOP:
            return STOP
        self._call("enterContinuousTimeMode", self.fmu.enterContinuousTimeMode)
        self.solver.reset(time)
        return None

    def _make_solver(self, t: float, H: float) -> None:
        from fmpy.sundials import CVodeSolver  # here: loads CVode's library, for model exchange only
        md, fmu = self.md, self.fmu
        self.solver = CVodeSolver(nx=md.numberOfContinuousStates, nz=md.numberOfEventIndicators,
                                  get_x=fmu.getContinuousStates, set_x=fmu.setContinuousStates,
                                  get_dx=self._derivatives(), get_z=fmu.getEventIndicators,
                                  get_nominals=fmu.getNominalsOfContinuousStates, set_time=fmu.setTime,
                                  input=_HeldInputs(), startTime=t, maxStep=self.max_step or H,
                                  relativeTolerance=self.tolerance)

    def do_step(self, t: float, H: float) -> str | None:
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
            self._call("setTime", self.fmu.setTime, time)
            step_event = terminate = False
            if needs_completed:
                step_event, terminate = self._call("completedIntegratorStep", self.fmu.completedIntegratorStep)
            if terminate:
                self.stop_time = time
                return STOP
            time_event = self.next_event is not None and abs(time - self.next_event) <= eps
            if (state_event or time_event or step_event) and self._event(time) is STOP:
                return STOP
        return None
