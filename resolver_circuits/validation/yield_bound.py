"""The yield a sample of boards supports: the Clopper-Pearson lower confidence bound.

``k`` of ``n`` boards within the goal show a yield of at least ``beta.ppf(alpha/2, k, n-k+1)``
at confidence ``1 - alpha`` (the lower end of the exact two-sided Clopper-Pearson interval; with
``alpha`` 0.05, 200 passing boards show 98.2%, 100,000 boards with 938 failures still 99.0%).
A part choice passes when that bound is at least the yield goal (99%).
"""

from __future__ import annotations

from scipy.stats import beta, binom

from resolver_circuits.errors import InputError

CONFIDENCE = 0.95
YIELD_GOAL = 0.99
FUTILITY = 0.025


def yield_lower_bound(passed: int, boards: int, confidence: float = CONFIDENCE) -> float:
    """The Clopper-Pearson lower bound on the yield of ``passed`` good boards out of ``boards``.

    Raises:
        InputError: ``boards`` below 1 or ``passed`` outside 0..boards.
    """
    if boards < 1 or not 0 <= passed <= boards:
        raise InputError(f"need 0 <= passed <= boards and boards >= 1; got {passed} of {boards}")
    if passed == 0:
        return 0.0
    alpha = 1.0 - confidence
    return float(beta.ppf(alpha / 2.0, passed, boards - passed + 1))


def yield_upper_bound(passed: int, boards: int, confidence: float = CONFIDENCE) -> float:
    """The Clopper-Pearson upper bound on the yield of ``passed`` good boards of ``boards``."""
    if boards < 1 or not 0 <= passed <= boards:
        raise InputError(f"need 0 <= passed <= boards and boards >= 1; got {passed} of {boards}")
    if passed == boards:
        return 1.0
    alpha = 1.0 - confidence
    return float(beta.ppf(1.0 - alpha / 2.0, passed + 1, boards - passed))


def allowed_failures(boards: int, goal: float = YIELD_GOAL, confidence: float = CONFIDENCE) -> int:
    """The most failed boards out of ``boards`` whose lower bound still meets ``goal`` (-1 when
    not even a clean sample does: too few boards for the goal)."""
    low, high = -1, boards  # bound(boards - low) >= goal holds for low, fails for high (or -1)
    if yield_lower_bound(boards, boards, confidence) < goal:
        return -1
    low = 0
    while high - low > 1:
        mid = (low + high) // 2
        if yield_lower_bound(boards - mid, boards, confidence) >= goal:
            low = mid
        else:
            high = mid
    return low


def pass_chance(
    failed: int, drawn: int, planned: int, allowed: int, confidence: float = CONFIDENCE
) -> float:
    """The chance that a full run of ``planned`` boards still ends with at most ``allowed``
    failures, ``failed`` of the first ``drawn`` having failed, if the yield were as high as
    the upper confidence bound of those boards allows: the most favourable yield they leave
    plausible. A run whose chance is below ``FUTILITY`` can stop: it would fail (the upper
    bound below 99% on its own gives a chance below 2.5% over 100,000 boards)."""
    remaining = planned - drawn
    if failed > allowed:
        return 0.0
    if remaining <= 0:
        return 1.0
    failure_rate = 1.0 - yield_upper_bound(drawn - failed, drawn, confidence)
    return float(binom.cdf(allowed - failed, remaining, failure_rate))
