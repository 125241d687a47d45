"""Which resistor family each resistor of a circuit is ordered from, and the tolerance its role
needs (pure; the rule is ``parts.orderable.Ordering``): read by the BOM, the KiCad writers and
the Monte Carlo's draws alike. An input buffer's series resistor (``Stage.series``) carries
only bias current: it gets the loosest family."""

from __future__ import annotations

from resolver_circuits.circuit.model import Circuit, PartKind, is_t_network
from resolver_circuits.parts.orderable import Ordering
from resolver_circuits.parts.passives import RESISTORS, ResistorFamily


def circuit_ordering(circuit: Circuit) -> Ordering:
    """How the circuit's resistors are ordered: its family and tolerance."""
    return Ordering(circuit.options.resistors, circuit.options.resistor_tolerance_pct)


def resistor_tolerances(circuit: Circuit) -> dict[str, float]:
    """The tolerance (%) each resistor needs, by designator (``parts.orderable``)."""
    ordering = circuit_ordering(circuit)
    needed = {p.designator: ordering.tolerance_pct for p in circuit.parts_of(PartKind.RESISTOR)}
    loosest = max(f.tolerance_pct for f in RESISTORS.values())
    for stage in circuit.stages:
        # a buffer's series resistor carries bias current only; an output's isolation
        # resistor is inside its loop: neither sets a gain
        for designator in (*stage.series, *stage.isolation):
            needed[designator] = max(ordering.tolerance_pct, loosest)
        for group in (*stage.inputs, *stage.feedback):
            ohms = [circuit.part(d).ohm for d in group]
            tolerances = ordering.group_tolerances_pct(ohms, is_t_network(circuit, group))
            needed.update(zip(group, tolerances, strict=True))
    return needed


def resistor_part_family(circuit: Circuit, tolerance_pct: float) -> ResistorFamily:
    """The family a resistor of that tolerance is ordered from: the circuit's chosen family
    (``CircuitOptions.resistor_family``, the one its Monte Carlo drew) when it is that precise,
    else the loosest family that holds the tolerance (a series trim)."""
    return circuit_ordering(circuit).family(tolerance_pct)
