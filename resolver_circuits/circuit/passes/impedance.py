"""Lower impedance levels where the compensation capacitors cost too much (pure).

A junction's capacitor cancels the pole of its resistances against the junction's
capacitance, so the delay it adds, about ``R_f C_f``, scales with the junction's impedance
level. Where the capacitors' delay mismatch exceeds its budget
(``circuit.passes.compensation``), a junction the loads pass (``circuit.passes.loads``) raised
higher than its sources need can come down a decade: ``scale_junctions`` keeps every ratio and
every E-series value, so the gains are unchanged. A step is taken only when every op-amp
output stays within its guarantee and every resistor within its family's range.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator

from resolver_circuits.circuit.model import Circuit
from resolver_circuits.circuit.passes.loads import DECADE, output_loads, scale_junctions


def _fits(circuit: Circuit, name: str) -> bool:
    stage = next(s for s in circuit.stages if s.name == name)
    low = circuit.options.resistors.min_ohm * (1 - 1e-9)
    return all(circuit.part(d).ohm >= low for g in (*stage.inputs, *stage.feedback) for d in g)


def lowered_junctions(circuit: Circuit, names: Iterable[str]) -> Iterator[Circuit]:
    """The circuit with each named junction (in order, lazily) a decade lower, where that
    keeps every op-amp output that was within its guarantee within it and every resistor in
    range."""
    external = circuit.options.load_ohm
    fine = {x.stage for x in output_loads(circuit, external) if x.ok}
    for name in names:
        trial = scale_junctions(circuit, {name}, 1.0 / DECADE)
        if _fits(trial, name) and all(
            x.ok for x in output_loads(trial, external) if x.stage in fine
        ):
            yield trial
