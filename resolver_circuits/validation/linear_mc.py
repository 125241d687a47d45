"""A linearised Monte Carlo in numpy: sensitivities per conduction state, many boards, chunked.

To first order every output's error at every point is linear in a board's parameter values
(``validation.draws``): ``e(v) = e0 + S v``, with ``e0`` the nominal board's error and ``S`` the
slopes ``validation.conduction`` finds in numpy (``bench_model``; for a netlist outside its DC
subset, ``validation.sensitivity.measured_sensitivities`` measures them in ngspice, ``P + 1``
boards). At the points near a crossing each board takes the errors of the conduction pattern
its values make consistent (``validation.crossing_table``). A board's score is its max ``|e|``
over the points and outputs, as in ngspice.

Draws are today's draws: board ``k`` of root ``seed`` is seeded by the ``k``-th child of
``numpy.random.SeedSequence(seed)`` (``board_seed``) and drawn by ``validation.draws`` (its
temperature, then two unit deviates per parameter), so board ``k`` here is draw ``k`` of
``validation.montecarlo.monte_carlo`` and ``drawn_board(..., seed, k)``. Boards are scored in
chunks of ``CHUNK_BOARDS`` (fewer for a large circuit, ``chunk_boards``): memory is one chunk's
(boards x points x outputs) errors, at most ``CHUNK_ERRORS`` values, whatever the count.
With a Dask ``scheduler`` each chunk is one task (``validation.parallel.parallel_map``).

Sensitivities depend only on the circuit's values, the op-amp model and the bench (points,
fixture), not on the tolerances a candidate's parts draw from: ``SharedWork`` keys them
by the nominal board's netlist and the bench, so candidates with identical values share one
model (a grade or resistor family only rescales the ranges the values are drawn from).
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from resolver_circuits.spice.flat import UnsupportedNetlist
from resolver_circuits.spice.session import NgspiceSession
from resolver_circuits.validation.board_streams import uniform_doubles
from resolver_circuits.validation.conduction import (
    ConductionModel,
    CriticalPoint,
    conduction_model,
)
from resolver_circuits.validation.crossing_table import CrossingTable
from resolver_circuits.validation.draws import (
    ROOM_C,
    BoardSetup,
    Distribution,
    Parameter,
    values_of,
)
from resolver_circuits.validation.montecarlo import Bench, FloatArray, MonteCarlo
from resolver_circuits.validation.parallel import parallel_map
from resolver_circuits.validation.sensitivity import Sensitivities, measured_sensitivities
from resolver_circuits.validation.yield_bound import FUTILITY, allowed_failures, pass_chance

LINEAR_BOARDS = 100_000
CHUNK_BOARDS = 2_000
FIRST_CHUNK_BOARDS = 250
CHUNK_ERRORS = 4_000_000
DRAW_CACHE_BYTES = 256 * 2**20


def board_seed(seed: int, index: int) -> np.random.SeedSequence:
    """The seed of board ``index`` of root ``seed``: ``SeedSequence(seed).spawn(n)[index]``."""
    return np.random.SeedSequence(seed, spawn_key=(index,))


@dataclass(frozen=True)
class LinearModel:
    """The linear error model of one bench: nominal errors (N x tendons, flattened) and slopes
    (P, N x tendons), % FS per unit of each parameter; at the critical points near a crossing,
    the errors of the conduction pattern each board takes (``validation.conduction``).
    Slopes are float32 for the matrix products (a slope's 7 digits lie far below the 0.02% FS
    the ngspice confirmation resolves); errors are summed in float32 too (1e-8% FS)."""

    nominal_pct_fs: FloatArray
    slopes: npt.NDArray[np.float32]
    shape: tuple[int, int]
    crossings: CrossingTable | None = None

    @classmethod
    def of(
        cls, sensitivities: Sensitivities, critical: tuple[CriticalPoint, ...] = ()
    ) -> LinearModel:
        e0 = np.nan_to_num(sensitivities.nominal_pct_fs, nan=np.inf)
        slopes = sensitivities.slopes
        table = CrossingTable.of(critical, e0.shape[1]) if critical else None
        flat = slopes.reshape(len(slopes), -1).astype(np.float32)
        return cls(e0.ravel(), flat, (e0.shape[0], e0.shape[1]), table)

    def _flat(self, values: FloatArray) -> npt.NDArray[np.float32]:
        flat: npt.NDArray[np.float32] = values.astype(np.float32) @ self.slopes
        flat += self.nominal_pct_fs.astype(np.float32)
        if self.crossings is not None:
            self.crossings.apply(values, flat)
        return flat

    def errors(self, values: FloatArray) -> FloatArray:
        """Signed errors (B, N, tendons) of boards with values (B, P), % FS."""
        return self._flat(values).astype(np.float64).reshape(len(values), *self.shape)

    def scores(self, values: FloatArray) -> FloatArray:
        """Each board's max |error| over points and outputs, % FS (B,)."""
        flat = self._flat(values)
        np.abs(flat, out=flat)
        return flat.max(axis=1).astype(np.float64) if flat.shape[1] else np.zeros(len(values))


Units = tuple[FloatArray, FloatArray, FloatArray]


def unit_draws(size: int, setup: BoardSetup, seed: int, indices: Sequence[int]) -> Units:
    """Boards ``indices``' temperatures (B,) and unit deviates u1, u2 (B, size): the numbers
    ``validation.draws.draw_values`` draws from each board's own seed. A uniform board's
    draws are its first ``1 + 2 size`` doubles (``Generator.uniform`` is
    ``low + (high - low) * random()``), computed for all boards at once
    (``validation.board_streams``); a normal board is drawn by its own generator."""
    count = len(indices)
    low, high = setup.temperature_c
    if setup.distribution is Distribution.UNIFORM:
        doubles = uniform_doubles(seed, np.asarray(indices), 1 + 2 * size)
        u1 = -1.0 + 2.0 * doubles[:, 1 : size + 1]
        u2 = -1.0 + 2.0 * doubles[:, size + 1 :]
        return low + (high - low) * doubles[:, 0], u1, u2
    temperature_c, u1, u2 = np.empty(count), np.empty((count, size)), np.empty((count, size))
    for row, index in enumerate(indices):
        rng = np.random.default_rng(board_seed(seed, index))
        temperature_c[row] = rng.uniform(low, high)
        u1[row] = setup.distribution.deviates(rng, size)
        u2[row] = setup.distribution.deviates(rng, size)
    return temperature_c, u1, u2


@dataclass
class DrawCache:
    """Unit draws of board chunks, kept for the next candidate with as many parameters (its
    boards are the same draws, rescaled by its own ranges), up to ``limit_bytes``."""

    limit_bytes: int = DRAW_CACHE_BYTES
    chunks: dict[tuple[object, ...], Units] = field(default_factory=dict)

    def units(self, size: int, setup: BoardSetup, seed: int, start: int, count: int) -> Units:
        key = (size, setup.distribution, setup.temperature_c, seed, start, count)
        found = self.chunks.get(key)
        if found is None:
            found = unit_draws(size, setup, seed, range(start, start + count))
            held = sum(a.nbytes for units in self.chunks.values() for a in units)
            if held + sum(a.nbytes for a in found) <= self.limit_bytes:
                self.chunks[key] = found
        return found


def board_draws(
    params: tuple[Parameter, ...], setup: BoardSetup, seed: int, indices: Sequence[int]
) -> tuple[FloatArray, FloatArray]:
    """The temperatures (B,) and values (B, P) of boards ``indices`` of root ``seed``."""
    temperature_c, u1, u2 = unit_draws(len(params), setup, seed, indices)
    return temperature_c, values_of(params, setup, temperature_c, u1, u2)


def score_chunk(
    model: LinearModel,
    params: tuple[Parameter, ...],
    setup: BoardSetup,
    seed: int,
    start: int,
    count: int,
    cache: DrawCache | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Scores and temperatures of boards ``start .. start + count - 1`` (one chunk)."""
    units = (cache or DrawCache(0)).units(len(params), setup, seed, start, count)
    return model.scores(values_of(params, setup, *units)), units[0]


def chunk_boards(model: LinearModel) -> int:
    """Boards per chunk: ``CHUNK_BOARDS``, fewer when one chunk's errors would exceed
    ``CHUNK_ERRORS`` values (32 MB) for a large circuit."""
    columns = max(len(model.nominal_pct_fs), 1)
    return max(1, min(CHUNK_BOARDS, CHUNK_ERRORS // columns))


def chunk_plan(boards: int, size: int) -> list[tuple[int, int]]:
    """The chunks (first board, count): ``FIRST_CHUNK_BOARDS`` (at most ``size``), doubling up
    to ``size``; a candidate far from the goal is decided by its first few hundred boards."""
    plan, start, count = [], 0, max(1, min(FIRST_CHUNK_BOARDS, size))
    while start < boards:
        plan.append((start, min(count, boards - start)))
        start += count
        count = min(2 * count, size)
    return plan


def _chunks(
    model: LinearModel,
    bench: Bench,
    boards: int,
    seed: int,
    scheduler: str | None,
    cache: DrawCache | None,
) -> Iterator[tuple[FloatArray, FloatArray]]:
    tasks = [
        (model, bench.params, bench.setup, seed, a, count)
        for a, count in chunk_plan(boards, chunk_boards(model))
    ]
    if scheduler is None:
        return (score_chunk(*task, cache=cache) for task in tasks)
    return parallel_map(score_chunk, tasks, 1, scheduler)


def linear_monte_carlo(
    model: LinearModel,
    bench: Bench,
    boards: int,
    seed: int,
    *,
    goal_pct_fs: float,
    stop_early: bool = False,
    scheduler: str | None = None,
    cache: DrawCache | None = None,
) -> MonteCarlo:
    """Score ``boards`` boards of the bench with the linear model (in draw order).

    Args:
        model: the bench's linear model (``LinearModel.of``).
        bench: the parameters and setup the boards are drawn from.
        boards: number of boards (>= 1); seed: root of the per-board seeds.
        goal_pct_fs: the error goal a board must meet.
        stop_early: stop once a full run would fail: more boards failed than the yield bound
            allows over ``boards``, or a full run would keep within that with a chance below
            ``FUTILITY`` even at the 95% upper bound of the yield so far
            (``yield_bound.pass_chance``).
        scheduler: a Dask scheduler address (one task per chunk); None runs here.
        cache: unit draws shared with other candidates (local runs only).
    """
    allowed = allowed_failures(boards)
    scores: list[FloatArray] = []
    temperatures: list[FloatArray] = []
    failed = drawn = 0
    for chunk_scores, chunk_temperatures in _chunks(model, bench, boards, seed, scheduler, cache):
        scores.append(chunk_scores)
        temperatures.append(chunk_temperatures)
        failed += int(np.sum(~(chunk_scores <= goal_pct_fs)))
        drawn += len(chunk_scores)
        if stop_early and pass_chance(failed, drawn, boards, allowed) < FUTILITY:
            break
    return MonteCarlo(
        bench.setup.label,
        bench.setup,
        boards,
        np.concatenate(scores),
        np.concatenate(temperatures),
        goal_pct_fs,
        len(bench.reference_n),
        seed,
    )


def values_key(bench: Bench) -> str:
    """What the sensitivities depend on: the nominal board's netlist (values and op-amp
    model), the fixture, the inputs and the reference (a SHA-256)."""
    digest = hashlib.sha256(bench.netlist(np.zeros(len(bench.params)), ROOM_C).encode())
    digest.update(repr(bench.fixture).encode())
    for name in sorted(bench.inputs_v):
        digest.update(name.encode() + np.ascontiguousarray(bench.inputs_v[name]).tobytes())
    digest.update(np.ascontiguousarray(bench.reference_n).tobytes())
    return digest.hexdigest()


@dataclass(frozen=True)
class BenchModel:
    """A bench's linear model and the sensitivities it came from.

    Attributes:
        model: the linear model; sensitivities: every point in its nominal pattern.
        method: ``numpy`` (``validation.conduction``, per conduction state) or ``ngspice``
            (finite differences, ``validation.sensitivity``: a netlist outside the DC subset).
        critical_points: points near a crossing modelled per conduction pattern.
    """

    model: LinearModel
    sensitivities: Sensitivities
    method: str
    critical_points: int


def bench_model(bench: Bench, jobs: int = 2, scheduler: str | None = None) -> BenchModel:
    """The bench's model: per conduction state in numpy, or in ngspice when the netlist is
    outside the DC subset."""
    try:
        found: ConductionModel = conduction_model(bench)
    except (UnsupportedNetlist, np.linalg.LinAlgError):  # outside the subset, or singular
        measured = measured_sensitivities(bench, jobs, scheduler)
        return BenchModel(LinearModel.of(measured), measured, "ngspice", 0)
    sensitivities = Sensitivities(found.nominal_pct_fs, found.slopes, 0)
    model = LinearModel.of(sensitivities, found.critical)
    return BenchModel(model, sensitivities, "numpy", len(found.critical))


@dataclass
class SharedWork:
    """What the candidates of one part choice share: models by the circuit's values
    (``values_key``), found once each, and the boards' unit draws.

    Attributes:
        jobs, scheduler: how the ngspice boards run (``montecarlo.board_errors``).
        found: key -> the bench models found so far; ngspice_boards: boards run for them.
        draws: the unit draws of the boards scored so far.
        session: an open ngspice session the confirmations run in (None: their own).
    """

    jobs: int = 2
    scheduler: str | None = None
    found: dict[str, BenchModel] = field(default_factory=dict)
    ngspice_boards: int = 0
    draws: DrawCache = field(default_factory=DrawCache)
    session: NgspiceSession | None = None

    def of(self, bench: Bench) -> BenchModel:
        """The bench's model: cached, or found now."""
        key = values_key(bench)
        if key not in self.found:
            self.found[key] = bench_model(bench, self.jobs, self.scheduler)
            self.ngspice_boards += self.found[key].sensitivities.boards
        return self.found[key]
