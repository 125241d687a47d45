"""The neutral circuit model: parts with designators, values and nets; op-amp sections;
stages that say which equation each op-amp computes. The netlist writer, the schematic and the
BOM read only this.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

GROUND = "0"
VCC, VEE = "vcc", "vee"


@dataclass(frozen=True, slots=True)
class Part:
    """One physical part (or one section's package, for op-amps).

    Attributes:
        designator: ``R7``, ``D3``, ``C2``, ``U1``.
        kind: ``resistor``, ``diode``, ``capacitor`` or ``opamp`` (a package).
        value: what the BOM prints: ``10.2k``, ``1N4148``, ``100n``, ``TL074``.
        nets: resistor/capacitor (a, b); diode (anode, cathode); op-amp package: the rails.
        ohm: resistance (resistors), farad (capacitors), else 0.
        role: what it does, for people (``input tau_q3 -> x1``, ``decoupling U1 vcc``).
    """

    designator: str
    kind: str
    value: str
    nets: tuple[str, ...]
    ohm: float = 0.0
    role: str = ""


@dataclass(frozen=True, slots=True)
class Section:
    """One op-amp section: ``U2B`` is section B of package U2; ``stage`` is None when unused."""

    designator: str
    package: str
    inp: str
    inn: str
    out: str
    stage: str | None


@dataclass(frozen=True, slots=True)
class Stage:
    """One op-amp and what it computes.

    Attributes:
        name: ``X1`` (node x1), ``F_f2`` (output f2), ``INV_delta`` (inverter).
        role: ``node``, ``output`` or ``inverter``.
        section: the op-amp section designator.
        junction: the inverting-input (summing junction) net.
        outputs: signal nets it drives: (negative branch, positive branch) for a rectifier,
            (output,) for a summer or inverter.
        inputs: designators of the input resistors (one logical input may be two in series:
            the first part touches the source net).
        sources: the source net of each input, same order as ``inputs``.
        feedback: designators of the feedback resistors (branch order for a rectifier).
        diodes: (negative branch, positive branch) diode designators for a rectifier.
        equation: what the stage computes, in the resolver's notation.
        swing_v: bound of |voltage| on each output net over the torque box.
        level: rectifiers in series from the inputs to this stage.
    """

    name: str
    role: str
    section: str
    junction: str
    outputs: tuple[str, ...]
    inputs: tuple[tuple[str, ...], ...]
    sources: tuple[str, ...]
    feedback: tuple[tuple[str, ...], ...]
    diodes: tuple[str, ...]
    equation: str
    swing_v: tuple[float, ...]
    level: int


@dataclass(frozen=True, slots=True)
class Pin:
    """A subcircuit pin: its net, and for signal pins the quantity and scale."""

    name: str
    direction: str
    units: str = ""
    volts_per_unit: float = 0.0


@dataclass(frozen=True)
class Circuit:
    """A resolver circuit: everything the netlist, schematic and BOM need."""

    name: str
    subckt: str
    pins: tuple[Pin, ...]
    parts: tuple[Part, ...]
    sections: tuple[Section, ...]
    stages: tuple[Stage, ...]
    links: tuple[tuple[str, str], ...]
    opamp_model: str
    opamp_part: str
    diode_model: str
    supply_v: float
    headroom_v: float
    summary: dict[str, Any]

    def part(self, designator: str) -> Part:
        return next(p for p in self.parts if p.designator == designator)

    def parts_of(self, kind: str) -> tuple[Part, ...]:
        return tuple(p for p in self.parts if p.kind == kind)

    @property
    def opamps(self) -> int:
        return sum(1 for s in self.sections if s.stage is not None)
