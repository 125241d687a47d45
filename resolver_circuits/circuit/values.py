"""Resistor values from an E-series (via the ``eseries`` package, IEC 60063 tables).

A junction only fixes resistor *ratios*, so each junction's common scale is chosen to make its
values land closest to the series; a resistor still off by more than the threshold becomes two
in series (the nearest lower value plus a trim).
"""

from __future__ import annotations

from dataclasses import dataclass

import eseries
import numpy as np

SERIES = {"E24": eseries.E24, "E96": eseries.E96, "E192": eseries.E192}
TOLERANCE_PCT = {"E24": 5.0, "E96": 1.0, "E192": 0.5}
_SCALE_STEPS = 400


@dataclass(frozen=True, slots=True)
class Realised:
    """One designed resistance realised as one or two E-series parts in series."""

    target_ohm: float
    parts_ohm: tuple[float, ...]

    @property
    def ohm(self) -> float:
        return float(sum(self.parts_ohm))

    @property
    def error(self) -> float:
        """Relative error of the realised value."""
        return self.ohm / self.target_ohm - 1.0


def nearest(series: str, ohm: float) -> float:
    return float(eseries.find_nearest(SERIES[series], ohm))


def realise(series: str, ohm: float, pair_threshold: float, allow_pairs: bool) -> Realised:
    """The nearest series value, or a series pair when that misses by more than the threshold."""
    single = nearest(series, ohm)
    if not allow_pairs or abs(single / ohm - 1.0) <= pair_threshold:
        return Realised(ohm, (single,))
    main = float(eseries.find_less_than_or_equal(SERIES[series], ohm))
    if main >= ohm:
        return Realised(ohm, (main,))
    trim = nearest(series, ohm - main)
    best = min((Realised(ohm, (single,)), Realised(ohm, (main, trim))), key=lambda r: abs(r.error))
    return best


def best_scale(series: str, targets_ohm: list[float], pair_threshold: float) -> float:
    """The common factor in [1, 10^(1/2)) that puts a junction's values closest to the series.

    Fewest values missing the pair threshold first (each costs a second resistor), then the
    smallest worst error.
    """
    values = np.array(targets_ohm)
    best_factor, best_key = 1.0, (len(values) + 1, float("inf"))
    for factor in np.logspace(0.0, 0.5, _SCALE_STEPS, endpoint=False):
        errors = [abs(nearest(series, v * factor) / (v * factor) - 1.0) for v in values]
        key = (sum(e > pair_threshold for e in errors), max(errors))
        if key < best_key:
            best_factor, best_key = float(factor), key
    return best_factor


def format_ohm(ohm: float) -> str:
    """``10.2k``, ``499``, ``1.00M``: three significant digits and an SI prefix (BOM, drawing)."""
    for limit, suffix in ((1e6, "M"), (1e3, "k"), (1.0, "")):
        if ohm >= limit:
            scaled = ohm / limit
            digits = 2 if scaled < 10 else 1 if scaled < 100 else 0
            return f"{scaled:.{digits}f}{suffix}"
    return f"{ohm:.3g}"
