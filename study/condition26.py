"""The paper's stability condition (26) for the time-delay estimate, on the reference
vehicle: the eigenvalues of I - M^-1 M_bar must lie inside the unit disc, where M is the
plant's inertia M_RB + k M_A (k scales the added mass) and M_bar the controller's
estimate. Eqs. (27)-(30): with M_bar = M_RB they are real and in [0, 1) for any k.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from fmus.common.kinetics import MA, MRB
from fmus.common.spheroid import reference_vehicle


def plant_inertia(added_mass_scale: float = 1.0, vehicle: dict | None = None) -> np.ndarray:
    """M = M_RB + k M_A (kg, kg m, kg m^2), 6 x 6, of ``vehicle`` (the plant's parameters
    by name, fmus/vehicles.py; default the reference vehicle)."""
    v = vehicle or reference_vehicle()
    k = added_mass_scale
    coupling = v.get("added_mass_coupling")
    M_A = MA([k * a for a in v["added_mass"]], None if coupling is None else [[k * c for c in r] for r in coupling])
    return rigid_body_inertia(v) + np.array(M_A)


def rigid_body_inertia(vehicle: dict | None = None) -> np.ndarray:
    """M_RB, 6 x 6: the estimate the paper recommends."""
    v = vehicle or reference_vehicle()
    return np.array(MRB(v["m"], v["r_g"], v["I"], v.get("I_prod", (0.0, 0.0, 0.0))))


def eigenvalues(M_bar: Any, added_mass_scale: float = 1.0, vehicle: dict | None = None) -> list:
    """Eigenvalues of I - M^-1 M_bar, sorted by real part; ``M_bar`` 6 x 6 or its diagonal."""
    M_bar = np.asarray(M_bar, float)
    M = plant_inertia(added_mass_scale, vehicle)
    eig = np.linalg.eigvals(np.eye(6) - np.linalg.solve(M, np.diag(M_bar) if M_bar.ndim == 1 else M_bar))
    return sorted(eig, key=lambda z: z.real)


def holds(M_bar: Any, added_mass_scale: float = 1.0) -> bool:
    """Condition (26): every eigenvalue strictly inside the unit disc."""
    return bool(np.all(np.abs(eigenvalues(M_bar, added_mass_scale)) < 1.0))
