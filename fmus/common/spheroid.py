"""The reference vehicle: a neutrally buoyant prolate spheroid (docs/plant.md).

The paper's vehicle (Spangelo and Egeland, 1994) is not tabulated in its text; this
stand-in is what the paper describes: symmetric about all three axes, neutrally
buoyant, CG = CB at the origin.

Lamb's k-factors of a prolate spheroid (Lamb, Hydrodynamics, 6th ed., art. 373;
Imlay 1961, DTMB report 1528; Fossen 2021, sec. 8.4.2), with eccentricity
e = sqrt(1 - (b/a)^2):
  alpha0 = 2 (1 - e^2) / e^3 * (ln((1 + e)/(1 - e)) / 2 - e)
  beta0  = 1 / e^2 - (1 - e^2) / (2 e^3) * ln((1 + e)/(1 - e))
  k1 = alpha0 / (2 - alpha0),  k2 = beta0 / (2 - beta0),
  k' = e^4 (beta0 - alpha0) / ((2 - e^2) (2 e^2 - (2 - e^2)(beta0 - alpha0))).
"""
import math

RHO = 1025.0  # sea water, kg/m^3
G = 9.81      # m/s^2


def lamb_k_factors(a, b):
    """Lamb's added-mass k-factors (k1 axial, k2 transverse, k' rotational) of a prolate
    spheroid with semi-axes a > b (m); dimensionless."""
    e = math.sqrt(1.0 - (b / a) ** 2)
    L = math.log((1.0 + e) / (1.0 - e))
    alpha0 = 2.0 * (1.0 - e * e) / e ** 3 * (0.5 * L - e)
    beta0 = 1.0 / (e * e) - (1.0 - e * e) / (2.0 * e ** 3) * L
    k1 = alpha0 / (2.0 - alpha0)
    k2 = beta0 / (2.0 - beta0)
    kp = e ** 4 * (beta0 - alpha0) / ((2.0 - e * e) * (2.0 * e * e - (2.0 - e * e) * (beta0 - alpha0)))
    return k1, k2, kp


def reference_vehicle(a=1.0, b=0.25, rho=RHO, g=G):
    """Parameters of the reference vehicle, by name, in the plant's units."""
    m = rho * 4.0 / 3.0 * math.pi * a * b * b
    Ix = 2.0 / 5.0 * m * b * b
    Iy = 1.0 / 5.0 * m * (a * a + b * b)
    k1, k2, kp = lamb_k_factors(a, b)
    half_rho = 0.5 * rho
    Cd_axial, Cd_cross = 0.2, 1.0
    d_axial = half_rho * Cd_axial * math.pi * b * b
    d_cross = half_rho * Cd_cross * math.pi * a * b
    d_rot = 8.0 / 15.0 * b * a ** 4 * half_rho * Cd_cross  # cross-flow strips
    return {
        "m": m,
        "I": [Ix, Iy, Iy],
        "r_g": [0.0, 0.0, 0.0],
        "r_b": [0.0, 0.0, 0.0],
        "W": m * g,
        "B": m * g,
        "added_mass": [k1 * m, k2 * m, k2 * m, 0.0, kp * Iy, kp * Iy],
        "D_lin": [10.0, 50.0, 50.0, 2.0, 20.0, 20.0],        # assumed
        "D_quad": [d_axial, d_cross, d_cross, 1.0, d_rot, d_rot],  # roll assumed
    }


def rigid_body_diagonal(vehicle):
    """diag(M_RB) of a vehicle with CG at the origin: the TDC's default M_bar."""
    m, I = vehicle["m"], vehicle["I"]
    return [m, m, m, I[0], I[1], I[2]]
