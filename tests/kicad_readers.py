"""Independent readers for the KiCad tests: KiCad's installed libraries, kiutils for
schematics, and the SPICE netlist text (kinparse reads the netlists).

Nothing here uses the package's own KiCad code: library symbols come from the text of
``/usr/share/kicad/symbols``, footprints' pads from the ``.kicad_mod`` files,
and a schematic's nets are worked out from its wires, labels, junctions and pin positions.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from kiutils.schematic import Schematic

from tests.sexpr import SExpr, children, sexpr

SYMBOLS = Path("/usr/share/kicad/symbols")
FOOTPRINTS = Path("/usr/share/kicad/footprints")
Point = tuple[float, float]
PinKey = tuple[str, str]


@cache
def _library_text(lib: str) -> str:
    return (SYMBOLS / f"{lib}.kicad_sym").read_text(encoding="utf-8")


def _symbol_text(lib: str, name: str) -> str:
    text = _library_text(lib)
    start = text.index(f'\n  (symbol "{name}"')
    end = text.find('\n  (symbol "', start + 1)
    return text[start : end if end > 0 else len(text)]


_UNIT = re.compile(r'\(symbol "[^"]*_(\d+)_(\d+)"')
_PIN = re.compile(r'\(pin \w+ \w+ \(at [^)]*\).*?\(name "([^"]*)".*?\(number "([^"]*)"', re.S)


def official_pins(lib_id: str) -> dict[str, tuple[int, str]]:
    """pin number -> (unit, pin name) of an installed library symbol (parents resolved),
    read from the library text (each pin follows the header of its unit)."""
    lib, name = lib_id.split(":", 1)
    block = _symbol_text(lib, name)
    parent = re.match(r'\s*\(symbol "[^"]*" \(extends "([^"]*)"\)', block)
    if parent:
        return official_pins(f"{lib}:{parent.group(1)}")
    pins: dict[str, tuple[int, str]] = {}
    units = list(_UNIT.finditer(block))
    for k, unit in enumerate(units):
        end = units[k + 1].start() if k + 1 < len(units) else len(block)
        if int(unit.group(2)) in (0, 1):
            for pin in _PIN.finditer(block, unit.end(), end):
                pins[pin.group(2)] = (int(unit.group(1)), pin.group(1))
    return pins


def symbol_exists(lib_id: str) -> bool:
    lib, name = lib_id.split(":", 1)
    path = SYMBOLS / f"{lib}.kicad_sym"
    return path.is_file() and f'\n  (symbol "{name}"' in _library_text(lib)


def footprint_pads(footprint: str) -> set[str] | None:
    """The pad numbers of an installed footprint (None if it does not exist)."""
    lib, name = footprint.split(":", 1)
    path = FOOTPRINTS / f"{lib}.pretty" / f"{name}.kicad_mod"
    if not path.is_file():
        return None
    return set(re.findall(r'\(pad "([^"]*)"', path.read_text(encoding="utf-8")))


def spice_elements(text: str) -> dict[str, list[str]]:
    """Element name -> its nodes, for the subcircuit body of a SPICE netlist."""
    body = text.split(".subckt", 1)[1].split(".ends", 1)[0].splitlines()[1:]
    out: dict[str, list[str]] = {}
    for line in body:
        if line and not line.startswith("*"):
            name, *rest = line.split()
            out[name] = rest
    return out


def partition(groups: Iterable[Iterable[PinKey]]) -> set[frozenset[PinKey]]:
    return {frozenset(g) for g in groups if g}


class _Union:
    def __init__(self) -> None:
        self.parent: dict[object, object] = {}

    def find(self, x: object) -> object:
        self.parent.setdefault(x, x)
        while self.parent[x] != x:
            self.parent[x] = self.parent[self.parent[x]]
            x = self.parent[x]
        return x

    def join(self, a: object, b: object) -> None:
        self.parent[self.find(a)] = self.find(b)


def _point(x: float, y: float) -> Point:
    """A point as floats (kiutils reads ``254`` as an int and ``33.02`` as a float; the union
    names a net by its root, so 254 and 254.0 must be one key, spelt alike)."""
    return (round(float(x), 3), round(float(y), 3))


def _placed_pin(sym_at: Point, angle: float, mirror: str | None, pin: Point) -> Point:
    """KiCad 6's placement of a library pin (library y up, schematic y down)."""
    x, y = pin[0], -pin[1]
    for _ in range(int(angle) // 90 % 4):
        x, y = y, -x
    if mirror == "y":
        x = -x
    if mirror == "x":
        y = -y
    return _point(sym_at[0] + x, sym_at[1] + y)


def _inside(p: Point, a: Point, b: Point) -> bool:
    if p in (a, b):
        return False
    if a[0] == b[0] == p[0]:
        return min(a[1], b[1]) < p[1] < max(a[1], b[1])
    if a[1] == b[1] == p[1]:
        return min(a[0], b[0]) < p[0] < max(a[0], b[0])
    return False


def schematic_nets(path: Path) -> tuple[dict[PinKey, str], list[str]]:
    """(component pin -> net id, problems) of a ``.kicad_sch``: wires join at their ends and at
    junctions, labels join the wire they sit on and every label of the same text, power
    symbols join their power-input pin's name's global net (a power flag joins nothing).
    Problems: a pin or wire end touching the middle of a wire without a junction (KiCad would
    not connect it)."""
    sch = Schematic.from_file(str(path))
    libs = {s.libId: s for s in sch.libSymbols}
    union = _Union()
    wires = [
        (_point(w.points[0].X, w.points[0].Y), _point(w.points[1].X, w.points[1].Y))
        for w in sch.graphicalItems
        if getattr(w, "type", "") == "wire"
    ]
    junctions = {_point(j.position.X, j.position.Y) for j in sch.junctions}
    labels = [(_point(lb.position.X, lb.position.Y), lb.text) for lb in sch.labels]
    pins: list[tuple[PinKey, Point]] = []
    for symbol in sch.schematicSymbols:
        lib = libs[symbol.libId]
        ref = next(p.value for p in symbol.properties if p.key == "Reference")
        at = (symbol.position.X, symbol.position.Y)
        for unit in lib.units:
            if unit.unitId not in (0, symbol.unit) or unit.styleId not in (0, 1):
                continue
            for pin in unit.pins:
                point = _placed_pin(
                    at, symbol.position.angle or 0, symbol.mirror, (pin.position.X, pin.position.Y)
                )
                if lib.isPower and pin.electricalType == "power_in":  # KiCad's power connection
                    union.join(("point", point), ("global", pin.name))
                elif not lib.isPower:
                    pins.append(((ref, pin.number), point))
    problems: list[str] = []
    for a, b in wires:
        union.join(("point", a), ("point", b))
        for j in junctions:
            if _inside(j, a, b):
                union.join(("point", j), ("point", a))
        for p, text in labels:
            if p in (a, b) or _inside(p, a, b):
                union.join(("point", a), ("label", text))
        for key, p in pins:
            if _inside(p, a, b):
                problems.append(f"pin {key} on the middle of a wire")
        for c, d in wires:
            for end in (c, d):
                if _inside(end, a, b) and end not in junctions:
                    problems.append(f"wire end {end} on the middle of a wire, no junction")
    for p, text in labels:
        union.join(("point", p), ("label", text))
    nets = {key: str(union.find(("point", p))) for key, p in pins}
    return nets, problems


def schematic_symbols(path: Path) -> list[tuple[str, str, str, str, int]]:
    """(reference, lib id, value, footprint, unit) of every placed symbol."""
    sch = Schematic.from_file(str(path))
    out = []
    for s in sch.schematicSymbols:
        props = {p.key: p.value for p in s.properties}
        out.append((props["Reference"], s.libId, props["Value"], props["Footprint"], s.unit))
    return out


def _atom(node: SExpr, head: str) -> str:
    (child,) = children(node, head)
    value = child[1]
    assert isinstance(value, str)
    return value


@dataclass(frozen=True)
class NetlistPart:
    ref: str
    value: str
    fields: dict[str, str]  # Manufacturer, MPN, ...


@dataclass(frozen=True)
class NetlistNet:
    code: str
    name: str
    pins: tuple[tuple[str, str], ...]  # (ref, pin number)


@dataclass(frozen=True)
class KicadNetlist:
    parts: tuple[NetlistPart, ...]
    nets: tuple[NetlistNet, ...]


def _fields(component: SExpr) -> dict[str, str]:
    out: dict[str, str] = {}
    for block in children(component, "fields"):
        for field in children(block, "field"):
            value = field[2] if len(field) > 2 else ""
            assert isinstance(value, str)
            out[_atom(field, "name")] = value
    return out


def read_kicad_netlist(text: str) -> KicadNetlist:
    """Components (reference, value) and nets (code, name, pins) of a KiCad ``.net``, read
    with ``sexpr``. kinparse reads the same in seconds per file (pyparsing), which a test
    that reads hundreds of boards cannot afford; ``tests/test_kicad.py`` checks that the two
    agree on a built-in."""
    root = sexpr(text)
    (components,) = children(root, "components")
    (nets,) = children(root, "nets")
    parts = tuple(
        NetlistPart(_atom(c, "ref"), _atom(c, "value"), _fields(c))
        for c in children(components, "comp")
    )
    return KicadNetlist(
        parts,
        tuple(
            NetlistNet(
                _atom(n, "code"),
                _atom(n, "name"),
                tuple((_atom(p, "ref"), _atom(p, "pin")) for p in children(n, "node")),
            )
            for n in children(nets, "net")
        ),
    )


def netlist_components(path: Path) -> dict[str, tuple[str, dict[str, str]]]:
    """reference -> (value, fields such as Manufacturer and MPN) of every component of a KiCad
    netlist (``.net``), by ``read_kicad_netlist``."""
    parts = read_kicad_netlist(path.read_text(encoding="utf-8")).parts
    return {p.ref: (p.value, p.fields) for p in parts}
