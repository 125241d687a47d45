"""``physical_parts(board)``: every part of a board as the orderable part it becomes (pure).

The one place that turns the model's parts into catalogue parts: KiCad symbol and footprint,
manufacturer and part number, the tolerance the part's role needs, and the package pin of
every terminal. The KiCad netlist, the KiCad schematic, the SVG schematic's pin numbers and
the BOM read it, so they cannot disagree.

Tolerance by role (``parts.orderable``, the rule the values pass realises within): a resistor
alone, the larger part of a series pair and every part of a T-network get the circuit's
tolerance ``t`` (``CircuitOptions.resistor_tolerance_pct``); a series trim of share ``s`` of
its pair may be as loose as ``TRIM_BUDGET * t / s`` (it adds at most a tenth of ``t`` to the
pair's worst case), so a trim that is 1% of a 0.1% pair is a 1% part. Capacitors and board
parts carry their catalogue tolerance.
"""

from __future__ import annotations

from dataclasses import dataclass

from resolver_circuits.circuit.model import Circuit, Part, PartKind
from resolver_circuits.circuit.ordering import resistor_part_family, resistor_tolerances
from resolver_circuits.errors import CircuitError
from resolver_circuits.hardware.assembly import Board
from resolver_circuits.parts.capacitors import capacitor_part
from resolver_circuits.parts.diodes import DIODES
from resolver_circuits.parts.passives import (
    RESISTOR_FOOTPRINT,
    RESISTOR_PINS,
    RESISTOR_SYMBOL,
)
from resolver_circuits.parts.types import PACKAGES, OpAmpGrade, PackageKind


@dataclass(frozen=True, slots=True)
class Pin:
    """A package pin and the net on it."""

    number: str
    net: str


@dataclass(frozen=True, slots=True)
class Physical:
    """One part as it is ordered, placed and wired.

    Attributes:
        designator, kind, value: as in the model (``Part``).
        symbol, footprint: KiCad library ids.
        manufacturer, mpn: the orderable part (empty for a simulation-only op-amp).
        description: what it is.
        tolerance: what the BOM asks for (``0.1%``; empty where none applies).
        pins: every wired pin, by pin number.
        purpose: the model part's purpose.
    """

    designator: str
    kind: PartKind
    value: str
    symbol: str
    footprint: str
    manufacturer: str
    mpn: str
    description: str
    tolerance: str
    pins: tuple[Pin, ...]
    purpose: str


def physical_parts(board: Board) -> tuple[Physical, ...]:
    """Every part of the board (circuit parts, then extras), as orderable parts.

    Raises:
        SpecError: a tolerance no resistor family of the catalogue holds.
        CircuitError: a part the catalogue does not know.
    """
    circuit = board.circuit
    tolerances = resistor_tolerances(circuit)
    out = [_physical(board, p, tolerances) for p in circuit.parts]
    for extra in board.extras:
        c = extra.catalog
        pins = _two_or_more(board, extra.part, c.pins)
        out.append(
            Physical(
                extra.part.designator,
                extra.part.kind,
                c.value,
                c.symbol,
                c.footprint,
                c.manufacturer,
                c.mpn,
                c.description,
                c.tolerance,
                pins,
                extra.part.purpose,
            )
        )
    return tuple(out)


def opamp_grade(circuit: Circuit) -> OpAmpGrade:
    """The grade the board is built with: the one the circuit records, else the family's
    first (cheapest)."""
    family = circuit.family
    recorded = getattr(circuit.options, "opamp_grade", None)
    return family.grade(recorded if isinstance(recorded, str) else None)


def _two_or_more(board: Board, part: Part, numbers: tuple[str, ...]) -> tuple[Pin, ...]:
    if len(numbers) != len(part.nets):
        raise CircuitError(
            f"{part.designator} has {len(part.nets)} terminals but its catalogue part "
            f"{len(numbers)} pins"
        )
    pins = (Pin(n, board.net(net)) for n, net in zip(numbers, part.nets, strict=True))
    return tuple(sorted(pins, key=lambda p: int(p.number)))


def _physical(board: Board, part: Part, tolerances: dict[str, float]) -> Physical:
    kind = part.kind
    if kind is PartKind.OPAMP:
        return _opamp(board, part)
    if kind is PartKind.RESISTOR:
        family = resistor_part_family(board.circuit, tolerances[part.designator], part.ohm)
        return Physical(
            part.designator,
            kind,
            part.value,
            RESISTOR_SYMBOL,
            RESISTOR_FOOTPRINT,
            family.manufacturer,
            family.mpn(part.ohm),
            family.description,
            f"{family.tolerance_pct:g}%",
            _two_or_more(board, part, RESISTOR_PINS),
            part.purpose,
        )
    table = {d.part: d.catalog_part for d in DIODES.values()} if kind is PartKind.DIODE else {}
    catalog = capacitor_part(part.value) if kind is PartKind.CAPACITOR else table.get(part.value)
    if catalog is None:
        raise CircuitError(f"{part.designator}: no {kind.value} {part.value!r} in the catalogue")
    return Physical(
        part.designator,
        kind,
        catalog.value,
        catalog.symbol,
        catalog.footprint,
        catalog.manufacturer,
        catalog.mpn,
        catalog.description,
        catalog.tolerance,
        _two_or_more(board, part, catalog.pins),
        part.purpose,
    )


def _opamp(board: Board, part: Part) -> Physical:
    """An op-amp package: each section's (+, -, out) on the package's pins, power on V+/V-."""
    circuit = board.circuit
    sections = [s for s in circuit.sections if s.package == part.designator]
    family = circuit.family
    grade = opamp_grade(circuit)
    quad = circuit.options.package is PackageKind.QUAD
    plus, minus = power_pins(circuit, part.designator)
    pins = [Pin(str(plus), part.nets[0]), Pin(str(minus), part.nets[1])]
    for section in sections:
        nets = (section.inp, section.inn, section.out)
        numbers = section_pins(circuit, section.designator)
        pins += [Pin(str(n), board.net(net)) for n, net in zip(numbers, nets, strict=True)]
    mpn = (grade.quad_mpn if quad else grade.dual_mpn) or ""
    kinds = "quad" if quad else "dual"
    description = (
        f"{kinds} {family.title}, grade {grade.name} ({grade.temperature_c[0]:g} to "
        f"{grade.temperature_c[1]:g} C, Vos <= {1e3 * (grade.offset_v.worst or 0):g} mV)"
        if mpn
        else f"{family.title}: simulation only, no orderable part"
    )
    return Physical(
        part.designator,
        part.kind,
        part.value,
        family.quad_symbol if quad else family.dual_symbol,
        PACKAGES[circuit.options.package].footprint,
        family.manufacturer,
        mpn,
        description,
        "",
        tuple(sorted(pins, key=lambda p: int(p.number))),
        part.purpose,
    )


def section_pins(circuit: Circuit, section: str) -> tuple[int, int, int]:
    """The package pins (+ input, - input, output) of an op-amp section (``U2B``)."""
    found = circuit.section(section)
    sections = [s.designator for s in circuit.sections if s.package == found.package]
    return PACKAGES[circuit.options.package].sections[sections.index(section)]


def power_pins(circuit: Circuit, package: str) -> tuple[int, int]:
    """The (V+, V-) pins of an op-amp package (``U1``; a circuit's packages are of one kind)."""
    pinout = PACKAGES[circuit.options.package]
    return pinout.v_plus, pinout.v_minus
