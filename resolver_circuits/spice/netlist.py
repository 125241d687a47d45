"""``write_netlist(circuit) -> str``: the SPICE netlist of a circuit.

The netlist is self-contained (op-amp and diode models included) and holds one ``.subckt``
whose pins, in order, are those of the circuit's interface (``interface.json``). Element names are
the parts' designators (R7, D3, C2) and ``X`` plus the section designator for op-amp sections
(XU2B). Names come only from validated structure names; every comment is sanitised so that no
text can start a new card.
"""

from __future__ import annotations

import re

from resolver_circuits.circuit.compile import Build
from resolver_circuits.circuit.drawn_board import DrawnBoard
from resolver_circuits.circuit.interface import Interface
from resolver_circuits.circuit.model import VCC, VEE, Circuit, PartKind, Section
from resolver_circuits.parts.diodes import D1N4148
from resolver_circuits.spice.models import OpAmpModel, diode_model_text, opamp_model

_UNSAFE = re.compile(r"[^\x20-\x7e]")


def comment(text: str) -> str:
    """A comment card: printable ASCII only, so nothing can break out of the comment."""
    return "* " + _UNSAFE.sub(" ", text)


def _number(value: float) -> str:
    return f"{value:.6g}"


def probe_nets(circuit: Circuit) -> tuple[str, ...]:
    """Every used op-amp's output net that is not already a pin (for clipping checks)."""
    pins = set(circuit.interface.pins)
    return tuple(s.out for s in circuit.sections if s.stage is not None and s.out not in pins)


def write_netlist(
    circuit: Circuit,
    header: tuple[str, ...] = (),
    probes: bool = False,
    drawn: DrawnBoard | None = None,
    model: OpAmpModel | None = None,
) -> str:
    """The ngspice text of a circuit (deterministic: same circuit, same bytes).

    Args:
        circuit: the circuit.
        header: comment lines (spec, equations) for the top of the file.
        probes: also expose every op-amp output as an extra pin after the contract's pins
            (validation only; the shipped netlist has exactly the contract's pins).
        drawn: drawn values (``circuit.drawn_board.DrawnBoard``): every resistor's ohms, every
            section's offset and bias currents on its instance line, a reverse-leakage current
            source across every diode. None: the nominal circuit, every section the model's typical.
        model: the op-amp macro-model (default: the typical model of the circuit's family).

    Raises:
        CircuitError: the board does not fit the circuit.
    """
    board = drawn
    if board is not None:
        board.check(circuit)
    pins = [*circuit.interface.pins, *(probe_nets(circuit) if probes else ())]
    model = model or opamp_model(circuit.family)
    lines = [comment(f"resolver-circuits: torque resolver '{circuit.name}'")]
    lines += [comment(h) for h in header]
    lines += [comment("pins: " + " ".join(pins)), "*"]
    lines.append(f".subckt {circuit.subckt} " + " ".join(pins))
    for stage in circuit.stages:
        lines.append(comment(f"{stage.section} stage {stage.name}: {stage.equation}"))
        for group in (stage.series, *stage.inputs, *stage.feedback, stage.isolation):
            lines += [_element(circuit, d, board) for d in group]
        lines += [_element(circuit, d, board) for d in (*stage.capacitors, *stage.diodes)]
        lines += [_leakage(circuit, d, board) for d in stage.diodes if board is not None]
        lines.append(_instance(circuit.section(stage.section), model, board))
    unused = [s for s in circuit.sections if s.stage is None]
    if unused:
        lines.append(comment("unused sections: grounded followers"))
        lines += [
            f"X{s.designator} {s.inp} {s.inn} {s.out} {VCC} {VEE} {model.name}" for s in unused
        ]
    lines.append(comment("decoupling, one pair per package"))
    feedback = {d for s in circuit.stages for d in s.capacitors}
    lines += [
        _element(circuit, p.designator)
        for p in circuit.parts_of(PartKind.CAPACITOR)
        if p.designator not in feedback
    ]
    for k, (a, b) in enumerate(circuit.links, start=1):
        lines.append(f"VLINK{k} {a} {b} 0")
    lines.append(f".ends {circuit.subckt}")
    lines.append(comment("models"))
    lines.append(model.subckt_text().rstrip("\n"))
    lines.append(diode_model_text(D1N4148).rstrip("\n"))
    return "\n".join(lines) + "\n"


def _element(circuit: Circuit, designator: str, board: DrawnBoard | None = None) -> str:
    part = circuit.part(designator)
    a, b = part.nets
    if part.kind is PartKind.DIODE:
        return f"{designator} {a} {b} {D1N4148.key}"
    if part.kind is PartKind.CAPACITOR:
        return f"{designator} {a} {b} {_number(part.farad)}"
    if board is not None:
        return f"{designator} {a} {b} {board.resistor_ohm[designator]:.9g}"
    return f"{designator} {a} {b} {_number(part.ohm)}"


def _leakage(circuit: Circuit, designator: str, board: DrawnBoard) -> str:
    """A reverse-leakage current source across a diode: from its cathode to its anode."""
    anode, cathode = circuit.part(designator).nets
    return f"ILK_{designator} {cathode} {anode} dc {board.leakage_a[designator]:.9g}"


def _instance(section: Section, model: OpAmpModel, board: DrawnBoard | None) -> str:
    line = f"X{section.designator} {section.inp} {section.inn} {section.out} {VCC} {VEE} "
    line += model.name
    if board is not None:
        v = board.sections[section.designator]
        line += f" vos={v.offset_v:.9g} ibp={v.bias_p_a:.9g} ibn={v.bias_n_a:.9g}"
    return line


def probed_interface(circuit: Circuit) -> Interface:
    """The interface of ``write_netlist(circuit, probes=True)``: every op-amp output exposed."""
    return circuit.interface.with_probes(probe_nets(circuit))


def build_netlist(result: Build) -> str:
    """The shipped netlist of a build: the subcircuit with the spec, tree, op-amp and the
    resolver's equations in its header."""
    header = (
        f"spec: {result.name}; tree {result.resolver.tree_text}; "
        f"op-amp {result.circuit.options.opamp}",
        *("  " + line for line in result.resolver.equations("text").splitlines()[1:]),
    )
    return write_netlist(result.circuit, header)
