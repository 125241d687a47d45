"""Output loads: what every op-amp output drives, and a pass that lightens the heavy ones.

An op-amp stage drives its signal nets (a rectifier's two branches, through its diodes; a
summer's or inverter's output). Each net is loaded by its own feedback resistor and by the input
resistors of every stage it feeds (all end at virtual grounds; a T-network loads it with
``R1 + R2 || R3``), plus the external load on a
tendon output. ``output_loads`` reports per op-amp output the heaviest net's load, its peak
current at the stage's swing bound, the output swing it needs (branch plus a diode drop for a
rectifier; plus the isolation resistor's drop for a tendon output, ``circuit.passes.isolation``)
and what the part guarantees at that load (``OpAmpFamily.guaranteed_headroom_v``,
``OpAmpFamily.guaranteed_current_a``). ``relieve_loads`` multiplies every resistor of the
junctions that load a failing net by ten (a decade keeps every value in its E-series and every
ratio, so the design's gains are unchanged) until every output is within its guarantee.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from resolver_circuits.circuit.model import Circuit, Part, PartKind, Role, Stage
from resolver_circuits.circuit.realisation.junctions import max_ohm
from resolver_circuits.circuit.realisation.values import format_ohm

DECADE = 10.0
MAX_RELIEFS = 4


@dataclass(frozen=True, slots=True)
class OutputLoad:
    """One op-amp output's duty and what its part guarantees.

    Attributes:
        stage: the stage (``X2``); section: its op-amp section (``U1B``).
        net: the heaviest driven net; load_ohm: the resistance it sees to (virtual) ground.
        peak_current_a: the current at the stage's swing bound into that load.
        required_swing_v: the op-amp output's swing bound (a diode drop above a branch).
        guaranteed_swing_v: the swing the datasheet guarantees into that load (0: none).
        current_limit_a: the current the datasheet guarantees.
        loaders: the stages whose junctions load the net (the stage itself for feedback).
    """

    stage: str
    section: str
    net: str
    load_ohm: float
    peak_current_a: float
    required_swing_v: float
    guaranteed_swing_v: float
    current_limit_a: float
    loaders: tuple[str, ...]

    @property
    def ok(self) -> bool:
        """Within the guaranteed swing and current."""
        return bool(
            self.required_swing_v <= self.guaranteed_swing_v + 1e-9
            and self.peak_current_a <= self.current_limit_a
        )  # a bool even when the figures are numpy floats (circuit.json writes it)


def _net_load(circuit: Circuit, net: str, external_ohm: float) -> tuple[float, tuple[str, ...]]:
    """(load resistance of a net, stages whose resistors load it)."""
    forces = {p.name for p in circuit.interface.force_pins}
    conductance = 1.0 / external_ohm if net in forces else 0.0
    loaders: list[str] = []
    for stage in circuit.stages:
        groups = [g for s, g in zip(stage.sources, stage.inputs, strict=True) if s == net]
        groups += [
            g for g, out in zip(stage.feedback, stage.signal_outputs, strict=False) if out == net
        ]
        if groups:
            loaders.append(stage.name)
            conductance += sum(1.0 / circuit.load_ohm(g) for g in groups)
    return (1.0 / conductance if conductance > 0 else math.inf), tuple(loaders)


def _net_loads(
    circuit: Circuit, nets: set[str], external_ohm: float
) -> dict[str, tuple[float, tuple[str, ...]]]:
    """``_net_load`` of each of ``nets`` in one pass over the stages (the same sums, in the
    same order)."""
    forces = {p.name for p in circuit.interface.force_pins}
    conductance = {n: 1.0 / external_ohm if n in forces else 0.0 for n in nets}
    loaders: dict[str, list[str]] = {n: [] for n in nets}
    for stage in circuit.stages:
        groups: dict[str, list[tuple[str, ...]]] = {}
        for source, group in zip(stage.sources, stage.inputs, strict=True):
            if source in conductance:
                groups.setdefault(source, []).append(group)
        for group, out in zip(stage.feedback, stage.signal_outputs, strict=False):
            if out in conductance:
                groups.setdefault(out, []).append(group)
        for net, found in groups.items():
            loaders[net].append(stage.name)
            conductance[net] += sum(1.0 / circuit.load_ohm(g) for g in found)
    return {
        n: ((1.0 / g if g > 0 else math.inf), tuple(loaders[n])) for n, g in conductance.items()
    }


def _load_of(
    circuit: Circuit,
    stage: Stage,
    net_loads: dict[str, tuple[float, tuple[str, ...]]],
) -> OutputLoad:
    family = circuit.family
    swings = stage.swing_v[1:] if stage.role is Role.NODE else stage.swing_v
    duties = []
    for net, swing in zip(stage.signal_outputs, swings, strict=True):
        load, loaders = net_loads[net]
        duties.append((swing / load, load, net, loaders))
    current, load, net, loaders = max(duties)
    isolation = sum(circuit.part(d).ohm for d in stage.isolation)
    headroom = family.guaranteed_headroom_v(load + isolation)
    return OutputLoad(
        stage=stage.name,
        section=stage.section,
        net=net,
        load_ohm=load,
        peak_current_a=current,
        required_swing_v=stage.swing_v[0] + current * isolation,
        guaranteed_swing_v=0.0 if headroom is None else circuit.supply_v - headroom,
        current_limit_a=family.guaranteed_current_a(circuit.supply_v),
        loaders=loaders,
    )


def output_loads(circuit: Circuit, external_ohm: float = math.inf) -> tuple[OutputLoad, ...]:
    """Every used op-amp output's load, peak current, needed and guaranteed swing.

    Args:
        circuit: the circuit.
        external_ohm: the load on each tendon output pin (``f_<tendon>``) besides the circuit.
    """
    nets = {net for stage in circuit.stages for net in stage.signal_outputs}
    net_loads = _net_loads(circuit, nets, external_ohm)
    return tuple(_load_of(circuit, stage, net_loads) for stage in circuit.stages)


def scale_junctions(circuit: Circuit, stages: set[str], factor: float) -> Circuit:
    """The circuit with every resistor of the named stages' junctions multiplied by ``factor``
    (inputs and feedback: the junction's gains are unchanged)."""
    chosen = {
        d
        for s in circuit.stages
        if s.name in stages
        for group in (*s.inputs, *s.feedback)
        for d in group
    }

    def scaled(part: Part) -> Part:
        if part.designator not in chosen or part.kind is not PartKind.RESISTOR:
            return part
        ohm = part.ohm * factor
        return replace(part, ohm=ohm, value=format_ohm(ohm))

    return replace(circuit, parts=tuple(scaled(p) for p in circuit.parts))


def _junction_max_ohm(circuit: Circuit, name: str) -> float:
    stage = next(s for s in circuit.stages if s.name == name)
    return max(circuit.part(d).ohm for g in (*stage.inputs, *stage.feedback) for d in g)


def _relieve_one(circuit: Circuit, load: OutputLoad, external_ohm: float) -> Circuit | None:
    """Scale the loaders of one failing output, heaviest first, until it is within its
    guarantee; None when the resistor range does not allow it."""
    limit = max_ohm(circuit.options) * (1 + 1e-9)
    for _ in range(len(load.loaders) * MAX_RELIEFS):
        current = next(x for x in output_loads(circuit, external_ohm) if x.stage == load.stage)
        if current.ok:
            return circuit
        weights = {
            name: _net_load(scale_junctions(circuit, {name}, DECADE), current.net, external_ohm)[0]
            for name in current.loaders
            if _junction_max_ohm(circuit, name) * DECADE <= limit
        }
        if not weights:
            return None
        circuit = scale_junctions(circuit, {max(weights, key=lambda n: weights[n])}, DECADE)
    return None


def relieve_loads(circuit: Circuit, external_ohm: float = math.inf) -> Circuit:
    """Raise, by a decade at a time, the junctions that load an output beyond its guarantee:
    for each failing output the loader whose scaling lightens it most, while every resistor
    stays within ``resistor_max_ohm``. Outputs that cannot be relieved so are left as they are
    (``output_loads`` still reports them); the circuit is unchanged when all are fine."""
    for load in output_loads(circuit, external_ohm):
        if not load.ok:
            circuit = _relieve_one(circuit, load, external_ohm) or circuit
    return circuit
