"""Choosing a node's equation: the combination of structure rows that resolves one split.

For a node over tendons S = L u R, any w supported on S with w.h = 0 and w_L.h_L != 0 works
(docs/theory.md, section 2); c solves ``A^T c = w``. Like the paper, we look for the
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

import numpy as np

from resolver_circuits.core.linalg import Matrix, Scalar, Vector, dot, is_zero, null_space, solve
from resolver_circuits.core.structure import Block, Structure

#: Row subsets examined per split before falling back to the two-tendon weight.
SUBSET_BUDGET = 250
#: Equations kept per split (the sparsest; the reducer picks the one with fewest terms).
MAX_CANDIDATES = 8


@dataclass(frozen=True, slots=True)
class Equation:
    """``weights . F = rows . t``, oriented so the last row used enters with a + sign."""

    rows: Vector
    weights: Vector
    used_rows: tuple[int, ...]


class EquationFinder:
    """Finds node equations for the splits of one block (precomputes what all splits share)."""

    def __init__(self, structure: Structure, block: Block) -> None:
        self.structure = structure
        self.block = block
        self.zero: Scalar = Fraction(0) if structure.exact else 0.0
        self._array = structure.as_array()
        self._inverse = _transposed_pseudo_inverse(structure, block)

    def candidates(self, group: frozenset[int], other: frozenset[int]) -> list[Equation]:
        """The sparsest equations (fewest rows) that resolve ``group | other``; never empty."""
        outside = [j for j in self.block.tendons if j not in group | other]
        found: list[Equation] = []
        budget = SUBSET_BUDGET
        for size in range(1, len(self.block.joints) + 1):
            budget -= comb(len(self.block.joints), size)
            if budget < 0:
                break
            for subset in self._rank_deficient(size, outside):
                equation = self._from_rows(subset, outside)
                if equation is not None and self._splits(equation, group):
                    found.append(equation)
            if found:
                return found[:MAX_CANDIDATES]
        return list(self._two_tendon_equations(group, other))[:MAX_CANDIDATES]

    def _rank_deficient(self, size: int, outside: list[int]) -> Iterator[tuple[int, ...]]:
        """The row subsets of ``size`` whose rows restricted to ``outside`` have rank size - 1
        in floating point (one stacked rank computation; ``_from_rows`` checks exactly)."""
        subsets = list(combinations(self.block.joints, size))
        if not outside:
            yield from subsets
            return
        stacked = self._array[np.ix_(range(self._array.shape[0]), outside)][np.array(subsets)]
        ranks = np.linalg.matrix_rank(stacked)
        yield from (subset for subset, r in zip(subsets, ranks, strict=True) if r == size - 1)

    def _from_rows(self, subset: tuple[int, ...], outside: list[int]) -> Equation | None:
        """The combination of exactly these rows that vanishes on ``outside``, if it is unique
        (the rows' rank on ``outside`` already checked by ``_rank_deficient``)."""
        if not outside:
            return self.orient(self._unit_rows(subset)) if len(subset) == 1 else None
        constraints: Matrix = tuple(
            tuple(self.structure.matrix[i][j] for i in subset) for j in outside
        )
        basis = null_space(constraints)
        if len(basis) != 1:
            return None
        scale = max(abs(float(x)) for x in basis[0])
        if any(is_zero(x, scale) for x in basis[0]):
            return None
        rows = [self.zero] * self.structure.n_joints
        for i, x in zip(subset, basis[0], strict=True):
            rows[i] = x
        return self.orient(tuple(rows))

    def _unit_rows(self, subset: tuple[int, ...]) -> Vector:
        return tuple(self.zero + (1 if i in subset else 0) for i in range(self.structure.n_joints))

    def orient(self, rows: Vector) -> Equation:
        """Scale c to the paper's form (primitive integers for paper-style structures, else
        max |c| = 1, exact where the structure is), last row positive."""
        scale = max(abs(float(x)) for x in rows)
        used = tuple(i for i, x in enumerate(rows) if not is_zero(x, scale))
        factor: Scalar
        if self.structure.paper_style:
            factor = _primitive_factor(rows)
        elif self.structure.exact:
            factor = 1 / max(abs(Fraction(x)) for x in rows)
        else:
            factor = 1.0 / scale
        if rows[used[-1]] < 0:
            factor = -factor
        rows = tuple(x * factor if i in used else self.zero for i, x in enumerate(rows))
        matrix = self.structure.matrix
        weights = tuple(
            dot(rows, tuple(row[j] for row in matrix)) for j in range(self.structure.n_tendons)
        )
        return Equation(rows, weights, used)

    def share(self, equation: Equation, group: frozenset[int]) -> Scalar:
        """w_G . h_G: how the node's equation weighs the pretension of one child group."""
        order = sorted(group)
        return dot(
            tuple(equation.weights[j] for j in order), tuple(self.structure.h[j] for j in order)
        )

    def _splits(self, equation: Equation, group: frozenset[int]) -> bool:
        scale = max(abs(float(x)) for x in equation.weights)
        return not is_zero(self.share(equation, group), scale)

    def _two_tendon_equations(
        self, group: frozenset[int], other: frozenset[int]
    ) -> Iterator[Equation]:
        """Equations with w = -e_i/h_i + e_j/h_j, i in one group, j in the other (always valid)."""
        h, columns = self.structure.h, {j: k for k, j in enumerate(self.block.tendons)}
        options = []
        for i in sorted(group):
            for j in sorted(other):
                local = [-row[columns[i]] / h[i] + row[columns[j]] / h[j] for row in self._inverse]
                rows = [self.zero] * self.structure.n_joints
                for k, joint in enumerate(self.block.joints):
                    rows[joint] = local[k]
                options.append(self.orient(tuple(rows)))
        fewest = min(len(e.used_rows) for e in options)
        yield from (e for e in options if len(e.used_rows) == fewest)


def _transposed_pseudo_inverse(structure: Structure, block: Block) -> Matrix:
    """G (k x (k+1)) with ``c = G w`` solving ``A_b^T c = w`` for every w in the row space."""
    sub = tuple(tuple(structure.matrix[i][j] for j in block.tendons) for i in block.joints)
    if not structure.exact:
        return tuple(
            tuple(float(x) for x in row) for row in np.linalg.pinv(np.array(sub, dtype=float).T)
        )
    gram = tuple(tuple(dot(a, b) for b in sub) for a in sub)  # A A^T, invertible (rank k)
    columns = [solve(gram, col) for col in zip(*sub, strict=True)]  # (A A^T)^-1 A, by column
    return tuple(tuple(col[r] for col in columns) for r in range(len(block.joints)))


def _primitive_factor(rows: Vector) -> Fraction:
    fractions = [Fraction(x) for x in rows if x != 0]
    denominator = lcm(*(f.denominator for f in fractions))
    numerator = gcd(*(int(f * denominator) for f in fractions))
    return Fraction(denominator, numerator)
