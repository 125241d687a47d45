"""The crossing table's pattern choice, against a plain argmax written out here."""

from __future__ import annotations

import numpy as np

from resolver_circuits.spice.mna import MARGIN_TOL_V
from resolver_circuits.validation.crossing_table import _picked, _reduced


def test_each_board_takes_the_first_pattern_of_largest_least_margin_or_largest_error() -> None:
    rng = np.random.default_rng(5)
    patterns, tendons, boards = 12, 3, 400
    least = rng.normal(0.0, 1e-4, (patterns, boards)).astype(np.float32)
    least[3, :50] = least[4, :50]  # ties: the first pattern wins
    least[6:9, 100:150] = -1.0  # no consistent pattern at the second point for these boards
    errors = rng.normal(0.0, 1.0, (patterns, tendons, boards)).astype(np.float32)
    groups = np.array([[0, 1, 2], [6, 7, 8], [3, 4, 5]])
    got = _picked(least, errors, groups)
    for c, members in enumerate(groups):
        for b in range(boards):
            margins = least[members, b]
            k = int(np.argmax(margins))
            if margins[k] < -MARGIN_TOL_V:
                k = int(np.argmax(np.abs(errors[members, :, b]).max(axis=1)))
            np.testing.assert_array_equal(got[c, :, b], errors[members[k], :, b])


def test_runs_are_reduced_over_their_members() -> None:
    rows = np.arange(24, dtype=np.float32).reshape(6, 4)[::-1].copy()
    members = np.array([[0, 2], [1, 5]])
    np.testing.assert_array_equal(
        _reduced(rows, members, np.minimum), np.minimum(rows[[0, 1]], rows[[2, 5]])
    )
