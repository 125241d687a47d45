"""Choosing parts to meet an error goal: the cheapest listed op-amp grade and resistor family
whose Monte Carlo yield in ngspice is at least 99%.

Candidates are every grade of every orderable op-amp family (``parts.opamps.OPAMPS``, the ideal
model excluded) rated over the temperature range, with every resistor family
(``parts.passives.RESISTORS``), ordered by the board's part cost (packages x the grade's
``price_usd`` + resistors x the family's ``price_usd``; approximate prices that only order the
list). Each is built (its swing guarantees can change the load relief) and its boards are
drawn; a candidate is dropped as soon as more of its draws have failed than a 99% yield allows
(``stop_early``), so the result is the one that full runs of every cheaper candidate would give.
The zero crossings (``validation.crossings``, typical model) are checked for the part found and
reported; with ``Study.require_dynamics`` a family must also meet the goal through them up to
the bandwidth before its boards are drawn (checked once per family).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

from resolver_circuits.circuit.compile import Build, build
from resolver_circuits.circuit.options import CircuitOptions
from resolver_circuits.errors import SpecError
from resolver_circuits.parts.opamps import OPAMPS
from resolver_circuits.parts.passives import RESISTORS
from resolver_circuits.parts.types import OpAmpKey, PackageKind
from resolver_circuits.spec import Spec
from resolver_circuits.spice.runner import NgspiceSession
from resolver_circuits.validation.crossings import ZeroCrossings, zero_crossings
from resolver_circuits.validation.draws import BoardSetup, Distribution
from resolver_circuits.validation.driver_view import DRIVER_BANDWIDTH_HZ
from resolver_circuits.validation.linear_mc import LINEAR_BOARDS, SharedWork
from resolver_circuits.validation.linear_yield import (
    CONFIRM_RANDOM,
    CONFIRM_WORST,
    LinearEvidence,
    YieldMethod,
    linear_yield,
)
from resolver_circuits.validation.montecarlo import Bench, MonteCarlo, bench_of, monte_carlo
from resolver_circuits.validation.parallel import local_workers
from resolver_circuits.validation.picked_parts import ChosenParts


@dataclass(frozen=True, slots=True)
class Candidate:
    """One choice of parts and its approximate part cost."""

    opamp: OpAmpKey
    grade: str
    resistors: str
    cost_usd: float

    @property
    def parts(self) -> ChosenParts:
        return ChosenParts(self.opamp, self.grade, self.resistors)

    @property
    def label(self) -> str:
        return self.parts.label

    def options(self, base: CircuitOptions) -> CircuitOptions:
        return self.parts.options(base)


@dataclass(frozen=True)
class Trial:
    """One candidate's build, zero-crossing check and Monte Carlo (possibly stopped early;
    None when the zero crossings already missed the goal). With the linear method,
    ``monte_carlo`` is the linear one unless it fell back to ngspice, and ``linear`` says so."""

    candidate: Candidate
    build: Build
    crossings: ZeroCrossings | None
    monte_carlo: MonteCarlo | None
    dynamics_required: bool = False
    linear: LinearEvidence | None = None

    @property
    def passed(self) -> bool:
        dynamics = not self.dynamics_required or (
            self.crossings is not None and self.crossings.passed
        )
        if self.linear is not None and not self.linear.fell_back:
            confirmed = self.linear.confirmation is not None and self.linear.confirmation.agrees
            return dynamics and self.linear.linear_passed and confirmed
        return dynamics and self.monte_carlo is not None and self.monte_carlo.passed


@dataclass(frozen=True)
class Choice:
    """The outcome: every trial, cheapest first; ``chosen`` is the first that met the goal
    (None if none did), ``best`` the chosen trial or the one with the highest yield."""

    trials: tuple[Trial, ...]

    @property
    def chosen(self) -> Trial | None:
        return next((t for t in self.trials if t.passed), None)

    @property
    def best(self) -> Trial:
        drawn = [t for t in self.trials if t.monte_carlo is not None] or list(self.trials)
        return self.chosen or max(
            drawn, key=lambda t: t.monte_carlo.yield_fraction if t.monte_carlo else 0.0
        )


def candidates(
    base: CircuitOptions,
    packages: int,
    resistor_count: int,
    temperature_c: tuple[float, float],
    opamp: str | None = None,
    grade: str | None = None,
    resistors: str | None = None,
) -> tuple[Candidate, ...]:
    """The candidates, cheapest first: every rated grade (of ``opamp`` only, when given; just
    ``grade`` of it, when given) with every resistor family (just ``resistors``, when given)."""
    found = []
    for family in OPAMPS.values():
        if family.quad is None or (opamp is not None and family.key != opamp):
            continue
        grades = [family.grade(grade)] if grade is not None else list(family.grades)
        for g in grades:
            orderable = g.quad_mpn if base.package is PackageKind.QUAD else g.dual_mpn
            if grade is None and (
                orderable is None or not all(g.rated_at(t) for t in temperature_c)
            ):
                continue
            keys = [resistors] if resistors is not None else list(RESISTORS)
            for key in keys:
                cost = packages * g.price_usd + resistor_count * RESISTORS[key].price_usd
                found.append(Candidate(family.key, g.name, key, cost))
    if not found:
        raise SpecError(
            f"no listed op-amp grade is rated over {temperature_c[0]:g}..{temperature_c[1]:g} C; "
            "narrow --temperature"
        )
    return tuple(sorted(found, key=lambda c: (c.cost_usd, c.label)))


@dataclass(frozen=True, slots=True)
class Study:
    """How to draw boards: count, seed, temperature range, distribution, parallelism (the
    goal is the circuit options' ``error_goal_pct_fs``)."""

    draws: int
    seed: int
    temperature_c: tuple[float, float]
    distribution: Distribution
    points: int = 500
    bandwidth_hz: float = 1000.0
    driver_bandwidth_hz: float = DRIVER_BANDWIDTH_HZ
    require_dynamics: bool = False
    jobs: int = 2
    scheduler: str | None = None
    progress: bool = False
    yield_method: YieldMethod = YieldMethod.LINEAR
    linear_boards: int = LINEAR_BOARDS


def choose_parts(
    spec: Spec,
    study: Study,
    tree: str | None = None,
    options: CircuitOptions | None = None,
    *,
    opamp: str | None = None,
    grade: str | None = None,
    resistors: str | None = None,
    report: Callable[[str], None] | None = None,
) -> Choice:
    """Try the candidates cheapest first; stop at the first whose yield is >= 99%.

    One ngspice session (``study.jobs`` workers, started at once so that their start overlaps
    the builds) runs the confirmations and the zero crossings."""
    confirms_here = study.yield_method is YieldMethod.LINEAR and study.scheduler is None
    workers = local_workers(study.jobs, CONFIRM_WORST + CONFIRM_RANDOM) if confirms_here else 1
    with NgspiceSession(workers=workers, timeout_s=600.0) as session:
        if confirms_here:
            session.launch()
        shared = SharedWork(study.jobs, study.scheduler, session=session)
        only = (opamp, grade, resistors)
        trials = _trials(spec, study, tree, options, shared, session, only, report)
        best = Choice(tuple(trials)).best
        if best.crossings is None:  # the dynamics of the part found, for the report
            checked = replace(best, crossings=_crossings(best.build, study, session))
            trials = [checked if t is best else t for t in trials]
    return Choice(tuple(trials))


def _trials(
    spec: Spec,
    study: Study,
    tree: str | None,
    options: CircuitOptions | None,
    shared: SharedWork,
    session: NgspiceSession,
    only: tuple[str | None, str | None, str | None],
    report: Callable[[str], None] | None,
) -> list[Trial]:
    """The trials, cheapest first, up to the first that passes."""
    opamp, grade, resistors = only
    base = options or spec.circuit
    first = build(spec, tree=tree, options=base)
    summary = first.circuit.summary
    listed = candidates(
        base, summary.packages, summary.resistors, study.temperature_c, opamp, grade, resistors
    )
    trials: list[Trial] = []
    dynamics: dict[str, ZeroCrossings | None] = {}
    required = study.require_dynamics
    built: dict[tuple[str, float, str], Build] = {}
    for candidate in listed:
        result = _build(spec, tree, candidate.options(base), built)
        if required and candidate.opamp not in dynamics:
            dynamics[candidate.opamp] = _crossings(result, study, session)
        crossings = dynamics.get(candidate.opamp)
        if crossings is not None and not crossings.passed:
            trials.append(Trial(candidate, result, crossings, None, required))
            if report is not None:
                report(f"{candidate.label}: misses the goal at {crossings.first_missed_hz:g} Hz")
            continue
        setup = BoardSetup.of(result.circuit.options, study.temperature_c, study.distribution)
        bench = bench_of(result, setup, study.points)
        if study.yield_method is YieldMethod.LINEAR:
            trial = _linear_trial(
                Trial(candidate, result, crossings, None, required), bench, study, shared
            )
        else:
            trial = Trial(candidate, result, crossings, _ngspice(bench, study), required)
        trials.append(trial)
        if report is not None:
            report(_line(trial))
        if trial.passed:
            break
    return trials


def _build(
    spec: Spec,
    tree: str | None,
    options: CircuitOptions,
    built: dict[tuple[str, float, str], Build],
) -> Build:
    """The build of a candidate. Its circuit depends on the op-amp family (the load relief),
    the resistor tolerance (the build's tolerance error) and, for buffered inputs, the grade
    (their source limit); candidates that differ only otherwise share one lowering and get
    their own options."""
    key = (
        options.opamp,
        options.resistor_tolerance_pct,
        options.grade.name if options.input_buffers else "",
    )
    if key not in built:
        built[key] = build(spec, tree=tree, options=options)
    result = built[key]
    own = replace(
        result.circuit.options,
        opamp_grade=options.opamp_grade,
        resistor_family=options.resistor_family,
    )
    return replace(result, circuit=replace(result.circuit, options=own))


def _ngspice(bench: Bench, study: Study) -> MonteCarlo:
    """Today's method: ``study.draws`` boards in ngspice, stopped once 99% is out of reach."""
    return monte_carlo(
        bench,
        study.draws,
        study.seed,
        goal_pct_fs=bench.circuit.options.error_goal_pct_fs,
        jobs=study.jobs,
        scheduler=study.scheduler,
        progress=study.progress,
        stop_early=True,
    )


def _linear_trial(trial: Trial, bench: Bench, study: Study, shared: SharedWork) -> Trial:
    """The linear yield of a trial and, when its confirmation disagrees, the ngspice one."""
    goal = bench.circuit.options.error_goal_pct_fs
    evidence = linear_yield(bench, shared, study.seed, goal, study.linear_boards)
    check = evidence.confirmation
    if check is None or check.agrees:
        return replace(trial, monte_carlo=evidence.linear, linear=evidence)
    fallback = replace(evidence, fell_back=True)
    return replace(trial, monte_carlo=_ngspice(bench, study), linear=fallback)


def _line(trial: Trial) -> str:
    """One progress line about a trial."""
    mc, evidence = trial.monte_carlo, trial.linear
    state = "meets the goal" if trial.passed else "misses the goal"
    if mc is None:
        return f"{trial.candidate.label}: no Monte Carlo, {state}"
    if evidence is None:
        return (
            f"{trial.candidate.label}: yield {mc.yield_fraction:.1%} after {mc.draws} draws, "
            + state
        )
    linear = evidence.linear
    line = (
        f"{trial.candidate.label}: linear yield {linear.yield_fraction:.2%} of {linear.draws} "
        f"boards (95% lower bound {evidence.yield_lower_95:.2%})"
    )
    check = evidence.confirmation
    if check is not None:
        line += (
            f"; ngspice on {len(check.indices)} of them: max |linear - ngspice| "
            f"{check.max_linearisation_error_pct_fs:.3g}% FS, {check.missed} missed"
        )
    if evidence.fell_back:
        line += f"; fell back to ngspice: yield {mc.yield_fraction:.1%} after {mc.draws} draws"
    return f"{line}, {state}"


def _crossings(result: Build, study: Study, session: NgspiceSession) -> ZeroCrossings | None:
    if study.bandwidth_hz <= 0:
        return None
    return zero_crossings(
        result,
        study.bandwidth_hz,
        result.circuit.options.error_goal_pct_fs,
        session,
        study.driver_bandwidth_hz,
    )
