"""Which catalogue family each resistor is ordered from, and so the range its value must be in.

One rule, read by the values pass (``circuit.realisation.junctions``: every value it realises is
orderable) and by the BOM (``hardware.physical``: the part number of every resistor). A
resistor alone, the largest part of a series group, and every part of a T-network get the
circuit's tolerance ``t`` and its family (``CircuitOptions.resistors``); a series trim of
share ``s`` of its group may be as loose as ``TRIM_BUDGET * t / s`` (it adds at most a tenth
of ``t`` to the group's worst case) and is ordered from the loosest family that holds that
(``parts.passives.resistor_family``), so a trim that is 1% of a 0.1% pair is a 1% part.
Where that family does not make a part's value, the part is ordered from another family at
least as precise (tolerance and temperature coefficient) that does, the cheapest such
(``substitute``); the values pass allows that only when no split within the family works.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from resolver_circuits.parts.passives import RESISTORS, ResistorFamily, resistor_family

TRIM_BUDGET = 0.1
_LOOSEST_PCT = max(f.tolerance_pct for f in RESISTORS.values())
_RELATIVE = 1e-9


@dataclass(frozen=True, slots=True)
class Ordering:
    """How the resistors of one circuit are ordered.

    Attributes:
        main: the family of every part that sets a value (the circuit's family).
        tolerance_pct: the circuit's resistor tolerance ``t``.
        t_network: the parts of a T-network, where every part sets the value (no trims).
    """

    main: ResistorFamily
    tolerance_pct: float
    t_network: bool = False

    def trim_tolerance_pct(self, share: float) -> float:
        """The tolerance a series trim of ``share`` (its part of the group's sum) needs."""
        t = self.tolerance_pct
        return max(t, min(_LOOSEST_PCT, TRIM_BUDGET * t / share))

    def family(self, tolerance_pct: float, ohm: float | None = None) -> ResistorFamily:
        """The family a resistor of that tolerance is ordered from: the circuit's own when it
        is that precise, else the loosest family that holds the tolerance (a series trim).
        With ``ohm``: where that family does not make the value, ``substitute`` (if any)."""
        rule = self.main
        if tolerance_pct > self.tolerance_pct * (1 + _RELATIVE):
            rule = resistor_family(tolerance_pct)
        if ohm is None or rule.makes(ohm):
            return rule
        return substitute(rule, ohm) or rule

    def group_tolerances_pct(self, ohms: Sequence[float], t_network: bool) -> tuple[float, ...]:
        """The tolerance of each part of one logical resistor (a series group, or a T-network
        whose every part sets its value)."""
        t = self.tolerance_pct
        if t_network or self.t_network or len(ohms) < 2:
            return tuple(t for _ in ohms)
        main = max(range(len(ohms)), key=lambda k: ohms[k])
        total = sum(ohms)
        return tuple(
            t if k == main else self.trim_tolerance_pct(ohm / total) for k, ohm in enumerate(ohms)
        )

    def group_families(self, ohms: Sequence[float], t_network: bool) -> tuple[ResistorFamily, ...]:
        """The family each part of one logical resistor is ordered from."""
        return tuple(self.family(t) for t in self.group_tolerances_pct(ohms, t_network))

    def ordered_families(
        self, ohms: Sequence[float], t_network: bool
    ) -> tuple[ResistorFamily, ...]:
        """The family each part of one logical resistor is ordered from, by its value too
        (``family`` with ``ohm``: another family where the rule's does not make it)."""
        tolerances = self.group_tolerances_pct(ohms, t_network)
        return tuple(self.family(t, ohm) for t, ohm in zip(tolerances, ohms, strict=True))

    def trims_in_range(self, trim_ohm: np.ndarray, total_ohm: np.ndarray) -> np.ndarray:
        """Whether each series trim (of a group summing to ``total_ohm``) is within the range
        of the family it would be ordered from (vectorised ``group_families``)."""
        low = np.full(np.shape(trim_ohm), self.main.min_ohm)
        high = np.full(np.shape(trim_ohm), self.main.max_ohm)
        if not self.t_network:
            t = self.tolerance_pct
            share = np.maximum(trim_ohm, 1e-300) / total_ohm
            needed = np.clip(TRIM_BUDGET * t / share, t, _LOOSEST_PCT)
            for level in sorted({f.tolerance_pct for f in RESISTORS.values()}):
                if level > t * (1 + _RELATIVE):
                    band = level <= needed * (1 + _RELATIVE)
                    family = resistor_family(level)
                    low = np.where(band, family.min_ohm, low)
                    high = np.where(band, family.max_ohm, high)
        within: np.ndarray = (trim_ohm >= low) & (trim_ohm <= high * (1 + _RELATIVE))
        return within

    def of_t_network(self) -> Ordering:
        """This ordering for the parts of a T-network: no part is a mere trim."""
        return replace(self, t_network=True)


def substitute(rule: ResistorFamily, ohm: float) -> ResistorFamily | None:
    """The cheapest catalogue family at least as precise as ``rule`` (tolerance and temperature
    coefficient) that makes ``ohm``; None if there is none."""
    fitting = [
        f
        for f in RESISTORS.values()
        if f.tolerance_pct <= rule.tolerance_pct * (1 + _RELATIVE)
        and f.tcr_ppm_per_k <= rule.tcr_ppm_per_k * (1 + _RELATIVE)
        and f.makes(ohm)
    ]
    return min(fitting, key=lambda f: (f.price_usd, f.key), default=None)
