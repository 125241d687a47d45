"""Monte Carlo in ngspice: boards drawn from the datasheet limits, each validated at DC.

Each draw is one board (``validation.draws``: resistor tolerance and TCR at a drawn temperature,
per-section offset and bias currents, diode leakage) written as its own netlist with the
datasheet-limit op-amp model (``spice.models.limit_model``), driven through each input's
``max_source_ohm`` with the external load on every tendon output, and solved at one fixed point
set aimed at the worst case (box vertices, zero crossings, random; ``validation.points``). Its
result is the max error over points and outputs in % FS.

Parallelism: draws are cut into chunks; each chunk is one task that opens a one-worker ngspice
session and runs its draws one after the other, so ``jobs`` tasks keep ``jobs`` ngspice
processes busy (the task's own process only waits on the pipe): no core is oversubscribed.
Tasks run through joblib (loky processes) on this machine or, with ``scheduler``, unchanged on a
Dask cluster (joblib's dask backend). Draw ``k`` is seeded by the ``k``-th child of
``numpy.random.SeedSequence(seed)``, so the numbers do not depend on chunking or scheduling.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from tqdm import tqdm

from resolver_circuits.circuit.compile import Build
from resolver_circuits.circuit.ideal.behavioral import NetlistBundle
from resolver_circuits.circuit.model import Circuit
from resolver_circuits.errors import InputError
from resolver_circuits.spice.models import OpAmpModel, limit_model
from resolver_circuits.spice.netlist import write_netlist
from resolver_circuits.spice.runner import NgspiceSession, operating_points
from resolver_circuits.spice.testbench import Fixture
from resolver_circuits.validation.draws import (
    BoardSetup,
    Parameter,
    board_of,
    draw_values,
    parameters,
)
from resolver_circuits.validation.parallel import parallel_map
from resolver_circuits.validation.points import validation_points

FloatArray = npt.NDArray[np.float64]
YIELD_GOAL = 0.99
CHUNK_DRAWS = 25
DEFAULT_POINTS = 500


@dataclass(frozen=True)
class Bench:
    """Everything one task needs to validate boards of a circuit (picklable, no session).

    Attributes:
        circuit: the circuit; setup: what boards are drawn from.
        params: the board parameters, in order.
        inputs_v: input pin -> source voltages at every point, shape (N,).
        reference_n: the digital resolver's tensions at the points, (N, tendons).
        fixture: source resistances and output loads around the board.
        model: the op-amp macro-model every section uses (its own offset and bias currents).
    """

    circuit: Circuit
    setup: BoardSetup
    params: tuple[Parameter, ...]
    inputs_v: Mapping[str, FloatArray]
    reference_n: FloatArray
    fixture: Fixture
    model: OpAmpModel

    def netlist(self, values: FloatArray, temperature_c: float) -> str:
        """The netlist of the board with one value per parameter."""
        board = board_of(self.circuit, self.params, values, temperature_c)
        return write_netlist(self.circuit, drawn=board, model=self.model)

    def errors(
        self, session: NgspiceSession, values: FloatArray, temperature_c: float
    ) -> FloatArray:
        """Signed error of every tendon output at every point, % FS (N, tendons); NaN rows
        where ngspice did not converge."""
        out = operating_points(
            self.netlist(values, temperature_c),
            self.circuit.interface,
            self.inputs_v,
            session=session,
            chunk_size=len(self.reference_n),
            allow_nonconvergence=True,
            fixture=self.fixture,
        )
        return self.errors_of(out)

    def errors_of(self, out: Mapping[str, FloatArray]) -> FloatArray:
        """Signed errors (N, tendons), % FS, of output pin -> voltages at the points."""
        return np.column_stack(
            [
                p.error_pct_fs(out[p.name], self.reference_n[:, k])
                for k, p in enumerate(self.circuit.interface.force_pins)
            ]
        )


def bench_of(
    result: Build, setup: BoardSetup, points: int = DEFAULT_POINTS, seed: int = 0
) -> Bench:
    """The bench of a build: its point set, reference tensions, fixture and limit model."""
    c, spec = result.circuit, result.request
    pts = validation_points(result.resolver, spec.max_torque_nm, c.max_bias_n, points, seed)
    reference = result.resolver.tensions(pts.tau, pts.bias)
    fixture = Fixture(
        source_ohm=c.interface.source_ohm,
        load_ohm=c.options.load_ohm,
        load_f=c.options.load_f,
        loaded=tuple(p.name for p in c.interface.force_pins),
    )
    return Bench(
        c,
        setup,
        parameters(c, setup),
        c.interface.input_volts(pts.tau, pts.bias),
        reference,
        fixture,
        limit_model(setup.family),
    )


@dataclass(frozen=True, slots=True)
class DrawOutcome:
    """One board's result: its index, temperature and max error (``inf``: no convergence)."""

    index: int
    temperature_c: float
    max_error_pct_fs: float


def _draw_chunk(
    bench: Bench, seeds: Sequence[tuple[int, np.random.SeedSequence]]
) -> list[DrawOutcome]:
    outcomes = []
    with NgspiceSession(workers=1, timeout_s=600.0) as session:
        for index, seed in seeds:
            temperature, values = draw_values(
                bench.params, bench.setup, np.random.default_rng(seed)
            )
            errors = np.abs(bench.errors(session, values, temperature))
            worst = float(np.max(errors)) if np.isfinite(errors).all() else math.inf
            outcomes.append(DrawOutcome(index, temperature, worst))
    return outcomes


def _values_chunk(bench: Bench, boards: Sequence[tuple[FloatArray, float]]) -> list[FloatArray]:
    with NgspiceSession(workers=1, timeout_s=600.0) as session:
        return [bench.errors(session, values, temp) for values, temp in boards]


@dataclass(frozen=True)
class MonteCarlo:
    """The draws of one Monte Carlo run (in draw order) and what they add up to.

    Attributes:
        label: the parts (``TL074BC + thin-0.1-25``); setup: what the boards were drawn from.
        planned: the draws asked for; max_error_pct_fs, temperature_c: per completed draw.
        goal_pct_fs: the error goal; points: DC points per draw; seed: the root seed.
    """

    label: str
    setup: BoardSetup
    planned: int
    max_error_pct_fs: FloatArray
    temperature_c: FloatArray
    goal_pct_fs: float
    points: int
    seed: int

    @property
    def draws(self) -> int:
        return len(self.max_error_pct_fs)

    @property
    def stopped_early(self) -> bool:
        """Stopped once more draws failed than a 99% yield over ``planned`` allows."""
        return self.draws < self.planned

    @property
    def failures(self) -> int:
        return int(np.sum(~(self.max_error_pct_fs <= self.goal_pct_fs)))

    @property
    def yield_fraction(self) -> float:
        """Fraction of the completed draws within the goal."""
        return (self.draws - self.failures) / max(self.draws, 1)

    @property
    def passed(self) -> bool:
        """All planned draws ran and at least 99% of them met the goal."""
        return not self.stopped_early and self.yield_fraction >= YIELD_GOAL

    def percentile(self, q: float) -> float:
        return float(np.percentile(self.max_error_pct_fs, q)) if self.draws else math.nan


def monte_carlo(
    bench: Bench,
    draws: int,
    seed: int = 0,
    *,
    goal_pct_fs: float,
    jobs: int = 2,
    scheduler: str | None = None,
    progress: bool = False,
    stop_early: bool = False,
) -> MonteCarlo:
    """Validate ``draws`` boards of the bench in ngspice.

    Args:
        bench: the circuit, parts, point set and fixture (``bench_of``).
        draws: number of boards (>= 1).
        seed: root of the per-draw seeds.
        goal_pct_fs: the error goal a board must meet.
        jobs: local worker processes (one ngspice each).
        scheduler: a Dask scheduler address; None runs locally.
        progress: show a tqdm progress bar on stderr.
        stop_early: stop once a 99% yield over ``draws`` is out of reach.

    Raises:
        InputError: ``draws`` or ``jobs`` below 1.
        SimulationError: ngspice failed.
    """
    if draws < 1 or jobs < 1:
        raise InputError(f"need draws >= 1 and jobs >= 1; got {draws} draws, {jobs} jobs")
    children = list(enumerate(np.random.SeedSequence(seed).spawn(draws)))
    tasks = [(bench, children[a : a + CHUNK_DRAWS]) for a in range(0, draws, CHUNK_DRAWS)]
    allowed = math.floor(draws * (1.0 - YIELD_GOAL) + 1e-9)
    done: list[DrawOutcome] = []
    bar = tqdm(total=draws, desc=bench.setup.label, disable=not progress, file=sys.stderr)
    with bar:
        for outcomes in parallel_map(_draw_chunk, tasks, jobs, scheduler):
            done += outcomes
            bar.update(len(outcomes))
            failed = sum(1 for o in done if not o.max_error_pct_fs <= goal_pct_fs)
            if stop_early and failed > allowed:
                break
    return MonteCarlo(
        bench.setup.label,
        bench.setup,
        draws,
        np.array([o.max_error_pct_fs for o in done]),
        np.array([o.temperature_c for o in done]),
        goal_pct_fs,
        len(bench.reference_n),
        seed,
    )


def board_errors(
    bench: Bench,
    boards: Sequence[tuple[FloatArray, float]],
    jobs: int = 2,
    scheduler: str | None = None,
) -> list[FloatArray]:
    """The signed error arrays (N, tendons) of explicit boards (values, temperature), in order."""
    size = max(1, -(-len(boards) // (2 * jobs)))
    tasks = [(bench, boards[a : a + size]) for a in range(0, len(boards), size)]
    return [e for chunk in parallel_map(_values_chunk, tasks, jobs, scheduler) for e in chunk]


def drawn_board(result: Build, setup: BoardSetup, seed: int, index: int) -> NetlistBundle:
    """The netlist of Monte Carlo draw ``index`` of root ``seed`` (the board ``monte_carlo``
    validates: per-section offsets and bias currents, resistors at the drawn temperature,
    diode leakage) with its interface, for circuit-in-the-loop runs of a drawn board. The
    interface states each input's ``max_source_ohm``; the caller's testbench adds sources."""
    child = np.random.SeedSequence(seed).spawn(index + 1)[index]
    params = parameters(result.circuit, setup)
    temperature, values = draw_values(params, setup, np.random.default_rng(child))
    board = board_of(result.circuit, params, values, temperature)
    text = write_netlist(result.circuit, drawn=board, model=limit_model(setup.family))
    return NetlistBundle(text, result.circuit.interface)
