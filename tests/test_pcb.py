"""``build --pcb``: placement (courtyards, decoupling, edges) from the footprints' own
courtyard layers, and the KiCad checks of a built board (DRC report, nets against SPICE,
Gerbers read back by gerbonara, determinism). KiCad's pcbnew is installed by
scripts/setup.sh; the tests that run it are ``slow`` and ``pcb``."""

from __future__ import annotations

import io
import re
import zipfile
from pathlib import Path

import pytest

from resolver_circuits import builtin
from resolver_circuits.circuit.compile import build
from resolver_circuits.circuit.model import PartKind
from resolver_circuits.cli import main
from resolver_circuits.hardware.assembly import Board, board_of_build
from resolver_circuits.hardware.pcb import pcbnew_edge
from resolver_circuits.hardware.pcb.footprints import load_footprint, parse_footprint
from resolver_circuits.hardware.pcb.groups import group_parts
from resolver_circuits.hardware.pcb.pcb_files import pcb_of
from resolver_circuits.hardware.pcb.placement import Placed, place
from resolver_circuits.hardware.physical import physical_parts, power_pins
from tests.test_kicad import _groups, _spice_pins

# its module fixture is costly: every test of this file runs on one xdist worker (loadgroup)
pytestmark = pytest.mark.xdist_group("test_pcb")

DECOUPLING_MM = 3.0


def _board(name: str) -> Board:
    """The board ``build NAME --pcb --grade TL074C`` lays out: its inputs buffered, as
    ``--board`` makes them, and the forced grade."""
    spec = builtin(name)
    options = spec.circuit.overridden(input_buffers=True, opamp="tl07x", opamp_grade="TL074C")
    return board_of_build(build(spec, options=options), extras=True)


def _placed(board: Board) -> list[Placed]:
    return place(group_parts(board, physical_parts(board)))


def test_courtyard_is_read_from_the_crtyd_layer() -> None:
    text = (
        '(footprint "X" (fp_line (start -2 -1) (end 3 -1) (layer "F.CrtYd") (width 0.05))'
        ' (fp_line (start 3 -1) (end 3 1.5) (layer "F.CrtYd") (width 0.05))'
        ' (fp_line (start -9 -9) (end 9 9) (layer "F.SilkS") (width 0.12))'
        ' (pad "1" smd rect (at 0 0 90) (size 1 2) (layers "F.Cu")))'
    )
    fp = parse_footprint("Lib:X", text)
    assert (fp.courtyard.x0, fp.courtyard.y0, fp.courtyard.x1, fp.courtyard.y1) == (-2, -1, 3, 1.5)
    pad = fp.pad("1").box
    assert (pad.width_mm, pad.height_mm) == (2, 1)  # turned by 90 degrees
    soic = load_footprint("Package_SO:SOIC-14_3.9x8.7mm_P1.27mm").courtyard
    assert soic.width_mm == pytest.approx(7.4) and soic.height_mm == pytest.approx(9.16)


@pytest.mark.parametrize("name", ["one-dof", pytest.param("fully-coupled", marks=pytest.mark.slow)])
def test_courtyards_never_overlap_and_every_part_is_placed(name: str) -> None:
    board = _board(name)
    placed = _placed(board)
    assert sorted(p.part.designator for p in placed) == sorted(
        p.designator for p in physical_parts(board)
    )
    for k, a in enumerate(placed):
        for b in placed[k + 1 :]:
            assert not a.courtyard.overlaps(b.courtyard), (a.part.designator, b.part.designator)


@pytest.mark.parametrize("name", ["one-dof", pytest.param("fully-coupled", marks=pytest.mark.slow)])
def test_decoupling_capacitors_sit_within_3_mm_of_their_power_pins(name: str) -> None:
    board = _board(name)
    placed = {p.part.designator: p for p in _placed(board)}
    owners = {p.designator: p.owner for p in board.parts}
    caps = [p for p in placed.values() if p.part.purpose.startswith("decoupling")]
    assert caps
    for cap in caps:
        package = placed[owners[cap.part.designator]]
        pins = power_pins(board.circuit, package.part.designator)
        nets = {q.number: q.net for q in package.part.pins}
        rail = next(str(n) for n in pins if nets[str(n)] in {q.net for q in cap.part.pins})
        cap_pad = next(q.number for q in cap.part.pins if q.net == nets[rail])
        gap = cap.pad_box(cap_pad).distance(package.pad_box(rail))
        assert gap <= DECOUPLING_MM, (cap.part.designator, gap)


def test_designators_overlap_no_other_designator_and_no_pad() -> None:
    from resolver_circuits.hardware.pcb.footprints import Box
    from resolver_circuits.hardware.pcb.silk import _text_box, designator_positions

    placed = tuple(_placed(_board("one-dof")))
    outline = Box(-20.0, -20.0, 200.0, 200.0)  # room all round: no place is outside
    at = designator_positions(placed, outline)
    boxes = {ref: _text_box(x, y, ref) for ref, (x, y) in at.items()}
    refs = sorted(boxes)
    for k, a in enumerate(refs):
        for b in refs[k + 1 :]:
            assert not boxes[a].overlaps(boxes[b]), (a, b)
    pads = [pad.box.moved(p.x_mm, p.y_mm) for p in placed for pad in p.footprint.pads]
    assert not any(box.overlaps(pad) for box in boxes.values() for pad in pads)


def test_connectors_sit_on_their_edges() -> None:
    board = _board("one-dof")
    placed = _placed(board)
    packages = [p.courtyard for p in placed if p.part.kind is PartKind.OPAMP]
    for p in placed:
        if p.part.kind is not PartKind.CONNECTOR:
            continue
        if p.part.purpose.startswith("input") or p.part.purpose.startswith("power"):
            assert all(p.courtyard.x1 < c.x0 for c in packages), p.part.designator
        if p.part.purpose.startswith("output"):
            assert all(p.courtyard.x0 > c.x1 for c in packages), p.part.designator


def test_without_pcbnew_build_pcb_says_what_to_install_and_writes_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(pcbnew_edge, "KICAD_PYTHON", str(tmp_path / "no-python"))
    out = tmp_path / "out"
    assert main(["build", "one-dof", "-o", str(out), "--pcb", "--grade", "TL074C"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "kicad" in err[0]
    assert not out.exists() or not any(out.iterdir())


def test_stable_uuids_number_uuids_in_order() -> None:
    a = b"(tstamp 0b1e4c5e-1111-4222-8333-123456789abc) (uuid 0b1e4c5e-1111-4222-8333-123456789abc)"
    b = b"(tstamp 9f00aa00-1111-4222-8333-123456789abc) (uuid 9f00aa00-1111-4222-8333-123456789abc)"
    assert pcbnew_edge.stable_uuids(a) == pcbnew_edge.stable_uuids(b)
    assert pcbnew_edge.stable_uuids(a) != a


BOARD = "one-dof"
"""The smallest built-in: the KiCad tests build it once (module fixture); the sweep over the
built-ins, random structures n = 2..8 and the hand is ``benchmarks/bench_pcb.py``."""


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("pcb")
    assert main(["build", BOARD, "-o", str(out), "--pcb", "--grade", "TL074C"]) == 0
    return out


def _report(out: Path) -> str:
    return (out / f"{BOARD}-drc.rpt").read_text()


def _error_kinds(report: str) -> set[str]:
    """The kinds (``[unconnected_items]``, ``[clearance]``, ...) of KiCad's error entries."""
    lines = report.splitlines()
    return {
        lines[k - 1].split("]")[0] + "]"
        for k, line in enumerate(lines)
        if "Severity: error" in line and k > 0
    }


def _unconnected(report: str) -> int:
    found = re.search(r"\*\* Found (\d+) unconnected pads \*\*", report)
    assert found is not None, "KiCad's report has no unconnected count"
    return int(found.group(1))


@pytest.mark.slow
@pytest.mark.pcb
def test_kicad_drc_finds_no_error_and_nothing_unconnected(built: Path) -> None:
    """Fully routed and clean in KiCad's own DRC: no violation, no unconnected item."""
    report = _report(built)
    assert _error_kinds(report) == set(), _error_kinds(report)
    assert report.count("Severity: error") == 0
    assert _unconnected(report) == 0


def _pcb_pads(path: Path) -> dict[tuple[str, str], str]:
    from kiutils.board import Board as KiBoard

    pads: dict[tuple[str, str], str] = {}
    for fp in KiBoard.from_file(str(path)).footprints:
        ref = next(t.text for t in fp.graphicItems if getattr(t, "type", "") == "reference")
        for pad in fp.pads:
            if pad.net is not None and pad.net.name:
                pads[(ref, pad.number)] = pad.net.name
    return pads


@pytest.mark.slow
@pytest.mark.pcb
def test_board_nets_equal_the_spice_netlists(built: Path) -> None:
    board = _board(BOARD)
    _, spice = _spice_pins(board.circuit)
    pads = _pcb_pads(built / f"{BOARD}.kicad_pcb")
    on_board = {key: net for key, net in pads.items() if key in spice}
    assert set(on_board) == set(spice)
    board_groups = {frozenset(g) for g in _groups(on_board).values()}
    spice_groups = {frozenset(g) for g in _groups(spice).values()}
    assert board_groups == spice_groups


@pytest.mark.slow
@pytest.mark.pcb
def test_gerbers_read_back_with_the_outline_and_two_copper_layers(built: Path) -> None:
    from gerbonara import GerberFile, LayerStack
    from gerbonara.utils import MM

    folder = built / "fab"
    with zipfile.ZipFile(io.BytesIO((built / f"{BOARD}-fab.zip").read_bytes())) as z:
        z.extractall(folder)
        names = set(z.namelist())
    assert {"README.md", "bom.csv", f"{BOARD}-pos.csv", f"{BOARD}-PTH.drl"} <= names
    stack = LayerStack.open(folder)
    layers = set(stack.graphic_layers)
    assert {("top", "copper"), ("bottom", "copper"), ("mechanical", "outline")} <= layers
    assert not any(side.startswith("inner") for side, _ in layers)
    (bx0, by0), (bx1, by1) = GerberFile.open(folder / f"{BOARD}-Edge_Cuts.gbr").bounding_box(
        unit=MM
    )
    outline = load_outline(built)
    assert bx1 - bx0 == pytest.approx(outline[0] + 0.1, abs=1e-3)
    assert by1 - by0 == pytest.approx(outline[1] + 0.1, abs=1e-3)


def load_outline(out: Path) -> tuple[float, float]:
    """The outline's width and height from the README of the fab zip."""
    with zipfile.ZipFile(out / f"{BOARD}-fab.zip") as z:
        readme = z.read("README.md").decode()
    width, height = re.search(r"Board ([\d.]+) x ([\d.]+) mm", readme).groups()  # type: ignore[union-attr]
    return float(width), float(height)


@pytest.mark.slow
@pytest.mark.pcb
def test_the_same_spec_gives_a_byte_identical_board(built: Path) -> None:
    """The fixture's files again from the same spec (placement, routing and KiCad's part
    run a second time), byte for byte."""
    again = pcb_of(_board(BOARD))
    for name in (f"{BOARD}.kicad_pcb", f"{BOARD}-fab.zip", f"{BOARD}-top.svg"):
        assert again.files[name] == (built / name).read_bytes(), name


@pytest.mark.slow
@pytest.mark.pcb
def test_four_layers_add_two_inner_ground_planes() -> None:
    pcb = pcb_of(_board(BOARD), layers=4)
    names = set(zipfile.ZipFile(io.BytesIO(pcb.files[f"{BOARD}-fab.zip"])).namelist())
    assert {f"{BOARD}-In1_Cu.gbr", f"{BOARD}-In2_Cu.gbr"} <= names
    text = pcb.files[f"{BOARD}.kicad_pcb"].decode()
    assert '(layer "In1.Cu")' in text and '(layer "In2.Cu")' in text
    report = pcb.files[f"{BOARD}-drc.rpt"].decode()
    assert _error_kinds(report) == set() and _unconnected(report) == 0
    assert pcb.complete


@pytest.mark.slow
def test_a_board_left_unrouted_is_said_in_one_line_and_exits_3(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """The command's answer to a routing that leaves nets (the router stubbed to leave one,
    KiCad's part stubbed): one line with the count, the placed board still written, exit 3."""
    from dataclasses import replace

    from resolver_circuits.hardware.pcb import pcb_files
    from resolver_circuits.hardware.pcb.board_layout import Layout, layout_board
    from resolver_circuits.hardware.pcb.routing import Routing

    def unfinished(board: Board, layers: int = 2) -> Layout:
        layout = layout_board(board, layers)
        return replace(layout, routing=Routing(layout.routing.tracks, (), ("n_x",)))

    def checked(plan: str, name: str, extra: dict[str, str]) -> pcbnew_edge.Checked:
        return pcbnew_edge.Checked({f"{name}.kicad_pcb": plan.encode()}, 0, 0, 1)

    monkeypatch.setattr(pcb_files, "layout_board", unfinished)
    monkeypatch.setattr(pcb_files, "run_pcbnew", checked)
    monkeypatch.setattr(pcb_files, "require_pcbnew", lambda: None)
    monkeypatch.setattr("resolver_circuits.commands.build.require_pcbnew", lambda: None)
    out = tmp_path / "out"
    assert main(["build", BOARD, "-o", str(out), "--pcb", "--grade", "TL074C"]) == 3
    lines = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("pcb ")]
    assert lines == [
        f"pcb {BOARD}: 1 nets left unrouted; KiCad DRC 0 errors, 1 unconnected items, 0 warnings"
    ]
    assert (out / f"{BOARD}.kicad_pcb").exists()
