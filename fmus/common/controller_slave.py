"""The FMI shell the three controllers share: the standard controller ports of
docs/interfaces.md, the sample-period check and the zero-order hold of tau."""
from pythonfmu.default_experiment import DefaultExperiment

from .slavebase import (
    BODY_NAMES,
    INERTIA_UNITS,
    POSE_ACC_UNITS,
    POSE_NAMES,
    POSE_RATE_UNITS,
    POSE_UNITS,
    WRENCH_UNITS,
    Slave,
    SlaveError,
    check_finite,
)
from .spheroid import reference_vehicle, rigid_body_diagonal

MEASURED = ("eta", "eta_dot", "eta_ddot")
REFERENCE = ("eta_ref", "eta_ref_dot", "eta_ref_ddot")
STEP_TOLERANCE = 1e-9  # relative: H may differ from sample_period by rounding only


class ControllerSlave(Slave):
    """Subclasses declare their own parameters and build ``self.law`` (an object with
    ``update(eta, eta_dot, eta_ddot, eta_ref, eta_ref_dot, eta_ref_ddot) -> tau``)
    in ``make_law()``."""

    default_experiment = DefaultExperiment(start_time=0.0, stop_time=32.0, step_size=0.01)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        units = (POSE_UNITS, POSE_RATE_UNITS, POSE_ACC_UNITS)
        for name, unit, what in zip(MEASURED, units, ("", "d/dt ", "d2/dt2 ")):
            self.vector(name, "input", unit, [f"measured {what}{n}" for n in POSE_NAMES], [0.0] * 6)
        for name, unit, what in zip(REFERENCE, units, ("", "d/dt ", "d2/dt2 ")):
            self.vector(name, "input", unit, [f"reference {what}{n}" for n in POSE_NAMES], [0.0] * 6)
        self.vector("tau", "output", WRENCH_UNITS, [f"command, body {n}" for n in BODY_NAMES], [0.0] * 6)
        self.scalar("sample_period", "parameter", "s", "sample period lambda; doStep must use it", 0.01)
        self.vector("Kp", "parameter", ["1/s2"] * 6, [f"proportional gain, {n}" for n in POSE_NAMES], [2.25] * 6)
        self.vector("Kd", "parameter", ["1/s"] * 6, [f"derivative gain, {n}" for n in POSE_NAMES], [3.0] * 6)
        self.vector("tau_max", "parameter", WRENCH_UNITS,
                    [f"saturation |tau|, body {n} (0: none)" for n in BODY_NAMES], [0.0] * 6)
        self.law = None

    def declare_inertia_estimate(self):
        """M_bar[1..6], the diagonal inertia estimate; defaults to the reference vehicle's M_RB."""
        self.vector("M_bar", "parameter", INERTIA_UNITS, [f"inertia estimate, diagonal, {n}" for n in BODY_NAMES],
                    rigid_body_diagonal(reference_vehicle()))

    def checked_inertia_estimate(self):
        check_finite("M_bar", self.M_bar)
        if any(v <= 0.0 for v in self.M_bar):
            raise SlaveError(f"M_bar = {self.M_bar} must be positive")
        return self.M_bar

    def setup(self):
        lam = self.sample_period
        if not lam > 0.0:
            raise SlaveError(f"sample_period = {lam} s must be positive")
        for name in ("Kp", "Kd", "tau_max"):
            check_finite(name, getattr(self, name))
            if any(v < 0.0 for v in getattr(self, name)):
                raise SlaveError(f"{name} = {getattr(self, name)} must not be negative")
        self.law = self.make_law()
        self.tau = list(self.initial_output())

    def initial_output(self):
        return [0.0] * 6

    def step(self, t, H):
        lam = self.sample_period
        if abs(H - lam) > STEP_TOLERANCE * lam:
            raise SlaveError(f"doStep with step size H = {H!r} s, but sample_period = {lam!r} s: "
                             f"a sampled controller must be stepped at its sample period")
        signals = [getattr(self, n) for n in MEASURED + REFERENCE]
        for name, values in zip(MEASURED + REFERENCE, signals):
            check_finite(name, values)
        self.tau = self.law.update(*signals)
