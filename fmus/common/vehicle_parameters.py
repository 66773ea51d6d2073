"""The vehicle model's parameters as FMI variables. The plant declares them as the
vehicle's, the computed-torque controller as its nominal model: one set, one place."""
from .slavebase import BODY_NAMES, INERTIA_UNITS
from .spheroid import reference_vehicle
from .vehicle import Vehicle

PARAMETERS = ("m", "I", "r_g", "r_b", "W", "B", "added_mass", "D_lin", "D_quad")


def declare(slave, qualifier=""):
    """m, I[1..3], r_g, r_b, W, B, added_mass, D_lin, D_quad with the reference vehicle's
    values; ``qualifier`` ("nominal ") goes in front of each description."""
    ref, q = reference_vehicle(), qualifier
    slave.scalar("m", "parameter", "kg", f"{q}mass", ref["m"])
    slave.vector("I", "parameter", ["kg.m2"] * 3,
                 [f"{q}principal moment of inertia about the CG, {a}" for a in "xyz"], ref["I"])
    slave.vector("r_g", "parameter", ["m"] * 3, [f"{q}centre of gravity, body {a}" for a in "xyz"], ref["r_g"])
    slave.vector("r_b", "parameter", ["m"] * 3, [f"{q}centre of buoyancy, body {a}" for a in "xyz"], ref["r_b"])
    slave.scalar("W", "parameter", "N", f"{q}weight", ref["W"])
    slave.scalar("B", "parameter", "N", f"{q}buoyancy", ref["B"])
    slave.vector("added_mass", "parameter", INERTIA_UNITS,
                 [f"{q}added mass -{c}' (positive)" for c in ("X_u", "Y_v", "Z_w", "K_p", "M_q", "N_r")],
                 ref["added_mass"])
    slave.vector("D_lin", "parameter", ["N.s/m"] * 3 + ["N.m.s/rad"] * 3,
                 [f"{q}linear damping, {n}" for n in BODY_NAMES], ref["D_lin"])
    slave.vector("D_quad", "parameter", ["N.s2/m2"] * 3 + ["N.m.s2/rad2"] * 3,
                 [f"{q}quadratic damping, {n}" for n in BODY_NAMES], ref["D_quad"])


def vehicle(slave):
    """The Vehicle of the slave's current parameter values."""
    return Vehicle(**{p: getattr(slave, p) for p in PARAMETERS})
