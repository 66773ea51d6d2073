"""FMU shell of a vehicle's thrusters (docs/plant.md, "Thrusters"): between the
controller and the plant, tau_c in, the tau the thrusters apply out. The maths is in
fmus/common/thrusters.py. Built per vehicle file with thrusters, as Thrusters_<vehicle>
(fmus/build.py writes the layout below); a scenario without it has ideal actuation.

In co-simulation ``u`` is each thruster's mean thrust over the step just taken, which the
plant holds over the next; ``thrust`` is the lag state at the step's end and
``thrust_rate`` its derivative there. The native twin (fmus/native/Thrusters.c) also
offers model exchange, where ``thrust`` is the continuous state, ``u`` is it (the mean
over a vanishing step) and ``thrust_rate`` its derivative."""
import math

from pythonfmu.default_experiment import DefaultExperiment

from fmus.common import thrusters as thr
from fmus.common.linalg import check_finite as check_parameter
from fmus.common.slavebase import BODY_NAMES, WRENCH_UNITS, Slave, SlaveError, check_finite

# The vehicle's thrusters: positions and unit directions (n x 3, m, body axes), limits (N),
# time constant (s). fmus/build.py writes a vehicle file's here (fmus/vehicles.py).
LAYOUT = None


class Thrusters(Slave):
    author = "tdc-cosim"
    description = ("Thrusters: tau_c allocated by the pseudo-inverse, each thruster saturated, "
                   "first-order dynamics; out: the tau applied")
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=32.0, step_size=0.01)
    # zero until the first sample, but the lag's initial rate: the initial command's
    initial_dependencies = {"tau": [], "tau_limited": [], "u": [], "saturated": [], "thrust": [],
                            "thrust_rate": ["tau_c", "position", "direction", "u_max", "u_min", "time_constant",
                                            "saturation"]}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        if LAYOUT is None:
            raise SlaveError("Thrusters is built per vehicle (Thrusters_<vehicle>): this one has no layout")
        n = len(LAYOUT["positions"])
        body = [f"body {b}" for b in BODY_NAMES]
        self.vector("tau_c", "input", WRENCH_UNITS, [f"commanded force, {b}" for b in body], [0.0] * 6)
        self.vector("tau", "output", WRENCH_UNITS, [f"applied force T u, {b}" for b in body], [0.0] * 6)
        self.vector("tau_limited", "output", WRENCH_UNITS,
                    [f"T u_c: the command within the thrusters' limits, before their lag, {b}" for b in body],
                    [0.0] * 6)
        self.vector("u", "output", ["N"] * n, [f"thrust of thruster {k}" for k in range(1, n + 1)], [0.0] * n)
        self.scalar("saturated", "output", "", "how many thrusters the last sample's command saturated", 0,
                    integer=True)
        self.matrix("position", "parameter", [["m"] * 3] * n, "thruster position, body axes", LAYOUT["positions"])
        self.matrix("direction", "parameter", [["1"] * 3] * n, "thrust direction (normalized), body axes",
                    LAYOUT["directions"])
        self.vector("u_max", "parameter", ["N"] * n, [f"largest thrust, thruster {k}" for k in range(1, n + 1)],
                    LAYOUT["f_max"])
        self.vector("u_min", "parameter", ["N"] * n,
                    [f"smallest (most negative) thrust, thruster {k}" for k in range(1, n + 1)], LAYOUT["f_min"])
        self.scalar("time_constant", "parameter", "s", "first-order thruster time constant T_u (0: none)",
                    LAYOUT["time_constant"])
        self.scalar("saturation", "parameter", "", "0: clip each thruster; 1: scale all, keeping tau_c's direction",
                    thr.CLIP, integer=True)
        self.vector("thrust", "output", ["N"] * n,
                    [f"thrust of thruster {k}, the lag state: at the end of the step" for k in range(1, n + 1)],
                    [0.0] * n)
        self.vector("thrust_rate", "output", ["N/s"] * n,
                    [f"d/dt thrust of thruster {k} = (u_c - thrust) / T_u (0 if T_u = 0)" for k in range(1, n + 1)],
                    [0.0] * n)
        self.n = n
        self.T = self.T_pinv = None
        self.state = [0.0] * n

    def setup(self):
        rows = lambda flat: [flat[3 * k:3 * k + 3] for k in range(self.n)]
        for name in ("position", "direction"):
            for k, row in enumerate(rows(getattr(self, name)), 1):
                for j, v in enumerate(row, 1):
                    if not math.isfinite(v):
                        raise SlaveError(f"{name}[{k},{j}] = {v} is not finite")
        for name in ("u_max", "u_min"):
            check_parameter(name, getattr(self, name), error=SlaveError)
        if not self.time_constant >= 0.0:
            raise SlaveError(f"time_constant = {self.time_constant} s must not be negative")
        if self.saturation not in (thr.CLIP, thr.SCALE):
            raise SlaveError(f"saturation = {self.saturation}: expected 0 (clip) or 1 (scale)")
        for k, (lo, hi) in enumerate(zip(self.u_min, self.u_max), 1):
            if not lo <= 0.0 <= hi:
                raise SlaveError(f"u_min[{k}] = {lo}, u_max[{k}] = {hi}: expected u_min <= 0 <= u_max")
        try:
            self.T = thr.allocation_matrix(rows(self.position), rows(self.direction))
            self.T_pinv = thr.pseudo_inverse(self.T)
        except thr.ThrusterError as e:
            raise SlaveError(str(e)) from None
        self.state = [0.0] * self.n
        check_finite("tau_c", self.tau_c)
        self.thrust_rate = thr.rate(self.state, self._command()[0], self.time_constant)

    def _command(self):
        """(u_c, how many thrusters it saturates): tau_c allocated, within the limits."""
        u_c = [sum(a * b for a, b in zip(row, self.tau_c)) for row in self.T_pinv]
        return thr.saturate(u_c, self.u_min, self.u_max, self.saturation), thr.beyond_limits(u_c, self.u_min,
                                                                                              self.u_max)

    def step(self, t, H):
        check_finite("tau_c", self.tau_c)
        u_c, self.saturated = self._command()
        self.tau_limited = thr.applied(self.T, u_c)
        self.u = thr.mean_over_step(self.state, u_c, H, self.time_constant)
        self.state = thr.lag(self.state, u_c, H, self.time_constant)
        self.tau = thr.applied(self.T, self.u)
        self.thrust = list(self.state)
        self.thrust_rate = thr.rate(self.state, u_c, self.time_constant)
