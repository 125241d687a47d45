"""The KiCad library symbols the writers embed: read from the vendored copy (package data).

``kicad_symbols.sexp`` holds every symbol the parts catalogue names (plus the power symbols),
copied from KiCad's official symbol libraries (CC-BY-SA 4.0 with the KiCad libraries'
exception for designs and generated files) and flattened: a derived symbol (``extends``) is
written as its parent's drawing and pins under the child's name and properties, which is what
KiCad 6 itself embeds in a schematic. ``scripts/vendor_kicad_symbols.py`` regenerates the copy
from ``/usr/share/kicad/symbols`` with ``flatten``; a test checks the copy is current.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache
from importlib import resources

from resolver_circuits.errors import CircuitError
from resolver_circuits.hardware.kicad.sexp import (
    Atom,
    Node,
    child,
    children,
    dump,
    head,
    parse,
    text_of,
)
from resolver_circuits.parts.board_parts import BOARD_PARTS
from resolver_circuits.parts.connectors import (
    BOX_PAIRS,
    MAX_HEADER_PINS,
    POWER_TERMINAL,
    REVERSE_POLARITY,
    TEST_POINT,
    box_header,
    pin_header,
)
from resolver_circuits.parts.diodes import DIODES
from resolver_circuits.parts.opamps import OPAMPS
from resolver_circuits.parts.passives import CAPACITORS, RESISTOR_SYMBOL

VENDORED = "kicad_symbols.sexp"
POWER_SYMBOLS = ("power:GND", "power:VCC", "power:VEE", "power:PWR_FLAG")
SOURCE = (
    "KiCad symbol libraries 6.0.10 (Debian kicad-symbols 6.0.10-1), CC-BY-SA 4.0 with the "
    "KiCad libraries exception; flattened by resolver_circuits.hardware.kicad.library.flatten"
)
_UNIT = re.compile(r"_(\d+)_(\d+)$")


@dataclass(frozen=True, slots=True)
class LibPin:
    """A library pin: number, name, electrical type, unit (0: every unit) and its connection
    point in library coordinates (mm, y up)."""

    number: str
    name: str
    kind: str
    unit: int
    x_mm: float
    y_mm: float


@dataclass(frozen=True)
class LibSymbol:
    """One flattened library symbol."""

    lib_id: str
    description: str
    power: bool
    units: int
    pins: tuple[LibPin, ...]
    node: list[Node] = field(compare=False, repr=False)

    def unit_pins(self, unit: int) -> tuple[LibPin, ...]:
        """The pins drawn with unit ``unit`` (its own and the common ones)."""
        return tuple(p for p in self.pins if p.unit in (0, unit))

    def pin(self, number: str) -> LibPin:
        for p in self.pins:
            if p.number == number:
                return p
        raise CircuitError(f"{self.lib_id} has no pin {number!r}")

    def unit_of(self, number: str) -> int:
        """The unit that draws pin ``number`` (1 for common pins)."""
        return max(self.pin(number).unit, 1)


def extract(lib_text: str, name: str) -> list[Node] | None:
    """The top-level ``(symbol "name" ...)`` of a ``.kicad_sym`` file's text, or None."""
    start = lib_text.find(f'\n  (symbol "{name}"')
    return None if start < 0 else parse(lib_text[start:])


def flatten(lib: str, name: str, lib_text: str) -> list[Node]:
    """The symbol ``name`` of library ``lib`` as KiCad 6 embeds it: named ``lib:name``, a
    derived symbol resolved into its parent's drawing and pins with its own properties.

    Raises:
        CircuitError: the symbol (or its parent) is not in the library.
    """
    own = extract(lib_text, name)
    if own is None:
        raise CircuitError(f"KiCad library {lib} has no symbol {name!r}")
    parent_of = child(own, "extends")
    if parent_of is None:
        return [Atom("symbol"), f"{lib}:{name}", *own[2:]]
    base = flatten(lib, text_of(parent_of[1]), lib_text)
    keep = [x for x in base[2:] if not (isinstance(x, list) and head(x) in ("property", "symbol"))]
    extra = [x for x in own[2:] if isinstance(x, list) and head(x) not in ("extends", "property")]
    units: list[Node] = []
    for sub in children(base, "symbol"):
        suffix = _UNIT.search(text_of(sub[1]))
        assert suffix is not None, f"unit name {sub[1]!r}"
        units.append([Atom("symbol"), f"{name}{suffix.group(0)}", *sub[2:]])
    return [Atom("symbol"), f"{lib}:{name}", *keep, *extra, *children(own, "property"), *units]


def _pins(symbol: list[Node]) -> tuple[LibPin, ...]:
    pins: list[LibPin] = []
    for sub in children(symbol, "symbol"):
        found = _UNIT.search(text_of(sub[1]))
        if found is None or int(found.group(2)) not in (0, 1):
            continue
        for pin in children(sub, "pin"):
            at = child(pin, "at")
            number, name = child(pin, "number"), child(pin, "name")
            assert at is not None and number is not None and name is not None
            pins.append(
                LibPin(
                    text_of(number[1]),
                    text_of(name[1]),
                    text_of(pin[1]),
                    int(found.group(1)),
                    float(text_of(at[1])),
                    float(text_of(at[2])),
                )
            )
    return tuple(sorted(pins, key=lambda p: (p.unit, _number_key(p.number))))


def _number_key(number: str) -> tuple[int, str]:
    return (int(number), "") if number.isdigit() else (1 << 30, number)


def _description(symbol: list[Node]) -> str:
    for prop in children(symbol, "property"):
        if text_of(prop[1]) == "ki_description":
            return text_of(prop[2])
    return ""


def symbol_of(node: list[Node]) -> LibSymbol:
    """A flattened symbol node as a ``LibSymbol``."""
    pins = _pins(node)
    return LibSymbol(
        lib_id=text_of(node[1]),
        description=_description(node),
        power=child(node, "power") is not None,
        units=max((p.unit for p in pins), default=1) or 1,
        pins=pins,
        node=node,
    )


@cache
def vendored() -> dict[str, LibSymbol]:
    """The vendored symbols by library id (``Device:R``), read once."""
    text = (resources.files("resolver_circuits.hardware.kicad") / VENDORED).read_text("utf-8")
    root = parse(text)
    return {s.lib_id: s for s in (symbol_of(n) for n in children(root, "symbol"))}


def library_symbol(lib_id: str) -> LibSymbol:
    """A vendored symbol by library id.

    Raises:
        CircuitError: the symbol is not vendored (run scripts/vendor_kicad_symbols.py).
    """
    found = vendored().get(lib_id)
    if found is None:
        raise CircuitError(
            f"KiCad symbol {lib_id} is not in the vendored symbols; add it to the catalogue "
            "and run scripts/vendor_kicad_symbols.py"
        )
    return found


def catalogue_symbols() -> tuple[str, ...]:
    """Every symbol the parts catalogue names, and the power symbols, sorted."""
    names = {RESISTOR_SYMBOL, *POWER_SYMBOLS}
    names |= {s for f in OPAMPS.values() for s in (f.quad_symbol, f.dual_symbol)}
    names |= {d.symbol for d in DIODES.values()} | {c.symbol for c in CAPACITORS.values()}
    names |= {p.symbol for p in (POWER_TERMINAL, REVERSE_POLARITY, TEST_POINT)}
    names |= {pin_header(k).symbol for k in range(2, MAX_HEADER_PINS + 1)}
    names |= {box_header(2 * k).symbol for k in BOX_PAIRS}
    names |= {p.symbol for p in BOARD_PARTS}
    return tuple(sorted(names))


def vendored_text(read_library: Callable[[str], str]) -> str:
    """The text of ``kicad_symbols.sexp``: every catalogue symbol, flattened, from the
    libraries ``read_library(lib)`` returns the text of (KiCad's ``<lib>.kicad_sym``)."""
    texts: dict[str, str] = {}
    symbols: list[Node] = []
    for lib_id in catalogue_symbols():
        lib, name = lib_id.split(":", 1)
        if lib not in texts:
            texts[lib] = read_library(lib)
        symbols.append(flatten(lib, name, texts[lib]))
    root: list[Node] = [
        Atom("resolver_circuits_kicad_symbols"),
        [Atom("source"), SOURCE],
        *symbols,
    ]
    return dump(root) + "\n"
