"""The board a person builds, assessed: the part choice with its Monte Carlo, the worst-case
bound with the ranking of the parts that dominate, and the zero-crossing dynamics. Data and its
one-line verdict only: ``assessment_document`` writes its part of ``metrics.json``,
``assessment_markdown`` its part of ``report.md``, ``assessment_figures`` its histogram.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from resolver_circuits.validation.choose import Choice, Trial
from resolver_circuits.validation.crossings import ZeroCrossings
from resolver_circuits.validation.draws import ParameterKind
from resolver_circuits.validation.linear_report import method_note
from resolver_circuits.validation.sensitivity import WorstCase

_ADVICE = {
    ParameterKind.RESISTOR: "tighter resistors (0.05% or 5 ppm/K) or a gain trim",
    ParameterKind.OFFSET: "an offset trim per section or a more precise op-amp",
    ParameterKind.BIAS_P: "lower-bias-current op-amps or lower resistor values",
    ParameterKind.BIAS_N: "lower-bias-current op-amps or lower resistor values",
    ParameterKind.LEAKAGE: "low-leakage diodes (BAV199/BAS416 class) or lower resistor values",
}


@dataclass(frozen=True)
class Assessment:
    """What ``validate --monte-carlo`` found (each part None when it was not run)."""

    choice: Choice | None
    worst: WorstCase | None
    crossings: ZeroCrossings | None

    @property
    def trial(self) -> Trial | None:
        """The chosen trial, or the best one when none met the goal."""
        return None if self.choice is None else self.choice.best

    @property
    def passed(self) -> bool:
        return self.choice is None or self.choice.chosen is not None

    @property
    def verdict(self) -> str:
        """One line: the part chosen and its yield, or that none meets the goal and what would."""
        trial = self.trial
        if trial is None:
            return "no Monte Carlo run"
        mc = trial.monte_carlo
        if mc is None:
            missed = trial.crossings.first_missed_hz if trial.crossings else math.nan
            return (
                f"no listed part meets the goal through the zero crossings (best "
                f"{trial.candidate.label} misses it at {missed:g} Hz); a faster op-amp would"
            )
        temp = f"{mc.setup.temperature_c[0]:g}..{mc.setup.temperature_c[1]:g} C"
        zc = trial.crossings or self.crossings
        dynamics = ""
        if zc is not None and not zc.passed:
            dynamics = (
                f"; its zero crossings miss the goal at {zc.first_missed_hz:g} Hz, within the "
                f"{zc.bandwidth_hz:g} Hz bandwidth (--require-bandwidth to choose by them)"
            )
        if self.passed:
            return (
                f"chose {trial.candidate.label}: yield {mc.yield_fraction:.1%} of {mc.draws} "
                f"boards within {mc.goal_pct_fs:g}% FS over {temp} "
                f"(p99 {mc.percentile(99):.3g}% FS){method_note(trial)}{dynamics}"
            )
        dominant = self.worst.kinds[0].kind if self.worst and self.worst.kinds else None
        fix = _ADVICE.get(dominant, "a more precise part") if dominant else "a more precise part"
        return (
            f"no listed part meets {mc.goal_pct_fs:g}% FS at 99% yield over {temp}: the best, "
            f"{trial.candidate.label}, reaches {mc.yield_fraction:.1%}; {fix} would{dynamics}"
        )
