"""The maze router's search (``hardware.pcb.astar``) on seeded random cost maps: the A* run
in a window around a connection finds the path the whole-grid search finds, windows that
would be left are grown, and a connection with no path gets None; and negotiated
congestion (``hardware.pcb.negotiate``) stalls on a board it cannot settle. Pure Python,
no KiCad: fast."""

from __future__ import annotations

import numpy as np
import pytest

from resolver_circuits.hardware.pcb import astar
from resolver_circuits.hardware.pcb.astar import INF, Maps, State, _Search
from resolver_circuits.hardware.pcb.footprints import Box
from resolver_circuits.hardware.pcb.negotiate import negotiate
from resolver_circuits.hardware.pcb.route_grid import BLOCKED, LAYERS, Grid
from resolver_circuits.hardware.pcb.router import NetJob


def _random_maps(seed: int) -> tuple[Grid, Maps]:
    """A 101 x 81 grid whose cells cost 1, 2 or 5 or are walls (three in ten), with vias
    allowed on a third of the cells at random prices."""
    rng = np.random.default_rng(seed)
    grid = Grid.empty(Box(0.0, 0.0, 50.0, 40.0))
    cost = rng.choice([1.0, 2.0, 5.0, INF], p=[0.4, 0.2, 0.1, 0.3], size=(LAYERS, grid.cells))
    cost[grid.owner == BLOCKED] = INF
    via = (rng.random(grid.cells) < 0.3) & (cost < INF).all(axis=0)
    maps = Maps(cost < INF, via, cost, rng.uniform(4.0, 12.0, grid.cells))
    return grid, maps


def _pairs(grid: Grid, maps: Maps, seed: int, count: int) -> list[tuple[State, State]]:
    """Passable (layer, cell) pairs at most 16 cells apart each way."""
    rng = np.random.default_rng(seed)
    out: list[tuple[State, State]] = []
    while len(out) < count:
        a = int(rng.integers(grid.cells))
        b = a + int(rng.integers(-16, 17)) * grid.nx + int(rng.integers(-16, 17))
        la, lb = (int(k) for k in rng.integers(LAYERS, size=2))
        if 0 <= b < grid.cells and maps.cost[la, a] < INF and maps.cost[lb, b] < INF:
            out.append(((la, a), (lb, b)))
    return out


@pytest.mark.parametrize("seed", [0, 1])
def test_a_search_in_a_window_finds_the_whole_grids_path(
    seed: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Each connection's path (or None) with the windows as the router runs them, against
    the same search on the whole grid at once; some windows must have been left."""
    grid, maps = _random_maps(seed)
    pairs = _pairs(grid, maps, seed, 24)
    for _, (_, b) in pairs[:4]:  # walled in: no path
        maps.cost[:, [b - 1, b + 1, b - grid.nx, b + grid.nx]] = INF
        maps.via[b] = False
    escaped = []
    search_in = astar.Window.search

    def counted(window: astar.Window, *args: object) -> list[State] | None:
        found = search_in(window, *args)  # type: ignore[arg-type]
        escaped.append(found is astar.ESCAPED)
        return found

    monkeypatch.setattr(astar.Window, "search", counted)
    windowed = [_Search(grid, 0, False, maps).find({a}, frozenset({b})) for a, b in pairs]
    monkeypatch.setattr(astar, "WINDOW_MARGIN", 10**6)
    whole = [_Search(grid, 0, False, maps).find({a}, frozenset({b})) for a, b in pairs]
    assert windowed == whole
    assert any(escaped) and not all(escaped)
    assert any(p is None for p in whole) and any(p is not None for p in whole)


def test_a_search_to_any_via_finds_the_whole_grids_path(monkeypatch: pytest.MonkeyPatch) -> None:
    """The ground-plane search (to the bottom layer through any via, no heuristic)."""
    grid, maps = _random_maps(3)
    sources = [a for a, _ in _pairs(grid, maps, 3, 30)]
    windowed = [_Search(grid, 0, False, maps).find({a}, None) for a in sources]
    monkeypatch.setattr(astar, "WINDOW_MARGIN", 10**6)
    whole = [_Search(grid, 0, False, maps).find({a}, None) for a in sources]
    assert windowed == whole and any(p is not None for p in whole)


def _column(grid: Grid, x: int, rows: range, layer: int) -> frozenset[State]:
    return frozenset((layer, y * grid.nx + x) for y in rows)


def _walled() -> Grid:
    """A 21 x 21 grid with a wall down its middle on both layers, open at one cell, and no
    room for a via anywhere (each net keeps to its layer)."""
    grid = Grid.empty(Box(0.0, 0.0, 10.0, 10.0))
    for y in range(grid.ny):
        if y != 10:
            grid.owner[:, y * grid.nx + 10] = BLOCKED
    grid.via_near[:] = 1
    grid.freeze()
    return grid


def test_negotiation_stalls_where_two_nets_need_the_same_only_cell() -> None:
    """Two nets on the front layer that must both cross the wall through its one gap never
    settle: the rounds stall and both jobs are left; one net alone settles at once."""
    rows = range(9, 12)
    jobs = [
        NetJob(net, False, (_column(_walled(), 4, rows, 0), _column(_walled(), 16, rows, 0)))
        for net in (0, 1)
    ]
    both = negotiate(_walled(), jobs)
    assert both.stalled and [j.net for j in both.left] == [0, 1]
    alone = negotiate(_walled(), jobs[:1])
    assert not alone.stalled and not alone.left and list(alone.kept) == [0]
