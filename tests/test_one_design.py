"""Every file of one ``build`` describes one design: the same parts, values and part numbers in
the SPICE netlist, the KiCad netlist, the KiCad schematic, the BOM and ``circuit.json``; and
the committed examples (netlists/, docs/kicad/) are the boards of the recorded part choice.

The files are read back from the output folder as a person (or KiCad) would read them, each by
its own reader: SPICE element lines, the KiCad netlist by a generic S-expression reader
(``tests.kicad_readers.read_kicad_netlist``, checked against kinparse in tests/test_kicad.py),
kiutils for the schematic, the csv module for the BOM.
"""

from __future__ import annotations

import csv
import io
import json
import math
import re
from pathlib import Path
from typing import Any

import pytest

from resolver_circuits.circuit.documents import circuit_json
from resolver_circuits.cli import main
from resolver_circuits.commands.artifacts import DOC_ENTRY, DOC_STRUCTURE, doc_build
from resolver_circuits.commands.chosen_parts import build_defaults, parts_record, request_sha256
from resolver_circuits.parts.board_parts import COMPARATOR, QUAD_COMPARATOR, REFERENCE
from resolver_circuits.parts.opamps import find_grade
from resolver_circuits.parts.passives import RESISTORS
from resolver_circuits.spec import BUILTINS, builtin
from resolver_circuits.spice.netlist import build_netlist
from resolver_circuits.validation.parts_record import RecordEntry
from tests.kicad_readers import netlist_components, schematic_symbols, spice_elements

ROOT = Path(__file__).resolve().parent.parent
NETLISTS = ROOT / "netlists"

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


def _check_one_design(
    spice_text: str,
    kicad_net: Path,
    bom: dict[str, tuple[str, str]] | None = None,
    sheet: Path | None = None,
    document: dict[str, Any] | None = None,
) -> dict[str, float]:
    """Every resistor and capacitor of the SPICE netlist has its value in the KiCad netlist,
    the BOM and the schematic (those given), and ``circuit.json``'s stage resistors are the
    netlist's; returns the SPICE values."""
    spice = _spice_values(spice_text)
    kicad = {ref: value for ref, (value, _) in netlist_components(kicad_net).items()}
    symbols = {ref: v for ref, _, v, _, _ in schematic_symbols(sheet)} if sheet else {}
    for designator, value in spice.items():
        _agree(value, kicad[designator], f"{kicad_net.name} {designator}")
        if bom is not None:
            _agree(value, bom[designator][0], f"bom.csv {designator}")
        if sheet is not None:
            _agree(value, symbols[designator], f"{sheet.name} {designator}")
    if bom is not None:
        assert set(bom) == set(kicad)
    if sheet is not None:
        assert set(kicad) <= {ref for ref in symbols if not ref.startswith("#")}
    for stage in (document or {"stages": []})["stages"]:
        for source in stage["inputs"]:
            if len(source["resistors"]) == 1 and not source.get("t_network"):
                (r,) = source["resistors"]
                assert math.isclose(source["ohm"], spice[r], rel_tol=1e-5), (r, source["ohm"])
    return spice


def _opamp_mpns(mpns: dict[str, str]) -> set[str]:
    """The op-amp packages' part numbers (the board's other ICs left out)."""
    board_ics = {REFERENCE.mpn, COMPARATOR.mpn, QUAD_COMPARATOR.mpn}  # reference, supervisor
    return {mpn for d, mpn in mpns.items() if d.startswith("U") and mpn not in board_ics}


@pytest.mark.slow
@pytest.mark.parametrize("name", BUILTINS)
def test_every_file_of_a_build_shows_the_same_parts(name: str, tmp_path: Path) -> None:
    out = tmp_path / name
    assert main(["build", name, "-o", str(out), "--board", "--grade", "OPA4277UA"]) == 0
    bom = _bom((out / "bom.csv").read_text(encoding="utf-8"))
    document = json.loads((out / "circuit.json").read_text(encoding="utf-8"))
    _check_one_design(
        (out / f"{name}.cir").read_text(encoding="utf-8"),
        out / f"{name}.net",
        bom,
        out / f"{name}.kicad_sch",
        document,
    )
    board_ics = {REFERENCE.mpn, COMPARATOR.mpn, QUAD_COMPARATOR.mpn}
    assert board_ics <= {mpn for _, mpn in bom.values()}
    assert _opamp_mpns({d: mpn for d, (_, mpn) in bom.items()}) == {
        find_grade("OPA4277UA")[1].quad_mpn
    }
    assert document["parts"]["opamp_grade"] == "OPA4277UA"


def _net_fields(path: Path) -> dict[str, dict[str, str]]:
    """designator -> its KiCad netlist fields (Manufacturer, MPN)."""
    return {ref: fields for ref, (_, fields) in netlist_components(path).items()}


def _title_comments(path: Path) -> list[str]:
    """The title block's comments of a KiCad netlist or schematic, in order."""
    text = path.read_text(encoding="utf-8")
    pattern = r'\(comment \(number "\d"\) \(value "([^"]*)"\)\)|\(comment \d "([^"]*)"\)'
    return [a or b for a, b in re.findall(pattern, text)]


def _check_parts_of_record(
    entry: RecordEntry,
    mpns: dict[str, str],
    title: list[str],
    expected_hash: str,
    document: dict[str, Any],
    spice: dict[str, float],
) -> None:
    """The op-amp MPN, the resistors' MPNs, circuit.json's parts and the title block are the
    recorded part choice's."""
    grade = find_grade(entry.parts.grade)[1]
    assert _opamp_mpns(mpns) == {grade.quad_mpn}, (entry.name, _opamp_mpns(mpns))
    assert document["parts"]["opamp_grade"] == entry.parts.grade
    assert document["parts"]["resistor_family"] == entry.parts.resistors
    parts = document["parts"]
    elsewhere = {e["resistor"]: e["family"] for e in parts.get("ordered_elsewhere", [])}
    precise = set()  # a resistor alone, or the larger part of a series pair (hardware.md)
    for stage in document["stages"]:
        groups = [s for s in stage["inputs"] if not s.get("t_network")] + stage["feedback"]
        for group in (g["resistors"] for g in groups):
            precise.add(max(group, key=lambda d: spice[d]))
    for designator, ohm in spice.items():
        if designator in precise:  # the gain-setting parts: the chosen family's
            family = RESISTORS[elsewhere.get(designator, entry.parts.resistors)]
            assert mpns[designator] == family.mpn(ohm), (entry.name, designator)
        elif designator.startswith("R"):  # series, isolation: a listed part of its value
            assert mpns[designator] in {f.mpn(ohm) for f in RESISTORS.values()}, designator
    assert title[0] == f"spec sha256 {expected_hash}", (entry.name, title)
    assert f"op-amp {entry.parts.grade} ({entry.parts.opamp})" in title[1], title
    assert f"resistors {entry.parts.resistors}" in title[1], title


@pytest.mark.parametrize("name", BUILTINS)
def test_the_committed_netlists_are_one_design_with_the_chosen_parts(name: str) -> None:
    """netlists/: the SPICE netlist, circuit.json and the KiCad netlist (values, MPNs, title
    block) of each built-in show the one board built with its recorded part choice."""
    entry = parts_record().entry(name)
    document = json.loads((NETLISTS / f"{name}.circuit.json").read_text(encoding="utf-8"))
    net = NETLISTS / f"{name}.net"
    spice = _check_one_design((NETLISTS / f"{name}.cir").read_text(), net, document=document)
    mpns = {d: f.get("MPN", "") for d, f in _net_fields(net).items()}
    spec = builtin(name)
    expected = request_sha256(spec, entry.parts.options(build_defaults(spec)[0]))
    _check_parts_of_record(entry, mpns, _title_comments(net), expected, document, spice)


def test_the_documented_board_is_one_design_with_the_chosen_parts() -> None:
    """docs/kicad/: the BOM, KiCad netlist and schematic of ``build fully-coupled --board``
    show one board, with the recorded part choice's op-amp and resistors, and the title
    block's hash is that build's (the docs quoting it: test_generated.py)."""
    entry = parts_record().entry(DOC_ENTRY)
    kicad = ROOT / "docs" / "kicad"
    bom = _bom((kicad / "bom.csv").read_text(encoding="utf-8"))
    sheet = kicad / f"{DOC_STRUCTURE}.kicad_sch"
    net = kicad / f"{DOC_STRUCTURE}.net"
    documented = doc_build()  # what `build fully-coupled --board` writes as .cir, circuit.json
    document = json.loads(circuit_json(documented))
    spice = _check_one_design(build_netlist(documented), net, bom, sheet, document)
    mpns = {d: mpn for d, (_, mpn) in bom.items()}
    assert mpns == {d: f.get("MPN", "") for d, f in _net_fields(net).items()}
    spec = builtin(DOC_STRUCTURE)
    expected = request_sha256(spec, entry.parts.options(build_defaults(spec, board=True)[0]))
    for title in (_title_comments(net), _title_comments(sheet)):
        _check_parts_of_record(entry, mpns, title, expected, document, spice)
