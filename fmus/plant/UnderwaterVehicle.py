"""FMU shell of the 6-DOF underwater vehicle (docs/plant.md). The maths is in
fmus/common/vehicle.py; this file only maps FMI variables onto it."""
from pythonfmu.default_experiment import DefaultExperiment

from fmus.common.slavebase import (BODY_NAMES, INERTIA_UNITS, POSE_ACC_UNITS, POSE_NAMES,
                                   POSE_RATE_UNITS, POSE_UNITS, WRENCH_UNITS, Slave)
from fmus.common.spheroid import reference_vehicle
from fmus.common.vehicle import Vehicle, VehicleSimulation

PARAMETERS = ("m", "I", "r_g", "r_b", "W", "B", "added_mass", "D_lin", "D_quad")


class UnderwaterVehicle(Slave):
    author = "tdc-cosim"
    description = ("6-DOF underwater vehicle, Fossen's model with added mass, Coriolis, "
                   "linear and quadratic damping, restoring forces and ocean current; RK4")
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=32.0, step_size=0.01)
    discrete_outputs = False
    initial_dependencies = {"eta": ["eta0"], "nu": ["nu0"], "eta_dot": ["eta0", "nu0"],
                            "nu_dot": list(PARAMETERS) + ["eta0", "nu0", "tau", "current"],
                            "eta_ddot": list(PARAMETERS) + ["eta0", "nu0", "tau", "current"]}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        ref = reference_vehicle()
        body = [f"body {n}" for n in BODY_NAMES]
        ned = POSE_NAMES
        self.vector("tau", "input", WRENCH_UNITS, [f"thrust, {n}" for n in body], [0.0] * 6)
        self.vector("current", "input", ["m/s"] * 3,
                    [f"ocean current velocity, NED {n}" for n in ("north", "east", "down")], [0.0] * 3)
        self.vector("eta", "output", POSE_UNITS, [f"position/attitude {n}" for n in ned], [0.0] * 6)
        self.vector("nu", "output", POSE_RATE_UNITS, [f"velocity, {n}" for n in body], [0.0] * 6)
        self.vector("eta_dot", "output", POSE_RATE_UNITS, [f"d/dt {n} = J nu" for n in ned], [0.0] * 6)
        self.vector("nu_dot", "output", POSE_ACC_UNITS, [f"acceleration, {n}" for n in body], [0.0] * 6)
        self.vector("eta_ddot", "output", POSE_ACC_UNITS,
                    [f"d2/dt2 {n} = J' nu + J nu'" for n in ned], [0.0] * 6)
        self.scalar("m", "parameter", "kg", "mass", ref["m"])
        self.vector("I", "parameter", ["kg.m2"] * 3,
                    [f"principal moment of inertia about the CG, {a}" for a in "xyz"], ref["I"])
        self.vector("r_g", "parameter", ["m"] * 3, [f"centre of gravity, body {a}" for a in "xyz"], ref["r_g"])
        self.vector("r_b", "parameter", ["m"] * 3, [f"centre of buoyancy, body {a}" for a in "xyz"], ref["r_b"])
        self.scalar("W", "parameter", "N", "weight", ref["W"])
        self.scalar("B", "parameter", "N", "buoyancy", ref["B"])
        self.vector("added_mass", "parameter", INERTIA_UNITS,
                    [f"added mass -{c}' (positive)" for c in ("X_u", "Y_v", "Z_w", "K_p", "M_q", "N_r")],
                    ref["added_mass"])
        self.vector("D_lin", "parameter", ["N.s/m"] * 3 + ["N.m.s/rad"] * 3,
                    [f"linear damping, {n}" for n in BODY_NAMES], ref["D_lin"])
        self.vector("D_quad", "parameter", ["N.s2/m2"] * 3 + ["N.m.s2/rad2"] * 3,
                    [f"quadratic damping, {n}" for n in BODY_NAMES], ref["D_quad"])
        self.vector("eta0", "parameter", POSE_UNITS, [f"initial {n}" for n in ned], [0.0] * 6)
        self.vector("nu0", "parameter", POSE_RATE_UNITS, [f"initial velocity, {n}" for n in body], [0.0] * 6)
        self.scalar("h", "parameter", "s", "RK4 step", 0.01)
        self.sim = None

    def setup(self):
        vehicle = Vehicle(**{p: getattr(self, p) for p in PARAMETERS})
        self.sim = VehicleSimulation(vehicle, self.eta0, self.nu0, self.h)
        self.sim.set_inputs(self.tau, self.current)
        self.sim.update_outputs()  # the initial outputs see the initial inputs
        self._publish()

    def inputs_set_before_first_step(self):
        self.sim.set_inputs(self.tau, self.current)
        self.sim.update_outputs()  # nu_dot, eta_ddot see the initial command
        self._publish()

    def step(self, t, H):
        self.sim.set_inputs(self.tau, self.current)
        self.sim.step(H)
        self._publish()

    def _publish(self):
        s = self.sim
        self.eta, self.nu, self.eta_dot = s.eta, s.nu, s.eta_dot
        self.nu_dot, self.eta_ddot = s.nu_dot, s.eta_ddot
