"""FMU shell of the navigation sensors: truth plus Gaussian noise (the paper's Table 1)."""
from pythonfmu.default_experiment import DefaultExperiment

from fmus.common.noise import GaussianNoise
from fmus.common.slavebase import (
    POSE_ACC_UNITS,
    POSE_NAMES,
    POSE_RATE_UNITS,
    POSE_UNITS,
    Slave,
    SlaveError,
    check_finite,
)

SIGNALS = ("eta", "eta_dot", "eta_ddot")


class NavigationSensors(Slave):
    author = "tdc-cosim"
    description = ("Measured eta, eta_dot, eta_ddot = truth + zero-mean Gaussian noise, one draw "
                   "per sample; sigma 0 is a pass-through")
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=32.0, step_size=0.01)
    initial_dependencies = {"eta": ["eta_true"], "eta_dot": ["eta_dot_true"], "eta_ddot": ["eta_ddot_true"]}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        units = (POSE_UNITS, POSE_RATE_UNITS, POSE_ACC_UNITS)
        for name, unit, what in zip(SIGNALS, units, ("", "d/dt ", "d2/dt2 ")):
            self.vector(f"{name}_true", "input", unit, [f"true {what}{n}" for n in POSE_NAMES], [0.0] * 6)
        for name, unit, what in zip(SIGNALS, units, ("", "d/dt ", "d2/dt2 ")):
            self.vector(name, "output", unit, [f"measured {what}{n}" for n in POSE_NAMES], [0.0] * 6)
        for name, unit in zip(SIGNALS, units):
            self.vector(f"sigma_{name}", "parameter", unit,
                        [f"noise standard deviation, {name} {n}" for n in POSE_NAMES], [0.0] * 6)
        self.scalar("seed", "parameter", "", "seed of the noise generator", 0, integer=True)
        self.noise = None

    def setup(self):
        sigmas = []
        for name in SIGNALS:
            values = getattr(self, f"sigma_{name}")
            check_finite(f"sigma_{name}", values)
            for i, v in enumerate(values, 1):
                if v < 0.0:
                    raise SlaveError(f"sigma_{name}[{i}] = {v} must not be negative")
            sigmas += values
        self.noise = GaussianNoise(sigmas, self.seed)
        self._pass_through()  # before the first sample: the truth, no noise drawn

    def inputs_set_before_first_step(self):
        self._pass_through()

    def step(self, t, H):
        truth = []
        for name in SIGNALS:
            check_finite(f"{name}_true", getattr(self, f"{name}_true"))
            truth += getattr(self, f"{name}_true")
        measured = self.noise.sample(truth)
        self.eta, self.eta_dot, self.eta_ddot = measured[0:6], measured[6:12], measured[12:18]

    def _pass_through(self):
        self.eta, self.eta_dot, self.eta_ddot = (list(getattr(self, f"{n}_true")) for n in SIGNALS)
