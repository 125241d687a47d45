"""Every file of one ``build`` describes one design: the same parts, values and part numbers in
the SPICE netlist, the KiCad netlist, the KiCad schematic, the BOM and ``circuit.json``.

The files are read back from the output folder as a person (or KiCad) would read them, each by
its own reader: SPICE element lines, kinparse for the KiCad netlist, kiutils for the
schematic, the csv module for the BOM.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import pytest
from kinparse import parse_netlist

from resolver_circuits.cli import main
from resolver_circuits.parts.board_parts import COMPARATOR, QUAD_COMPARATOR, REFERENCE
from resolver_circuits.parts.opamps import find_grade
from resolver_circuits.spec import BUILTINS
from tests.kicad_readers import schematic_symbols, spice_elements

SI = {"p": 1e-12, "n": 1e-9, "u": 1e-6, "m": 1e-3, "k": 1e3, "M": 1e6}


def _number(text: str) -> float:
    """``590k``, ``1.5M`` or the RKM code capacitors are marked with (``4p7`` = 4.7 pF)."""
    text = text.strip()
    for letter, scale in SI.items():
        whole, _, fraction = text.partition(letter)
        if _ and fraction and whole.isdigit() and fraction.isdigit():
            return float(f"{whole}.{fraction}") * scale
    return float(text[:-1]) * SI[text[-1]] if text[-1] in SI else float(text)


def _spice_values(text: str) -> dict[str, float]:
    """Resistor and capacitor values of the subcircuit (ohm, farad)."""
    return {n: float(nodes[2]) for n, nodes in spice_elements(text).items() if n[0] in "RC"}


def _bom(text: str) -> dict[str, tuple[str, str]]:
    """designator -> (value, MPN) of every BOM row."""
    rows = list(csv.DictReader(io.StringIO(text)))
    out: dict[str, tuple[str, str]] = {}
    for row in rows:
        for designator in row["Designators"].split(", "):
            out[designator] = (row["Value"], row["MPN"])
    return out


def _agree(expected: float, shown: str, what: str) -> None:
    """A value printed with three significant digits stands for the exact one."""
    assert math.isclose(_number(shown), expected, rel_tol=5e-3), (what, shown, expected)


@pytest.mark.slow
@pytest.mark.parametrize("name", BUILTINS)
def test_every_file_of_a_build_shows_the_same_parts(name: str, tmp_path: Path) -> None:
    out = tmp_path / name
    assert main(["build", name, "-o", str(out), "--board", "--grade", "OPA4277UA"]) == 0
    spice = _spice_values((out / f"{name}.cir").read_text(encoding="utf-8"))
    bom = _bom((out / "bom.csv").read_text(encoding="utf-8"))
    kicad = {p.ref: p.value for p in parse_netlist(str(out / f"{name}.net")).parts}
    symbols = {ref: value for ref, _, value, _, _ in schematic_symbols(out / f"{name}.kicad_sch")}
    for designator, value in spice.items():
        _agree(value, bom[designator][0], f"bom.csv {designator}")
        _agree(value, kicad[designator], f"{name}.net {designator}")
        _agree(value, symbols[designator], f"{name}.kicad_sch {designator}")
    assert set(bom) == set(kicad)
    assert set(kicad) <= {ref for ref in symbols if not ref.startswith("#")}
    document = json.loads((out / "circuit.json").read_text(encoding="utf-8"))
    for stage in document["stages"]:
        for source in stage["inputs"]:
            if len(source["resistors"]) == 1 and not source.get("t_network"):
                (r,) = source["resistors"]
                assert math.isclose(source["ohm"], spice[r], rel_tol=1e-5), (r, source["ohm"])
    board_ics = {REFERENCE.mpn, COMPARATOR.mpn, QUAD_COMPARATOR.mpn}  # reference, supervisor
    opamps = {mpn for d, (_, mpn) in bom.items() if d.startswith("U") and mpn not in board_ics}
    assert board_ics <= {mpn for _, mpn in bom.values()}
    assert opamps == {find_grade("OPA4277UA")[1].quad_mpn}
    assert document["parts"]["opamp_grade"] == "OPA4277UA"
