"""The ground plane's islands (pure): where the pours of the plane net can reach once every
signal is routed, and tracks that join a piece of pour cut off from the rest.

The pour of a layer is taken as the plane net's own cells plus the free cells with no other
net's cell among their eight neighbours (two tracks one or two cells apart leave no room for
a pour between them: 0.3 mm clearance each side and 0.25 mm minimum width). Plane vias and
through-hole plane pads join the two layers. Pads of the plane net whose pours are not
joined to the largest piece are tied to it by a track of the plane net, island by island.
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy import ndimage

from resolver_circuits.hardware.pcb.astar import State
from resolver_circuits.hardware.pcb.route_grid import FREE, LAYERS, Bools, Grid, Ints
from resolver_circuits.hardware.pcb.router import NetJob


def _pour(grid: Grid, plane: int, own: Ints) -> Bools:
    """The cells of each layer the plane's pours and copper can cover."""
    other = (own != FREE) & (own != plane)
    n = grid.nx
    near = other.copy()
    for dy, dx in itertools.product((-1, 0, 1), repeat=2):
        near |= np.roll(other, -(dy * n + dx), axis=-1)
    return np.asarray((own == plane) | ((own == FREE) & ~near), dtype=np.bool_)


def pieces(grid: Grid, plane: int, owner: Ints | None = None) -> Ints:
    """The connected pieces of the plane's copper by flat state (front, then back; 0: none),
    with the grid's owners or the given ones."""
    pour = _pour(grid, plane, grid.owner if owner is None else owner)
    joins = np.zeros(grid.cells, dtype=np.bool_)
    joins[sorted(grid.net_vias.get(plane, set()))] = True
    joins |= grid.interior.all(axis=0) & (grid.base[0] == plane)
    stack = np.stack([pour[0], joins & pour[0] & pour[1], pour[1]])
    labels, _ = ndimage.label(stack.reshape(3, grid.ny, grid.nx))
    return np.asarray(labels.reshape(3, -1)[[0, 2]].ravel(), dtype=np.int32)


def _groups(
    labels: Ints, pads: tuple[frozenset[State], ...], cells: int
) -> list[tuple[int, set[int]]]:
    """The pieces the plane pads lie on, each with its pads, the most pads first."""
    by_piece: dict[int, set[int]] = {}
    for k, pad in enumerate(pads):
        piece = max(int(labels[layer * cells + i]) for layer, i in pad)
        by_piece.setdefault(piece, set()).add(k)
    return sorted(by_piece.items(), key=lambda g: (-len(g[1]), min(g[1])))


def next_island(
    grid: Grid, job: NetJob, tried: set[int], owner: Ints | None = None
) -> NetJob | None:
    """The next island of the plane not yet tried (by its first pad), as a job of two
    "pads": the island's pads and the copper of the largest piece a track may end on (its
    pads and vias; a tie ending on the pour alone would dangle); None if none."""
    cells = grid.cells
    labels = pieces(grid, job.net, owner)
    groups = _groups(labels, job.pads, cells)
    islands = [pads for _, pads in groups[1:] if min(pads) not in tried]
    if not islands:
        return None
    tried.add(min(islands[0]))
    piece = groups[0][0]
    vias = {
        (layer, i)
        for i in grid.net_vias.get(job.net, set())
        for layer in range(LAYERS)
        if labels[layer * cells + i] == piece
    }
    main = frozenset(vias).union(*(job.pads[k] for k in groups[0][1]))
    island = frozenset().union(*(job.pads[k] for k in islands[0]))
    return NetJob(job.net, False, (island, main))


def islands_left(grid: Grid, job: NetJob) -> int:
    return len(_groups(pieces(grid, job.net), job.pads, grid.cells)) - 1
