"""A candidate's yield by the linear model, confirmed in ngspice (``YieldMethod.LINEAR``).

The linear Monte Carlo (``validation.linear_mc``) scores ``linear_boards`` boards; the candidate
passes when the Clopper-Pearson 95% lower bound on its yield (``validation.yield_bound``) is at
least 99%. A candidate that passes is confirmed: its ``CONFIRM_WORST`` worst boards by the linear
model and ``CONFIRM_RANDOM`` random others (seeded) are validated in ngspice, each the very
board the linear model scored (its own seed). If a board's ngspice score differs from its linear
score by more than ``AGREEMENT_PCT_FS``, or ngspice fails a board the linear model passed, the
linear model is not trusted for that candidate: it falls back to the ngspice Monte Carlo
(``validation.montecarlo``, today's method) and the evidence says so.

Where one linear model breaks: a board's offsets shift every rectifier's zero crossing, so at
points where a node argument is within reach of zero (the crossing points, the box vertices with
a zero tension, torques near the origin) a diode can hand over. Those points are modelled per
conduction pattern (``validation.conduction``): each board takes, at each such point, the
pattern its own values make consistent, so the model holds across the crossing. The
confirmation still runs every point of the worst boards in ngspice, and the fallback catches
what the model misses (docs/validation.md gives the measured disagreement).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, replace

import numpy as np

from resolver_circuits.spice.session import NgspiceSession
from resolver_circuits.validation.linear_mc import (
    LINEAR_BOARDS,
    LinearModel,
    SharedWork,
    board_draws,
    linear_monte_carlo,
)
from resolver_circuits.validation.montecarlo import Bench, FloatArray, MonteCarlo
from resolver_circuits.validation.sensitivity import Sensitivities
from resolver_circuits.validation.swept_boards import swept_board_errors
from resolver_circuits.validation.yield_bound import YIELD_GOAL, yield_lower_bound

CONFIRM_WORST = 100
CONFIRM_RANDOM = 100
AGREEMENT_PCT_FS = 0.02


class YieldMethod(enum.Enum):
    """How a candidate's yield is found: the linear model confirmed in ngspice, or ngspice."""

    LINEAR = "linear"
    NGSPICE = "ngspice"


@dataclass(frozen=True)
class Confirmation:
    """Boards of the linear Monte Carlo validated again in ngspice.

    Attributes:
        indices: the boards (draw indices), worst by the linear model first.
        linear_pct_fs, ngspice_pct_fs: each board's score by the linear model and in ngspice
            (``inf``: ngspice did not converge).
        goal_pct_fs: the error goal.
    """

    indices: tuple[int, ...]
    linear_pct_fs: FloatArray
    ngspice_pct_fs: FloatArray
    goal_pct_fs: float

    @property
    def max_linearisation_error_pct_fs(self) -> float:
        """Max over the boards of |linear score - ngspice score|, % FS."""
        return float(np.max(np.abs(self.linear_pct_fs - self.ngspice_pct_fs)))

    def error_pct_fs(self, worst: bool) -> float:
        """The same max over the worst boards only (``worst``) or over the random ones."""
        part = slice(0, CONFIRM_WORST) if worst else slice(CONFIRM_WORST, None)
        gap = np.abs(self.linear_pct_fs[part] - self.ngspice_pct_fs[part])
        return float(np.max(gap, initial=0.0))

    @property
    def missed(self) -> int:
        """Boards the linear model passed and ngspice failed."""
        lin_ok = self.linear_pct_fs <= self.goal_pct_fs
        return int(np.sum(lin_ok & ~(self.ngspice_pct_fs <= self.goal_pct_fs)))

    @property
    def agrees(self) -> bool:
        return self.max_linearisation_error_pct_fs <= AGREEMENT_PCT_FS and self.missed == 0

    @property
    def yield_fraction(self) -> float:
        """Fraction of the confirmed boards within the goal in ngspice."""
        return float(np.mean(self.ngspice_pct_fs <= self.goal_pct_fs))


@dataclass(frozen=True)
class LinearEvidence:
    """What the linear method found for one candidate.

    Attributes:
        linear: the linear Monte Carlo (its scores, possibly stopped early).
        yield_lower_95: the Clopper-Pearson 95% lower bound on its yield.
        sensitivity_boards: ngspice boards its sensitivities took (0: found in numpy, or
            shared with a candidate of identical values).
        sensitivity_method: ``numpy`` (per conduction state) or ``ngspice`` (finite
            differences, for a netlist outside the DC solver's subset).
        critical_points: points near a crossing modelled per conduction pattern.
        confirmation: the ngspice check (None unless the linear yield passed).
        fell_back: the confirmation disagreed and the ngspice Monte Carlo decided.
        sensitivities: the bench's sensitivities (for the worst-case bound of the same bench).
    """

    linear: MonteCarlo
    yield_lower_95: float
    sensitivity_boards: int
    confirmation: Confirmation | None
    fell_back: bool
    sensitivities: Sensitivities
    sensitivity_method: str = "numpy"
    critical_points: int = 0

    @property
    def linear_passed(self) -> bool:
        return not self.linear.stopped_early and self.yield_lower_95 >= YIELD_GOAL


def confirm(
    bench: Bench,
    model: LinearModel,
    linear: MonteCarlo,
    jobs: int = 2,
    scheduler: str | None = None,
    session: NgspiceSession | None = None,
) -> Confirmation:
    """The worst ``CONFIRM_WORST`` boards by the linear model and ``CONFIRM_RANDOM`` others
    drawn at random (seeded by the Monte Carlo's seed), validated in ngspice (in ``session``
    when given, else in their own; ``validation.swept_boards``)."""
    order = np.argsort(-linear.max_error_pct_fs, kind="stable")
    worst = order[:CONFIRM_WORST]
    rest = order[CONFIRM_WORST:]
    rng = np.random.default_rng([linear.seed, len(order)])
    picked = rng.permutation(rest)[:CONFIRM_RANDOM]
    indices = [int(k) for k in (*worst, *np.sort(picked))]
    temperature_c, values = board_draws(bench.params, bench.setup, linear.seed, indices)
    errors = swept_board_errors(
        bench, list(zip(values, temperature_c.tolist(), strict=True)), jobs, scheduler, session
    )
    ngspice = np.array(
        [float(np.max(np.abs(e))) if np.isfinite(e).all() else math.inf for e in errors]
    )
    return Confirmation(tuple(indices), model.scores(values), ngspice, linear.goal_pct_fs)


def linear_yield(
    bench: Bench,
    shared: SharedWork,
    seed: int,
    goal_pct_fs: float,
    boards: int = LINEAR_BOARDS,
) -> LinearEvidence:
    """The linear Monte Carlo of one candidate (stopped once its bound is out of reach) and,
    when it passes, the ngspice confirmation; ``fell_back`` is left to the caller."""
    before = shared.ngspice_boards
    found = shared.of(bench)
    model, sensitivities = found.model, found.sensitivities
    mc = linear_monte_carlo(
        model,
        bench,
        boards,
        seed,
        goal_pct_fs=goal_pct_fs,
        stop_early=True,
        scheduler=shared.scheduler,
        cache=shared.draws,
    )
    bound = yield_lower_bound(mc.draws - mc.failures, mc.draws)
    measured = shared.ngspice_boards - before
    evidence = LinearEvidence(
        mc, bound, measured, None, False, sensitivities, found.method, found.critical_points
    )
    if not evidence.linear_passed:
        return evidence
    confirmation = confirm(bench, model, mc, shared.jobs, shared.scheduler, shared.session)
    return replace(evidence, confirmation=confirmation)
