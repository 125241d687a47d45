"""The routing grid (pure): 0.5 mm cells on the two outer copper layers, each cell owned by
a net, free, or blocked, so that any two nets' copper keeps KiCad's clearance by construction.

A cell belongs to a net when it lies inside one of the net's pads or within ``KEEP_MM`` of
one (tracks of other nets stay out), or when a track, a wide track's halo or a via's 3 x 3
block of that net covers it. Tracks move only between 4-neighbours, so two nets' track
centres are at least one pitch (0.5 mm) apart: 0.25 mm tracks leave 0.25 mm > 0.2 mm.

The maps are numpy arrays indexed ``[layer, iy * nx + ix]``, so that a search can turn them
into its net's cost map in a few whole-array operations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from resolver_circuits.hardware.pcb.footprints import Box

PITCH_MM = 0.5
CLEARANCE_MM = 0.2
TRACK_MM = 0.25
POWER_TRACK_MM = 0.5
VIA_MM, VIA_DRILL_MM = 0.6, 0.3
EDGE_MM = 0.8
"""Copper to the board edge."""
FREE, BLOCKED = -1, -2
LAYERS = 2
VIA_REACH = 2
"""No two via drills closer than this many cells (centre to centre)."""

Ints = npt.NDArray[np.int32]
Floats = npt.NDArray[np.float64]
Bools = npt.NDArray[np.bool_]


def keep_mm(half_width_mm: float) -> float:
    """How far a track centre stays from another net's pad: half the track, the clearance,
    and the sag of a 0.5 mm step past a pad corner."""
    reach = half_width_mm + CLEARANCE_MM
    return math.sqrt(reach * reach + (PITCH_MM / 2) ** 2) + 0.01


KEEP_MM = keep_mm(TRACK_MM / 2)
WIDE_KEEP_MM = keep_mm(POWER_TRACK_MM / 2)


def _none() -> Ints:
    return np.zeros((0, 0), dtype=np.int32)


@dataclass
class Grid:
    """Cell owners by layer; ``wide`` is the stricter owner map that power tracks also obey.
    Mutable while one routing pass runs."""

    origin_x_mm: float
    origin_y_mm: float
    nx: int
    ny: int
    owner: Ints = field(default_factory=_none)
    wide: Ints = field(default_factory=_none)
    interior: Bools = field(default_factory=lambda: np.zeros((0, 0), dtype=np.bool_))
    """Cells inside a pad's copper, by layer (no via there)."""
    base: Ints = field(default_factory=_none)
    """The owners before any track: pads and keep-outs (``freeze``)."""
    via_near: Ints = field(default_factory=_none)
    """How many vias lie within ``VIA_REACH`` cells of each cell (a new via needs 0)."""
    history: Floats = field(default_factory=lambda: np.zeros((0, 0)))
    """The congestion history by (layer, cell): what routing there costs on top of a step,
    raised where nets were found fighting for the cell (negotiated congestion)."""
    vias: set[int] = field(default_factory=set)
    claimed: dict[int, set[tuple[int, int]]] = field(default_factory=dict)
    """The (layer, cell)s each net's tracks, halos and via blocks took."""
    net_vias: dict[int, set[int]] = field(default_factory=dict)

    @property
    def cells(self) -> int:
        return self.nx * self.ny

    def freeze(self) -> None:
        """Record the pads' owners: ``unroute`` restores them."""
        self.base = self.owner.copy()

    def take(self, layer: int, index: int, net: int) -> None:
        self.owner[layer, index] = net
        self.claimed.setdefault(net, set()).add((layer, index))

    def add_via(self, index: int, net: int) -> None:
        self.vias.add(index)
        self.net_vias.setdefault(net, set()).add(index)
        self._count_via(index, 1)

    def _count_via(self, index: int, delta: int) -> None:
        iy, ix = divmod(index, self.nx)
        r = VIA_REACH
        window = self.via_near.reshape(self.ny, self.nx)[
            max(iy - r, 0) : iy + r + 1, max(ix - r, 0) : ix + r + 1
        ]
        window += delta

    def unroute(self, net: int) -> None:
        """Remove a net's tracks and vias (its pads stay)."""
        cells = self.claimed.pop(net, set())
        if cells:
            layer, index = np.array(sorted(cells), dtype=np.int64).T
            self.owner[layer, index] = self.base[layer, index]
        for via in self.net_vias.pop(net, set()):
            self.vias.discard(via)
            self._count_via(via, -1)

    @classmethod
    def empty(cls, outline: Box) -> Grid:
        nx = int(outline.width_mm / PITCH_MM) + 1
        ny = int(outline.height_mm / PITCH_MM) + 1
        grid = cls(outline.x0, outline.y0, nx, ny)
        owner = np.full((LAYERS, ny, nx), FREE, dtype=np.int32)
        edge = math.ceil(EDGE_MM / PITCH_MM)
        owner[:, :edge, :] = owner[:, -edge:, :] = BLOCKED
        owner[:, :, :edge] = owner[:, :, -edge:] = BLOCKED
        grid.owner = owner.reshape(LAYERS, nx * ny)
        grid.wide = np.full((LAYERS, nx * ny), FREE, dtype=np.int32)
        grid.interior = np.zeros((LAYERS, nx * ny), dtype=np.bool_)
        grid.via_near = np.zeros(nx * ny, dtype=np.int32)
        grid.history = np.zeros((LAYERS, nx * ny))
        return grid

    def point(self, index: int) -> tuple[float, float]:
        iy, ix = divmod(index, self.nx)
        return self.origin_x_mm + ix * PITCH_MM, self.origin_y_mm + iy * PITCH_MM

    def cells_near(self, box: Box, reach_mm: float) -> list[tuple[int, float]]:
        """Cells within ``reach_mm`` of a box, with their distance to it (0 inside)."""
        ix0 = max(0, math.floor((box.x0 - reach_mm - self.origin_x_mm) / PITCH_MM))
        iy0 = max(0, math.floor((box.y0 - reach_mm - self.origin_y_mm) / PITCH_MM))
        ix1 = min(self.nx - 1, math.ceil((box.x1 + reach_mm - self.origin_x_mm) / PITCH_MM))
        iy1 = min(self.ny - 1, math.ceil((box.y1 + reach_mm - self.origin_y_mm) / PITCH_MM))
        out = []
        for iy in range(iy0, iy1 + 1):
            y = self.origin_y_mm + iy * PITCH_MM
            dy = max(box.y0 - y, y - box.y1, 0.0)
            for ix in range(ix0, ix1 + 1):
                x = self.origin_x_mm + ix * PITCH_MM
                d = math.hypot(max(box.x0 - x, x - box.x1, 0.0), dy)
                if d < reach_mm:
                    out.append((iy * self.nx + ix, d))
        return out

    @staticmethod
    def claim(table: Ints, layer: int, index: int, net: int) -> None:
        """A cell for ``net``; a cell two nets claim is blocked for both."""
        current = int(table[layer, index])
        if current == FREE:
            table[layer, index] = net
        elif current != net:
            table[layer, index] = BLOCKED

    def keep_out(self, box: Box, layers: tuple[int, ...], net: int) -> None:
        """Cells near a pad: other nets' tracks keep out (first, for every pad)."""
        for layer in layers:
            for index, _ in self.cells_near(box, KEEP_MM):
                self.claim(self.owner, layer, index, net)
            for index, _ in self.cells_near(box, WIDE_KEEP_MM):
                self.claim(self.wide, layer, index, net)

    def add_interior(self, box: Box, layers: tuple[int, ...], net: int) -> None:
        """A pad's copper: its cells are its net's (after every pad's keep-out)."""
        for layer in layers:
            for index, d in self.cells_near(box, 1e-9):
                if d == 0.0:
                    self.owner[layer, index] = net
                    self.interior[layer, index] = True

    def add_hole(self, box: Box, reach_mm: float) -> None:
        for layer in range(LAYERS):
            for index, _ in self.cells_near(box, reach_mm):
                self.owner[layer, index] = BLOCKED
