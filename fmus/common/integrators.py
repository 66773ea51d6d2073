"""Fixed-step explicit Runge-Kutta 4, and a communication step split into RK4 steps."""


def rk4_step(f, x, h):
    """x(t + h) from x(t) by the classical fourth-order Runge-Kutta step of x' = f(x)."""
    k1 = f(x)
    hh = 0.5 * h  # the product 0.5 * h * b is (0.5 * h) * b: the same bits
    k2 = f([a + hh * b for a, b in zip(x, k1)])
    k3 = f([a + hh * b for a, b in zip(x, k2)])
    k4 = f([a + h * b for a, b in zip(x, k3)])
    h6 = h / 6.0
    return [a + h6 * (b1 + 2.0 * b2 + 2.0 * b3 + b4) for a, b1, b2, b3, b4 in zip(x, k1, k2, k3, k4)]


def substeps(H, h):
    """A communication step H as floor(H/h) steps of h and one shorter step for the rest.

    H/h within 1e-9 of an integer counts as that integer, so that 0.1 / 0.01 is ten
    steps of 0.01 and not nine steps and a remainder of 0.01 - 1e-17.
    """
    n = int(H / h + 1e-9)
    rest = H - n * h
    steps = [h] * n
    if rest > 1e-9 * h:
        steps.append(rest)
    return steps


def integrate(f, x, H, h):
    """x advanced over a communication step H (s) in RK4 steps of at most h (s)."""
    for step in substeps(H, h):
        x = rk4_step(f, x, step)
    return x
