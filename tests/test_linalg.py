"""The exact linear algebra (integer elimination) against textbook Gauss-Jordan on Fractions."""

from __future__ import annotations

from fractions import Fraction

from hypothesis import given, settings
from hypothesis import strategies as st

from resolver_circuits.core.linalg import dot, null_space, rref

ENTRIES = st.one_of(
    st.just(Fraction(0)),
    st.builds(Fraction, st.integers(-150, 150), st.sampled_from([1, 2, 3, 7, 10, 100, 10_000])),
)
MATRICES = st.integers(1, 6).flatmap(
    lambda n: st.lists(st.lists(ENTRIES, min_size=n, max_size=n), min_size=1, max_size=6)
)


def _gauss_jordan(matrix: list[list[Fraction]]) -> tuple[list[list[Fraction]], list[int]]:
    rows = [list(r) for r in matrix]
    pivots: list[int] = []
    for col in range(len(rows[0])):
        r = len(pivots)
        found = [i for i in range(r, len(rows)) if rows[i][col] != 0]
        if r == len(rows) or not found:
            continue
        rows[r], rows[found[0]] = rows[found[0]], rows[r]
        rows[r] = [x / rows[r][col] for x in rows[r]]
        for i in range(len(rows)):
            if i != r:
                rows[i] = [a - rows[i][col] * b for a, b in zip(rows[i], rows[r], strict=True)]
        pivots.append(col)
    return rows, pivots


@settings(max_examples=150, derandomize=True, deadline=None)
@given(MATRICES)
def test_rref_is_the_textbook_rref(matrix: list[list[Fraction]]) -> None:
    assert rref(matrix) == _gauss_jordan(matrix)


@settings(max_examples=60, derandomize=True, deadline=None)
@given(MATRICES)
def test_null_vectors_are_exact_null_vectors(matrix: list[list[Fraction]]) -> None:
    for vector in null_space(matrix):
        assert all(dot(row, vector) == 0 for row in matrix)


@settings(max_examples=150, derandomize=True, deadline=None)
@given(st.integers(0, 8).flatmap(lambda n: st.tuples(*[st.tuples(ENTRIES, ENTRIES)] * n)))
def test_dot_is_the_exact_sum_of_products(pairs: tuple[tuple[Fraction, Fraction], ...]) -> None:
    a, b = [x for x, _ in pairs], [y for _, y in pairs]
    assert dot(a, b) == sum((x * y for x, y in pairs), Fraction(0))
    assert isinstance(dot(a, b), Fraction)
