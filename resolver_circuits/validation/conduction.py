"""A bench's sensitivities without ngspice, per conduction state (``spice.mna``).

The board's netlist (the one ngspice runs, ``Bench.netlist``) is flattened (``spice.flat``) and
solved in numpy in the testbench ngspice sees (supplies, each input through its source
resistance, the loads): at every point the consistent conduction pattern of every diode, the
outputs' errors and their slopes per parameter. Which element values a parameter moves, and
how fast, is read from the netlists of the nominal board and of the board with that parameter
at ``Parameter.high``: the code that writes ngspice's netlists is the only description used.

Zero crossings: where a point sits near a rectifier's crossing, a drawn board's offsets flip
its diodes and one linear model does not hold across. A point is *critical* when some diode's
margin (``spice.mna``) can reach zero within the parameter ranges (a linearised worst case).
At a critical point the conduction patterns boards take are found by Katzenelson's iteration in
the linear domain (flip the diodes whose linear margins are negative, take that pattern's
model, repeat) for ``PROBE_BOARDS`` boards spread over the ranges and the corners that violate
each margin; each pattern found gets its own linear model. A board then takes, at that point,
the pattern whose margins its values leave non-negative (``validation.linear_mc``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from resolver_circuits.spice.flat import Flat, UnsupportedNetlist, flatten
from resolver_circuits.spice.mna import (
    MARGIN_TOL_V,
    SIMULTANEOUS_FLIPS,
    DcSystem,
    Derivative,
    ParameterStamps,
    StateSolution,
)
from resolver_circuits.validation.draws import ROOM_C
from resolver_circuits.validation.montecarlo import Bench, FloatArray

BoolArray = npt.NDArray[np.bool_]
PROBE_BOARDS = 256
MAX_PATTERNS = 16
PATTERN_STEPS = 30


@dataclass(frozen=True)
class PatternModel:
    """The linear model of one conduction pattern at one point: errors (T,) and slopes
    (P, T) in % FS; margins (Dc,) and slopes (P, Dc) of the point's critical diodes, volts."""

    errors_pct_fs: FloatArray
    slopes: FloatArray
    margins_v: FloatArray
    margin_slopes: FloatArray


@dataclass(frozen=True)
class CriticalPoint:
    """A point near a crossing: its index and the patterns boards take there."""

    point: int
    patterns: tuple[PatternModel, ...]


@dataclass(frozen=True)
class ConductionModel:
    """Every point's model in its nominal pattern, and the critical points' other patterns.

    Attributes:
        nominal_pct_fs: errors of the nominal board (N, T); slopes: (P, N, T).
        critical: the points where a board can flip a diode, with their patterns.
    """

    nominal_pct_fs: FloatArray
    slopes: FloatArray
    critical: tuple[CriticalPoint, ...]


@dataclass(frozen=True)
class _Setup:
    system: DcSystem
    stamps: ParameterStamps
    inputs_v: FloatArray
    gain: FloatArray  # % FS per output volt (T,)
    offset: FloatArray  # -% FS of the reference (N, T)
    outputs: tuple[int, ...]


def _system(bench: Bench, flat: Flat) -> DcSystem:
    """A flattened board in the bench's testbench."""
    iface = bench.circuit.interface
    loads = {p.lower(): bench.fixture.load_ohm for p in bench.fixture.loaded}
    return DcSystem(
        flat,
        {p.lower(): v for p, v in iface.supplies},
        [p.lower() for p in iface.input_names],
        {p.lower(): r for p, r in bench.fixture.source_ohm.items()},
        {p: r for p, r in loads.items() if np.isfinite(r)},
    )


def solved_errors(bench: Bench, values: FloatArray, temperature_c: float) -> FloatArray:
    """One board's errors (N, T) solved in numpy in its own consistent patterns, without
    linearising in its values (NaN where no pattern was found): what the linear model
    approximates, for tests and diagnosis."""
    iface = bench.circuit.interface
    system = _system(bench, flatten(bench.netlist(values, temperature_c), iface.subckt))
    inputs = np.column_stack([np.asarray(bench.inputs_v[p]) for p in iface.input_names])
    x, _, done = system.solve(inputs)
    pins = iface.force_pins
    volts = np.stack([x[system.row(p.name)] for p in pins], axis=1)
    errors = np.column_stack(
        [p.error_pct_fs(volts[:, k], bench.reference_n[:, k]) for k, p in enumerate(pins)]
    )
    errors[~done] = np.nan
    return errors


def _setup(bench: Bench) -> _Setup:
    iface = bench.circuit.interface
    zero = np.zeros(len(bench.params))
    nominal = flatten(bench.netlist(zero, ROOM_C), iface.subckt)
    system = _system(bench, nominal)
    derivatives = []
    for k, p in enumerate(bench.params):
        if p.high == 0.0:  # a part that cannot vary (a zero datasheet limit)
            derivatives.append(Derivative(()))
            continue
        values = zero.copy()
        values[k] = p.high
        moved = flatten(bench.netlist(values, ROOM_C), iface.subckt).elements
        if len(moved) != len(nominal.elements):
            raise UnsupportedNetlist("a parameter changed the netlist's elements")
        changes = tuple(
            (j, (e.value - e0.value) / p.high)
            for j, (e, e0) in enumerate(zip(moved, nominal.elements, strict=True))
            if e.value != e0.value
        )
        derivatives.append(Derivative(changes))
    pins = iface.force_pins
    inputs = np.column_stack([np.asarray(bench.inputs_v[p]) for p in iface.input_names])
    gain = np.array([p.error_pct_fs(1.0, 0.0) for p in pins])
    offset = np.column_stack(
        [p.error_pct_fs(0.0, bench.reference_n[:, k]) for k, p in enumerate(pins)]
    )
    outputs = tuple(system.row(p.name) for p in pins)
    return _Setup(system, system.parameter_stamps(derivatives), inputs, gain, offset, outputs)


def conduction_model(bench: Bench) -> ConductionModel:
    """The bench's conduction model (numpy only).

    Raises:
        UnsupportedNetlist: the netlist uses an element outside the DC subset, or some point
            has no consistent conduction pattern (the caller measures in ngspice instead).
    """
    s = _setup(bench)
    _, on, done = s.system.solve(s.inputs_v)
    if not done.all():
        raise UnsupportedNetlist(f"no consistent conduction pattern at {int((~done).sum())} points")
    count, tendons = len(s.inputs_v), len(s.outputs)
    errors = np.empty((count, tendons))
    slopes = np.empty((len(bench.params), count, tendons))
    spans = np.array([max(abs(p.low), abs(p.high)) for p in bench.params])
    critical_points: list[int] = []
    for pattern, cols in _patterns(on):
        sol = s.system.sensitivities(s.inputs_v[cols], pattern, s.stamps, s.outputs)
        errors[cols], slopes[:, cols] = _errors(s, sol, cols)
        reach = np.einsum("p,pdk->dk", spans, np.abs(sol.dmargins_v))
        near = (sol.margins_v - reach < 0).any(axis=0)
        critical_points += [int(c) for c in cols[near]]
    critical = tuple(_critical(s, bench, j, on[:, j]) for j in sorted(critical_points))
    return ConductionModel(errors, slopes, critical)


def _patterns(on: BoolArray) -> list[tuple[BoolArray, npt.NDArray[np.intp]]]:
    """The distinct patterns among the columns of ``on`` (D, K) and the columns of each."""
    return _rows_by_pattern(on.T)


def _rows_by_pattern(rows: BoolArray) -> list[tuple[BoolArray, npt.NDArray[np.intp]]]:
    """The distinct rows of ``rows`` and where each occurs, in the order they first occur
    (grouped by their packed bits, as one ``numpy.unique``)."""
    if not len(rows):
        return []
    packed = np.ascontiguousarray(np.packbits(rows, axis=1))
    keys = packed.view(np.dtype((np.void, packed.shape[1]))).ravel()
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    members = np.argsort(inverse.ravel(), kind="stable")
    bounds = np.cumsum(np.bincount(inverse.ravel(), minlength=len(first)))[:-1]
    groups = np.split(members.astype(np.intp), bounds)
    return [(rows[first[g]], groups[g]) for g in np.argsort(first, kind="stable")]


def _errors(s: _Setup, sol: StateSolution, cols: np.ndarray) -> tuple[FloatArray, FloatArray]:
    errors = sol.outputs_v.T * s.gain + s.offset[cols]
    slopes = sol.doutputs_v.transpose(0, 2, 1) * s.gain
    return errors, slopes


def _probes(bench: Bench, margins: FloatArray, slopes: FloatArray) -> FloatArray:
    """Boards to find patterns with: uniform in the ranges (seeded), and for each diode
    whose margin can reach zero the corner that drives it furthest down."""
    low = np.array([p.low for p in bench.params])
    high = np.array([p.high for p in bench.params])
    rng = np.random.default_rng(len(bench.params))
    boards = [low + (high - low) * rng.random((PROBE_BOARDS, len(low)))]
    for d in np.flatnonzero(margins - np.abs(slopes).T @ np.maximum(-low, high) < 0):
        boards.append(np.where(slopes[:, d] > 0, low, high)[None, :])
    return np.concatenate(boards)


def _critical(s: _Setup, bench: Bench, point: int, nominal: BoolArray) -> CriticalPoint:
    """The patterns boards take at a critical point: each probe board's consistent pattern,
    reached by linear-domain flips from the nominal one (the most frequent ``MAX_PATTERNS``)."""
    inputs = s.inputs_v[point : point + 1]
    models: dict[bytes, StateSolution] = {}

    def model(key: bytes) -> StateSolution:
        if key not in models:
            on = np.frombuffer(key, dtype=bool).copy()
            models[key] = s.system.sensitivities(inputs, on, s.stamps, s.outputs)
        return models[key]

    first = model(nominal.tobytes())
    boards = _probes(bench, first.margins_v[:, 0], first.dmargins_v[:, :, 0])
    state = np.repeat(nominal[None, :], len(boards), axis=0)
    settled: BoolArray = np.zeros(len(boards), dtype=bool)
    for step in range(PATTERN_STEPS):
        margins = np.zeros(state.shape)
        for pattern, rows in _rows_by_pattern(state):
            sol = model(pattern.tobytes())
            margins[rows] = sol.margins_v[:, 0] + boards[rows] @ sol.dmargins_v[:, :, 0]
        bad = margins < -MARGIN_TOL_V
        settled = np.logical_not(bad.any(axis=1))
        if settled.all():
            break
        if step >= SIMULTANEOUS_FLIPS:  # as in ``DcSystem.solve``: end cycles of flips
            bad &= margins == margins.min(axis=1, keepdims=True)
        state ^= bad
    found: dict[bytes, int] = {}
    for row in state[settled]:
        found[row.tobytes()] = found.get(row.tobytes(), 0) + 1
    keys = sorted(found, key=lambda k: -found[k])[:MAX_PATTERNS] or [nominal.tobytes()]
    return CriticalPoint(point, _pattern_models(s, bench, point, [model(k) for k in keys]))


def _pattern_models(
    s: _Setup, bench: Bench, point: int, sols: list[StateSolution]
) -> tuple[PatternModel, ...]:
    """Each pattern's model at the point, with the margins of the diodes any board can flip."""
    reach = np.maximum(-np.array([p.low for p in bench.params]), [p.high for p in bench.params])
    flips = np.zeros(len(sols[0].margins_v), dtype=bool)
    for sol in sols:
        flips |= sol.margins_v[:, 0] - reach @ np.abs(sol.dmargins_v[:, :, 0]) < 0
    if not flips.any():  # no board flips a diode in the patterns kept: select by all margins
        flips[:] = True
    patterns = []
    for sol in sols:
        errors, slopes = _errors(s, sol, np.array([point]))
        patterns.append(
            PatternModel(
                errors[0], slopes[:, 0], sol.margins_v[flips, 0], sol.dmargins_v[:, flips, 0]
            )
        )
    return tuple(patterns)
