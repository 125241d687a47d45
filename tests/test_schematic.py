"""Schematic layout and drawing: files, determinism, no overlaps, legibility limits."""

from __future__ import annotations

from dataclasses import replace
from itertools import combinations
from pathlib import Path

import pytest

from resolver_circuits import builtin, derive
from resolver_circuits.circuit.lower import lower
from resolver_circuits.circuit.model import Circuit, PartKind, Role
from resolver_circuits.core.structure import Structure
from resolver_circuits.hardware.schematic import (
    block_diagram_image,
    layout_schematic,
    schematic_images,
)
from resolver_circuits.hardware.schematic.geometry import (
    Box,
    NetLabel,
    OpampSymbol,
    Sheet,
    Text,
    TwoTerminal,
    extent,
)
from resolver_circuits.hardware.schematic.layout import MAX_HEIGHT, MAX_WIDTH
from resolver_circuits.spec import BUILTINS, Spec
from tests.conftest import sample_spec


def _circuit(name: str = "fully-coupled") -> Circuit:
    spec = builtin(name)
    return lower(derive(spec.structure), spec)


def _chain(n: int) -> Circuit:
    """A pseudo-triangular chain of n joints: the deepest tree (n rectifier levels)."""
    rows = [[-1 if j <= i else 0 for j in range(n)] + [0] for i in range(n)]
    for i, row in enumerate(rows):
        row[i + 1] = i + 1
    structure = Structure(rows, [0.01] * n)
    return lower(derive(structure), Spec(structure, max_torque_nm=(0.05,) * n))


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


@pytest.mark.parametrize(
    ("kind", "seed", "n", "lowering"),
    [("moment-arms", 17, 3, "folded"), ("real", 4, 3, "direct")],
)
def test_t_networks_and_direct_stages_do_not_overlap(
    kind: str, seed: int, n: int, lowering: str
) -> None:
    spec = sample_spec(kind, seed, n)
    circuit = lower(derive(spec.structure), spec, replace(spec.circuit, lowering=lowering))
    for sheet in layout_schematic(circuit).sheets:
        boxes = _boxes(sheet)
        assert [(a, b) for (a, ba), (b, bb) in combinations(boxes, 2) if ba.overlaps(bb)] == []


@pytest.mark.slow
def test_large_structure_stays_on_sheets_without_overlaps() -> None:
    schematic = layout_schematic(_chain(8))
    assert len(schematic.sheets) > 1
    for sheet in schematic.sheets:
        assert sheet.width <= MAX_WIDTH + 30 and sheet.height <= MAX_HEIGHT + 12
        boxes = _boxes(sheet)
        assert [(a, b) for (a, ba), (b, bb) in combinations(boxes, 2) if ba.overlaps(bb)] == []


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
    assert len(first) == len(layout_schematic(circuit).sheets) == 2
    assert first == second
    assert all(b"<svg" in sheet for sheet in first)
    a = block_diagram_image(circuit)
    b = block_diagram_image(derive(builtin("fully-coupled").structure))
    assert a.startswith(b"<svg") and len(b) > 0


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


@pytest.mark.slow
def test_doc_images_are_current() -> None:
    from resolver_circuits.hardware.schematic.outputs import doc_images

    docs = Path(__file__).resolve().parent.parent / "docs" / "images"
    for name, data in doc_images().items():
        if name.endswith(".svg"):
            assert data == (docs / name).read_bytes(), f"regenerate {name} (make generated)"
