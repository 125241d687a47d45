"""Shared helpers: the paper's structures and random controllable structures."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from resolver_circuits import Structure, builtin
from resolver_circuits.spec import BUILTINS

PAPER = {name: builtin(name).structure for name in BUILTINS}


@st.composite
def controllable_structures(draw: st.DrawFn, max_joints: int = 12) -> Structure:
    """A random controllable structure: integer or real, random positive h and radii."""
    n = draw(st.integers(1, max_joints))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    radii = rng.uniform(0.003, 0.05, n).tolist()
    if draw(st.booleans()):
        h = rng.integers(1, 4, n + 1)
        h[rng.integers(n + 1)] = 1
        pivot = int(np.flatnonzero(h == 1)[0])
        rows = rng.integers(-2, 3, (n, n + 1))
        rows[:, pivot] = 0
        rows[:, pivot] = -(rows @ h)
        matrix: list[list[int]] | list[list[float]] = rows.tolist()
    else:
        h_real = rng.uniform(0.2, 1.0, n + 1)
        raw = rng.normal(size=(n, n + 1))
        matrix = (raw - np.outer(raw @ h_real, h_real) / (h_real @ h_real)).tolist()
    try:
        return Structure(matrix, radii)
    except ValueError:
        from hypothesis import assume

        assume(False)
        raise


@st.composite
def routing_structures(draw: st.DrawFn, max_joints: int = 8) -> Structure:
    """A random tendon routing like the paper's: entries -1, 0, +1, h in {1, 2}, random radii."""
    n = draw(st.integers(1, max_joints))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    h = rng.integers(1, 3, n + 1)
    h[0] = 1
    rows: list[np.ndarray] = []
    for _ in range(5000):
        row = rng.integers(-1, 2, n + 1)
        row[0] = 0
        row[0] = -(row @ h)
        if abs(row[0]) <= 1 and np.any(row):
            rows.append(row)
        if len(rows) == n:
            break
    from hypothesis import assume

    assume(len(rows) == n)
    try:
        return Structure(np.array(rows).tolist(), rng.uniform(0.003, 0.05, n).tolist())
    except ValueError:
        assume(False)
        raise
