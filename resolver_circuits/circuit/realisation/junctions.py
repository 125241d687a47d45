"""Resistor values of each summing junction, from the plan's weights and the scaling.

Every junction fixes only ratios. A source s of scale ``kappa_s`` (V per N) entering with
weight ``beta_s`` needs ``R_s = rho kappa_s / beta_s``; each driven signal o of scale
``kappa_o`` needs the feedback ``R_o = rho kappa_o``: a rectifier then returns
``-kappa_n O+(u)`` and ``+kappa_p O-(u)``, a summer ``-kappa_o sum(beta_s s)``, and an
inverter has ``R_in = R_f``. The common scale rho puts the smallest resistor at the target
value (or lower, down to ``MIN_OHM``, when the largest would exceed the maximum), then nudges
it up by at most 10^(1/2) so the values land on the E-series. A resistance still above the
maximum becomes a T-network.

Every part must be orderable: within the range of the family it is ordered from
(``parts.orderable``: a trim of a small share from a looser family, every part of a
T-network from the circuit's own), and no resistor above the circuit's family's maximum. When
the first realisation puts a part outside its range, the junction is realised again with only
orderable splits (pairs, triples, T shunts) at each candidate scale, so it may be re-scaled
too. Where even that leaves a part outside its family's range, the first realisation is kept
and each of its parts outside the range is ordered from another catalogue family at least as
precise that makes it (``parts.orderable.substitute``), if every one has such a family.
``JunctionValues.ranged`` and ``JunctionValues.substituted`` record that for ``circuit.json``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace

from resolver_circuits.circuit.options import CircuitOptions
from resolver_circuits.circuit.planning.plan import Junction
from resolver_circuits.circuit.planning.sources import Source, source_net
from resolver_circuits.circuit.realisation.scaling import Scaling
from resolver_circuits.circuit.realisation.values import (
    Realised,
    TNetwork,
    best_scale,
    format_ohm,
    realise,
    t_network,
    t_network_reach_ohm,
)
from resolver_circuits.core.structure import Structure
from resolver_circuits.errors import CircuitError
from resolver_circuits.parts.orderable import Ordering
from resolver_circuits.parts.passives import RESISTORS, ResistorFamily

#: No resistor below this (op-amp output drive and input loading).
MIN_OHM = 1e3
#: How far past the maximum an input may land once it follows its feedback's realised value.
FOLLOW_SLACK = 1e-3


@dataclass(frozen=True, slots=True)
class OutOfRange:
    """A part outside the range of the family it would be ordered from.

    Attributes:
        source: the input the part belongs to (None: a feedback resistor).
        ohm: its value.
        family: the family it would be ordered from.
        family_tolerance_pct: the tolerance the part needs (its rule's: ``parts.orderable``).
    """

    source: Source | None
    ohm: float
    family: ResistorFamily
    family_tolerance_pct: float = 0.0

    def where(self, structure: Structure) -> str:
        """``input tau_q1`` or ``feedback``."""
        return "feedback" if self.source is None else f"input {source_net(structure, self.source)}"

    def text(self, structure: Structure) -> str:
        f = self.family
        return (
            f"{self.where(structure)}: a {format_ohm(self.ohm)} Ohm part outside the "
            f"{f.manufacturer} {f.prefix} ({f.key}) range {format_ohm(f.min_ohm)}.."
            f"{format_ohm(f.max_ohm)} Ohm"
        )


@dataclass(frozen=True, slots=True)
class JunctionValues:
    """Realised input resistors (one per plan input) and feedback resistors (per output).

    Attributes:
        inputs, feedback: the realised values.
        ranged: the parts the first realisation put outside their ranges (then realised
            again within them); empty when it did not.
        rescaled: the second realisation's common scale over the first's (1: only re-split).
        substituted: where no split within the rule's families is orderable, the first
            realisation is kept and its parts outside their rule's family are listed here,
            each with the family it is ordered from instead (``parts.orderable.substitute``).
    """

    inputs: tuple[tuple[Source, Realised | TNetwork], ...]
    feedback: tuple[Realised, ...]
    ranged: tuple[OutOfRange, ...] = ()
    rescaled: float = 1.0
    substituted: tuple[tuple[OutOfRange, ResistorFamily], ...] = ()

    @property
    def t_networks(self) -> tuple[tuple[Source, TNetwork], ...]:
        return tuple((s, r) for s, r in self.inputs if isinstance(r, TNetwork))

    def range_details(self, structure: Structure) -> tuple[str, ...]:
        """What the values pass did to keep every part orderable, one line per part moved."""
        how = "re-split within the ordered ranges"
        if abs(self.rescaled - 1.0) > 1e-12:
            how = f"junction re-scaled x{self.rescaled:.4g} and " + how
        moved = tuple(f"{r.text(structure)}; {how}" for r in self.ranged)
        return moved + tuple(
            f"{r.text(structure)}, and no split or scale within it is orderable; kept, to be "
            f"ordered from {f.key} ({f.manufacturer} {f.prefix}, {f.tolerance_pct:g}%, "
            f"{f.tcr_ppm_per_k:g} ppm/K), which makes it (the parts so ordered: parts -> "
            "ordered_elsewhere)"
            for r, f in self.substituted
        )

    def output_gains(self) -> tuple[float, ...]:
        """Relative error of each driven signal's realised scale: a rectifier branch's is its
        feedback resistor's (downstream junctions compensate it); a single-feedback stage's
        inputs followed its feedback, so its output is as designed."""
        if len(self.feedback) == 1:
            return (0.0,)
        return tuple(r.error for r in self.feedback)


def relative_values(
    junction: Junction, scaling: Scaling, gains: Mapping[Source, float] | None = None
) -> tuple[list[float], list[float]]:
    """Input and feedback resistances up to one common factor; ``gains``: the relative error
    of each source's realised scale (an upstream branch's feedback resistor), compensated."""
    gains = gains or {}
    inputs = [scaling.volts_per_newton(s) * (1 + gains.get(s, 0.0)) / w for s, w in junction.inputs]
    return inputs, [scaling.volts_per_newton(o) for o in junction.outputs]


def spread(junction: Junction, scaling: Scaling) -> float:
    """Largest over smallest resistance the junction needs."""
    inputs, feedback = relative_values(junction, scaling)
    values = inputs + feedback
    return max(values) / min(values)


def max_ohm(options: CircuitOptions) -> float:
    """The largest resistor: ``circuit.resistor_max_ohm``, at most the family's maximum."""
    return min(options.resistor_max_ohm, options.resistors.max_ohm)


def ordering(options: CircuitOptions) -> Ordering:
    """How the circuit's resistors are ordered (``parts.orderable``)."""
    return Ordering(options.resistors, options.resistor_tolerance_pct)


def common_scale(
    values: list[float], options: CircuitOptions, ordered: Ordering | None = None
) -> float:
    """rho: the smallest value at the target (lower when the largest would pass the maximum,
    down to ``MIN_OHM``), nudged so the values within range land best on the E-series (with
    ``ordered``: on orderable splits only)."""
    r_max = max_ohm(options)
    rho = options.resistor_target_ohm / min(values)
    if max(values) * rho > r_max:  # shift down, toward the minimum
        rho = max(r_max / max(values), MIN_OHM / min(values))
    plain = [v for v in values if v * rho <= r_max * (1 + 1e-9)]
    reach = 0.99 * t_network_reach_ohm(options.resistor_series, r_max, MIN_OHM)
    rho = max(min(rho, reach / max(values)), MIN_OHM / min(values))
    room = min(r_max / (max(plain) * rho), reach / (max(values) * rho))  # no clamp after it
    return rho * best_scale(
        options.resistor_series,
        [v * rho for v in plain],
        options.pair_threshold,
        options.series_pairs,
        max_factor=room,
        ordering=ordered,
    )


def junction_values(
    junction: Junction,
    scaling: Scaling,
    options: CircuitOptions,
    gains: Mapping[Source, float] | None = None,
) -> JunctionValues:
    """Realise one junction's resistors (see the module docstring), every part orderable.

    Raises:
        CircuitError: a resistance is beyond even a T-network's reach, or no split of the
            junction at any scale is orderable; names the stage, the value and what to change.
    """
    inputs, feedback = relative_values(junction, scaling, gains)
    ordered = ordering(options)
    first, rho = _realise(junction, inputs, feedback, options, None)
    outside = out_of_range(first, ordered)
    if not outside:
        return first
    second, rho_ranged = _realise(junction, inputs, feedback, options, ordered)
    still = out_of_range(second, ordered)
    if not still:
        return replace(second, ranged=outside, rescaled=rho_ranged / rho)
    if out_of_range(first, ordered, substitutes=True):  # no other family makes them either
        raise CircuitError(_unorderable_message(junction, still[0], options))
    substituted = tuple((r, ordered.family(r.family_tolerance_pct, r.ohm)) for r in outside)
    return replace(first, substituted=substituted)


def _realise(
    junction: Junction,
    inputs: list[float],
    feedback: list[float],
    options: CircuitOptions,
    ordered: Ordering | None,
) -> tuple[JunctionValues, float]:
    """The junction's values and common scale; with ``ordered``, orderable splits only. The
    feedback is realised first; with one feedback resistor the input targets follow its
    realised value, so the junction's ratios are as designed up to the inputs' matching."""
    everything = inputs + feedback
    r_max, series = max_ohm(options), options.resistor_series
    rho = common_scale(everything, options, ordered)
    ratio = f"{max(everything) / min(everything):.0f}:1 resistor ratio"
    if max(feedback) * rho > r_max * (1 + 1e-9):
        raise CircuitError(
            f"stage {junction.name} needs a {ratio}, beyond {MIN_OHM:.0f}..{r_max:.0f} Ohm (its "
            f"feedback resistor would be {format_ohm(max(feedback) * rho)}); {_hint(options)}"
        )

    def make(value: float) -> Realised:
        return realise(series, value * rho, options.pair_threshold, options.series_pairs, ordered)

    def make_input(value: float) -> Realised | TNetwork:
        if value * rho <= r_max * (1 + FOLLOW_SLACK):  # within the range, or just past it
            return make(value)
        network = t_network(series, value * rho, r_max, MIN_OHM, options.pair_threshold, ordered)
        if network is None:
            raise CircuitError(
                f"stage {junction.name} needs a {ratio}, beyond {MIN_OHM:.0f}..{r_max:.0f} Ohm "
                f"even with a T-network; {_hint(options)}"
            )
        return network

    realised_feedback = tuple(make(v) for v in feedback)
    follow = 1.0 + realised_feedback[0].error if len(realised_feedback) == 1 else 1.0
    realised_inputs = tuple(
        (s, make_input(v * follow)) for (s, _), v in zip(junction.inputs, inputs, strict=True)
    )
    return JunctionValues(realised_inputs, realised_feedback), rho


def out_of_range(
    values: JunctionValues, ordered: Ordering, substitutes: bool = False
) -> tuple[OutOfRange, ...]:
    """Every part of the junction outside the range of the family its rule orders it from
    (with ``substitutes``: outside every family it may be ordered from, ``Ordering.family``
    with its value)."""
    groups: list[tuple[Source | None, tuple[float, ...], bool]] = [
        (None, r.parts_ohm, False) for r in values.feedback
    ]
    for source, r in values.inputs:
        if isinstance(r, TNetwork):
            groups.append((source, (*r.series_ohm, *r.shunt.parts_ohm), True))
        else:
            groups.append((source, r.parts_ohm, False))
    families = ordered.ordered_families if substitutes else ordered.group_families
    return tuple(
        OutOfRange(source, ohm, family, tolerance)
        for source, ohms, t_net in groups
        for ohm, family, tolerance in zip(
            ohms, families(ohms, t_net), ordered.group_tolerances_pct(ohms, t_net), strict=True
        )
        if not family.makes(ohm)
    )


def _hint(options: CircuitOptions) -> str:
    """What the user can change: the largest resistor (where the family makes larger ones),
    the family (naming the catalogue's wider ones), the torque box, the tree."""
    family = options.resistors
    changes = []
    if options.resistor_max_ohm < family.max_ohm * (1 - 1e-9):
        changes.append(
            f"raise --resistor-max-ohm (circuit.resistor_max_ohm, now "
            f"{format_ohm(options.resistor_max_ohm)}; {family.key} makes up to "
            f"{format_ohm(family.max_ohm)})"
        )
    wider = [
        f"{f.key} {format_ohm(f.min_ohm)}..{format_ohm(f.max_ohm)}"
        for f in RESISTORS.values()
        if f.min_ohm < family.min_ohm or f.max_ohm > family.max_ohm
    ]
    changes.append(
        "choose a family with a wider range (--resistors"
        + (f": {', '.join(wider)} Ohm)" if wider else ")")
    )
    changes.append("change the torque box (max_torque) or force another tree (--tree)")
    return ", ".join(changes)


def _unorderable_message(junction: Junction, part: OutOfRange, options: CircuitOptions) -> str:
    """One line: the stage, the part and the range it would need, and what to change."""
    where = "feedback" if part.source is None else "an input"
    f = part.family
    return (
        f"stage {junction.name}: {where} needs a {format_ohm(part.ohm)} Ohm part, outside the "
        f"{f.key} range {format_ohm(f.min_ohm)}..{format_ohm(f.max_ohm)} Ohm, and no other "
        f"split or scale of the junction is orderable; {_hint(options)}"
    )
