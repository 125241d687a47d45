"""``write_kicad_schematic(board) -> str``: the KiCad 6 schematic (``.kicad_sch``) (pure).

File format version 20211123, the one KiCad 6.0 writes and the newest it opens (KiCad 7 and
later open it too and convert it). Every library symbol used is embedded, flattened, in
``lib_symbols``; every part carries its reference, value, footprint, manufacturer and part
number; op-amp packages are placed unit by unit (sections A-D and the power unit). Wires are
split wherever another wire, pin or label meets them and a junction marks every point where
three or more connections meet, as eeschema itself draws them.
"""

from __future__ import annotations

import bisect
import itertools
from collections import Counter

from resolver_circuits.hardware.assembly import Board
from resolver_circuits.hardware.kicad.grid import (
    GRID_MM,
    GridPoint,
    Label,
    Note,
    Placed,
    Wire,
    pin_point,
)
from resolver_circuits.hardware.kicad.library import library_symbol
from resolver_circuits.hardware.kicad.names import item_uuid, symbol_uuid
from resolver_circuits.hardware.kicad.page import Page, layout_page
from resolver_circuits.hardware.kicad.sexp import Atom, Node, dump, mm, node
from resolver_circuits.hardware.physical import Physical

VERSION = 20211123
FONT = node("font", node("size", 1.27, 1.27))


def _xy(p: GridPoint) -> tuple[Atom, Atom]:
    return mm(p[0] * GRID_MM), mm(p[1] * GRID_MM)


def _at(p: GridPoint, angle: int | None = None) -> list[Node]:
    return node("at", *_xy(p), *(() if angle is None else (Atom(str(angle)),)))


def _effects(hidden: bool = False, justify: tuple[str, ...] = ()) -> list[Node]:
    extra: list[Node] = [node("justify", *map(Atom, justify))] if justify else []
    return node("effects", FONT, *extra, *([Atom("hide")] if hidden else []))


def split_wires(wires: list[Wire], points: set[GridPoint]) -> list[Wire]:
    """Wires cut at every connection point that lies inside them (only horizontal and
    vertical wires are cut; the points are looked up by row and column)."""
    by_x: dict[int, list[int]] = {}
    by_y: dict[int, list[int]] = {}
    for x, y in points:
        by_x.setdefault(x, []).append(y)
        by_y.setdefault(y, []).append(x)
    for coordinates in (*by_x.values(), *by_y.values()):
        coordinates.sort()
    out: list[Wire] = []
    for w in wires:
        (ax, ay), (bx, by) = w.a, w.b
        inside: list[GridPoint] = []
        if ax == bx and ay != by:
            inside = [(ax, y) for y in _between(by_x.get(ax, []), ay, by)]
        elif ay == by and ax != bx:
            inside = [(x, ay) for x in _between(by_y.get(ay, []), ax, bx)]
        if w.a > w.b:
            inside.reverse()
        chain = [w.a, *inside, w.b]
        out += [Wire(a, b) for a, b in itertools.pairwise(chain)]
    return out


def _between(sorted_values: list[int], a: int, b: int) -> list[int]:
    """The values strictly between a and b (ascending), from a sorted list."""
    low, high = min(a, b), max(a, b)
    start = bisect.bisect_right(sorted_values, low)
    return sorted_values[start : bisect.bisect_left(sorted_values, high)]


def _pins(item: Placed) -> list[GridPoint]:
    symbol = library_symbol(item.lib_id)
    return [pin_point(p, item.at, item.angle, item.mirror) for p in symbol.unit_pins(item.unit)]


def _wiring(page: Page) -> tuple[list[Wire], list[GridPoint]]:
    """The split wires and the junction points of a page."""
    placed = [i for i in page.items if isinstance(i, Placed)]
    wires = [i for i in page.items if isinstance(i, Wire)]
    pins = [p for item in placed for p in _pins(item)]
    points = {*pins, *(w.a for w in wires), *(w.b for w in wires)}
    points |= {i.at for i in page.items if isinstance(i, Label)}
    wires = split_wires(wires, points)
    degree: Counter[GridPoint] = Counter(pins)
    for w in wires:
        degree[w.a] += 1
        degree[w.b] += 1
    return wires, sorted(p for p, d in degree.items() if d >= 3)


def _properties(item: Placed, ref: str, part: Physical | None) -> list[Node]:
    """Reference and value (shown), footprint, datasheet, manufacturer and MPN (hidden)."""
    value = part.value if part else library_symbol(item.lib_id).pins[0].name
    value = "PWR_FLAG" if item.lib_id == "power:PWR_FLAG" else value
    fields = [
        ("Reference", ref, item.ref_at, part is None),
        ("Value", value, item.value_at, False),
        ("Footprint", part.footprint if part else "", item.at, True),
        ("Datasheet", "", item.at, True),
    ]
    if part:
        fields += [
            ("Manufacturer", part.manufacturer, item.at, True),
            ("MPN", part.mpn, item.at, True),
        ]
    justify = ("left",) if item.left else ()
    return [
        node(
            "property",
            name,
            text,
            node("id", k),
            _at(at, item.angle),
            _effects(hidden, justify if k < 2 else ()),
        )
        for k, (name, text, at, hidden) in enumerate(fields)
    ]


def _symbol(design: str, item: Placed, ref: str, part: Physical | None) -> list[Node]:
    """One placed unit: library id, placement, properties and a UUID for each pin."""
    pins = [
        node("pin", p.number, _uuid(design, "pin", ref, item.unit, p.number))
        for p in library_symbol(item.lib_id).unit_pins(item.unit)
    ]
    mirror = [node("mirror", Atom(item.mirror))] if item.mirror else []
    return node(
        "symbol",
        node("lib_id", item.lib_id),
        _at(item.at, item.angle),
        *mirror,
        node("unit", item.unit),
        node("in_bom", Atom("yes")),
        node("on_board", Atom("yes")),
        node("uuid", Atom(symbol_uuid(design, ref, item.unit))),
        *_properties(item, ref, part),
        *pins,
    )


def _refs(page: Page) -> list[tuple[Placed, str]]:
    """Every placed unit with its reference; power symbols numbered #PWR01, #FLG01, ..."""
    counts: Counter[str] = Counter()
    out = []
    for item in page.items:
        if isinstance(item, Placed):
            ref = item.ref
            if ref.startswith("power:"):
                prefix = "#FLG" if ref.endswith("PWR_FLAG") else "#PWR"
                counts[prefix] += 1
                ref = f"{prefix}{counts[prefix]:02d}"
            out.append((item, ref))
    return out


def _title_block(board: Board) -> list[Node]:
    t = board.title
    comments = [node("comment", k, c) for k, c in enumerate(t.comments, start=1)]
    return node(
        "title_block",
        node("title", t.title),
        node("date", ""),
        node("rev", t.revision),
        node("company", ""),
        *comments,
    )


STROKE = node("stroke", node("width", 0), node("type", Atom("default")), node("color", 0, 0, 0, 0))


def _uuid(design: str, *key: object) -> list[Node]:
    return node("uuid", Atom(item_uuid(design, *key)))


def _graphics(design: str, page: Page, wires: list[Wire], junctions: list[GridPoint]) -> list[Node]:
    """Junctions, wires, free texts and labels, in the order KiCad 6 writes them."""
    notes = [i for i in page.items if isinstance(i, Note)]
    labels = [i for i in page.items if isinstance(i, Label)]
    out: list[Node] = [
        node(
            "junction",
            _at(p),
            node("diameter", 0),
            node("color", 0, 0, 0, 0),
            _uuid(design, "junction", *p),
        )
        for p in junctions
    ]
    out += [
        node(
            "wire",
            node("pts", node("xy", *_xy(w.a)), node("xy", *_xy(w.b))),
            STROKE,
            _uuid(design, "wire", k),
        )
        for k, w in enumerate(wires)
    ]
    out += [
        node(
            "text",
            n.text,
            _at(n.at, 0),
            _effects(justify=("left", "bottom")),
            _uuid(design, "text", k),
        )
        for k, n in enumerate(notes)
    ]
    out += [
        node(
            "label",
            lb.net,
            _at(lb.at, lb.angle),
            _effects(justify=("left" if lb.angle == 0 else "right", "bottom")),
            _uuid(design, "label", k),
        )
        for k, lb in enumerate(labels)
    ]
    return out


def _instances(
    design: str, refs: list[tuple[Placed, str]], parts: dict[str, Physical]
) -> list[Node]:
    out: list[Node] = []
    for item, ref in refs:
        part = parts.get(ref)
        value = part.value if part else item.lib_id.split(":")[1]
        out.append(
            node(
                "path",
                f"/{symbol_uuid(design, ref, item.unit)}",
                node("reference", ref),
                node("unit", item.unit),
                node("value", value),
                node("footprint", part.footprint if part else ""),
            )
        )
    return out


def _paper(page: Page) -> list[Node]:
    if page.paper == "User":
        return node("paper", "User", page.width_mm, page.height_mm)
    return node("paper", page.paper)


def write_kicad_schematic(board: Board) -> str:
    """The ``.kicad_sch`` text of a board (deterministic: same board, same bytes).

    Raises:
        CircuitError: a part whose symbol is not vendored.
        SpecError: a resistor tolerance the catalogue cannot meet.
    """
    page = layout_page(board)
    design = board.name
    parts = {p.designator: p for p in page.parts}
    wires, junctions = _wiring(page)
    refs = _refs(page)
    used = sorted({item.lib_id for item, _ in refs})
    root = node(
        "kicad_sch",
        node("version", VERSION),
        node("generator", Atom("eeschema")),
        _uuid(design, "root"),
        _paper(page),
        _title_block(board),
        node("lib_symbols", *(library_symbol(s).node for s in used)),
        *_graphics(design, page, wires, junctions),
        *(_symbol(design, item, ref, parts.get(ref)) for item, ref in refs),
        node("sheet_instances", node("path", "/", node("page", "1"))),
        node("symbol_instances", *_instances(design, refs, parts)),
    )
    return dump(root) + "\n"
