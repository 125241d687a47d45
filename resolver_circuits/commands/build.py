"""``resolver-circuits build SPEC -o DIR``: the netlist, interface and reports.

Unless ``--grade`` forces one (or ``--monte-carlo 0``), the op-amp grade and resistor family
are chosen: the cheapest listed parts whose boards meet ``--error-goal`` at a 99% Monte Carlo
yield in ngspice (``validation.choose``); the BOM names the grade
(``CircuitOptions.opamp_grade``).
"""

from __future__ import annotations

import argparse
import re
import sys
from typing import Any

from resolver_circuits.circuit.compile import Build, build
from resolver_circuits.circuit.options import Lowering
from resolver_circuits.commands import SPEC_HELP
from resolver_circuits.commands.artifacts import bringup_file, text_files
from resolver_circuits.commands.boards import (
    BUILD_DRAWS,
    add_board_arguments,
    board_options,
    board_study,
)
from resolver_circuits.commands.files import check_output_folder, write_files
from resolver_circuits.errors import SpecError
from resolver_circuits.hardware.assembly import Board, board_of_build
from resolver_circuits.hardware.bom import BOM_FORMATS, BomFormat
from resolver_circuits.hardware.pcb.board_layout import LAYER_COUNTS
from resolver_circuits.hardware.pcb.pcb_files import pcb_of
from resolver_circuits.hardware.pcb.pcbnew_edge import require_pcbnew
from resolver_circuits.hardware.schematic.drawing_files import drawing_files
from resolver_circuits.parts.opamps import OPAMP_NAMES, opamp
from resolver_circuits.spec import resolve_spec
from resolver_circuits.validation.assessment import Assessment
from resolver_circuits.validation.choose import choose_parts
from resolver_circuits.validation.faults import fault_cases, faults_json, faults_summary

EXIT_GOAL_MISSED = 1
EXIT_UNROUTED = 3
DRAWS = BUILD_DRAWS


def register(sub: Any) -> None:
    p = sub.add_parser(
        "build", help="compile the resolver into an op-amp circuit and write its files"
    )
    p.add_argument("spec", help=SPEC_HELP)
    p.add_argument("-o", "--output", required=True, help="output folder")
    p.add_argument("--tree", help="force the tree, e.g. '((1,2),(3,4))'")
    p.add_argument("--opamp", choices=OPAMP_NAMES, help="op-amp model (default: spec or tl07x)")
    add_board_arguments(p, draws_default=DRAWS)
    p.add_argument(
        "--lowering",
        choices=[m.value for m in Lowering],
        help="folded (default: one rectifier op-amp per tree node) or direct (the equations "
        "as written: a summer per node argument, a rectifier per O+/O-, a stage per |x|)",
    )
    p.add_argument(
        "--board",
        action="store_true",
        help="add the board extras: input/output/power connectors, reverse-polarity "
        "protection, bulk capacitors, test points (KiCad files, schematic and BOM alike); "
        "turns on --input-buffers (series resistor and follower per input, clamps on the board)",
    )
    p.add_argument(
        "--bom-format",
        choices=BOM_FORMATS,
        default=BomFormat.FULL.value,
        help="bom.csv columns: full (default) or assembly (designator, quantity, value, "
        "footprint, manufacturer, MPN)",
    )
    p.add_argument("--revision", default="A", help="board revision for the title block (A)")
    p.add_argument(
        "--faults",
        action="store_true",
        help="with --board: simulate overdrive (inputs at 2x full scale), a missing rail and "
        "power-up in ngspice and write faults.json (docs/hardware.md)",
    )
    p.add_argument(
        "--pcb",
        action="store_true",
        help="also place and route the board (implies --board) and write <name>.kicad_pcb, "
        "KiCad's DRC report, top and bottom renders and <name>-fab.zip (Gerbers, drill, "
        "pick and place, assembly BOM); needs KiCad 6 (Debian package kicad)",
    )
    p.add_argument(
        "--layers",
        type=int,
        choices=LAYER_COUNTS,
        default=2,
        help="copper layers of the --pcb board (2; 4 adds two inner ground planes)",
    )
    p.set_defaults(run=run)


def _progress(message: str) -> None:
    print(f"build: {message}", file=sys.stderr, flush=True)


def run(args: argparse.Namespace) -> int:
    check_output_folder(args.output)
    revision = _revision(args.revision)
    args.board = args.board or args.pcb  # a PCB is of the board with its interfaces
    if args.faults and not args.board:
        raise SpecError("--faults checks the board's interfaces; add --board")
    if args.pcb:
        require_pcbnew()
    spec = resolve_spec(args.spec)
    options = board_options(args, spec.circuit.overridden(lowering=args.lowering))
    if args.board:  # a board's inputs are buffered (series resistor, clamps, follower)
        options = options.overridden(input_buffers=True)
    study = board_study(args, options)
    verdict, status = "", 0
    if study.draws > 0 and not args.grade and not opamp(options.opamp).is_ideal:
        family = options.opamp if args.opamp else None
        resistors = options.resistors.key if args.resistors else None
        choice = choose_parts(
            spec, study, args.tree, options, opamp=family, resistors=resistors, report=_progress
        )
        result = choice.best.build
        assessment = Assessment(choice, None, choice.best.crossings)
        verdict = "; " + assessment.verdict
        status = 0 if assessment.passed else EXIT_GOAL_MISSED
    else:
        result = build(spec, tree=args.tree, options=options)
    board = board_of_build(result, extras=args.board, revision=revision)
    drawings = {
        **drawing_files(board, BomFormat(args.bom_format)),
        **_board_files(args, result, board),
    }
    pcb = pcb_of(board, args.layers) if args.pcb else None
    pcb_files = pcb.files if pcb else {}
    written = write_files(args.output, {**text_files(result), **drawings, **pcb_files})
    c = result.circuit.summary
    print(
        f"{spec.name}: {c.opamps} op-amps ({c.packages} x {result.circuit.options.grade.name}), "
        f"{c.resistors} resistors ({result.circuit.options.resistors.key}), {c.diodes} diodes, "
        f"depth {c.depth}; nominal error {result.nominal.max_pct_fs:.4f}% FS, "
        f"{result.tolerance_p95_pct_fs:.3f}% FS (p95) with "
        f"{result.circuit.options.resistor_tolerance_pct:g}% resistors{verdict}",
        file=sys.stderr,
    )
    for path in written:
        print(path)
    if pcb is not None:
        print(pcb.verdict(), file=sys.stderr)
        if not pcb.complete:
            return EXIT_UNROUTED
    return status


def _board_files(args: argparse.Namespace, result: Build, board: Board) -> dict[str, bytes]:
    """``bringup.csv`` with ``--board``; ``faults.json`` with ``--faults`` (ngspice)."""
    files: dict[str, bytes] = {}
    if args.board:
        files["bringup.csv"] = bringup_file(result, board).encode("utf-8")
    if args.faults:
        cases = fault_cases(result)
        files["faults.json"] = faults_json(cases).encode("utf-8")
        _progress(faults_summary(cases))
    return files


def _revision(text: str) -> str:
    """A revision for the title block: 1 to 16 of ``A-Z a-z 0-9 . _ + -`` (it is written
    into SVG, KiCad S-expressions and Markdown, where other characters mean something)."""
    if not re.fullmatch(r"[A-Za-z0-9._+-]{1,16}", text):
        raise SpecError(
            f"--revision {text!r}: expected 1 to 16 letters, digits or . _ + -, e.g. A or 1.2"
        )
    return text
