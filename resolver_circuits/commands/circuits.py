"""The circuit options shared by ``simulate`` and ``replay``: which circuit to run.

By default the circuit ``build SPEC`` writes, with the parts its part choice picks
(``commands.chosen_parts.default_parts``; one line says which). ``--parts-from DIR`` takes the
parts of a build folder; ``--opamp`` (an op-amp model, or ``behavioral``) and ``--grade`` force
them; ``--netlist``/``--interface`` run a netlist file as it is. ``--model`` is kept as an
alias of ``--opamp`` that prints a one-line notice."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from resolver_circuits.circuit.ideal.behavioral import NetlistBundle
from resolver_circuits.circuit.interface import Interface
from resolver_circuits.circuit.options import CircuitOptions
from resolver_circuits.commands.chosen_parts import (
    build_defaults,
    circuit_with,
    default_parts,
    parts_from,
)
from resolver_circuits.errors import CircuitError
from resolver_circuits.parts.opamps import find_grade
from resolver_circuits.spec import Spec
from resolver_circuits.spice.netlist_guard import read_netlist
from resolver_circuits.textfiles import read_text
from resolver_circuits.validation.transient import BEHAVIORAL, MODELS, circuit_for


def add_circuit_options(p: Any, what: str) -> None:
    """``--parts-from``, ``--opamp`` (alias ``--model``), ``--grade``, or ``--netlist`` with
    ``--interface`` (files from ``build``)."""
    p.add_argument("--netlist", help=f"circuit to {what}: subcircuit file (.cir) from build")
    p.add_argument("--interface", help="the netlist's interface.json")
    p.add_argument(
        "--parts-from",
        metavar="DIR",
        help=f"{what} the spec's circuit with the parts (op-amp grade, resistor family, input "
        "buffers) of this build folder or its circuit.json",
    )
    p.add_argument(
        "--opamp",
        choices=MODELS,
        help=f"{what} the circuit built with this op-amp model, or the behavioral reference "
        "(default: the parts build chooses for the spec)",
    )
    p.add_argument("--grade", help="force an op-amp grade (TL074C, OPA4277UA, ...)")
    p.add_argument("--model", choices=MODELS, help="alias of --opamp (kept for old scripts)")


def opamp_choice(args: argparse.Namespace) -> str | None:
    """The ``--opamp`` given, or the ``--model`` alias (with a one-line notice)."""
    if args.model is not None:
        if args.opamp is not None and args.opamp != args.model:
            raise CircuitError(f"--model {args.model} and --opamp {args.opamp} disagree; give one")
        print("resolver-circuits: note: --model is an alias of --opamp", file=sys.stderr)
        return str(args.model)
    return None if args.opamp is None else str(args.opamp)


def chosen_circuit(
    args: argparse.Namespace, spec: Spec, report: Callable[[str], None]
) -> tuple[str, NetlistBundle]:
    """(label, circuit) from --netlist/--interface, --parts-from, --opamp/--grade, or by
    default with the parts ``build`` chooses for the spec (``report`` gets one line on them).

    Raises:
        CircuitError: conflicting or incomplete options, or unreadable files.
        UnsafeNetlistError: the netlist (or a file it includes) holds a card that is not
            allowed (``spice.netlist_guard``).
    """
    model = opamp_choice(args)
    files = args.netlist is not None or args.interface is not None
    if sum([files, args.parts_from is not None, model is not None or args.grade is not None]) > 1:
        raise CircuitError(
            "give one of --netlist CIR with --interface JSON, --parts-from DIR, or --opamp/--grade"
        )
    if files:
        return _netlist_files(args)
    if model == BEHAVIORAL or (model is not None and args.grade is None):
        return model, circuit_for(spec, model)
    if args.grade is not None:
        options, line = _forced_grade(spec, args.grade, model)
    elif args.parts_from is not None:
        options, line = parts_from(args.parts_from, spec)
    else:
        options, line = default_parts(spec, report=report)
    report(line)
    return circuit_with(spec, options)


def _forced_grade(spec: Spec, name: str, model: str | None) -> tuple[CircuitOptions, str]:
    """``build SPEC --grade NAME``'s options (the spec's resistor family)."""
    family, grade = find_grade(name)
    if model is not None and family.key != model:
        raise CircuitError(f"--grade {grade.name} is a {family.key} part, not {model}")
    options, _ = build_defaults(spec)
    forced = replace(options, opamp=family.key, opamp_grade=grade.name)
    return forced, f"parts: {grade.name} + {forced.resistors.key}, forced by --grade"


def _netlist_files(args: argparse.Namespace) -> tuple[str, NetlistBundle]:
    if args.netlist is None or args.interface is None:
        raise CircuitError("give --netlist CIR with --interface JSON, or --opamp, not both")
    text = read_netlist(args.netlist)
    interface = Interface.from_json(
        read_text(args.interface, "interface", CircuitError), args.interface
    )
    return str(args.netlist), NetlistBundle(text, interface)
