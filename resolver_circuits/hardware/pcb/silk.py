"""Where each reference designator goes on the silkscreen (pure): beside its part, above,
below, left or right of the courtyard, the first place where its text overlaps no other
designator and no pad (silk over a pad is clipped by the mask), so every designator stays
readable. A designator with no free place keeps the first (above the part)."""

from __future__ import annotations

from resolver_circuits.hardware.pcb.footprints import Box
from resolver_circuits.hardware.pcb.placement import Placed

TEXT_MM = 0.8
"""The designators' text height (the pcbnew script sets the same size)."""
CHAR_MM = 0.75 * TEXT_MM
"""The advance of one character of KiCad's stroke font, about."""
CLEAR_MM = 0.15


def _text_box(cx: float, cy: float, text: str) -> Box:
    half_w = len(text) * CHAR_MM / 2 + CLEAR_MM
    half_h = TEXT_MM / 2 + CLEAR_MM
    return Box(cx - half_w, cy - half_h, cx + half_w, cy + half_h)


def _candidates(p: Placed) -> list[tuple[float, float]]:
    """Text centres beside the courtyard: above, below, left, right (absolute mm)."""
    c = p.courtyard
    cx, cy = (c.x0 + c.x1) / 2, (c.y0 + c.y1) / 2
    half_w = len(p.part.designator) * CHAR_MM / 2 + CLEAR_MM
    half_h = TEXT_MM / 2 + CLEAR_MM
    return [
        (cx, c.y0 - half_h),
        (cx, c.y1 + half_h),
        (c.x0 - half_w, cy),
        (c.x1 + half_w, cy),
    ]


def designator_positions(
    placed: tuple[Placed, ...], outline: Box
) -> dict[str, tuple[float, float]]:
    """Each part's designator centre (absolute mm), by designator."""
    pads = [pad.box.moved(p.x_mm, p.y_mm) for p in placed for pad in p.footprint.pads]
    taken: list[Box] = []
    out: dict[str, tuple[float, float]] = {}
    for p in placed:
        options = _candidates(p)
        chosen = options[0]
        for cx, cy in options:
            box = _text_box(cx, cy, p.part.designator)
            inside = (
                box.x0 > outline.x0
                and box.y0 > outline.y0
                and box.x1 < outline.x1
                and box.y1 < outline.y1
            )
            if (
                inside
                and not any(box.overlaps(b) for b in taken)
                and not any(box.overlaps(b) for b in pads)
            ):
                chosen = (cx, cy)
                break
        taken.append(_text_box(*chosen, p.part.designator))
        out[p.part.designator] = (round(chosen[0], 3), round(chosen[1], 3))
    return out
