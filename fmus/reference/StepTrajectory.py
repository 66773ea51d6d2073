"""FMU shell of a step reference: eta_ref = initial + amplitude for t >= t_step (validation suite)."""
from pythonfmu.default_experiment import DefaultExperiment

from fmus.common.slavebase import POSE_ACC_UNITS, POSE_NAMES, POSE_RATE_UNITS, POSE_UNITS, Slave, check_finite


class StepTrajectory(Slave):
    author = "tdc-cosim"
    description = "Step reference: eta_ref = initial before t_step, initial + amplitude from t_step on; rates zero"
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=15.0, step_size=0.01)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.vector("eta_ref", "output", POSE_UNITS, [f"reference {n}" for n in POSE_NAMES], [0.0] * 6)
        self.vector("eta_ref_dot", "output", POSE_RATE_UNITS, [f"reference d/dt {n}" for n in POSE_NAMES], [0.0] * 6)
        self.vector("eta_ref_ddot", "output", POSE_ACC_UNITS, [f"reference d2/dt2 {n}" for n in POSE_NAMES], [0.0] * 6)
        self.vector("initial", "parameter", POSE_UNITS, [f"reference before the step, {n}" for n in POSE_NAMES],
                    [0.0] * 6)
        self.vector("amplitude", "parameter", POSE_UNITS, [f"step size, {n}" for n in POSE_NAMES], [0.0] * 6)
        self.scalar("t_step", "parameter", "s", "time of the step", 1.0)
        self.start_time = 0.0

    def setup_experiment(self, start_time, stop_time, tolerance):
        self.start_time = start_time

    def setup(self):
        check_finite("initial", self.initial)
        check_finite("amplitude", self.amplitude)
        self._sample(self.start_time)

    def step(self, t, H):
        self._sample(t)

    def _sample(self, t):
        on = t >= self.t_step - 1e-12
        self.eta_ref = [a + (b if on else 0.0) for a, b in zip(self.initial, self.amplitude)]
