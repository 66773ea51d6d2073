"""FMU shell of the computed-torque baseline: inverse dynamics with a nominal model."""
from fmus.common.control import ComputedTorqueControl
from fmus.common.controller_slave import ControllerSlave
from fmus.common.slavebase import BODY_NAMES, INERTIA_UNITS
from fmus.common.spheroid import reference_vehicle
from fmus.common.vehicle import Vehicle

MODEL = ("m", "I", "r_g", "r_b", "W", "B", "added_mass", "D_lin", "D_quad")


class ComputedTorqueController(ControllerSlave):
    author = "tdc-cosim"
    initial_dependencies = {"tau": []}  # zero until the first sample
    description = ("Baseline: tau = M J^-1 (u - J' nu) + C(nu) nu + D(nu) nu + g(eta) with a "
                   "nominal model (the plant's parameters by default), no current")

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        ref = reference_vehicle()
        self.scalar("m", "parameter", "kg", "nominal mass", ref["m"])
        self.vector("I", "parameter", ["kg.m2"] * 3, [f"nominal inertia about the CG, {a}" for a in "xyz"], ref["I"])
        self.vector("r_g", "parameter", ["m"] * 3, [f"nominal CG, body {a}" for a in "xyz"], ref["r_g"])
        self.vector("r_b", "parameter", ["m"] * 3, [f"nominal CB, body {a}" for a in "xyz"], ref["r_b"])
        self.scalar("W", "parameter", "N", "nominal weight", ref["W"])
        self.scalar("B", "parameter", "N", "nominal buoyancy", ref["B"])
        self.vector("added_mass", "parameter", INERTIA_UNITS,
                    [f"nominal added mass, {n}" for n in BODY_NAMES], ref["added_mass"])
        self.vector("D_lin", "parameter", ["N.s/m"] * 3 + ["N.m.s/rad"] * 3,
                    [f"nominal linear damping, {n}" for n in BODY_NAMES], ref["D_lin"])
        self.vector("D_quad", "parameter", ["N.s2/m2"] * 3 + ["N.m.s2/rad2"] * 3,
                    [f"nominal quadratic damping, {n}" for n in BODY_NAMES], ref["D_quad"])

    def make_law(self):
        return ComputedTorqueControl(Vehicle(**{p: getattr(self, p) for p in MODEL}),
                                     self.Kp, self.Kd, self.tau_max)
