"""FMU shell of the PD(+I) baseline: the time-delay controller without its estimate."""
from fmus.common.control import PDControl
from fmus.common.controller_slave import ControllerSlave
from fmus.common.slavebase import INERTIA_UNITS, POSE_NAMES, BODY_NAMES, SlaveError, check_finite
from fmus.common.spheroid import reference_vehicle, rigid_body_diagonal


class PDController(ControllerSlave):
    author = "tdc-cosim"
    initial_dependencies = {"tau": []}  # zero until the first sample
    description = "Baseline: tau_k = M_bar J^-1 (u_k + Ki sum(e) lambda), no estimate of the dynamics"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.vector("M_bar", "parameter", INERTIA_UNITS,
                    [f"inertia estimate, diagonal, {n}" for n in BODY_NAMES],
                    rigid_body_diagonal(reference_vehicle()))
        self.vector("Ki", "parameter", ["1/s3"] * 6, [f"integral gain, {n}" for n in POSE_NAMES], [0.0] * 6)

    def make_law(self):
        check_finite("M_bar", self.M_bar)
        check_finite("Ki", self.Ki)
        if any(v <= 0.0 for v in self.M_bar):
            raise SlaveError(f"M_bar = {self.M_bar} must be positive")
        return PDControl(self.M_bar, self.Kp, self.Kd, self.Ki, self.sample_period, self.tau_max)
