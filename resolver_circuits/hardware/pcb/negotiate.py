"""Negotiated congestion (pure): PathFinder (McMurchie and Ebeling, FPGA 1995) on the
routing grid.

Every net is routed as if alone, other nets' tracks passable at a price: a (layer, cell)
that k other nets use costs (step + history) * (1 + present * k). After each round the
cells still shared get a higher history cost, the present factor grows, and only the nets
on shared cells are routed again, until no cell is shared (or ``ITERATIONS``). Pads and
their keep-outs stay walls for other nets, and vias keep their spacing, so a round without
shared cells is a legal routing. Once settled, every island of the ground pour (``plane``)
is tied to its largest piece by a track routed the same way, and the rounds settle again
with the plane fixed (the others move). The nets still sharing at the end are taken out and
left to the strict router with rip-up (``ripup.route_all``) on the grid of the others.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from resolver_circuits.hardware.pcb.astar import INF, VIA_COST, Maps, State, _Search
from resolver_circuits.hardware.pcb.plane import next_island
from resolver_circuits.hardware.pcb.route_grid import FREE, LAYERS, Grid, Ints
from resolver_circuits.hardware.pcb.router import (
    BOTTOM_COST,
    NetJob,
    Route,
    footprint,
    usable,
    via_cells,
    wide_ok,
)

ITERATIONS = 40
PRESENT_START = 0.5
PRESENT_GROWTH = 2.0
HISTORY_STEP = 1.0
STALL_ROUNDS = 8
"""Rounds without fewer shared cells than ever after which the rounds stop: a placement
that settles makes a new low every round or two (one-dof, pseudo-triangular and
fully-coupled, measured), one that does not hovers at a few cells (routing-n5 and n6 at
gaps x 1: 5 to 7 shared cells for 10 rounds)."""
TIE_ROUNDS = 4
"""Settle, tie the plane's islands, settle again: at most this many times."""


@dataclass
class _Usage:
    """Which nets use which cells (mutable while the rounds run)."""

    count: Ints
    cells: dict[int, set[State]] = field(default_factory=dict)
    routes: dict[int, Route] = field(default_factory=dict)
    missed: dict[int, int] = field(default_factory=dict)
    flat: dict[int, np.ndarray] = field(default_factory=dict)
    """Each net's cells as flat indices into ``count`` (kept while its cells are)."""

    def add(self, net: int, cells: set[State]) -> None:
        self.cells.setdefault(net, set()).update(cells)
        self.flat.pop(net, None)

    def place(self, net: int) -> None:
        layer, index = _arrays(self.cells.get(net, set()))
        np.add.at(self.count, (layer, index), 1)

    def remove(self, net: int) -> None:
        layer, index = _arrays(self.cells.pop(net, set()))
        self.flat.pop(net, None)
        np.add.at(self.count, (layer, index), -1)

    def flat_cells(self, net: int) -> np.ndarray:
        if net not in self.flat:
            layer, index = _arrays(self.cells[net])
            self.flat[net] = layer * self.count.shape[1] + index
        return self.flat[net]


def _arrays(cells: set[State]) -> tuple[np.ndarray, np.ndarray]:
    if not cells:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    layer, index = np.array(sorted(cells), dtype=np.int64).T
    return layer, index


def _maps(grid: Grid, usage: _Usage, net: int, wide: bool, present: float) -> Maps:
    """The net's maps: pads of other nets are walls, other nets' tracks cost more the more
    nets share them (the net's own use is taken out before it is routed again)."""
    base = grid.base
    mine = (base == FREE) | (base == net)
    ok = wide_ok(grid, mine, base, net) if wide else mine
    shared = usage.count.astype(np.float64)
    if wide:
        n = grid.nx
        for s in (-1, 1, -n, n):
            shared = np.maximum(shared, np.roll(usage.count, -s, axis=-1))
    step = np.array([1.0, BOTTOM_COST])[:, None] + grid.history
    cost = np.where(ok, step * (1.0 + present * shared), INF)
    block = usage.count.max(axis=0)
    n = grid.nx
    around = block.copy()
    for k in (-n - 1, -n, -n + 1, -1, 1, n - 1, n, n + 1):
        around = np.maximum(around, np.roll(block, -k))
    via_cost = VIA_COST * (1.0 + present * around)
    return Maps(ok, via_cells(grid, mine), cost, via_cost)


def _route(grid: Grid, usage: _Usage, job: NetJob, present: float) -> None:
    """One net routed on the maps of the moment, its use recorded."""
    searches: dict[bool, _Search] = {}
    paths: list[tuple[tuple[State, ...], bool]] = []
    missed = 0
    pads = [p for p in job.pads if not (job.plane and any(la == LAYERS - 1 for la, _ in p))]
    tree: set[State] = set() if job.plane else set(job.pads[0])
    for pad in pads if job.plane else pads[1:]:
        if tree & pad and not job.plane:
            tree |= pad
            continue
        starts = set(pad) if job.plane else tree
        found = _connect(grid, usage, job, present, searches, starts, None if job.plane else pad)
        if found is None:
            missed += 1
            continue
        path, wide = found
        cells, vias = footprint(grid, wide, path)
        usage.add(job.net, cells)
        for a in vias:
            grid.add_via(a, job.net)
        for search in searches.values():
            search.forget_vias(vias)
        paths.append((tuple(path), wide))
        if not job.plane:
            tree |= set(path) | pad
    usage.routes[job.net] = Route(job.net, tuple(paths))
    usage.missed[job.net] = missed
    usage.place(job.net)


def _connect(
    grid: Grid,
    usage: _Usage,
    job: NetJob,
    present: float,
    searches: dict[bool, _Search],
    sources: set[State],
    targets: frozenset[State] | None,
) -> tuple[list[State], bool] | None:
    """One connection of the job, wide when it is a power job and there is room; the path
    and its width, or None."""
    for wide in (True, False) if job.wide else (False,):
        if wide not in searches:
            maps = _maps(grid, usage, job.net, wide, present)
            searches[wide] = _Search(grid, job.net, wide, maps)
        search = searches[wide]
        starts = usable(search.usable, sources) if wide else sources
        path = search.find(starts, targets) if starts else None
        if path is not None:
            return path, wide
    return None


def _rip(grid: Grid, usage: _Usage, net: int) -> None:
    usage.remove(net)
    grid.unroute(net)
    usage.routes.pop(net, None)
    usage.missed.pop(net, None)


def _sharing(usage: _Usage) -> list[int]:
    """The nets on a cell another net uses too."""
    shared = (usage.count > 1).ravel()
    return sorted(net for net in usage.cells if shared[usage.flat_cells(net)].any())


def _settle(
    grid: Grid,
    usage: _Usage,
    by_net: dict[int, NetJob],
    present: float,
    fixed: frozenset[int],
) -> tuple[float, bool]:
    """Rounds until no cell is shared (or ``ITERATIONS``, or ``STALL_ROUNDS`` without fewer
    shared cells than ever: stalled); the present factor reached and whether it stalled. The
    ``fixed`` nets are not routed again (the plane once it has ties: the others move)."""
    fewest, since = grid.cells * LAYERS, 0
    for _ in range(ITERATIONS):
        sharing = _sharing(usage)
        if not sharing:
            return present, False
        shared = usage.count > 1
        count = int(shared.sum())
        fewest, since = (count, 0) if count < fewest else (fewest, since + 1)
        if since >= STALL_ROUNDS:
            return present, True
        grid.history[shared] += HISTORY_STEP
        present *= PRESENT_GROWTH
        movable = [n for n in sharing if n not in fixed] or sharing
        for net in movable:
            _rip(grid, usage, net)
            _route(grid, usage, by_net[net], present)
    return present, False


def _owners(grid: Grid, usage: _Usage) -> Ints:
    """The grid's owners with every net's use on it (the last net wins a shared cell)."""
    owner = grid.base.copy()
    for net, cells in sorted(usage.cells.items()):
        layer, index = _arrays(cells)
        owner[layer, index] = net
    return owner


def _tie(grid: Grid, usage: _Usage, plane: NetJob, present: float) -> bool:
    """Tracks of the plane net from each island of its pour to the largest piece, routed
    like any connection (other nets' tracks passable at a price, so that the next rounds
    move them out of the way); whether any was added."""
    tried: set[int] = set()
    added = False
    while (island := next_island(grid, plane, tried, _owners(grid, usage))) is not None:
        own = usage.cells.get(plane.net, set())
        layer, index = _arrays(own)
        np.add.at(usage.count, (layer, index), -1)  # the plane's own copper costs it nothing
        maps = _maps(grid, usage, plane.net, False, present)
        np.add.at(usage.count, (layer, index), 1)
        path = _Search(grid, plane.net, False, maps).find(set(island.pads[0]), island.pads[1])
        if path is None:
            continue
        cells, vias = footprint(grid, False, path)
        new_layer, new_index = _arrays(cells - own)
        np.add.at(usage.count, (new_layer, new_index), 1)
        usage.add(plane.net, cells)
        for a in vias:
            grid.add_via(a, plane.net)
        old = usage.routes[plane.net].paths
        usage.routes[plane.net] = Route(plane.net, (*old, (tuple(path), False)))
        added = True
    return added


@dataclass(frozen=True, slots=True)
class Negotiated:
    """What negotiation routed (the routes that share no cell, their copper and vias
    committed to the grid), the jobs left (a pad unreached or a cell still shared at the
    end), and whether its rounds stalled (``STALL_ROUNDS``)."""

    kept: dict[int, Route]
    left: list[NetJob]
    stalled: bool


def negotiate(grid: Grid, jobs: list[NetJob]) -> Negotiated:
    """The jobs (signal and plane, not the tie) routed by negotiated congestion."""
    usage = _Usage(np.zeros((LAYERS, grid.cells), dtype=np.int32))
    by_net = {j.net: j for j in jobs}
    present = PRESENT_START
    for job in jobs:
        _route(grid, usage, job, present)
    plane = next((j for j in jobs if j.plane), None)
    present, stalled = _settle(grid, usage, by_net, present, frozenset())
    for _ in range(TIE_ROUNDS if plane else 0):
        if plane is None or stalled or not _tie(grid, usage, plane, present):
            break
        present, stalled = _settle(grid, usage, by_net, present, frozenset({plane.net}))
    left = set(_sharing(usage)) | {n for n, m in usage.missed.items() if m}
    for net in sorted(left):
        _rip(grid, usage, net)
    for net, cells in sorted(usage.cells.items()):
        for layer, index in sorted(cells):
            grid.take(layer, index, net)
    kept = {n: usage.routes[n] for n in sorted(usage.routes) if n not in left}
    return Negotiated(kept, [by_net[n] for n in sorted(left)], stalled)
