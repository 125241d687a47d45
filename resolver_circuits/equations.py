"""Choosing a node's equation: the combination of structure rows that resolves one split.

For a node over tendons S = L u R, any w supported on S with w.h = 0 and w_L.h_L != 0 works
(DESIGN.md section 2, fact 2); c solves ``A^T c = w``. Like the paper, we look for the
combination of the fewest rows (the rows themselves where one row already involves only S,
half-sums and half-differences next), and fall back to the two-tendon weight
``w = -e_i/h_i + e_j/h_j`` when no sparse combination exists within the search budget.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from fractions import Fraction
from itertools import combinations
from math import comb, gcd, lcm

from resolver_circuits.linalg import Scalar, Vector, dot, is_zero, null_space, solve
from resolver_circuits.structure import Block, Structure

#: Row subsets examined per split before falling back to the two-tendon weight.
SUBSET_BUDGET = 600


@dataclass(frozen=True, slots=True)
class Equation:
    """``weights . F = rows . t``, oriented so the last row used enters with a + sign."""

    rows: Vector
    weights: Vector
    used_rows: tuple[int, ...]


def candidates(structure: Structure, block: Block, group: frozenset[int], other: frozenset[int]) -> list[Equation]:
    """The sparsest equations (fewest structure rows) that resolve the split ``group | other``.

    Returns:
        Every equation with the minimal number of rows found, each oriented; never empty.
    """
    tendons = group | other
    outside = [j for j in block.tendons if j not in tendons]
    found: list[Equation] = []
    budget = SUBSET_BUDGET
    for size in range(1, len(block.joints) + 1):
        budget -= comb(len(block.joints), size)
        if budget < 0:
            break
        for subset in combinations(block.joints, size):
            equation = _from_rows(structure, subset, outside)
            if equation is not None and _splits(structure, equation, group):
                found.append(equation)
        if found:
            return found
    return list(_two_tendon_equations(structure, block, group, other))


def _from_rows(structure: Structure, subset: tuple[int, ...], outside: list[int]) -> Equation | None:
    """The combination of exactly these rows that vanishes on ``outside``, if it is unique."""
    if outside:
        constraints = tuple(tuple(structure.matrix[i][j] for i in subset) for j in outside)
        basis = null_space(constraints)
        if len(basis) != 1:
            return None
        coefficients = basis[0]
    elif len(subset) == 1:
        coefficients = (zero_of(structure) + 1,)
    else:
        return None
    scale = max(abs(float(x)) for x in coefficients)
    if any(is_zero(x, scale) for x in coefficients):
        return None
    rows = [zero_of(structure)] * structure.n_joints
    for i, x in zip(subset, coefficients, strict=True):
        rows[i] = x
    return orient(structure, tuple(rows))


def orient(structure: Structure, rows: Vector) -> Equation:
    """Scale c to the paper's form (primitive integers, or max |c| = 1) with its last row positive."""
    exact = all(isinstance(x, Fraction) for x in rows)
    scale = max(abs(float(x)) for x in rows)
    used = tuple(i for i, x in enumerate(rows) if not is_zero(x, scale))
    factor: Scalar = _primitive_factor(rows) if exact else 1.0 / scale
    if rows[used[-1]] < 0:
        factor = -factor
    rows = tuple(x * factor if i in used else x * 0 for i, x in enumerate(rows))  # exact zeros
    weights = tuple(
        dot(rows, tuple(structure.matrix[i][j] for i in range(structure.n_joints)))
        for j in range(structure.n_tendons)
    )
    return Equation(rows, weights, used)


def zero_of(structure: Structure) -> Scalar:
    """The zero of the structure's number type (exact ``Fraction`` or float)."""
    return Fraction(0) if structure.exact else 0.0


def _primitive_factor(rows: Vector) -> Fraction:
    fractions = [Fraction(x) for x in rows if x != 0]
    denominator = lcm(*(f.denominator for f in fractions))
    numerator = gcd(*(int(f * denominator) for f in fractions))
    return Fraction(denominator, numerator)


def share(structure: Structure, equation: Equation, group: frozenset[int]) -> Scalar:
    """w_G . h_G: how the node's equation weighs the pretension of one child group."""
    return dot(tuple(equation.weights[j] for j in sorted(group)), tuple(structure.h[j] for j in sorted(group)))


def _splits(structure: Structure, equation: Equation, group: frozenset[int]) -> bool:
    scale = max(abs(float(x)) for x in equation.weights)
    return not is_zero(share(structure, equation, group), scale)


def _two_tendon_equations(
    structure: Structure, block: Block, group: frozenset[int], other: frozenset[int]
) -> Iterator[Equation]:
    """Equations with w = -e_i/h_i + e_j/h_j, i in one group and j in the other (always valid)."""
    transposed = tuple(
        tuple(structure.matrix[i][j] for i in block.joints) for j in block.tendons
    )
    position = {j: k for k, j in enumerate(block.tendons)}
    zero = zero_of(structure)
    best: list[Equation] = []
    for i in sorted(group):
        for j in sorted(other):
            w = [zero] * len(block.tendons)
            w[position[i]] = -1 / structure.h[i]
            w[position[j]] = 1 / structure.h[j]
            local = solve(transposed, tuple(w))
            rows = [zero] * structure.n_joints
            for k, joint in enumerate(block.joints):
                rows[joint] = local[k]
            best.append(orient(structure, tuple(rows)))
    fewest = min(len(e.used_rows) for e in best)
    yield from (e for e in best if len(e.used_rows) == fewest)
