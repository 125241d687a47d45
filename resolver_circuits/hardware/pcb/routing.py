"""Routing a placed board (pure): the grid from the pads and holes, one ``NetJob`` per net
with two or more pads, the passes of the maze router, and its paths as tracks and vias."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

from resolver_circuits.hardware.pcb.footprints import Box
from resolver_circuits.hardware.pcb.negotiate import negotiate
from resolver_circuits.hardware.pcb.placement import Placed
from resolver_circuits.hardware.pcb.ripup import route_all
from resolver_circuits.hardware.pcb.route_grid import (
    CLEARANCE_MM,
    LAYERS,
    POWER_TRACK_MM,
    TRACK_MM,
    Grid,
)
from resolver_circuits.hardware.pcb.router import NetJob, Route

HOLE_KEEP_MM = 0.8
CORE = 0.7
"""Below 1/sqrt(2): the core of a round pad's box lies inside the circle."""


@dataclass(frozen=True, slots=True)
class Track:
    """A straight copper segment (mm): net name, layer (0 front, 1 back), ends and width."""

    net: str
    layer: int
    x0_mm: float
    y0_mm: float
    x1_mm: float
    y1_mm: float
    width_mm: float


@dataclass(frozen=True, slots=True)
class Via:
    net: str
    x_mm: float
    y_mm: float


@dataclass(frozen=True, slots=True)
class Routing:
    """The tracks and vias of a board and the nets the router could not finish."""

    tracks: tuple[Track, ...]
    vias: tuple[Via, ...]
    unrouted: tuple[str, ...]


def _layers(through: bool) -> tuple[int, ...]:
    return tuple(range(LAYERS)) if through else (0,)


def _grid(outline: Box, placed: list[Placed], holes: list[Box], ids: dict[str, int]) -> Grid:
    grid = Grid.empty(outline)
    pads: list[tuple[Box, tuple[int, ...], int]] = []
    for p in placed:
        nets = {pin.number: pin.net for pin in p.part.pins}
        for pad in p.footprint.pads:
            box = pad.box.moved(p.x_mm, p.y_mm)
            if not pad.plated:
                holes.append(box)
                continue
            net = ids.get(nets.get(pad.number, ""), len(ids) + len(pads) + 1)
            pads.append((box, _layers(pad.through), net))
    for box, layers, net in pads:
        grid.keep_out(box, layers, net)
    for box, layers, net in pads:
        grid.add_interior(box, layers, net)
    for box in holes:
        grid.add_hole(box, HOLE_KEEP_MM)
    grid.freeze()
    return grid


def _jobs(
    grid: Grid, placed: list[Placed], ids: dict[str, int], power: frozenset[str], plane: str
) -> list[NetJob]:
    pads: dict[str, list[frozenset[tuple[int, int]]]] = {}
    for p in placed:
        for pin in p.part.pins:
            pad = p.footprint.pad(pin.number)
            box = pad.box.moved(p.x_mm, p.y_mm)
            cells = frozenset(
                (layer, index) for layer in _layers(pad.through) for index in _terminals(grid, box)
            )
            pads.setdefault(pin.net, []).append(cells)
    jobs = [
        NetJob(ids[net], net in power, _prim(grid, found), net == plane)
        for net, found in pads.items()
        if len(found) > 1 and net != plane
    ]
    jobs.sort(key=lambda j: (len(j.pads), j.net))
    if plane not in pads:
        return jobs
    ground = tuple(pads[plane])
    return [
        NetJob(ids[plane], False, ground, True),
        *jobs,
        NetJob(ids[plane], False, ground, tie=True),
    ]


def _core(box: Box) -> Box:
    """The middle of a pad's box, ``CORE`` of its size: inside the pad whatever its shape
    (a round pad's corners are not copper, nor a rounded rectangle's), so that a track
    ending on one of its cells ends on copper."""
    cx, cy = (box.x0 + box.x1) / 2, (box.y0 + box.y1) / 2
    hx, hy = box.width_mm * CORE / 2, box.height_mm * CORE / 2
    return Box(cx - hx, cy - hy, cx + hx, cy + hy)


def _terminals(grid: Grid, box: Box) -> list[int]:
    """The cells a track may end on in a pad: those in its core, else the one nearest its
    centre."""
    core = [i for i, d in grid.cells_near(_core(box), 1e-9) if d == 0.0]
    if core:
        return core
    cx, cy = (box.x0 + box.x1) / 2, (box.y0 + box.y1) / 2
    inside = [i for i, d in grid.cells_near(box, 1e-9) if d == 0.0]
    return [min(inside, key=lambda i: (math.dist(grid.point(i), (cx, cy)), i))]


def _centre(grid: Grid, pad: frozenset[tuple[int, int]]) -> tuple[float, float]:
    cells = [divmod(i, grid.nx) for _, i in pad]
    return sum(c[1] for c in cells) / len(cells), sum(c[0] for c in cells) / len(cells)


def _prim(
    grid: Grid, pads: list[frozenset[tuple[int, int]]]
) -> tuple[frozenset[tuple[int, int]], ...]:
    """A net's pads in the order a minimum spanning tree (Manhattan, from the first pad)
    reaches them, so each connection joins the tree where it is nearest."""
    centres = [_centre(grid, p) for p in pads]
    order = [0]
    gap = [abs(c[0] - centres[0][0]) + abs(c[1] - centres[0][1]) for c in centres]
    left = set(range(1, len(pads)))
    while left:
        k = min(left, key=lambda j: (gap[j], j))
        left.remove(k)
        order.append(k)
        for j in left:
            d = abs(centres[j][0] - centres[k][0]) + abs(centres[j][1] - centres[k][1])
            gap[j] = min(gap[j], d)
    return tuple(pads[k] for k in order)


def route_board(
    outline: Box,
    placed: list[Placed],
    holes: list[Box],
    power: frozenset[str],
    plane: str,
    give_up: bool = False,
) -> Routing:
    """Route every net of a placed board (deterministic: nets in a fixed order): negotiated
    congestion first, the strict router with rip-up for what it leaves and for the ground
    plane's islands; the ``plane`` net's pads get vias into the bottom ground zone. With
    ``give_up``, a board whose negotiation stalls stops there (the nets it left unrouted):
    the placement is too tight, and another is tried (``board_layout.SPREADS``)."""
    names = sorted({pin.net for p in placed for pin in p.part.pins})
    ids = {name: k for k, name in enumerate(names)}
    grid = _grid(outline, placed, list(holes), ids)
    jobs = _jobs(grid, placed, ids, power, plane)
    negotiated = negotiate(grid, [j for j in jobs if not j.tie])
    if give_up and negotiated.stalled:
        kept = [negotiated.kept[n] for n in sorted(negotiated.kept)]
        return _tracks(kept, negotiated.left, grid, names)
    routes, failed = route_all(grid, jobs, negotiated.kept)
    return _tracks(routes, failed, grid, names)


def _tracks(routes: list[Route], failed: list[NetJob], grid: Grid, names: list[str]) -> Routing:
    tracks: list[Track] = []
    vias: list[Via] = []
    for route in routes:
        for path, wide in route.paths:
            width = POWER_TRACK_MM if wide else TRACK_MM
            t, v = _segments(grid, path, names[route.net], width)
            tracks += t
            vias += v
    unrouted = tuple(sorted(names[j.net] for j in failed))
    return Routing(tuple(tracks), tuple(vias), unrouted)


def _segments(
    grid: Grid, path: tuple[tuple[int, int], ...], net: str, width_mm: float
) -> tuple[list[Track], list[Via]]:
    """A cell path as straight segments (collinear steps merged) and vias."""
    runs: list[list[tuple[int, int]]] = [[path[0]]]
    vias = []
    for a, b in itertools.pairwise(path):
        if a[0] != b[0]:
            vias.append(Via(net, *grid.point(a[1])))
            runs.append([b])
        else:
            runs[-1].append(b)
    tracks = []
    for run in runs:
        cells = [c for _, c in run]
        corners = (
            [cells[0]]
            + [
                cells[k]
                for k in range(1, len(cells) - 1)
                if cells[k] - cells[k - 1] != cells[k + 1] - cells[k]
            ]
            + [cells[-1]]
        )
        for c0, c1 in itertools.pairwise(corners):
            if c0 != c1:
                (x0, y0), (x1, y1) = grid.point(c0), grid.point(c1)
                tracks.append(Track(net, run[0][0], x0, y0, x1, y1, width_mm))
    return tracks, vias


__all__ = ["CLEARANCE_MM", "Routing", "Track", "Via", "route_board"]
