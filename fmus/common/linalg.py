"""Small dense linear algebra on lists: what 3- and 6-vectors need."""
import math


def Smtrx(a):
    """Skew-symmetric S(a) with S(a) b = a x b (Fossen's Smtrx)."""
    return [[0.0, -a[2], a[1]],
            [a[2], 0.0, -a[0]],
            [-a[1], a[0], 0.0]]



def matvec(A, x):
    return [sum(a * b for a, b in zip(row, x)) for row in A]


def matvec6(A, x):
    """A x for a 6 x 6 A, unrolled: the same sums as matvec, in the same order (from 0.0,
    as sum() starts, so that an exact zero has the same sign)."""
    return [0.0 + r[0] * x[0] + r[1] * x[1] + r[2] * x[2] + r[3] * x[3] + r[4] * x[4] + r[5] * x[5] for r in A]


def matmul(A, B):
    Bt = list(zip(*B))
    return [[sum(a * b for a, b in zip(row, col)) for col in Bt] for row in A]



def block(A11, A12, A21, A22):
    """[[A11, A12], [A21, A22]] from four 3x3 blocks."""
    return [r1 + r2 for r1, r2 in zip(A11, A12)] + [r1 + r2 for r1, r2 in zip(A21, A22)]



def inverse(A):
    """Gauss-Jordan inverse with partial pivoting; raises on a singular matrix."""
    n = len(A)
    M = [list(map(float, row)) + [1.0 if i == j else 0.0 for j in range(n)]
         for i, row in enumerate(A)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(M[r][c]))
        if abs(M[p][c]) < 1e-300:
            raise ValueError("singular matrix")
        M[c], M[p] = M[p], M[c]
        piv = M[c][c]
        M[c] = [v / piv for v in M[c]]
        for r in range(n):
            if r != c and M[r][c] != 0.0:
                f = M[r][c]
                M[r] = [a - f * b for a, b in zip(M[r], M[c])]
    return [row[n:] for row in M]


def all_finite(values):
    return all(math.isfinite(v) for v in values)


def check_finite(name, values, error=ValueError, what=""):
    """Raise ``error`` naming the first element of ``name`` that is NaN or infinite."""
    if math.isfinite(sum(values)):  # NaN and inf propagate through the sum: one test per vector
        return
    for i, v in enumerate(values, 1):
        if not math.isfinite(v):
            raise error(f"{what}{name}[{i}] = {v} is not finite")
