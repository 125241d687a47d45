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


def resistor_part_family(
    circuit: Circuit, tolerance_pct: float, ohm: float | None = None
) -> ResistorFamily:
    """The family a resistor of that tolerance (and value) is ordered from: the circuit's
    chosen family (``CircuitOptions.resistor_family``) when it is that precise, else the
    loosest family that holds the tolerance (a series trim); with ``ohm``, another family as
    precise where that one does not make the value (``parts.orderable.substitute``)."""
    return circuit_ordering(circuit).family(tolerance_pct, ohm)


def ordered_elsewhere(circuit: Circuit) -> tuple[tuple[str, str, str], ...]:
    """(designator, the family its rule names, the family it is ordered from) of each resistor
    whose rule's family does not make its value (``parts.orderable.substitute``): what
    ``circuit.json`` -> ``parts`` -> ``ordered_elsewhere`` lists, as the BOM orders it."""
    ordering = circuit_ordering(circuit)
    found = []
    for designator, tolerance_pct in resistor_tolerances(circuit).items():
        rule = ordering.family(tolerance_pct)
        actual = ordering.family(tolerance_pct, circuit.part(designator).ohm)
        if actual.key != rule.key:
            found.append((designator, rule.key, actual.key))
    return tuple(found)
