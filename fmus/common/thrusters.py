"""Thrusters between the controller and the plant (docs/plant.md, "Thrusters"): the
commanded generalized force tau_c mapped to thruster forces, limited, lagged, and the
generalized force the thrusters actually apply.

  tau = T u,  T = [d_1 .. d_n ; r_1 x d_1 .. r_n x d_n]     (Fossen 2021, sec. 11.2.1)
  u_c = T^+ tau_c,  T^+ = T^T (T T^T)^-1                    (the least-squares allocation)
  u_min <= u_c <= u_max, by clipping each thruster or by scaling u_c as a whole
  T_u u' = u_c - u                                          (first-order thruster dynamics)
"""
import math

from .linalg import inverse

CLIP, SCALE = 0, 1  # saturation: each thruster at its limit, or u_c scaled to keep tau_c's direction


class ThrusterError(ValueError):
    pass


def allocation_matrix(positions, directions):
    """T, 6 x n: column k is [d_k ; r_k x d_k] of thruster k at r_k (m, body axes) pushing
    along the unit vector d_k."""
    cols = []
    for r, d in zip(positions, directions):
        cols.append([d[0], d[1], d[2], r[1] * d[2] - r[2] * d[1], r[2] * d[0] - r[0] * d[2], r[0] * d[1] - r[1] * d[0]])
    return [[c[i] for c in cols] for i in range(6)]


def pseudo_inverse(T):
    """T^+ = T^T (T T^T)^-1, n x 6; the thrusters must reach all six degrees of freedom."""
    n = len(T[0])
    TTt = [[sum(T[i][k] * T[j][k] for k in range(n)) for j in range(6)] for i in range(6)]
    try:
        inv = inverse(TTt)
    except (ValueError, ZeroDivisionError):
        inv = None
    if inv is None or not all(math.isfinite(v) for row in inv for v in row) or _rank_deficient(TTt, inv):
        raise ThrusterError("the thrusters do not reach all six degrees of freedom (T T^T is singular): "
                            "check their positions and directions")
    return [[sum(T[j][k] * inv[j][i] for j in range(6)) for i in range(6)] for k in range(n)]


def _rank_deficient(A, inv):
    """A inv far from I: a numerically singular T T^T."""
    return any(abs(sum(A[i][k] * inv[k][j] for k in range(6)) - (1.0 if i == j else 0.0)) > 1e-6
               for i in range(6) for j in range(6))


def saturate(u, u_min, u_max, mode=CLIP):
    """u limited to [u_min, u_max] per thruster: clipped, or (SCALE) all scaled by the one
    factor that brings the worst thruster to its limit (zero limits on one side allowed)."""
    if mode == CLIP:
        return [min(max(x, lo), hi) for x, lo, hi in zip(u, u_min, u_max)]
    s = 1.0
    for x, lo, hi in zip(u, u_min, u_max):
        if x > hi:
            s = min(s, hi / x)
        elif x < lo:
            s = min(s, lo / x)
    return [s * x for x in u]


def beyond_limits(u, u_min, u_max):
    """How many of the thrust commands u lie outside [u_min, u_max]: the thrusters that
    saturate() limits."""
    return sum(not lo <= x <= hi for x, lo, hi in zip(u, u_min, u_max))


def lag(u, u_c, H, T_u):
    """u after H (s) of T_u u' = u_c - u with u_c held, exactly: u_c + (u - u_c) e^(-H/T_u);
    T_u = 0: u_c at once."""
    if T_u == 0.0:
        return list(u_c)
    a = math.exp(-H / T_u)
    return [c + (x - c) * a for x, c in zip(u, u_c)]


def rate(u, u_c, T_u):
    """u' = (u_c - u) / T_u; T_u = 0: 0 (u is u_c at once)."""
    if T_u == 0.0:
        return [0.0] * len(u)
    return [(c - x) / T_u for x, c in zip(u, u_c)]


def applied(T, u):
    """tau = T u (N, N m)."""
    return [sum(t * x for t, x in zip(row, u)) for row in T]


def mean_over_step(u, u_c, H, T_u):
    """The mean of u over the H that lag() spans: u_c + (u - u_c) (T_u / H)(1 - e^(-H/T_u)).
    The plant holds its input over the step, and the mean gives it the impulse the lagging
    thrusters deliver."""
    if T_u == 0.0:
        return list(u_c)
    f = T_u / H * -math.expm1(-H / T_u)
    return [c + (x - c) * f for x, c in zip(u, u_c)]
