"""The vehicle model's parameters as FMI variables. The plant declares them as the
vehicle's, the computed-torque controller as its nominal model: one set, one place."""
from .slavebase import BODY_NAMES, INERTIA_UNITS
from .spheroid import reference_vehicle
from .vehicle import Vehicle

PARAMETERS = ("m", "I", "r_g", "r_b", "W", "B", "added_mass", "D_lin", "D_quad")
# a general vehicle's (docs/plant.md): zero for the paper's, which is symmetric about its planes
GENERAL = ("I_prod", "added_mass_coupling", "D_lin_coupling", "D_quad_coupling")
MATRICES = GENERAL[1:]
ALL = PARAMETERS + GENERAL


def defaults(vehicle=None):
    """Every parameter's value: the reference vehicle's, overridden by ``vehicle`` (a
    dict of some of ALL, matrices nested 6 x 6)."""
    out = dict(reference_vehicle(), I_prod=[0.0] * 3, **{n: [[0.0] * 6 for _ in range(6)] for n in MATRICES})
    out.update(vehicle or {})
    return out


def declare(slave, qualifier="", vehicle=None):
    """m, I[1..3], r_g, r_b, W, B, added_mass, D_lin, D_quad, I_prod and the coupling
    matrices, with the values of ``vehicle`` (default: the reference vehicle);
    ``qualifier`` ("nominal ") goes in front of each description."""
    ref, q = defaults(vehicle), qualifier
    slave.scalar("m", "parameter", "kg", f"{q}mass", ref["m"])
    slave.vector("I", "parameter", ["kg.m2"] * 3,
                 [f"{q}moment of inertia about the CG, {a}" for a in "xyz"], ref["I"])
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
    slave.vector("I_prod", "parameter", ["kg.m2"] * 3,
                 [f"{q}product of inertia about the CG, I_{a} (integral of {a[0]} {a[1]} dm)"
                  for a in ("xy", "xz", "yz")],
                 ref["I_prod"])
    for name, blocks, what in (("added_mass_coupling", ("kg", "kg.m", "kg.m", "kg.m2"), "added mass M_A"),
                               ("D_lin_coupling", ("N.s/m", "N.s/rad", "N.s", "N.m.s/rad"), "linear damping D_L"),
                               ("D_quad_coupling", ("N.s2/m2", "N.s2/rad2", "N.s2/m", "N.m.s2/rad2"),
                                "quadratic damping Q of Q (|nu| o nu)")):
        slave.matrix(name, "parameter", block_units(*blocks), f"{q}{what}, off-diagonal (zero diagonal)", ref[name])


def block_units(tt, tr, rt, rr):
    """6 x 6 units of a matrix acting on nu = [v; omega] with blocks [[tt, tr], [rt, rr]]."""
    return [[(tt if j < 3 else tr) if i < 3 else (rt if j < 3 else rr) for j in range(6)] for i in range(6)]


def vehicle(slave):
    """The Vehicle of the slave's current parameter values."""
    values = {p: getattr(slave, p) for p in ALL}
    for name in MATRICES:
        flat = values[name]
        values[name] = [flat[6 * i:6 * i + 6] for i in range(6)]
    return Vehicle(**values)
