"""Small linear algebra over exact rationals (``Fraction``) and floats.

Integer and rational structure matrices stay exact, so null vectors and node coefficients print
as the paper writes them (1/2, 1/4). Real matrices use floats with an explicit rank tolerance.
The functions here take and return plain tuples so the rest of the package never needs to know
which number type it holds.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from math import gcd, lcm
from typing import cast

import numpy as np

Scalar = Fraction | float
Vector = tuple[Scalar, ...]
Matrix = tuple[Vector, ...]

#: Relative tolerance (to the largest singular value) below which a float matrix is singular.
RANK_RTOL = 1e-10


def is_exact(matrix: Sequence[Sequence[Scalar]]) -> bool:
    """True when every entry is a ``Fraction`` (the exact path)."""
    return all(isinstance(x, Fraction) for row in matrix for x in row)


def rref(matrix: Sequence[Sequence[Scalar]]) -> tuple[list[list[Scalar]], list[int]]:
    """Reduced row echelon form and pivot columns.

    Exact for ``Fraction`` entries; for floats, partial pivoting with a tolerance scaled to the
    matrix norm.
    """
    rows = [list(r) for r in matrix]
    n_cols = len(rows[0]) if rows else 0
    if is_exact(rows):
        return _exact_rref(rows, n_cols)
    scale = max((abs(float(x)) for r in rows for x in r), default=0.0)
    tol = RANK_RTOL * max(scale, 1e-300) * max(len(rows), n_cols)
    pivots: list[int] = []
    r = 0
    for col in range(n_cols):
        if r == len(rows):
            break
        best = max(range(r, len(rows)), key=lambda i: abs(float(rows[i][col])))
        if abs(float(rows[best][col])) <= tol:
            continue
        rows[r], rows[best] = rows[best], rows[r]
        pivot = rows[r][col]
        rows[r] = [x / pivot for x in rows[r]]
        for i in range(len(rows)):
            if i != r and rows[i][col] != 0:
                factor = rows[i][col]
                rows[i] = [a - factor * b for a, b in zip(rows[i], rows[r], strict=True)]
        pivots.append(col)
        r += 1
    return rows, pivots


def _exact_rref(rows: list[list[Scalar]], n_cols: int) -> tuple[list[list[Scalar]], list[int]]:
    """The rref of a ``Fraction`` matrix by fraction-free elimination on integer rows (each
    row scaled by its denominators' lcm, kept primitive); the rref is unique, so this is the
    rref exact Gauss-Jordan gives, several times faster than ``Fraction`` arithmetic."""
    work: list[list[int]] = []
    for row in rows:
        common = lcm(*(Fraction(x).denominator for x in row)) if row else 1
        work.append([int(Fraction(x) * common) for x in row])
    pivots: list[int] = []
    r = 0
    for col in range(n_cols):
        if r == len(work):
            break
        found = next((i for i in range(r, len(work)) if work[i][col] != 0), None)
        if found is None:
            continue
        work[r], work[found] = work[found], work[r]
        top = work[r]
        for i in range(len(work)):
            factor = work[i][col]
            if i != r and factor != 0:
                pivot = top[col]
                pairs = zip(work[i], top, strict=True)
                work[i] = _primitive([pivot * a - factor * b for a, b in pairs])
        pivots.append(col)
        r += 1
    reduced: list[list[Scalar]] = [
        [Fraction(x, row[pivots[k]]) for x in row] if k < len(pivots) else [Fraction(0)] * n_cols
        for k, row in enumerate(work)
    ]
    return reduced, pivots


def _primitive(row: list[int]) -> list[int]:
    divisor = gcd(*row)
    return row if divisor in (0, 1) else [x // divisor for x in row]


def rank(matrix: Sequence[Sequence[Scalar]]) -> int:
    """Rank (exact for fractions, SVD with ``RANK_RTOL`` for floats)."""
    if not matrix or not matrix[0]:
        return 0
    if is_exact(matrix):
        return len(rref(matrix)[1])
    singular = np.linalg.svd(np.asarray(matrix, dtype=float), compute_uv=False)
    return int(np.sum(singular > RANK_RTOL * singular[0])) if singular[0] > 0 else 0


def null_space(matrix: Sequence[Sequence[Scalar]]) -> list[Vector]:
    """A basis of the right null space, one vector per free column.

    Exact matrices give the rref basis (free variable = 1); float matrices give an orthonormal
    basis from the SVD.
    """
    n_cols = len(matrix[0])
    if is_exact(matrix):
        reduced, pivots = rref(matrix)
        basis: list[Vector] = []
        for free in (c for c in range(n_cols) if c not in pivots):
            vec: list[Scalar] = [Fraction(0)] * n_cols
            vec[free] = Fraction(1)
            for row, pivot in zip(reduced, pivots, strict=False):
                vec[pivot] = -row[free]
            basis.append(tuple(vec))
        return basis
    array = np.asarray(matrix, dtype=float)
    _, singular, vt = np.linalg.svd(array)
    r = int(np.sum(singular > RANK_RTOL * singular[0])) if singular.size and singular[0] else 0
    return [tuple(float(x) for x in vt[i]) for i in range(r, n_cols)]


def solve(matrix: Sequence[Sequence[Scalar]], rhs: Sequence[Scalar]) -> Vector:
    """The unique solution x of ``matrix @ x = rhs`` for a consistent full-column-rank system.

    Raises:
        ValueError: the system has no solution or more than one.
    """
    n_cols = len(matrix[0])
    augmented = [[*row, b] for row, b in zip(matrix, rhs, strict=True)]
    if is_exact(augmented):
        reduced, pivots = rref(augmented)
        if n_cols in pivots or len(pivots) != n_cols:
            raise ValueError("system is inconsistent or underdetermined")
        return tuple(reduced[i][n_cols] for i in range(n_cols))
    a = np.asarray(matrix, dtype=float)
    b = np.asarray(rhs, dtype=float)
    x, *_ = np.linalg.lstsq(a, b, rcond=None)
    residual = float(np.max(np.abs(a @ x - b), initial=0.0))
    if residual > 1e-9 * max(1.0, float(np.max(np.abs(b), initial=0.0))):
        raise ValueError(f"system is inconsistent (residual {residual:.3g})")
    return tuple(float(v) for v in x)


def dot(a: Sequence[Scalar], b: Sequence[Scalar]) -> Scalar:
    """Inner product that keeps fractions exact."""
    if not is_exact([a, b]):
        total = 0.0
        for x, y in zip(a, b, strict=True):
            total += float(x) * float(y)
        return total
    num, den = 0, 1  # over one common denominator: a single reduction at the end
    for x, y in zip(cast(Sequence[Fraction], a), cast(Sequence[Fraction], b), strict=True):
        n = x.numerator * y.numerator
        if n == 0:
            continue
        d = x.denominator * y.denominator
        if d != den:
            common = lcm(den, d)
            num, n, den = num * (common // den), n * (common // d), common
        num += n
    return Fraction(num, den)


def is_zero(x: Scalar, scale: float = 1.0) -> bool:
    """Exact zero for fractions; ``|x| <= 1e-12 * scale`` for floats."""
    if isinstance(x, Fraction):
        return x == 0
    return abs(x) <= 1e-12 * scale
