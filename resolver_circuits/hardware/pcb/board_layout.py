"""The whole board (pure): parts grouped and placed, the outline sized to them with four
mounting holes in its corners, and the routing; ``Layout`` is what the pcbnew edge builds."""

from __future__ import annotations

from dataclasses import dataclass

from resolver_circuits.circuit.model import GROUND, VCC, VEE
from resolver_circuits.hardware.assembly import Board
from resolver_circuits.hardware.pcb.footprints import Box
from resolver_circuits.hardware.pcb.groups import Edge, group_parts, nets_of
from resolver_circuits.hardware.pcb.placement import Placed, Spacing, bounds, place
from resolver_circuits.hardware.pcb.routing import Routing, route_board
from resolver_circuits.hardware.physical import physical_parts

MARGIN_MM = 8.0
"""Content to board edge: room for the M3 holes in the corners."""
HOLE_INSET_MM = 4.0
HOLE_DIAMETER_MM = 3.2
HOLE_FOOTPRINT = "MountingHole:MountingHole_3.2mm_M3"
ORIGIN_MM = (30.0, 30.0)
"""The board's top-left corner on KiCad's page."""
LAYER_COUNTS = (2, 4)
SPREADS = (1.0, 1.5, 2.0)
"""The placement gaps tried in turn (``Spacing.scaled``) until a board routes completely."""


@dataclass(frozen=True, slots=True)
class Layout:
    """A placed and routed board: name, copper layers, outline, parts, hole centres, the
    power nets (wide tracks), the ground-plane net and the routing."""

    name: str
    layers: int
    outline: Box
    placed: tuple[Placed, ...]
    holes: tuple[tuple[float, float], ...]
    power_nets: tuple[str, ...]
    plane: str
    routing: Routing
    spread: float = 1.0
    """The factor of the placement gaps this layout was made with (``SPREADS``)."""


def power_nets(board: Board, placed: list[Placed]) -> frozenset[str]:
    """The rails and every net of a power connector, but ground (a plane)."""
    groups = [p for p in placed if p.part.purpose.lower().startswith(Edge.POWER.value)]
    nets = {VCC, VEE}.union(*(nets_of(p.part) for p in groups if p.part.kind.value == "connector"))
    return frozenset(board.net(n) for n in nets) - {GROUND}


def _outline(placed: list[Placed]) -> tuple[Box, list[Placed]]:
    """The outline around the content and the parts moved so it starts at ``ORIGIN_MM``."""
    content = bounds(placed)
    dx = ORIGIN_MM[0] + MARGIN_MM - content.x0
    dy = ORIGIN_MM[1] + MARGIN_MM - content.y0
    dx, dy = round(dx * 2) / 2, round(dy * 2) / 2
    moved = [Placed(p.part, p.footprint, p.x_mm + dx, p.y_mm + dy, p.rotation_deg) for p in placed]
    c = content.moved(dx, dy)
    outline = Box(ORIGIN_MM[0], ORIGIN_MM[1], round(c.x1 + MARGIN_MM), round(c.y1 + MARGIN_MM))
    return outline, moved


def holes_of(outline: Box) -> tuple[tuple[float, float], ...]:
    i = HOLE_INSET_MM
    return (
        (outline.x0 + i, outline.y0 + i),
        (outline.x1 - i, outline.y0 + i),
        (outline.x0 + i, outline.y1 - i),
        (outline.x1 - i, outline.y1 - i),
    )


def layout_board(board: Board, layers: int = 2) -> Layout:
    """Place and route a board (``board_of_build(..., extras=True)``); a board that does not
    route completely is placed again with more room (``SPREADS``), and the first complete
    routing is kept (else the one with the fewest nets left). A placement whose negotiated
    congestion stalls is given up at once, but the last (``routing.route_board``).

    Raises:
        FootprintError: a part's footprint is not in KiCad's libraries.
    """
    best: Layout | None = None
    for spread in SPREADS:
        layout = _layout(board, layers, spread, give_up=spread != SPREADS[-1])
        if best is None or len(layout.routing.unrouted) < len(best.routing.unrouted):
            best = layout
        if not best.routing.unrouted:
            break
    assert best is not None
    return best


def _layout(board: Board, layers: int, spread: float, give_up: bool = False) -> Layout:
    """One placement, its gaps scaled by ``spread``, and its routing (stopped early when
    ``give_up`` and the placement is too tight: ``routing.route_board``)."""
    parts = physical_parts(board)
    placed = place(group_parts(board, parts), Spacing().scaled(spread))
    outline, placed = _outline(placed)
    holes = holes_of(outline)
    r = HOLE_DIAMETER_MM / 2
    hole_boxes = [Box(x - r, y - r, x + r, y + r) for x, y in holes]
    power = power_nets(board, placed)
    routing = route_board(outline, placed, hole_boxes, power, GROUND, give_up)
    return Layout(
        board.name,
        layers,
        outline,
        tuple(placed),
        holes,
        tuple(sorted(power)),
        GROUND,
        routing,
        spread,
    )
