"""A ``Layout`` as the JSON the pcbnew script reads (pure; the one writer of that file)."""

from __future__ import annotations

from resolver_circuits.hardware.pcb.board_layout import HOLE_FOOTPRINT, Layout
from resolver_circuits.hardware.pcb.footprints import FOOTPRINT_DIR
from resolver_circuits.hardware.pcb.route_grid import (
    CLEARANCE_MM,
    POWER_TRACK_MM,
    TRACK_MM,
    VIA_DRILL_MM,
    VIA_MM,
)
from resolver_circuits.hardware.pcb.silk import designator_positions
from resolver_circuits.jsontext import canonical_json

ZONE_CLEARANCE_MM = 0.3


def _zones(layers: int) -> list[str]:
    """Ground pours: the bottom (the plane), the inner layers of a 4-layer board, and the
    top between its tracks (it joins the bottom's islands through the ground vias)."""
    return ["F.Cu", "In1.Cu", "In2.Cu", "B.Cu"] if layers == 4 else ["F.Cu", "B.Cu"]


def _footprints(layout: Layout) -> list[dict[str, object]]:
    """Each part (library, position, turn, designator position, pad nets), then the
    mounting holes."""
    refs = designator_positions(layout.placed, layout.outline)
    footprints: list[dict[str, object]] = [
        {
            "ref": p.part.designator,
            "lib": p.part.footprint,
            "value": p.part.value,
            "x": p.x_mm,
            "y": p.y_mm,
            "rotation": p.rotation_deg,
            "ref_at": list(refs[p.part.designator]),
            "pads": {pin.number: pin.net for pin in p.part.pins},
        }
        for p in layout.placed
    ]
    footprints += [
        {
            "ref": f"H{k}",
            "lib": HOLE_FOOTPRINT,
            "value": "M3",
            "x": x,
            "y": y,
            "rotation": 0,
            "pads": {},
        }
        for k, (x, y) in enumerate(layout.holes, start=1)
    ]
    return footprints


def plan_json(layout: Layout) -> str:
    """The board for ``pcbnew_script.py``: footprints (library, position, pad nets), holes,
    outline, tracks, vias, zones and net classes."""
    footprints = _footprints(layout)
    o = layout.outline
    document = {
        "name": layout.name,
        "libs": str(FOOTPRINT_DIR),
        "layers": layout.layers,
        "outline": [o.x0, o.y0, o.x1, o.y1],
        "footprints": footprints,
        "tracks": [
            [t.net, t.layer, t.x0_mm, t.y0_mm, t.x1_mm, t.y1_mm, t.width_mm]
            for t in layout.routing.tracks
        ],
        "vias": [[v.net, v.x_mm, v.y_mm] for v in layout.routing.vias],
        "via": [VIA_MM, VIA_DRILL_MM],
        "track": TRACK_MM,
        "power_track": POWER_TRACK_MM,
        "clearance": CLEARANCE_MM,
        "zone_clearance": ZONE_CLEARANCE_MM,
        "power_nets": list(layout.power_nets),
        "plane": layout.plane,
        "zones": _zones(layout.layers),
    }
    return canonical_json(document)
