"""Schematic layout and drawing: files, determinism, no overlaps, legibility limits."""

from __future__ import annotations

from dataclasses import replace
from itertools import combinations

import pytest

from resolver_circuits import builtin
from resolver_circuits.circuit.compile import build
from resolver_circuits.circuit.model import Circuit, PartKind, Role
from resolver_circuits.core.structure import Structure
from resolver_circuits.hardware.physical import section_pins
from resolver_circuits.hardware.schematic import (
    block_diagram_image,
    layout_schematic,
    schematic_images,
)
from resolver_circuits.hardware.schematic.geometry import (
    FONT_PT,
    Box,
    NetLabel,
    OpampSymbol,
    Rect,
    Sheet,
    Text,
    TwoTerminal,
    extent,
)
from resolver_circuits.hardware.schematic.layout import SHEET_H, SHEET_W
from resolver_circuits.spec import BUILTINS, Spec
from tests.conftest import sample_spec


def _circuit(name: str = "fully-coupled") -> Circuit:
    spec = builtin(name)
    return build(spec).circuit


def _chain(n: int) -> Circuit:
    """A pseudo-triangular chain of n joints: the deepest tree (n rectifier levels)."""
    rows = [[-1 if j <= i else 0 for j in range(n)] + [0] for i in range(n)]
    for i, row in enumerate(rows):
        row[i + 1] = i + 1
    structure = Structure(rows, [0.01] * n)
    return build(Spec(structure, max_torque_nm=(0.05,) * n)).circuit


def _boxes(sheet: Sheet) -> list[tuple[str, Box]]:
    out = []
    for item in sheet.items:
        box = extent(item)
        if box is not None:
            out.append(
                (
                    type(item).__name__
                    + ":"
                    + getattr(item, "designator", getattr(item, "text", "")),
                    box,
                )
            )
    return out


@pytest.mark.parametrize("name", BUILTINS)
def test_nothing_overlaps(name: str) -> None:
    for sheet in layout_schematic(_circuit(name)).sheets:
        boxes = _boxes(sheet)
        clashes = [(a, b) for (a, ba), (b, bb) in combinations(boxes, 2) if ba.overlaps(bb)]
        assert clashes == []


A3_MM = (420.0, 297.0)
MM_PER_UNIT = 12.7
"""schemdraw's drawing unit on screen (0.5 inch); an A3 print scales the sheet to A3_MM."""


def _check_a3(sheet: Sheet) -> None:
    """The sheet is A3's shape, everything lies inside its frame, the content stays clear of
    the title block, and every text prints at 5.5 pt or more on A3 (body text 7 pt)."""
    assert (sheet.width, sheet.height) == (SHEET_W, SHEET_H)
    assert sheet.width / sheet.height == pytest.approx(A3_MM[0] / A3_MM[1], rel=2e-3)
    scale = A3_MM[0] / (sheet.width * MM_PER_UNIT)
    frame = Box(0.0, -sheet.height, sheet.width, 0.0)
    title = next(i.box for i in sheet.items if isinstance(i, Rect) and i.box != frame)
    for item in sheet.items:
        box = extent(item)
        if box is None:
            continue
        assert frame.xmin <= box.xmin and box.xmax <= frame.xmax, item
        assert frame.ymin <= box.ymin and box.ymax <= frame.ymax, item
        inside_title = title.xmin <= box.xmin and box.ymax <= title.ymax
        assert inside_title or not box.overlaps(title), item
        if isinstance(item, Text):
            assert item.size * scale >= 5.5, item
    assert FONT_PT * scale >= 7.0


@pytest.mark.parametrize("name", BUILTINS)
def test_sheets_are_a3_readable_with_a_title_block(name: str) -> None:
    schematic = layout_schematic(_circuit(name))
    for sheet in schematic.sheets:
        _check_a3(sheet)
        texts = {i.text for i in sheet.items if isinstance(i, Text)}
        assert f"sheet {sheet.number} of {len(schematic.sheets)}   rev -" in texts


def test_every_opamp_pin_is_numbered() -> None:
    circuit = _circuit()
    for sheet in layout_schematic(circuit).sheets:
        texts = [i for i in sheet.items if isinstance(i, Text)]
        for symbol in (i for i in sheet.items if isinstance(i, OpampSymbol)):
            plus, minus, out = section_pins(circuit, symbol.designator)
            for number, at in ((minus, symbol.inn), (plus, symbol.inp), (out, symbol.out)):
                near = [
                    t
                    for t in texts
                    if t.text == str(number)
                    and abs(t.at[0] - at[0]) < 0.2
                    and abs(t.at[1] - at[1]) < 0.2
                ]
                assert near, (symbol.designator, number)


@pytest.mark.parametrize(
    ("kind", "seed", "n", "lowering"),
    [("moment-arms", 17, 3, "folded"), ("real", 4, 3, "direct")],
)
def test_t_networks_and_direct_stages_do_not_overlap(
    kind: str, seed: int, n: int, lowering: str
) -> None:
    spec = sample_spec(kind, seed, n)
    circuit = build(spec, options=replace(spec.circuit, lowering=lowering)).circuit
    for sheet in layout_schematic(circuit).sheets:
        boxes = _boxes(sheet)
        assert [(a, b) for (a, ba), (b, bb) in combinations(boxes, 2) if ba.overlaps(bb)] == []


@pytest.mark.slow
def test_large_structure_stays_on_sheets_without_overlaps() -> None:
    schematic = layout_schematic(_chain(8))
    assert len(schematic.sheets) > 1
    for sheet in schematic.sheets:
        _check_a3(sheet)
        boxes = _boxes(sheet)
        assert [(a, b) for (a, ba), (b, bb) in combinations(boxes, 2) if ba.overlaps(bb)] == []


def test_each_block_of_a_hand_has_sheets_of_its_own() -> None:
    rows = [[1, -1, 0, 0, 0], [0, 0, 1, -1, 0], [0, 0, 1, 1, -2]]  # a 1-joint and a 2-joint finger
    structure = Structure(rows, [0.01] * 3)
    circuit = build(Spec(structure, max_torque_nm=(0.05,) * 3)).circuit
    assert [b.tendons for b in structure.blocks] == [(0, 1), (2, 3, 4)]
    block_of = {s.section: s.block for s in circuit.stages}
    for stage in circuit.stages_of(Role.OUTPUT):
        tendon = structure.tendons.index(stage.name.removeprefix("F_"))
        assert stage.block == (0 if tendon < 2 else 1)
    assert {s.block for s in circuit.stages_of(Role.NODE)} == {0, 1}
    drawn: set[str] = set()
    for sheet in layout_schematic(circuit).sheets:
        sections = [i.designator for i in sheet.items if isinstance(i, OpampSymbol)]
        drawn.update(sections)
        assert len({block_of.get(d) for d in sections} - {None}) <= 1, sheet.number  # ties: None
    assert drawn >= set(block_of)


def test_every_part_labelled_with_designator_and_value() -> None:
    circuit = _circuit()
    texts = {i.text for i in layout_schematic(circuit).items() if isinstance(i, Text)}
    for part in circuit.parts:
        if part.kind is not PartKind.OPAMP:
            assert part.designator in texts and part.value in texts


def test_sections_and_labels_named() -> None:
    items = layout_schematic(_circuit()).items()
    sections = {i.designator for i in items if isinstance(i, OpampSymbol)}
    assert sections == {f"U{p}{s}" for p in (1, 2) for s in "ABCD"}
    assert {"n_x1_neg", "n_x1_pos", "tau_q1", "f_f4"} <= {
        i.net for i in items if isinstance(i, NetLabel)
    }


def test_output_is_deterministic() -> None:
    circuit = _circuit()
    first, second = schematic_images(circuit), schematic_images(_circuit())
    assert len(first) == len(layout_schematic(circuit).sheets) == 5
    assert first == second
    assert all(b"<svg" in sheet for sheet in first)
    assert all(b'height="297mm"' in s[:400] and b'width="420mm"' in s[:400] for s in first)
    a = block_diagram_image(circuit)
    assert a.startswith(b"<svg") and a == block_diagram_image(_circuit())


@pytest.mark.slow
def test_png_is_deterministic() -> None:
    circuit = _circuit("one-dof")
    first, second = schematic_images(circuit, "png"), schematic_images(circuit, "png")
    assert first == second
    assert first[0].startswith(b"\x89PNG")


def test_drawing_leaves_matplotlib_global_state_alone() -> None:
    import matplotlib
    import matplotlib.pyplot as plt

    backend, params = matplotlib.get_backend(), dict(matplotlib.rcParams)
    schematic_images(_circuit("one-dof"), "png")
    assert plt.get_fignums() == []
    assert matplotlib.get_backend() == backend and dict(matplotlib.rcParams) == params


def test_unknown_format_is_refused() -> None:
    with pytest.raises(ValueError, match=r"expected one of svg, png, pdf"):
        schematic_images(_circuit("one-dof"), "jpg")


def test_diodes_point_the_netlist_way() -> None:
    """Drawn start is the anode: the negative branch diode runs from its branch net down to the
    op-amp output, the positive one from the output down to its branch net."""
    circuit = _circuit()
    drawn = {
        i.designator: i for i in layout_schematic(circuit).items() if isinstance(i, TwoTerminal)
    }
    for stage in circuit.stages_of(Role.NODE):
        neg, pos = (drawn[d] for d in stage.diodes)
        assert neg.start[1] > neg.end[1] and pos.start[1] > pos.end[1]
        assert neg.end == pos.start
