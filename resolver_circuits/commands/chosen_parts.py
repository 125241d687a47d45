"""The parts of a spec's build, for ``simulate``, ``replay`` and the committed examples.

``build SPEC`` chooses the op-amp grade and resistor family (``validation.choose``); every
other command that builds a circuit from a spec alone uses the same parts:
``default_parts`` gives the options ``build SPEC`` (``--board``: ``build SPEC --board``) writes
its files with. It reads them from the parts record (``validation.parts_record``,
``specs/parts_chosen.json``) when the record holds this exact request and study, and otherwise
runs the part choice exactly as ``build`` does. ``parts_from`` reads the parts of an existing
build folder's ``circuit.json`` (``--parts-from``).
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable
from dataclasses import replace
from importlib import resources
from pathlib import Path
from typing import Any

from resolver_circuits.circuit.compile import Request, build
from resolver_circuits.circuit.ideal.behavioral import NetlistBundle
from resolver_circuits.circuit.options import CircuitOptions
from resolver_circuits.commands.boards import (
    BUILD_DRAWS,
    add_board_arguments,
    board_options,
    board_study,
)
from resolver_circuits.errors import CircuitError
from resolver_circuits.hardware.assembly import spec_hash
from resolver_circuits.parts.opamps import opamp
from resolver_circuits.parts.types import OpAmpKey
from resolver_circuits.spec import Spec
from resolver_circuits.spice.netlist import build_netlist
from resolver_circuits.textfiles import read_text
from resolver_circuits.validation.choose import Study, choose_parts
from resolver_circuits.validation.parts_record import RECORD_FILE, PartsRecord, RecordEntry
from resolver_circuits.validation.picked_parts import ChosenParts

#: ``circuit.json``'s name for the pass that adds the input buffers (``--board``).
_BUFFERS_PASS = "input buffers"


def build_defaults(spec: Spec, board: bool = False) -> tuple[CircuitOptions, Study]:
    """The circuit options and part-choice study of ``build SPEC`` (with ``--board``) before
    the parts are chosen: the build command's own option defaults, parsed by its parser."""
    parser = argparse.ArgumentParser(add_help=False)
    add_board_arguments(parser, draws_default=BUILD_DRAWS)
    args = parser.parse_args(["--no-progress"], argparse.Namespace(opamp=None))  # no --opamp
    options = board_options(args, spec.circuit)
    if board:
        options = options.overridden(input_buffers=True)
    return options, board_study(args, options)


def request_sha256(spec: Spec, options: CircuitOptions) -> str:
    """The spec hash (as the title block's ``spec sha256``) of ``spec`` with ``options``."""
    return spec_hash(Request(spec.structure, spec.max_torque_nm, spec.motors, options))


def parts_record() -> PartsRecord:
    """The committed parts record (``resolver_circuits/specs/parts_chosen.json``)."""
    path = resources.files("resolver_circuits").joinpath("specs", RECORD_FILE)
    return PartsRecord.from_json(path.read_text(encoding="utf-8"))


def record_path() -> Path:
    """Where ``scripts/update_generated.py`` writes the parts record (in this checkout)."""
    return Path(__file__).resolve().parent.parent / "specs" / RECORD_FILE


def choose_entry(
    name: str, spec: Spec, board: bool = False, report: Callable[[str], None] | None = None
) -> RecordEntry:
    """Run ``build``'s part choice for ``spec`` and describe its outcome as a record entry."""
    options, study = build_defaults(spec, board)
    choice = choose_parts(spec, study, None, options, report=report)
    return RecordEntry.of_choice(name, request_sha256(spec, options), study, choice)


def default_parts(
    spec: Spec, board: bool = False, report: Callable[[str], None] | None = None
) -> tuple[CircuitOptions, str]:
    """The options of ``build SPEC``'s files (its chosen parts) and one line saying so.

    Raises:
        CircuitError: the record cannot be read, or the circuit cannot be built.
    """
    options, label, source = _build_parts(spec, board, report)
    return options, f"parts: {label}, {source}"


def _build_parts(
    spec: Spec, board: bool, report: Callable[[str], None] | None
) -> tuple[CircuitOptions, str, str]:
    """(options, parts label, where the parts come from) of ``build SPEC``'s files."""
    options, study = build_defaults(spec, board)
    if study.draws == 0 or opamp(options.opamp).is_ideal:
        return options, options.grade.name, "the spec's (build chooses none)"
    command = f"build {spec.name}{' --board' if board else ''}"
    entry = parts_record().lookup(request_sha256(spec, options), study)
    if entry is not None:
        source = f"the part choice of `{command}`, recorded in {RECORD_FILE}"
        return entry.parts.options(options), entry.parts.label, source
    if report is not None:
        report(f"choosing parts as `{command}` does (not in {RECORD_FILE}); this takes a while")
    parts = choose_entry(spec.name, spec, board, report).parts
    return parts.options(options), parts.label, f"chosen as `{command}` chooses them"


Forced = tuple[str | None, str | None, str | None]
"""The op-amp family, grade and resistor family a command line forces (None: free)."""


def forced_parts(args: argparse.Namespace, options: CircuitOptions) -> Forced:
    """What ``--opamp``, ``--grade`` and ``--resistors`` force (``board_options`` read them)."""
    family = options.opamp if (args.grade or args.opamp) else None
    grade = options.opamp_grade if args.grade else None
    return family, grade, options.resistors.key if args.resistors else None


def command_parts(
    spec: Spec,
    options: CircuitOptions,
    forced: Forced,
    report: Callable[[str], None] | None = None,
) -> tuple[CircuitOptions, str]:
    """``options`` with the parts of ``build SPEC`` (``default_parts``) for a command that
    builds the spec itself (``validate``, ``compare``), but for what its command line forces
    (``forced_parts``): a forced op-amp comes with the spec's resistor family unless that is
    forced too, as ``build --grade`` has it; forced resistors keep the chosen op-amp. Returns
    the options and one line on them."""
    family, _, resistors = forced
    if family is not None or opamp(options.opamp).is_ideal:
        how = "forced" if family is not None else "the spec's (build chooses none)"
        return options, f"parts: {options.grade.name} + {options.resistors.key}, {how}"
    chosen, label, source = _build_parts(spec, False, report)
    if resistors is None:
        return ChosenParts.of(chosen).options(options), f"parts: {label}, {source}"
    parts = replace(ChosenParts.of(chosen), resistors=resistors)
    line = f"parts: {parts.label}, the resistors forced, the op-amp {source}"
    return parts.options(options), line


def circuit_with(spec: Spec, options: CircuitOptions) -> tuple[str, NetlistBundle]:
    """(label, netlist and interface) of ``spec``'s build with ``options``' parts."""
    result = build(spec, options=options)
    bundle = NetlistBundle(build_netlist(result), result.circuit.interface)
    return f"{options.grade.name} + {options.resistors.key}", bundle


def parts_from(path: str, spec: Spec) -> tuple[CircuitOptions, str]:
    """The options of ``spec``'s build with the parts (and input buffers) of a build folder
    ``path`` (or its ``circuit.json``), and one line saying so.

    Raises:
        CircuitError: no readable ``circuit.json``, a build of another structure, or parts the
            catalogue does not list.
    """
    given = Path(path)
    file = given / "circuit.json" if given.is_dir() else given
    document = _circuit_document(read_text(str(file), "circuit.json", CircuitError), str(file))
    if document.get("name") != spec.name:
        raise CircuitError(
            f"--parts-from {path}: circuit.json is a build of {document.get('name')!r}, not of "
            f"{spec.name!r}; give the folder of a build of {spec.name}"
        )
    parts = document["parts"]
    try:
        chosen = ChosenParts(
            OpAmpKey(parts["opamp_model"]), str(parts["opamp_grade"]), str(parts["resistor_family"])
        )
    except (KeyError, TypeError, ValueError) as exc:
        message = f"--parts-from {path}: circuit.json names no listed parts ({exc})"
        raise CircuitError(message) from None
    buffered = _BUFFERS_PASS in document.get("passes", [])
    options, _ = build_defaults(spec, board=buffered)
    return chosen.options(options), f"parts: {chosen.label}, from {file}"


def _circuit_document(text: str, source: str) -> dict[str, Any]:
    try:
        document = json.loads(text)
    except json.JSONDecodeError as exc:
        raise CircuitError(f"{source} is not valid JSON: {exc}") from None
    if not isinstance(document, dict) or not isinstance(document.get("parts"), dict):
        raise CircuitError(f"{source} has no 'parts' object; give a build's circuit.json")
    return document
