"""The paper's closed loop with the FMUs' maths called directly, no FMI: the yardstick
for the master (tests: same trajectories; benchmarks: the master's overhead).

It steps exactly as the master's algorithms do (docs/interfaces.md): in Gauss-Seidel,
reference -> sensors -> controller -> plant with the newest values; in Jacobi, every
component with the outputs of the previous communication point.
"""
from __future__ import annotations

from fmus.common.control import TimeDelayControl
from fmus.common.spheroid import reference_vehicle, rigid_body_diagonal
from fmus.common.trajectory import helix
from fmus.common.vehicle import Vehicle, VehicleSimulation


def paper_loop(lam: float, T: float = 32.0, algorithm: str = "gauss-seidel", plant: dict | None = None,
               current: tuple = (0.0, 0.0, 0.0), Kp: float = 2.25, Kd: float = 3.0, delay_samples: int = 1) -> list:
    """Rows (t_k, eta(t_k), eta_ref as used at t_k, tau applied from t_k), k = 0 .. N-1."""
    p = reference_vehicle()
    p.update(plant or {})
    sim = VehicleSimulation(Vehicle(**p), helix(0.0)[0], [0.0] * 6, 0.01)
    law = TimeDelayControl(rigid_body_diagonal(reference_vehicle()), [Kp] * 6, [Kd] * 6, lam, [0.0] * 6, [0.0] * 6,
                           delay_samples=delay_samples)
    n = round(T / lam)
    ref = helix(0.0)
    meas = (sim.eta, sim.eta_dot, sim.eta_ddot)
    tau = list(law.tau)
    rows = []
    for k in range(n):
        t = k * lam
        if algorithm == "gauss-seidel":
            ref = helix(t)
            meas = (sim.eta, sim.eta_dot, sim.eta_ddot)
            tau = law.update(*meas, *ref)
            rows.append((t, sim.eta, ref[0], tau))
            sim.set_inputs(tau, current)
        else:  # jacobi: everyone from the previous communication point
            rows.append((t, sim.eta, ref[0], tau))
            new_ref, new_meas, new_tau = helix(t), (sim.eta, sim.eta_dot, sim.eta_ddot), law.update(*meas, *ref)
            sim.set_inputs(tau, current)
            ref, meas, tau = new_ref, new_meas, new_tau
        sim.step(lam)
    return rows
