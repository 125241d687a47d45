"""The text files of one ``Build``, and the committed ``netlists/`` (every file from one build).

``text_files``: the SPICE netlist, ``interface.json``, ``circuit.json`` and ``equations.md``;
the drawings, BOM and KiCad files come from ``hardware.schematic.drawing_files`` on the same
build's board; ``bringup_file`` the bring-up vectors of a board (``build --board``).

The committed examples are built with the parts ``build``'s part choice picks:
``record_parts`` runs it for every ``recorded_targets`` entry (``scripts/update_generated.py``
writes the record), and ``shipped_netlists`` and ``doc_build`` build with the recorded parts.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from resolver_circuits.circuit.compile import Build, build
from resolver_circuits.circuit.documents import circuit_json, equations_markdown
from resolver_circuits.circuit.model import PartKind
from resolver_circuits.circuit.options import CircuitOptions
from resolver_circuits.commands.chosen_parts import (
    build_defaults,
    choose_entry,
    parts_record,
    request_sha256,
)
from resolver_circuits.dynamics.scenario import builtin_scenarios, resolve_scenario
from resolver_circuits.hardware.assembly import Board, board_of_build
from resolver_circuits.hardware.bom import bom_rows, write_bom_csv
from resolver_circuits.hardware.kicad.pcb_netlist import write_kicad_netlist
from resolver_circuits.hardware.kicad.project import kicad_files
from resolver_circuits.hardware.schematic.drawing_files import doc_images
from resolver_circuits.spec import BUILTINS, Spec, builtin
from resolver_circuits.spice.netlist import build_netlist
from resolver_circuits.validation.bringup import bringup_csv, bringup_probes
from resolver_circuits.validation.parts_record import PartsRecord, RecordEntry

#: The structure whose board docs/hardware.md and docs/schematic.md show.
DOC_STRUCTURE = "fully-coupled"
#: The record entry of the documented board (``build fully-coupled --board``).
DOC_ENTRY = f"{DOC_STRUCTURE} --board"


def recorded_targets() -> dict[str, tuple[Spec, bool]]:
    """Record entry name -> (spec, with ``--board``): every built-in spec, the documented
    board, and every built-in scenario's spec (what ``simulate``/``replay`` default to)."""
    targets = {name: (builtin(name), False) for name in BUILTINS}
    targets[DOC_ENTRY] = (builtin(DOC_STRUCTURE), True)
    for name in builtin_scenarios():
        targets[f"scenario {name}"] = (resolve_scenario(name).spec, False)
    return targets


def record_parts(report: Callable[[str], None] | None = None) -> PartsRecord:
    """Run ``build``'s part choice for every recorded target (minutes; ngspice); a target
    whose request is one already chosen (a scenario of a built-in spec) shares its entry."""
    entries: list[RecordEntry] = []
    for name, (spec, board) in recorded_targets().items():
        request = request_sha256(spec, build_defaults(spec, board)[0])
        same = [e for e in entries if e.request_sha256 == request]
        if same:
            entries.append(replace(same[0], name=name))
            continue
        if report is not None:
            report(f"part choice of {name}")
        entries.append(choose_entry(name, spec, board, report))
    return PartsRecord(tuple(entries))


def recorded_options(name: str, spec: Spec, board: bool = False) -> CircuitOptions:
    """``build``'s options for ``spec`` (``--board``) with the parts recorded as ``name``."""
    options, _ = build_defaults(spec, board)
    return parts_record().entry(name).parts.options(options)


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
    """``netlists/``: the SPICE netlist, its interface, ``circuit.json`` and the KiCad netlist
    of each of the paper's structures, each from one build with the parts ``build`` chooses."""
    files: dict[str, str] = {}
    for name in BUILTINS:
        spec = builtin(name)
        result = build(spec, options=recorded_options(name, spec))
        files[result.netlist_name] = build_netlist(result)
        files[f"{name}.interface.json"] = result.circuit.interface.to_json()
        files[f"{name}.circuit.json"] = circuit_json(result)
        files[f"{name}.net"] = write_kicad_netlist(board_of_build(result))
    return files


def doc_build() -> Build:
    """The build the documentation shows: ``build fully-coupled --board``'s circuit, with the
    parts its part choice picks."""
    spec = builtin(DOC_STRUCTURE)
    return build(spec, options=recorded_options(DOC_ENTRY, spec, board=True))


def doc_files(image_formats: tuple[str, ...] = ("svg", "png")) -> dict[str, dict[str, bytes]]:
    """``docs/kicad/`` (the KiCad project and BOM of ``build fully-coupled --board``) and the
    schematic and block-diagram images of ``docs/images/`` in ``image_formats``, all from one
    build's board."""
    board = board_of_build(doc_build(), extras=True)
    kicad = {name: text.encode("utf-8") for name, text in kicad_files(board).items()}
    kicad["bom.csv"] = write_bom_csv(bom_rows(board)).encode("utf-8")
    return {"kicad": kicad, "images": doc_images(board, DOC_STRUCTURE, image_formats)}
