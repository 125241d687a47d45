"""The neutral circuit model: parts with designators, values and nets; op-amp sections;
stages that say which equation each op-amp computes; the pin contract. The SPICE netlist, the
schematic, the BOM and the KiCad writers read only this.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from functools import cached_property

from resolver_circuits.circuit.interface import Interface
from resolver_circuits.circuit.options import CircuitOptions, Lowering
from resolver_circuits.circuit.realisation.techniques import DroppedTerm, TechniqueUse
from resolver_circuits.parts.types import OpAmpFamily

GROUND = "0"
VCC, VEE = "vcc", "vee"


class Role(enum.Enum):
    """What one op-amp stage computes."""

    NODE = "node"
    """A precision rectifier: ``-O+(u)`` and ``+O-(u)`` of its summing junction ``u``."""
    OUTPUT = "output"
    """An inverting summer whose output is a tendon force."""
    INVERTER = "inverter"
    """A unity-gain inverter of a signal (an input pin or a rectifier branch)."""
    SUMMER = "summer"
    """An inverting summer of internal signals (the literal lowering's node-argument summers
    and absolute-value stages)."""
    BUFFER = "buffer"
    """A unity-gain follower in front of an input pin (``circuit.passes.buffers``)."""


class PartKind(enum.Enum):
    """The kinds of physical part."""

    RESISTOR = "resistor"
    DIODE = "diode"
    CAPACITOR = "capacitor"
    OPAMP = "opamp"
    CONNECTOR = "connector"
    """A board connector (``build --board``): ``nets`` in pin order."""
    TEST_POINT = "test_point"
    """A board test point (``build --board``): ``nets`` is the one net it probes."""
    IC = "ic"
    """A board integrated circuit (reference, comparator; ``build --board``): ``nets`` in pin
    order."""
    POTENTIOMETER = "potentiometer"
    """A board trimmer (``build --board``): ``nets`` (track end, wiper, track end)."""


@dataclass(frozen=True, slots=True)
class Part:
    """One physical part (or one section's package, for op-amps).

    Attributes:
        designator: ``R7``, ``D3``, ``C2``, ``U1``.
        kind: the part's kind.
        value: what the BOM prints: ``10.2k``, ``1N4148``, ``100n``, ``TL074``.
        nets: resistor/capacitor (a, b); diode (anode, cathode); op-amp package: the rails;
            connector: one net per pin; test point: its net.
        ohm: resistance of a resistor (0 otherwise).
        farad: capacitance of a capacitor (0 otherwise).
        owner: the stage (``X1``, ``F_f2``) or package (``U1``) the part belongs to.
        purpose: what it does, for people (``input tau_q3``, ``decoupling vcc``).
    """

    designator: str
    kind: PartKind
    value: str
    nets: tuple[str, ...]
    ohm: float = 0.0
    farad: float = 0.0
    owner: str = ""
    purpose: str = ""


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
        role: what the stage computes.
        section: the op-amp section designator.
        junction: the inverting-input (summing junction) net.
        outputs: nets it drives: (op-amp output, negative branch, positive branch) for a
            rectifier, (output,) for a summer or inverter.
        inputs: designators of the input resistors (one logical input may be two in series:
            the first part touches the source net).
        sources: the source net of each input, same order as ``inputs``.
        feedback: designators of the feedback resistors (branch order for a rectifier).
        diodes: (negative branch, positive branch) diode designators for a rectifier.
        equation: what the stage computes, in the resolver's notation.
        swing_v: bound of |voltage| on each driven net over the torque box: the op-amp output
            first, then each branch for a rectifier.
        level: rectifiers in series from the inputs to this stage.
        block: the structure block (``Structure.blocks``) whose signals the stage computes;
            None for a stage every block shares (the bias inverter, an input buffer).
        capacitors: the feedback (compensation) capacitors, one across each feedback group in
            ``feedback`` order, or none (``circuit.passes.compensation``).
        series: a buffer's input series resistor(s), from the pin it follows to its + input
            (they carry only the bias current; ``circuit.passes.buffers``).
        isolation: a tendon output's isolation resistor(s), from the op-amp output (the
            section's ``out``) to ``outputs[0]``, the pin; the feedback resistor reads the
            pin, a compensation capacitor the op-amp output (``circuit.passes.isolation``).
    """

    name: str
    role: Role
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
    block: int | None = None
    capacitors: tuple[str, ...] = ()
    series: tuple[str, ...] = ()
    isolation: tuple[str, ...] = ()

    @property
    def signal_outputs(self) -> tuple[str, ...]:
        """The nets other stages read: the two branches of a rectifier, else the output."""
        return self.outputs[1:] if self.role is Role.NODE else self.outputs


@dataclass(frozen=True, slots=True)
class CircuitSummary:
    """Counts and scales of a circuit, derived from the model (see ``Circuit.summary``)."""

    opamps: int
    packages: int
    resistors: int
    diodes: int
    capacitors: int
    depth: int
    inverters: tuple[str, ...]
    naive_opamps: int
    max_bias_n: float
    force_v_per_n: float
    lowering: Lowering = Lowering.FOLDED
    summers: int = 0
    t_networks: int = 0


@dataclass(frozen=True)
class Circuit:
    """A resolver circuit: everything the netlist, schematic, BOM and KiCad writers need.

    Attributes:
        name: the spec's name.
        interface: the pin contract (pins in order, scales, full scales, supplies).
        parts: every physical part.
        sections: every op-amp section, used or tied off.
        stages: the used sections' stages, in build order.
        links: (force net, motor-torque net) pairs joined by 0 V sources.
        options: the lowering options it was built with (op-amp, rails, resistor series).
        family: the op-amp family of ``options.opamp``, resolved once from the registry.
        max_bias_n: the pretension at the bias pin's full scale.
        force_v_per_n: the tendon outputs' scale.
        headroom_v: the op-amp's output headroom to each rail (from the parts catalogue).
        lowering: which lowering built it.
        naive_opamps: op-amps of the literal translation, for comparison (3K + m + 1 for K
            nodes and m tendons: a summer, an O+ and an O- per node, a summer per tendon, the
            bias inverter).
        techniques: how junctions with wide coefficient spreads were built.
        dropped: terms left out, each with the bound of its effect.
        absolutes: where the default lowering forms each |x_k|: (stage, nodes k whose |x_k|
            its summing junction forms from the two branches of node k).
        inverter_reasons: (inverter stage, why the plan needs it).
    """

    name: str
    interface: Interface
    parts: tuple[Part, ...]
    sections: tuple[Section, ...]
    stages: tuple[Stage, ...]
    links: tuple[tuple[str, str], ...]
    options: CircuitOptions
    family: OpAmpFamily
    max_bias_n: float
    force_v_per_n: float
    headroom_v: float
    lowering: Lowering = Lowering.FOLDED
    naive_opamps: int = 0
    techniques: tuple[TechniqueUse, ...] = ()
    dropped: tuple[DroppedTerm, ...] = ()
    absolutes: tuple[tuple[str, tuple[int, ...]], ...] = ()
    inverter_reasons: tuple[tuple[str, str], ...] = ()

    @property
    def subckt(self) -> str:
        return self.interface.subckt

    @property
    def supply_v(self) -> float:
        return self.options.supply_v

    def part(self, designator: str) -> Part:
        return self._index[designator]

    @cached_property
    def _index(self) -> dict[str, Part]:
        return {p.designator: p for p in self.parts}

    def input_ohm(self, group: tuple[str, ...]) -> float:
        """The transresistance of one logical input: the sum of a series group, or
        ``R1 + R2 + R1 R2 / R3`` for a T-network (its third part returns to ground)."""
        return transresistance_ohm(tuple(self.part(d) for d in group))

    def load_ohm(self, group: tuple[str, ...]) -> float:
        """The resistance one logical input presents to the net that drives it (its far end
        at a virtual ground): the sum of a series group, or ``R1 + R2 R3 / (R2 + R3)`` for a
        T-network."""
        return load_ohm(tuple(self.part(d) for d in group))

    def parts_of(self, kind: PartKind) -> tuple[Part, ...]:
        return tuple(p for p in self.parts if p.kind is kind)

    def stages_of(self, role: Role) -> tuple[Stage, ...]:
        return tuple(s for s in self.stages if s.role is role)

    def section(self, designator: str) -> Section:
        return next(s for s in self.sections if s.designator == designator)

    def followed(self, stage: Stage) -> str:
        """The net a buffer follows: the pin at the far end of its series resistor, else its
        + input."""
        if stage.series:
            return self.part(stage.series[0]).nets[0]
        return self.section(stage.section).inp

    @property
    def opamps(self) -> int:
        return sum(1 for s in self.sections if s.stage is not None)

    @property
    def summary(self) -> CircuitSummary:
        """Counts (op-amps, packages, parts, depth), inverters and scales."""
        return CircuitSummary(
            opamps=len(self.stages),
            packages=len(self.parts_of(PartKind.OPAMP)),
            resistors=len(self.parts_of(PartKind.RESISTOR)),
            diodes=len(self.parts_of(PartKind.DIODE)),
            capacitors=len(self.parts_of(PartKind.CAPACITOR)),
            depth=max((s.level for s in self.stages), default=0),
            inverters=tuple(s.outputs[0] for s in self.stages_of(Role.INVERTER)),
            naive_opamps=self.naive_opamps,
            max_bias_n=self.max_bias_n,
            force_v_per_n=self.force_v_per_n,
            lowering=self.lowering,
            summers=len(self.stages_of(Role.SUMMER)),
            t_networks=sum(
                1 for s in self.stages for group in s.inputs if is_t_network(self, group)
            ),
        )


def is_t_network(circuit: Circuit, group: tuple[str, ...]) -> bool:
    """Whether a logical input is a T-network (its last part returns to ground)."""
    return len(group) >= 3 and GROUND in circuit.part(group[-1]).nets


def transresistance_ohm(parts: tuple[Part, ...]) -> float:
    """Series resistance of a group, or ``R1 + R2 + R1 R2 / R3`` for a T-network: R1 from
    the source to the mid node, R2 on to the junction, then R3 (one to three parts in
    series) from the mid node to ground."""
    if len(parts) >= 3 and GROUND in parts[-1].nets:
        r1, r2 = parts[0].ohm, parts[1].ohm
        r3 = sum(p.ohm for p in parts[2:])
        return r1 + r2 + r1 * r2 / r3
    return sum(p.ohm for p in parts)


def load_ohm(parts: tuple[Part, ...]) -> float:
    """What a group loads its source with: the series sum, or ``R1 + R2 || R3`` for a
    T-network (R2's far end sits at the junction's virtual ground)."""
    if len(parts) >= 3 and GROUND in parts[-1].nets:
        r1, r2 = parts[0].ohm, parts[1].ohm
        r3 = sum(p.ohm for p in parts[2:])
        return r1 + r2 * r3 / (r2 + r3)
    return sum(p.ohm for p in parts)
