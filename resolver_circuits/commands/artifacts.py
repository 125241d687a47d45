"""The text files of one ``Build``, and the committed ``netlists/`` (every file from one build).

``text_files``: the SPICE netlist, ``interface.json``, ``circuit.json`` and ``equations.md``;
the drawings, BOM and KiCad files come from ``hardware.schematic.drawing_files`` on the same
build's board; ``bringup_file`` the bring-up vectors of a board (``build --board``).
"""

from __future__ import annotations

from dataclasses import replace

from resolver_circuits.circuit.compile import Build, build
from resolver_circuits.circuit.documents import circuit_json, equations_markdown
from resolver_circuits.circuit.model import PartKind
from resolver_circuits.hardware.assembly import Board, board_of_build
from resolver_circuits.hardware.bom import bom_rows, write_bom_csv
from resolver_circuits.hardware.kicad.pcb_netlist import write_kicad_netlist
from resolver_circuits.hardware.kicad.project import kicad_files
from resolver_circuits.hardware.schematic.drawing_files import doc_images
from resolver_circuits.spec import BUILTINS, builtin
from resolver_circuits.spice.netlist import build_netlist
from resolver_circuits.validation.bringup import bringup_csv, bringup_probes

#: The structure whose board docs/hardware.md and docs/schematic.md show.
DOC_STRUCTURE = "fully-coupled"


def text_files(result: Build) -> dict[str, str]:
    """The netlist, ``interface.json``, ``circuit.json`` and ``equations.md`` of a build."""
    return {
        result.netlist_name: build_netlist(result),
        "interface.json": result.circuit.interface.to_json(),
        "circuit.json": circuit_json(result),
        "equations.md": equations_markdown(result),
    }


def bringup_file(result: Build, board: Board) -> str:
    """``bringup.csv`` of a board: every test point's and tendon output's expected reading."""
    probed = [e.part.nets[0] for e in board.extras if e.part.kind is PartKind.TEST_POINT]
    outputs = [p.name for p in result.circuit.interface.force_pins]
    nets = tuple(dict.fromkeys((*probed, *outputs)))
    return bringup_csv(result, bringup_probes(result, nets))


def shipped_netlists() -> dict[str, str]:
    """``netlists/``: the SPICE netlist, its interface and the KiCad netlist of each of the
    paper's structures, each trio from one build."""
    files: dict[str, str] = {}
    for name in BUILTINS:
        result = build(builtin(name))
        files[result.netlist_name] = build_netlist(result)
        files[f"{name}.interface.json"] = result.circuit.interface.to_json()
        files[f"{name}.net"] = write_kicad_netlist(board_of_build(result))
    return files


def doc_build() -> Build:
    """The build the documentation shows: ``build fully-coupled --board``'s circuit."""
    spec = builtin(DOC_STRUCTURE)
    return build(spec, options=replace(spec.circuit, input_buffers=True))  # as --board has it


def doc_files(image_formats: tuple[str, ...] = ("svg", "png")) -> dict[str, dict[str, bytes]]:
    """``docs/kicad/`` (the KiCad project and BOM of ``build fully-coupled --board``) and the
    schematic and block-diagram images of ``docs/images/`` in ``image_formats``, all from one
    build's board."""
    board = board_of_build(doc_build(), extras=True)
    kicad = {name: text.encode("utf-8") for name, text in kicad_files(board).items()}
    kicad["bom.csv"] = write_bom_csv(bom_rows(board)).encode("utf-8")
    return {"kicad": kicad, "images": doc_images(board, DOC_STRUCTURE, image_formats)}
