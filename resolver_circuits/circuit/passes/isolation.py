"""Output isolation: a resistor inside every tendon output's loop (``Stage.isolation``).

A tendon output drives a cable (about ``loop_model.CABLE_F``) to a motor driver. Driven
straight from the op-amp, that capacitance and the op-amp's open-loop output impedance ``R_o``
put a pole at ``1 / (2 pi R_o C_L)`` inside the loop, and no feedback capacitor across the
summer's resistor removes it: the capacitor carries the cable's lag back to the junction.

The classic in-loop isolation (dual feedback) breaks the two paths apart. The op-amp drives
the pin through ``ISOLATION_OHM`` (net ``n_iso_<pin>``, the section's output); the feedback
resistor stays on the pin, so at DC the loop holds the pin itself to its equation (R_iso's
drop, the load current times 100 Ohm, is inside the loop: no error); the compensation
capacitor (``circuit.passes.compensation``) goes from the junction to the op-amp's own output,
so above ``1 / (2 pi R_f C_f)`` the loop is closed around the op-amp alone and the cable hangs
outside it behind R_iso (``docs/hardware.md``, "Output isolation", has the loop maths). R_iso
also limits the current into a shorted or ESD-struck output, with the board's TVS.
"""

from __future__ import annotations

from dataclasses import replace

from resolver_circuits.circuit.model import Circuit, Part, PartKind, Role, Stage
from resolver_circuits.circuit.realisation.values import format_ohm

ISOLATION_OHM = 100.0
"""E96 100 Ohm: above every listed family's open-loop output impedance near crossover
(30-75 Ohm, ``AcFigures.output_ohm``), so the cable's pole-zero pair sits within an octave,
and 0.5 V of extra swing at the 5 mA a 2 kOhm driver input draws at 10 V."""


def isolated_net(pin: str) -> str:
    """The op-amp output net in front of a tendon output's isolation resistor."""
    return f"n_iso_{pin.lower()}"


def _isolated(circuit: Circuit, stage: Stage, designator: str) -> tuple[Stage, Part]:
    pin = stage.outputs[0]
    part = Part(
        designator,
        PartKind.RESISTOR,
        format_ohm(ISOLATION_OHM),
        (isolated_net(pin), pin),
        ohm=ISOLATION_OHM,
        owner=stage.name,
        purpose=f"output isolation {pin}",
    )
    return replace(stage, isolation=(designator,)), part


def isolate_outputs(circuit: Circuit) -> Circuit:
    """The circuit with an isolation resistor between every tendon output stage's op-amp and
    its pin (unchanged if it has them already)."""
    if any(s.isolation for s in circuit.stages):
        return circuit
    pins = set(circuit.interface.output_names)
    number = max((int(p.designator[1:]) for p in circuit.parts_of(PartKind.RESISTOR)), default=0)
    stages, added = [], []
    for stage in circuit.stages:
        if stage.role is not Role.OUTPUT or stage.outputs[0] not in pins:
            stages.append(stage)
            continue
        number += 1
        isolated, part = _isolated(circuit, stage, f"R{number}")
        stages.append(isolated)
        added.append(part)
    moved = {s.section: isolated_net(s.outputs[0]) for s in stages if s.isolation}
    sections = tuple(
        replace(sec, out=moved[sec.designator]) if sec.designator in moved else sec
        for sec in circuit.sections
    )
    return replace(circuit, parts=(*circuit.parts, *added), sections=sections, stages=tuple(stages))


def isolation_ohm(circuit: Circuit, stage: Stage) -> float:
    """A stage's isolation resistance (0 without one)."""
    return sum(circuit.part(d).ohm for d in stage.isolation)


ISOLATION_CHOICES_OHM = (ISOLATION_OHM, 200.0, 499.0)
"""What the compensation may choose per output, smallest first (E96): a larger R_iso lowers
the loop's high-frequency feedback factor further (the cable's pole moves below crossover and
the op-amp output's capacitor path dominates) at the cost of output swing, I_load R_iso."""


def with_isolation(circuit: Circuit, stage_name: str, ohm: float) -> Circuit:
    """The circuit with the named stage's isolation resistor set to ``ohm``."""
    stage = next(s for s in circuit.stages if s.name == stage_name)
    chosen = set(stage.isolation)
    parts = tuple(
        replace(p, ohm=ohm, value=format_ohm(ohm)) if p.designator in chosen else p
        for p in circuit.parts
    )
    return replace(circuit, parts=parts)


def without_isolation(circuit: Circuit) -> Circuit:
    """The circuit with every tendon output driven straight from its op-amp (no isolation
    resistor; a capacitor on the op-amp side moves to the pin): the board as it was before
    this pass, for comparisons."""
    dropped = {d for s in circuit.stages for d in s.isolation}
    if not dropped:
        return circuit
    outs = {isolated_net(s.outputs[0]): s.outputs[0] for s in circuit.stages if s.isolation}
    parts = tuple(
        replace(p, nets=tuple(outs.get(n, n) for n in p.nets))
        for p in circuit.parts
        if p.designator not in dropped
    )
    sections = tuple(replace(s, out=outs.get(s.out, s.out)) for s in circuit.sections)
    stages = tuple(replace(s, isolation=()) for s in circuit.stages)
    return replace(circuit, parts=parts, sections=sections, stages=stages)
