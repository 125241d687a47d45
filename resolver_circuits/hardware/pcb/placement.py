"""Placement by function (pure): each group laid out around its anchor, the groups laid out
on the board (power at the top-left corner, inputs down the left edge, packages in the middle,
outputs down the right edge, the loose row along the bottom).

Inside a group each member takes the free spot nearest the anchor pads it shares nets with
(decoupling capacitors at the power pins, summing-junction parts at the inverting inputs),
searched on a 0.5 mm lattice; courtyards (the footprints' own F.CrtYd) keep a routing gap
between them, never overlap, and connectors' members stay on the board side of them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np
import numpy.typing as npt

from resolver_circuits.circuit.model import GROUND
from resolver_circuits.hardware.pcb.footprints import Box, Footprint, load_footprint
from resolver_circuits.hardware.pcb.groups import Edge, Group, nets_of
from resolver_circuits.hardware.physical import Physical

LATTICE_MM = 0.5
"""The step of the placement search and of every part's position."""
GAP_MM = 2.0
"""Courtyard to courtyard inside a group: room for two tracks between parts."""
ANCHOR_GAP_MM = 2.5
"""Members (but decoupling) to the anchor's courtyard: room for the pins to escape."""
DECOUPLING_GAP_MM = 0.25
GROUP_GAP_MM = 4.0
"""Between groups: a routing channel."""
SEARCH_MM = 40.0


@dataclass(frozen=True, slots=True)
class Spacing:
    """The gaps of one placement (mm): courtyard to courtyard inside a group, members to
    their anchor, and between groups; ``scaled`` grows them all (a board that does not
    route is placed again with more room)."""

    gap_mm: float = GAP_MM
    anchor_gap_mm: float = ANCHOR_GAP_MM
    group_gap_mm: float = GROUP_GAP_MM

    def scaled(self, factor: float) -> Spacing:
        return Spacing(
            _snap(self.gap_mm * factor),
            _snap(self.anchor_gap_mm * factor),
            _snap(self.group_gap_mm * factor),
        )


@dataclass(frozen=True, slots=True)
class Placed:
    """A part on the board: its footprint's origin (mm, KiCad frame), unrotated, front side."""

    part: Physical
    footprint: Footprint
    """The footprint as placed (turned when ``rotation_deg`` is 180)."""
    x_mm: float
    y_mm: float
    rotation_deg: int = 0

    @property
    def courtyard(self) -> Box:
        return self.footprint.courtyard.moved(self.x_mm, self.y_mm)

    def pad_box(self, number: str) -> Box:
        return self.footprint.pad(number).box.moved(self.x_mm, self.y_mm)


def _snap(value_mm: float) -> float:
    return round(value_mm / LATTICE_MM) * LATTICE_MM


def _target(anchor: Placed, part: Physical) -> tuple[float, float]:
    """The mean of the anchor's pads on the part's signal nets (the anchor's centre if none)."""
    nets = nets_of(part) - {GROUND}
    points = []
    for pin in anchor.part.pins:
        if pin.net in nets:
            box = anchor.pad_box(pin.number)
            points.append(((box.x0 + box.x1) / 2, (box.y0 + box.y1) / 2))
    if not points:
        c = anchor.courtyard
        return (c.x0 + c.x1) / 2, (c.y0 + c.y1) / 2
    return sum(p[0] for p in points) / len(points), sum(p[1] for p in points) / len(points)


def _free(box: Box, placed: list[Placed], gap_mm: float, anchor_gap_mm: float) -> bool:
    grown = Box(box.x0 - gap_mm, box.y0 - gap_mm, box.x1 + gap_mm, box.y1 + gap_mm)
    if any(grown.overlaps(p.courtyard) for p in placed[1:]):
        return False
    g = anchor_gap_mm
    return not Box(box.x0 - g, box.y0 - g, box.x1 + g, box.y1 + g).overlaps(placed[0].courtyard)


@cache
def _offsets(side: float, search_mm: float) -> npt.NDArray[np.float64]:
    """Lattice offsets (i, j) within ``search_mm`` by distance (then by position, for a
    fixed order); read-only."""
    steps = int(search_mm / LATTICE_MM)
    span = np.arange(-steps, steps + 1)
    i, j = np.repeat(span, len(span)), np.tile(span, len(span))
    keep = (i * side >= 0) if side != 0 else np.ones(len(i), dtype=np.bool_)
    ki, kj = i[keep], j[keep]
    order = np.lexsort((kj, ki, ki * ki + kj * kj))
    out = np.stack([ki[order], kj[order]], axis=1).astype(np.float64)
    out.flags.writeable = False
    return out


def _spot(
    fp: Footprint,
    target: tuple[float, float],
    placed: list[Placed],
    gaps: tuple[float, float],
    side: float,
) -> tuple[float, float]:
    """The free lattice position nearest ``target`` (courtyard centre), on the anchor's
    board side when ``side`` is +1 (right of it) or -1 (left of it); every candidate of the
    search window tested at once, the window doubled while none is free."""
    c = fp.courtyard
    ox = _snap(target[0] - (c.x0 + c.x1) / 2)
    oy = _snap(target[1] - (c.y0 + c.y1) / 2)
    for search_mm in (SEARCH_MM, 2 * SEARCH_MM, 4 * SEARCH_MM):
        offsets = _offsets(side, search_mm)
        x = ox + offsets[:, 0] * LATTICE_MM
        y = oy + offsets[:, 1] * LATTICE_MM
        x0, y0, x1, y1 = c.x0 + x, c.y0 + y, c.x1 + x, c.y1 + y
        free = np.ones(len(x), dtype=np.bool_)
        for k, p in enumerate(placed):
            g = gaps[1] if k == 0 else gaps[0]
            q = p.courtyard
            free &= ~((x0 - g < q.x1) & (q.x0 < x1 + g) & (y0 - g < q.y1) & (q.y0 < y1 + g))
        if free.any():
            first = int(np.argmax(free))
            return float(x[first]), float(y[first])
    raise AssertionError("no free spot within four times the search window")


def layout_group(group: Group, side: float = 0.0, spacing: Spacing = Spacing()) -> list[Placed]:
    """A group around its anchor at the origin (the loose row: a row from the origin)."""
    if group.anchor is None:
        return _row(group.members, spacing.gap_mm)
    anchor = Placed(group.anchor, load_footprint(group.anchor.footprint), 0.0, 0.0)
    placed = [anchor]
    for part in group.members:
        fp = load_footprint(part.footprint)
        decoupling = part.purpose.startswith("decoupling")
        gaps = (
            (DECOUPLING_GAP_MM, DECOUPLING_GAP_MM)
            if decoupling
            else (spacing.gap_mm, spacing.anchor_gap_mm)
        )
        target = _target(anchor, part)
        x, y = _spot(fp, target, placed, gaps, side)
        placed.append(_facing(Placed(part, fp, x, y), anchor, target, placed, gaps))
    return placed


def _facing(
    part: Placed,
    anchor: Placed,
    target: tuple[float, float],
    placed: list[Placed],
    gaps: tuple[float, float],
) -> Placed:
    """A two-pad part turned so its pad on the anchor's nets faces the target (when the
    turned courtyard is free too)."""
    shared = [pin.number for pin in part.part.pins if pin.net in nets_of(anchor.part) - {GROUND}]
    if len(part.footprint.pads) != 2 or len(shared) != 1:
        return part
    turned = Placed(part.part, part.footprint.turned(), part.x_mm, part.y_mm, 180)

    def gap(p: Placed) -> float:
        b = p.pad_box(shared[0])
        return math.hypot((b.x0 + b.x1) / 2 - target[0], (b.y0 + b.y1) / 2 - target[1])

    if gap(turned) < gap(part) and _free(turned.courtyard, placed, *gaps):
        return turned
    return part


def _row(parts: tuple[Physical, ...], gap_mm: float) -> list[Placed]:
    placed: list[Placed] = []
    x = 0.0
    for part in parts:
        fp = load_footprint(part.footprint)
        placed.append(Placed(part, fp, _snap(x - fp.courtyard.x0), 0.0))
        x = placed[-1].courtyard.x1 + gap_mm
    return placed


def bounds(placed: list[Placed]) -> Box:
    box = placed[0].courtyard
    for p in placed[1:]:
        box = box.union(p.courtyard)
    return box


def _moved(placed: list[Placed], dx_mm: float, dy_mm: float) -> list[Placed]:
    dx, dy = _snap(dx_mm), _snap(dy_mm)
    return [Placed(p.part, p.footprint, p.x_mm + dx, p.y_mm + dy, p.rotation_deg) for p in placed]


def _stack(
    blocks: list[list[Placed]], x_mm: float, y_mm: float, right: bool, gap_mm: float
) -> list[Placed]:
    """Blocks one below the other from ``y_mm``, left-aligned at ``x_mm`` (right-aligned when
    ``right``)."""
    out: list[Placed] = []
    y = y_mm
    for block in blocks:
        b = bounds(block)
        dx = (x_mm - b.x1) if right else (x_mm - b.x0)
        out += _moved(block, dx, y - b.y0)
        y += b.height_mm + gap_mm
    return out


def _shelves(
    blocks: list[list[Placed]], x_mm: float, width_mm: float, gap_mm: float
) -> list[Placed]:
    """Blocks in rows of at most ``width_mm`` (shelf packing), from (x_mm, 0)."""
    out: list[Placed] = []
    x, y, row_h = x_mm, 0.0, 0.0
    for block in blocks:
        b = bounds(block)
        if x > x_mm and x + b.width_mm > x_mm + width_mm:
            x, y, row_h = x_mm, y + row_h + gap_mm, 0.0
        out += _moved(block, x - b.x0, y - b.y0)
        x += b.width_mm + gap_mm
        row_h = max(row_h, b.height_mm)
    return out


def place(groups: tuple[Group, ...], spacing: Spacing = Spacing()) -> list[Placed]:
    """Every part of the board, placed; the content's top-left courtyard corner near (0, 0)."""
    by_edge = {e: [g for g in groups if g.edge is e and (g.anchor or g.members)] for e in Edge}
    left = [layout_group(g, +1.0, spacing) for g in (*by_edge[Edge.POWER], *by_edge[Edge.INPUT])]
    right = [layout_group(g, -1.0, spacing) for g in by_edge[Edge.OUTPUT]]
    middle = [layout_group(g, 0.0, spacing) for g in by_edge[Edge.MIDDLE]]
    gap = spacing.group_gap_mm
    placed = _stack(left, 0.0, 0.0, False, gap)
    x = (bounds(placed).x1 if placed else 0.0) + gap * 2
    area = sum(bounds(b).width_mm * bounds(b).height_mm for b in middle) if middle else 1.0
    width = max(math.sqrt(area) * 1.3, max((bounds(b).width_mm for b in middle), default=1.0))
    placed += _shelves(middle, x, width, gap)
    x = bounds(placed).x1 + gap * 2
    for block in right:
        x = max(x, bounds(placed).x1 + gap * 2 + bounds(block).width_mm)
    placed += _stack(right, x, 0.0, True, gap)
    loose = [layout_group(g, 0.0, spacing) for g in by_edge[Edge.LOOSE]]
    if loose:
        placed += _moved(
            loose[0],
            0.0 - bounds(loose[0]).x0 + x / 4,
            bounds(placed).y1 + gap - bounds(loose[0]).y0,
        )
    return placed
