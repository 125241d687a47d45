"""The parts catalogue against KiCad's installed libraries: every symbol and footprint it
names exists, its pin numbers are the official symbols' and the footprints' pads, and the
vendored symbols are the official ones."""

from __future__ import annotations

import pytest

from resolver_circuits.hardware.kicad.library import VENDORED, catalogue_symbols, vendored_text
from resolver_circuits.parts.connectors import (
    BOX_PAIRS,
    MAX_BOX_PAIRS,
    MAX_HEADER_PINS,
    POWER_TERMINAL,
    REVERSE_POLARITY,
    TEST_POINT,
    box_header,
    box_pairs,
    pin_header,
)
from resolver_circuits.parts.diodes import DIODES
from resolver_circuits.parts.opamps import OPAMP_NAMES, opamp
from resolver_circuits.parts.passives import CAPACITORS, RESISTOR_FOOTPRINT, RESISTOR_SYMBOL
from resolver_circuits.parts.types import DUAL, QUAD
from tests.kicad_readers import SYMBOLS, footprint_pads, official_pins, symbol_exists

CATALOGUE = [
    *(d.catalog_part for d in DIODES.values()),
    *CAPACITORS.values(),
    POWER_TERMINAL,
    REVERSE_POLARITY,
    TEST_POINT,
    *(pin_header(k) for k in range(2, MAX_HEADER_PINS + 1)),
    *(box_header(2 * k) for k in BOX_PAIRS),
]


def test_vendored_symbols_are_the_official_ones_flattened() -> None:
    from importlib import resources

    shipped = (resources.files("resolver_circuits.hardware.kicad") / VENDORED).read_text("utf-8")
    current = vendored_text(lambda lib: (SYMBOLS / f"{lib}.kicad_sym").read_text("utf-8"))
    assert shipped == current, "run scripts/vendor_kicad_symbols.py"


@pytest.mark.parametrize("lib_id", catalogue_symbols())
def test_every_catalogue_symbol_exists(lib_id: str) -> None:
    assert symbol_exists(lib_id)


@pytest.mark.parametrize("part", CATALOGUE, ids=lambda p: p.mpn)
def test_catalogue_parts_have_their_pins_on_symbol_and_footprint(part: object) -> None:
    from resolver_circuits.parts.passives import CatalogPart

    assert isinstance(part, CatalogPart) and part.mpn and part.manufacturer and part.source
    pads = footprint_pads(part.footprint)
    assert pads is not None, part.footprint
    assert set(part.pins) <= pads and set(part.pins) <= set(official_pins(part.symbol))


def test_every_signal_count_gets_a_box_header_kicad_has() -> None:
    """2 x 9 has no KiCad footprint: 9 signals get a 2 x 10 header, its spare pair grounded."""
    for needed in range(1, MAX_BOX_PAIRS + 1):
        pairs = box_pairs(needed)
        assert pairs >= needed and pairs in BOX_PAIRS
        assert not any(needed <= p < pairs for p in BOX_PAIRS)
        assert footprint_pads(box_header(2 * pairs).footprint) is not None
    assert box_pairs(9) == 10


def test_diode_pins_are_anode_then_cathode() -> None:
    for part in (*(d.catalog_part for d in DIODES.values()), REVERSE_POLARITY):
        names = official_pins(part.symbol)
        assert [names[n][1] for n in part.pins] == ["A", "K"]


def test_resistor_symbol_and_footprint() -> None:
    assert symbol_exists(RESISTOR_SYMBOL) and footprint_pads(RESISTOR_FOOTPRINT) == {"1", "2"}


@pytest.mark.parametrize("name", OPAMP_NAMES)
def test_opamp_pinouts_are_the_official_symbols(name: str) -> None:
    family = opamp(name)
    for symbol, package in ((family.quad_symbol, QUAD), (family.dual_symbol, DUAL)):
        pins = official_pins(symbol)
        for unit, numbers in enumerate(package.sections, start=1):
            assert [pins[str(n)] for n in numbers] == [(unit, "+"), (unit, "-"), (unit, "~")]
        assert pins[str(package.v_plus)][1] == "V+" and pins[str(package.v_minus)][1] == "V-"
        pads = footprint_pads(package.footprint)
        assert pads == {str(k) for k in range(1, 3 * len(package.sections) + 3)}
        assert pads == set(pins)
