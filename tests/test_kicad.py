"""KiCad outputs: the netlist read back (by an S-expression reader checked against
kinparse) equals the SPICE netlist, every symbol, footprint and pad named exists in KiCad's
installed libraries, the schematic's nets (worked out from its wires, labels and pins) are the
model's, and the files are deterministic."""

from __future__ import annotations

import math
import re
from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, given, settings
from kinparse import parse_netlist

from resolver_circuits import builtin
from resolver_circuits.circuit.compile import build
from resolver_circuits.circuit.model import Circuit
from resolver_circuits.errors import CircuitError
from resolver_circuits.hardware.assembly import Board, board_of_build
from resolver_circuits.hardware.kicad.names import net_name
from resolver_circuits.hardware.kicad.pcb_netlist import write_kicad_netlist
from resolver_circuits.hardware.kicad.schematic import write_kicad_schematic
from resolver_circuits.hardware.physical import physical_parts
from resolver_circuits.spec import BUILTINS, Spec
from resolver_circuits.spice.netlist import write_netlist
from tests.conftest import controllable_structures, sample_spec
from tests.kicad_readers import (
    PinKey,
    footprint_pads,
    official_pins,
    partition,
    read_kicad_netlist,
    schematic_nets,
    schematic_symbols,
    spice_elements,
    symbol_exists,
)

SI = {"k": 1e3, "M": 1e6, "n": 1e-9, "u": 1e-6, "p": 1e-12}


def _board(spec: Spec, extras: bool = False) -> Board:
    """A build's board; with the extras, its inputs buffered as ``build --board`` has them."""
    options = replace(spec.circuit, input_buffers=True) if extras else None
    return board_of_build(build(spec, options=options), extras)


def _number(text: str) -> float:
    """``4k7``, ``4p7`` (the unit letter as the decimal point), ``22p``, ``100``."""
    inner = next((c for c in text[1:-1] if c in SI), None)
    if inner is not None:
        return float(text.replace(inner, ".")) * SI[inner]
    return float(text[:-1]) * SI[text[-1]] if text[-1] in SI else float(text)


def _spice_pins(circuit: Circuit) -> tuple[dict[str, float | str], dict[PinKey, str]]:
    """Values and (designator, KiCad pin) -> net of the SPICE netlist; a section's pins and
    the power pins are found by name (+, -, output, V+, V-) on KiCad's own symbol."""
    elements = spice_elements(write_netlist(circuit))
    links = {nodes[1]: nodes[0] for name, nodes in elements.items() if name.startswith("VLINK")}
    values: dict[str, float | str] = {}
    nets: dict[PinKey, str] = {}
    for name, nodes in elements.items():
        nodes = [links.get(n, n) for n in nodes]
        if name[0] in "RC":
            values[name] = float(nodes[2])
            nets[(name, "1")], nets[(name, "2")] = nodes[0], nodes[1]
        elif name[0] == "D":
            values[name] = nodes[2]
            pins = {n: num for num, (_, n) in official_pins("Diode:1N4148W").items()}
            nets[(name, pins["A"])], nets[(name, pins["K"])] = nodes[0], nodes[1]
        elif name.startswith("XU"):
            package, letter = name[1:-1], name[-1]
            symbol = (
                "Amplifier_Operational:TL074"
                if circuit.options.package == "quad"
                else ("Amplifier_Operational:TL072")
            )
            pins = official_pins(symbol)
            unit = "ABCD".index(letter) + 1
            by_name = {n: num for num, (u, n) in pins.items() if u == unit}
            power = {n: num for num, (u, n) in pins.items() if n in ("V+", "V-")}
            for pin_name, net in zip(("+", "-", "~"), nodes[:3], strict=True):
                nets[(package, by_name[pin_name])] = net
            nets[(package, power["V+"])], nets[(package, power["V-"])] = nodes[3], nodes[4]
    return values, nets


def _groups(nets: dict[PinKey, str]) -> dict[str, set[PinKey]]:
    out: dict[str, set[PinKey]] = {}
    for key, net in nets.items():
        out.setdefault(net, set()).add(key)
    return out


def _check_against_spice(circuit: Circuit, board: Board, tmp_path: Path) -> None:
    path = tmp_path / "x.net"
    text = write_kicad_netlist(board)
    # pcbnew's NETLIST_READER::GuessNetlistFileType matches "[ ]*\(export[ ]+" line by line
    assert re.match(r" *\(export +\(version \"E\"\)\n", text)
    path.write_text(text, encoding="utf-8")
    parsed = read_kicad_netlist(path.read_text(encoding="utf-8"))
    values, spice = _spice_pins(circuit)
    kicad = {(p.ref, p.value) for p in parsed.parts}
    assert {ref for ref, _ in kicad} == {k[0] for k in spice}
    for ref, value in kicad:
        expected = values.get(ref)
        if isinstance(expected, float):
            assert math.isclose(_number(value), expected, rel_tol=5e-3), (ref, value, expected)
        elif expected is not None:
            assert expected == "d1n4148" and value == "1N4148W"
    kicad_nets = {n.name: set(n.pins) for n in parsed.nets}
    expected_nets = {net_name(net): pins for net, pins in _groups(spice).items()}
    assert kicad_nets == expected_nets
    codes = sorted(int(n.code) for n in parsed.nets)
    assert codes == list(range(1, len(codes) + 1))


@pytest.mark.parametrize(
    "name",
    [n if n == "one-dof" else pytest.param(n, marks=pytest.mark.slow) for n in BUILTINS],
)
def test_kicad_netlist_equals_the_spice_netlist(name: str, tmp_path: Path) -> None:
    board = _board(builtin(name))
    _check_against_spice(board.circuit, board, tmp_path)


def _check_library(board: Board) -> None:
    for part in physical_parts(board):
        assert symbol_exists(part.symbol), part.symbol
        pads = footprint_pads(part.footprint)
        assert pads is not None, f"{part.designator}: no footprint {part.footprint}"
        assert {p.number for p in part.pins} <= pads, part.designator
        symbol_pins = official_pins(part.symbol)
        assert set(symbol_pins) == pads or set(symbol_pins) <= pads, part.designator


@pytest.mark.parametrize("name", BUILTINS)
def test_symbols_footprints_and_pads_exist_in_kicad_libraries(name: str) -> None:
    _check_library(_board(builtin(name), extras=True))


def _model_nets(board: Board) -> set[frozenset[PinKey]]:
    nets: dict[str, set[PinKey]] = {}
    for part in physical_parts(board):
        for pin in part.pins:
            nets.setdefault(pin.net, set()).add((part.designator, pin.number))
    return partition(nets.values())


def _check_schematic(board: Board, tmp_path: Path) -> None:
    path = tmp_path / "x.kicad_sch"
    text = write_kicad_schematic(board)
    assert text.startswith("(kicad_sch\n  (version 20211123)\n  (generator eeschema)")
    path.write_text(text, encoding="utf-8")
    nets, problems = schematic_nets(path)
    assert problems == []
    parts = {p.designator: p for p in physical_parts(board)}
    drawn: dict[str, set[PinKey]] = {}
    for key, net in nets.items():
        drawn.setdefault(net, set()).add(key)
    wired = {(p.designator, q.number) for p in parts.values() for q in p.pins}
    unconnected = [g for g in drawn.values() if len(g) == 1 and not g <= wired]
    assert unconnected == []
    assert partition(drawn.values()) == _model_nets(board)
    for ref, lib_id, value, footprint, _ in schematic_symbols(path):
        if not ref.startswith("#"):
            part = parts[ref]
            assert (lib_id, value, footprint) == (part.symbol, part.value, part.footprint)


@pytest.mark.parametrize("extras", [False, True])
@pytest.mark.parametrize("name", ["one-dof", "fully-coupled"])
def test_schematic_nets_are_the_models(name: str, extras: bool, tmp_path: Path) -> None:
    _check_schematic(_board(builtin(name), extras), tmp_path)


def test_board_extras_are_in_netlist_schematic_and_bom_alike(tmp_path: Path) -> None:
    from resolver_circuits.hardware.bom import bom_rows

    board = _board(builtin("stanford-jpl"), extras=True)
    extras = {e.part.designator for e in board.extras}
    assert {d[:1] for d in extras} >= {"J", "T", "D", "C"}
    in_netlist = set(re.findall(r'\(comp\n\s*\(ref "([^"]*)"\)', write_kicad_netlist(board)))
    sch = tmp_path / "x.kicad_sch"
    sch.write_text(write_kicad_schematic(board), encoding="utf-8")
    in_schematic = {ref for ref, *_ in schematic_symbols(sch) if not ref.startswith("#")}
    in_bom = {d for row in bom_rows(board) for d in row.designators}
    every = {p.designator for p in board.parts}
    assert extras < every and in_netlist == in_schematic == in_bom == every


def test_outputs_are_deterministic() -> None:
    from resolver_circuits.hardware.bom import bom_rows, write_bom_csv

    first, second = (_board(builtin("stanford-jpl"), True) for _ in range(2))
    assert write_kicad_netlist(first) == write_kicad_netlist(second)
    assert write_kicad_schematic(first) == write_kicad_schematic(second)
    assert write_bom_csv(bom_rows(first)) == write_bom_csv(bom_rows(second))


@pytest.mark.slow
@settings(max_examples=5, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(controllable_structures(max_joints=8))
def test_random_structures_in_kicad(structure: object) -> None:
    import tempfile

    from resolver_circuits import Structure

    assert isinstance(structure, Structure)
    spec = Spec(structure, max_torque_nm=(0.05,) * structure.n_joints)
    try:
        plain, extras = _board(spec), _board(spec, extras=True)
    except CircuitError:
        assume(False)
        raise
    with tempfile.TemporaryDirectory() as folder:
        _check_against_spice(plain.circuit, plain, Path(folder))
        _check_library(extras)
        _check_schematic(extras, Path(folder))


@pytest.mark.slow
def test_the_netlist_reader_reads_what_kinparse_reads() -> None:
    """``read_kicad_netlist`` (a generic S-expression reader) against kinparse, on the
    committed fully-coupled netlist: the same parts, values, fields, nets, codes and pins."""
    path = Path(__file__).resolve().parent.parent / "netlists" / "fully-coupled.net"
    ours = read_kicad_netlist(path.read_text(encoding="utf-8"))
    theirs = parse_netlist(str(path))
    assert {p.ref: (p.value, p.fields) for p in ours.parts} == {
        p.ref: (p.value, {str(f.name): str(f.value) for f in p.fields}) for p in theirs.parts
    }
    assert len(ours.parts) == len(theirs.parts) > 50
    assert {(n.code, n.name, frozenset(n.pins)) for n in ours.nets} == {
        (n.code, n.name, frozenset((p.ref, p.num) for p in n.pins)) for n in theirs.nets
    }


@pytest.mark.parametrize(
    ("kind", "seed", "n", "lowering"),
    [("moment-arms", 17, 3, "folded"), ("real", 4, 3, "direct")],
)
@pytest.mark.slow
def test_t_networks_and_direct_stages_in_kicad(
    kind: str, seed: int, n: int, lowering: str, tmp_path: Path
) -> None:
    """A T-network input (its shunt to ground) and the literal lowering's stages: the KiCad
    netlist equals the SPICE one, and the schematic's drawn nets are the model's."""
    spec = sample_spec(kind, seed, n)
    spec = replace(spec, circuit=replace(spec.circuit, lowering=lowering))
    plain, extras = _board(spec), _board(spec, extras=True)
    assert lowering == "direct" or plain.circuit.summary.t_networks > 0
    _check_against_spice(plain.circuit, plain, tmp_path)
    _check_schematic(extras, tmp_path)
