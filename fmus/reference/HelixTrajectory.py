"""FMU shell of the paper's helical reference trajectory (fmus/common/trajectory.py)."""
import math

from pythonfmu.default_experiment import DefaultExperiment

from fmus.common.slavebase import (
    POSE_ACC_UNITS,
    POSE_NAMES,
    POSE_RATE_UNITS,
    POSE_UNITS,
    Slave,
    SlaveError,
    check_finite,
)
from fmus.common.trajectory import helix


class HelixTrajectory(Slave):
    author = "tdc-cosim"
    description = ("The paper's helix, eta_ref = [r cos(as), r sin(as), b s, 0, 0, psi_offset + as] "
                   "+ center, s(t) accelerating 5 s, 2 m/s to 27 s, at rest from 32 s")
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=32.0, step_size=0.01)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.vector("eta_ref", "output", POSE_UNITS, [f"reference {n}" for n in POSE_NAMES], [0.0] * 6)
        self.vector("eta_ref_dot", "output", POSE_RATE_UNITS, [f"reference d/dt {n}" for n in POSE_NAMES], [0.0] * 6)
        self.vector("eta_ref_ddot", "output", POSE_ACC_UNITS, [f"reference d2/dt2 {n}" for n in POSE_NAMES], [0.0] * 6)
        self.scalar("r", "parameter", "m", "helix radius", 10.0)
        self.scalar("b", "parameter", "", "climb per unit arc length (|b| < 1)", 0.3)
        self.vector("center", "parameter", ["m"] * 3, [f"helix axis offset, NED {a}" for a in "xyz"], [0.0] * 3)
        self.scalar("psi_offset", "parameter", "rad", "heading at s = 0", math.pi / 2)
        self.scalar("speed_scale", "parameter", "1", "k: arc length k s(t), k times the paper's speed (k > 0)", 1.0)
        self.start_time = 0.0
        self._sample(0.0)

    def setup_experiment(self, start_time, stop_time, tolerance):
        self.start_time = start_time

    def setup(self):
        check_finite("center", self.center)
        if not self.r > 0.0:
            raise SlaveError(f"r = {self.r} m must be positive")
        if not abs(self.b) < 1.0:
            raise SlaveError(f"b = {self.b} must satisfy |b| < 1 (a = sqrt(1 - b^2) / r)")
        if not self.speed_scale > 0.0:
            raise SlaveError(f"speed_scale = {self.speed_scale} must be positive")
        self._sample(self.start_time)

    def step(self, t, H):
        self._sample(t)  # outputs for t_k, held over [t_k, t_k + H)

    def _sample(self, t):
        self.eta_ref, self.eta_ref_dot, self.eta_ref_ddot = helix(
            t, self.r, self.b, self.center, self.psi_offset, self.speed_scale)
