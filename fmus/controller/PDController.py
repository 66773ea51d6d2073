"""FMU shell of the PD(+I) baseline: the time-delay controller without its estimate."""
from fmus.common.control import PDControl
from fmus.common.controller_slave import ControllerSlave
from fmus.common.slavebase import POSE_NAMES, check_finite


class PDController(ControllerSlave):
    author = "tdc-cosim"
    initial_dependencies = {"tau": []}  # zero until the first sample
    description = "Baseline: tau_k = M_bar J^-1 (u_k + Ki sum(e) lambda), no estimate of the dynamics"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.declare_inertia_estimate()
        self.vector("Ki", "parameter", ["1/s3"] * 6, [f"integral gain, {n}" for n in POSE_NAMES], [0.0] * 6)

    def make_law(self):
        check_finite("Ki", self.Ki)
        return PDControl(self.checked_inertia_estimate(), self.Kp, self.Kd, self.Ki, self.sample_period, self.tau_max)
