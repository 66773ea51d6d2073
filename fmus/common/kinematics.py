"""Kinematics of a 6-DOF vehicle, Z-Y-X Euler angles: paper eq. (5), eta' = J(eta) nu.

eta = [x, y, z, phi, theta, psi] (NED position, Euler angles);
nu = [u, v, w, p, q, r] (body-frame linear and angular velocity).
J(eta) = diag(R_zyx(phi, theta, psi), T_zyx(phi, theta)).
"""
import math

PITCH_LIMIT = math.radians(89.0)  # T_zyx is singular at theta = +-90 deg


def ssa(angle):
    """Smallest signed angle: wraps to (-pi, pi]."""
    a = math.fmod(angle + math.pi, 2.0 * math.pi)
    if a <= 0.0:
        a += 2.0 * math.pi
    return a - math.pi


def Rzyx(phi, theta, psi):
    """R(Theta): rotation body -> NED, 3 x 3, of the Euler angles (rad)."""
    return Rzyx_cs(math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta), math.cos(psi), math.sin(psi))


def Rzyx_cs(cphi, sphi, cth, sth, cpsi, spsi):
    """R(Theta) of the angles' cosines and sines (shared by a caller that needs them too)."""
    return [
        [cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth],
        [spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi],
        [-sth, cth * sphi, cth * cphi],
    ]


def Tzyx(phi, theta):
    """T(Theta): body angular velocity (rad/s) -> Euler angle rates (rad/s), 3 x 3."""
    return Tzyx_cs(math.cos(phi), math.sin(phi), math.cos(theta), math.tan(theta))


def Tzyx_cs(cphi, sphi, cth, tth):
    """T(Theta) of cos and sin of phi, cos and tan of theta."""
    return [[1.0, sphi * tth, cphi * tth],
            [0.0, cphi, -sphi],
            [0.0, sphi / cth, cphi / cth]]


def Tzyx_inv(phi, theta):
    """Euler angle rates -> body angular velocity (analytic inverse of T_zyx)."""
    cphi, sphi = math.cos(phi), math.sin(phi)
    cth, sth = math.cos(theta), math.sin(theta)
    return [[1.0, 0.0, -sth],
            [0.0, cphi, cth * sphi],
            [0.0, -sphi, cth * cphi]]


def mv3(A, x):
    """A x, 3 x 3."""
    return [A[0][0] * x[0] + A[0][1] * x[1] + A[0][2] * x[2],
            A[1][0] * x[0] + A[1][1] * x[1] + A[1][2] * x[2],
            A[2][0] * x[0] + A[2][1] * x[1] + A[2][2] * x[2]]


def mtv3(A, x):
    """A^T x, 3 x 3."""
    return [A[0][0] * x[0] + A[1][0] * x[1] + A[2][0] * x[2],
            A[0][1] * x[0] + A[1][1] * x[1] + A[2][1] * x[2],
            A[0][2] * x[0] + A[1][2] * x[1] + A[2][2] * x[2]]


def J_times(eta, nu):
    """eta' = J(eta) nu: eq. (5); eta (m, rad), nu (m/s, rad/s) -> eta' (m/s, rad/s)."""
    return J_times_RT(Rzyx(eta[3], eta[4], eta[5]), Tzyx(eta[3], eta[4]), nu)


def J_times_RT(R, T, nu):
    """J nu with J = diag(R, T) given."""
    return mv3(R, nu[0:3]) + mv3(T, nu[3:6])


def Jinv_times(eta, v):
    """J(eta)^-1 v, with R^-1 = R^T and the analytic T^-1 (paper section 5)."""
    R = Rzyx(eta[3], eta[4], eta[5])
    return mtv3(R, v[0:3]) + mv3(Tzyx_inv(eta[3], eta[4]), v[3:6])


def eta_ddot(eta, nu, nu_dot):
    """eta'' = J'(eta, nu) nu + J(eta) nu': Jdot_times(eta, nu, nu) and J_times(eta, nu_dot)
    with the sines and cosines taken once, the same operations in the same order (the
    plant's outputs, once per step; tests/test_plant_physics.py checks the bits)."""
    phi, theta, psi = eta[3], eta[4], eta[5]
    cphi, sphi, cth, sth = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    R = Rzyx_cs(cphi, sphi, cth, sth, math.cos(psi), math.sin(psi))
    p, q, r = nu[3], nu[4], nu[5]
    w_x_v = [q * nu[2] - r * nu[1], r * nu[0] - p * nu[2], p * nu[1] - q * nu[0]]
    tth = sth / cth
    phid = p + (sphi * q + cphi * r) * tth
    thd = cphi * q - sphi * r
    sec2 = 1.0 / (cth * cth)
    Tdot = [[0.0, cphi * tth * phid + sphi * sec2 * thd, -sphi * tth * phid + cphi * sec2 * thd],
            [0.0, -sphi * phid, -cphi * phid],
            [0.0, (cphi * phid + sphi * tth * thd) / cth, (-sphi * phid + cphi * tth * thd) / cth]]
    jd = mv3(R, w_x_v) + mv3(Tdot, nu[3:6])
    j = mv3(R, nu_dot[0:3]) + mv3(Tzyx_cs(cphi, sphi, cth, math.tan(theta)), nu_dot[3:6])
    return [a + b for a, b in zip(jd, j)]


def Jdot_times(eta, nu, v):
    """J'(eta, nu) v, with J' = diag(R S(omega), dT/dt) and omega = nu[3:6]."""
    phi, theta = eta[3], eta[4]
    R = Rzyx(phi, theta, eta[5])
    p, q, r = nu[3], nu[4], nu[5]
    # S(omega) v1 = omega x v1
    w_x_v = [q * v[2] - r * v[1], r * v[0] - p * v[2], p * v[1] - q * v[0]]
    # Euler rates phi', theta' from T(phi, theta) omega
    cphi, sphi = math.cos(phi), math.sin(phi)
    cth, sth = math.cos(theta), math.sin(theta)
    tth = sth / cth
    phid = p + (sphi * q + cphi * r) * tth
    thd = cphi * q - sphi * r
    sec2 = 1.0 / (cth * cth)
    Tdot = [[0.0,
             cphi * tth * phid + sphi * sec2 * thd,
             -sphi * tth * phid + cphi * sec2 * thd],
            [0.0, -sphi * phid, -cphi * phid],
            [0.0,
             (cphi * phid + sphi * tth * thd) / cth,
             (-sphi * phid + cphi * tth * thd) / cth]]
    return mv3(R, w_x_v) + mv3(Tdot, v[3:6])
