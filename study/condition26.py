"""The paper's stability condition (26) for the time-delay estimate, on the reference
vehicle: the eigenvalues of I - M^-1 M_bar must lie inside the unit disc, where M is the
plant's inertia M_RB + k M_A (k scales the added mass) and M_bar the controller's
estimate. Eqs. (27)-(30): with M_bar = M_RB they are real and in [0, 1) for any k.
"""
import numpy as np

from fmus.common.kinetics import MA_diag, MRB
from fmus.common.spheroid import reference_vehicle


def plant_inertia(added_mass_scale=1.0):
    """M = M_RB + k M_A of the reference vehicle (kg, kg m, kg m^2), 6 x 6."""
    v = reference_vehicle()
    return np.array(MRB(v["m"], v["r_g"], v["I"])) + np.array(MA_diag([added_mass_scale * a for a in v["added_mass"]]))


def rigid_body_inertia():
    """M_RB of the reference vehicle, 6 x 6: the estimate the paper recommends."""
    v = reference_vehicle()
    return np.array(MRB(v["m"], v["r_g"], v["I"]))


def eigenvalues(M_bar, added_mass_scale=1.0):
    """Eigenvalues of I - M^-1 M_bar, sorted by real part; ``M_bar`` 6 x 6 or its diagonal."""
    M_bar = np.asarray(M_bar, float)
    M = plant_inertia(added_mass_scale)
    eig = np.linalg.eigvals(np.eye(6) - np.linalg.solve(M, np.diag(M_bar) if M_bar.ndim == 1 else M_bar))
    return sorted(eig, key=lambda z: z.real)


def holds(M_bar, added_mass_scale=1.0):
    """Condition (26): every eigenvalue strictly inside the unit disc."""
    return bool(np.all(np.abs(eigenvalues(M_bar, added_mass_scale)) < 1.0))
