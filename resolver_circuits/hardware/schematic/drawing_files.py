"""The drawing files of a board, as name -> bytes (writing them is the caller's job).

``drawing_files(board)``: ``schematic.svg`` (+ ``schematic-2.svg``...), ``block-diagram.svg``,
``bom.csv`` and the KiCad project (``<name>.kicad_sch``, ``<name>.net``, ``<name>.kicad_pro``);
``doc_images(board, stem)``: the same drawings as SVG and PNG, for docs/schematic.md.
"""

from __future__ import annotations

from resolver_circuits.hardware.assembly import Board
from resolver_circuits.hardware.bom import BomFormat, bom_rows, write_bom_csv
from resolver_circuits.hardware.kicad.project import kicad_files
from resolver_circuits.hardware.schematic.block_diagram import block_diagram_image
from resolver_circuits.hardware.schematic.draw import schematic_images, sheet_names


def drawing_files(board: Board, bom_format: BomFormat = BomFormat.FULL) -> dict[str, bytes]:
    """Schematic sheets, block diagram, BOM (in ``bom_format``) and KiCad project of a board.

    Raises:
        SpecError: a resistor tolerance no catalogue family holds.
    """
    sheets = schematic_images(board, "svg")
    files = dict(zip(sheet_names("schematic.svg", len(sheets)), sheets, strict=True))
    files["block-diagram.svg"] = block_diagram_image(board.circuit, "svg")
    files["bom.csv"] = write_bom_csv(bom_rows(board), bom_format).encode("utf-8")
    files.update((name, text.encode("utf-8")) for name, text in kicad_files(board).items())
    return files


def doc_images(
    board: Board, stem: str, formats: tuple[str, ...] = ("svg", "png")
) -> dict[str, bytes]:
    """A board's schematic sheets and block diagram in ``formats`` (SVG and PNG), named
    ``<stem>-...`` (the images embedded in docs/schematic.md)."""
    files: dict[str, bytes] = {}
    for fmt in formats:
        sheets = schematic_images(board, fmt)
        files.update(zip(sheet_names(f"{stem}-schematic.{fmt}", len(sheets)), sheets, strict=True))
        files[f"{stem}-block-diagram.{fmt}"] = block_diagram_image(board.circuit, fmt)
    return files
