"""FMU shell of the 6-DOF underwater vehicle (docs/plant.md). The maths is in
fmus/common/vehicle.py; this file only maps FMI variables onto it."""
from pythonfmu.default_experiment import DefaultExperiment

from fmus.common import vehicle_parameters
from fmus.common.slavebase import (
    BODY_NAMES,
    POSE_ACC_UNITS,
    POSE_NAMES,
    POSE_RATE_UNITS,
    POSE_UNITS,
    WRENCH_UNITS,
    Slave,
)
from fmus.common.vehicle import VehicleSimulation
from fmus.common.vehicle_parameters import ALL

# The parameters' start values: None, the reference vehicle; fmus/build.py writes a vehicle
# file's values here for UnderwaterVehicle_<vehicle> (docs/plant.md).
VEHICLE = None


class UnderwaterVehicle(Slave):
    author = "tdc-cosim"
    description = ("6-DOF underwater vehicle, Fossen's model with added mass, Coriolis, "
                   "linear and quadratic damping, restoring forces and ocean current; RK4")
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=32.0, step_size=0.01)
    discrete_outputs = False
    initial_dependencies = {"eta": ["eta0"], "nu": ["nu0"], "eta_dot": ["eta0", "nu0"],
                            "nu_dot": list(ALL) + ["eta0", "nu0", "tau", "current"],
                            "eta_ddot": list(ALL) + ["eta0", "nu0", "tau", "current"]}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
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
        vehicle_parameters.declare(self, vehicle=VEHICLE)
        self.vector("eta0", "parameter", POSE_UNITS, [f"initial {n}" for n in ned], [0.0] * 6)
        self.vector("nu0", "parameter", POSE_RATE_UNITS, [f"initial velocity, {n}" for n in body], [0.0] * 6)
        self.scalar("h", "parameter", "s", "RK4 step", 0.01)
        self.sim = None

    def setup(self):
        self.sim = VehicleSimulation(vehicle_parameters.vehicle(self), self.eta0, self.nu0, self.h)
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
