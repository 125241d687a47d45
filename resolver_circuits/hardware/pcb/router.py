"""A grid maze router (pure): A* over the two outer layers of a ``Grid``, each multi-pad net
grown as a tree from its first pad; a power connection that finds no room for a wide track
is routed narrow. The searches of the strict router (``ripup``: other nets' copper is a
wall) and of negotiated congestion (``negotiate``: it has a price) differ only in their maps.

Each search first turns the grid into its net's cost map with whole-array numpy operations
(what entering each (layer, cell) costs, infinite where another net's copper is, plus the
grid's congestion history) and the cells where it may drop a via; the A* itself
(``astar``) then reads flat tables.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from resolver_circuits.hardware.pcb.astar import INF, Maps, State, _Search
from resolver_circuits.hardware.pcb.route_grid import BLOCKED, FREE, LAYERS, Bools, Grid

BOTTOM_COST = 1
"""A bottom-layer step costs as much as a top one: the bottom is the ground plane, but the
top pour and the vias of every ground pad stitch its pieces together, and a board whose
signals keep to the top does not route (fully-coupled: 7 nets left at 2, 1 at 1 with
``astar.VIA_COST`` 8 and 1.5 times the gaps)."""
SOFT_COST = 30
"""What crossing another net's track costs the blocker search."""


@dataclass(frozen=True, slots=True)
class NetJob:
    """One net to route: its grid id, whether it is a power net (wide tracks), and each pad
    as its set of (layer, cell) terminals."""

    net: int
    wide: bool
    pads: tuple[frozenset[State], ...]
    plane: bool = False
    """A net of the ground plane: each front-only pad gets a via to the bottom zone."""
    tie: bool = False
    """The plane net again, after the signals: every island of its pour tied to the largest
    piece (``plane``, ``ripup``); an island left is a failure of the plane net."""


@dataclass(frozen=True, slots=True)
class Route:
    """A routed net: its cell paths, each with whether it was routed wide."""

    net: int
    paths: tuple[tuple[tuple[State, ...], bool], ...]


def _shifted(mask: Bools, offset: int) -> Bools:
    """``out[..., i] = mask[..., i + offset]`` (wrapping: only border cells wrap, blocked)."""
    return np.roll(mask, -offset, axis=-1)


def strict_maps(grid: Grid, net: int, wide: bool, soft: bool = False) -> Maps:
    """A net's maps on the grid as it is now: cells taken by another net are walls (the
    blocker search, ``soft``, may cross other nets' tracks, not their pads, at a price)."""
    own = grid.owner
    mine = (own == FREE) | (own == net)
    ok = wide_ok(grid, mine, own, net) if wide else mine
    step = np.array([1.0, BOTTOM_COST])[:, None] + grid.history
    cost = np.where(ok, step, INF)
    if soft:
        crossable = ~mine & ((grid.base == FREE) | (grid.base == net)) & (own >= 0)
        cost = np.where(crossable, step + SOFT_COST, cost)
    return Maps(ok, via_cells(grid, mine), cost)


def wide_ok(grid: Grid, mine: Bools, own: npt.NDArray[np.int32], net: int) -> Bools:
    """Where a wide track's centre may go: its cell and its halo (the four neighbours) free
    of other nets, and the stricter wide keep-out of other nets' pads."""
    loose = mine | (own == BLOCKED)
    ok = mine & ((grid.wide == FREE) | (grid.wide == net))
    for s in (-1, 1, -grid.nx, grid.nx):
        ok &= _shifted(loose, s)
    return np.asarray(ok, dtype=np.bool_)


def via_cells(grid: Grid, mine: Bools) -> Bools:
    """Cells where a net may drop a via: its 3 x 3 block its own (or free) on both layers,
    no pad copper there, no other via within reach."""
    both = mine[0] & mine[1]
    n = grid.nx
    out = both.copy()
    for dy, dx in itertools.product((-1, 0, 1), repeat=2):
        out &= _shifted(both, dy * n + dx)
    return np.asarray(out & ~grid.interior.any(axis=0) & (grid.via_near == 0), dtype=np.bool_)


def usable(mask: Bools, states: set[State]) -> set[State]:
    """The states where ``mask`` (by layer and cell) is true."""
    listed = list(states)
    if not listed:
        return set()
    layer, index = np.array(listed, dtype=np.int64).T
    return {s for s, ok in zip(listed, mask[layer, index].tolist(), strict=True) if ok}


def footprint(grid: Grid, wide: bool, path: list[State]) -> tuple[set[State], list[int]]:
    """The (layer, cell)s a path's copper takes (its cells, a wide path's halo of free
    cells, each via's 3 x 3 block on both layers) and its via cells."""
    n = grid.nx
    block3 = [dy * n + dx for dy in (-1, 0, 1) for dx in (-1, 0, 1)]
    cells: set[State] = set(path)
    vias = [a for (la, a), (lb, _) in itertools.pairwise(path) if la != lb]
    for a in vias:
        cells.update((layer, a + k) for layer in range(LAYERS) for k in block3)
    if wide:
        for layer, index in path:
            for s in (-1, 1, -n, n):
                if grid.base[layer, index + s] == FREE:
                    cells.add((layer, index + s))
    return cells, vias


def commit_path(grid: Grid, net: int, wide: bool, path: list[State]) -> list[int]:
    """Mark a path's copper as the net's on the grid (halo cells only where still free);
    returns its vias."""
    cells, vias = footprint(grid, wide, path)
    on_path = set(path)
    for a in vias:
        grid.add_via(a, net)
    for layer, index in sorted(cells):
        if not wide or (layer, index) in on_path or grid.owner[layer, index] == FREE:
            grid.take(layer, index, net)
    return vias


def _connect(
    grid: Grid,
    job: NetJob,
    sources: set[State],
    targets: frozenset[State] | None,
    searches: dict[bool, _Search],
) -> tuple[list[State], bool] | None:
    """One connection, wide when the job is and there is room, else narrow; committed.
    ``searches`` keeps the job's searches between its connections (by width)."""
    for wide in (True, False) if job.wide else (False,):
        search = searches.get(wide) or _Search(
            grid, job.net, wide, strict_maps(grid, job.net, wide)
        )
        searches[wide] = search
        starts = usable(search.usable, sources) if wide else sources
        path = search.find(starts, targets) if starts else None
        if path is not None:
            search.forget_vias(commit_path(grid, job.net, wide, path))
            for other in [k for k in searches if k != wide]:
                del searches[other]
            return path, wide
    return None


def route_net(grid: Grid, job: NetJob) -> tuple[Route, int]:
    """One net on the grid (committed as it goes): the route and how many of its pads it
    could not reach (for a plane net, pads left without a via)."""
    if job.plane:
        return _route_plane(grid, job)
    paths: list[tuple[tuple[State, ...], bool]] = []
    missed = 0
    searches: dict[bool, _Search] = {}
    tree = set(job.pads[0])
    for pad in job.pads[1:]:
        if tree & pad:
            tree |= pad
            continue
        found = _connect(grid, job, tree, pad, searches)
        if found is None:
            missed += 1
            continue
        paths.append((tuple(found[0]), found[1]))
        tree |= set(found[0]) | pad
    return Route(job.net, tuple(paths)), missed


def _route_plane(grid: Grid, job: NetJob) -> tuple[Route, int]:
    """A via from each front-only pad of the plane net, else a track to another of its pads."""
    paths: list[tuple[tuple[State, ...], bool]] = []
    missed = 0
    searches: dict[bool, _Search] = {}
    for pad in job.pads:
        if any(layer == LAYERS - 1 for layer, _ in pad):
            continue
        found = _connect(grid, job, set(pad), None, searches)
        if found is None:
            others = frozenset().union(*(p for p in job.pads if p is not pad))
            found = _connect(grid, job, set(pad), others, searches)
        if found is None:
            missed += 1
        else:
            paths.append((tuple(found[0]), found[1]))
    return Route(job.net, tuple(paths)), missed
