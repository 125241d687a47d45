"""Analyses of a subcircuit that honours the netlist contract: DC operating points,
transients and small-signal bandwidth. Pure data in and out (numpy arrays).

DC method (measured in ``benchmarks/bench_spice_dc.py``): the points are put in a
continuation order (by the signs of the inputs, where rectifiers switch, then by value) and
cut into chunks; each chunk is one ``.dc`` sweep of an index source ``idx`` over 0..n-1, with
every input a B-source ``pwl(v(idx), ...)`` table held flat around each integer. Each point
is a converged Newton solution (an exact operating point) that starts from its neighbour's
solution. Chunks run in parallel on the session's workers. A point where the sweep stops is
retried alone with ``op`` (gmin and source stepping); one that still fails is reported.
"""

from __future__ import annotations

import contextlib
import math
import tempfile
from collections.abc import Iterator, Mapping
from pathlib import Path

import numpy as np
import numpy.typing as npt

from resolver_circuits.circuit.interface import Interface
from resolver_circuits.errors import CircuitError, SimulationError
from resolver_circuits.spice.session import PEAK, Job, JobResult, NgspiceSession
from resolver_circuits.spice.testbench import (
    Fixture,
    ac_sources,
    dc_index_sources,
    filesource_lines,
    filesource_text,
    node,
    testbench,
)

__all__ = ["NgspiceSession", "bandwidths", "operating_points", "transient"]

FloatArray = npt.NDArray[np.float64]
_GARBAGE = "no operating point (gmin stepping ended far outside the supply range)"
_OPTIONS = ".options reltol=1e-6 vntol=1e-9 abstol=1e-13"


@contextlib.contextmanager
def _using(
    session: NgspiceSession | None, workers: int, timeout_s: float
) -> Iterator[NgspiceSession]:
    if session is not None:
        yield session
        return
    with NgspiceSession(workers=workers, timeout_s=timeout_s) as own:
        yield own


def _input_matrix(iface: Interface, inputs_v: Mapping[str, npt.ArrayLike]) -> FloatArray:
    """Stack the inputs into shape (N, len(iface.input_names)), checking names, shapes, values."""
    if sorted(inputs_v) != sorted(iface.input_names):
        raise CircuitError(
            f"inputs given for {sorted(inputs_v)}, expected exactly {sorted(iface.input_names)}"
        )
    columns = [np.asarray(inputs_v[pin], dtype=np.float64).reshape(-1) for pin in iface.input_names]
    if len({c.shape for c in columns}) > 1 or not all(np.isfinite(c).all() for c in columns):
        raise CircuitError("input arrays must be finite and share one shape (N,)")
    return np.column_stack(columns) if columns else np.zeros((0, 0))


def _continuation_order(values: FloatArray) -> npt.NDArray[np.intp]:
    """Order points so that neighbours share input signs and are close in value."""
    columns = range(values.shape[1])
    keys = [values[:, j] for j in reversed(columns)] + [values[:, j] > 0 for j in reversed(columns)]
    return np.lexsort(keys) if keys else np.arange(values.shape[0])


def _dc_job(netlist: str, iface: Interface, values: FloatArray, fixture: Fixture) -> Job:
    inputs = {pin: values[:, j] for j, pin in enumerate(iface.input_names)}
    if len(values) == 1:  # a single point: a full .op, with gmin and source stepping
        sources = [
            f"v_in_{p.lower()} {fixture.driven(p)} 0 dc {float(v[0])!r}" for p, v in inputs.items()
        ] + fixture.lines()
        command = "op"
    else:
        sources = dc_index_sources(inputs, fixture)
        command = f"dc v_idx 0 {len(values) - 1} 1"
    nets = (*(node(p) for p in iface.output_names), *(fixture.driven(p) for p in iface.input_names))
    text = testbench(netlist, iface, sources, _OPTIONS)
    return Job(text, (command,), nets, peak=True)


def _rows(result: JobResult, iface: Interface, values: FloatArray, fixture: Fixture) -> FloatArray:
    """The rows a DC job solved, shape (L, outputs) with L <= len(values).

    A row is NaN where some net lies far outside every source's voltage: ngspice's gmin
    stepping can "converge" to such a non-solution (e.g. 1 A into a 1e-12 S gmin gives 1e12 V)
    where no operating point exists. A resistive circuit with diodes and rail-clamped op-amps
    keeps every net within its sources' range, so the bound loses no real solution.
    """
    if not result.loaded:
        raise SimulationError(f"ngspice rejected the netlist: {result.failure}")
    names = [
        *(node(p) for p in iface.output_names),
        *(fixture.driven(p) for p in iface.input_names),
    ]
    if not all(name in result.vectors for name in (*names, PEAK)):
        return np.zeros((0, len(iface.output_names)))
    data = np.column_stack([np.real(result.vectors[name]) for name in names])[: len(values)]
    applied = data[:, len(iface.output_names) :]
    if not np.allclose(applied, values[: len(data)], rtol=1e-12, atol=1e-12):
        raise SimulationError("ngspice applied other input values than asked (internal error)")
    supplies = max([abs(v) for _, v in iface.supplies], default=0.0)
    bound = 1.0 + 1.1 * np.maximum(supplies, np.abs(applied).max(axis=1, initial=0.0))
    rows = data[:, : len(iface.output_names)]
    rows[result.vectors[PEAK][: len(data)] > bound] = np.nan
    return rows


def _solve_dc(
    session: NgspiceSession,
    netlist: str,
    iface: Interface,
    values: FloatArray,
    chunk: int,
    fixture: Fixture,
) -> tuple[FloatArray, list[str]]:
    """Rows of output voltages in the order of ``values``; NaN rows did not converge."""
    n = len(values)
    out = np.full((n, len(iface.output_names)), np.nan)
    segments = [(a, min(a + chunk, n)) for a in range(0, n, chunk)]
    failures: list[str] = []
    limit, stops = max(10, n // 100), 0
    while segments:
        results = session.run([_dc_job(netlist, iface, values[a:b], fixture) for a, b in segments])
        retry: list[tuple[int, int]] = []
        for (a, b), result in zip(segments, results, strict=True):
            rows = _rows(result, iface, values[a:b], fixture)
            stop = a + len(rows)
            out[a:stop] = rows
            failures += [_GARBAGE] * int(np.isnan(rows).any(axis=1).sum())
            if stop < b and b - a > 1:  # the sweep stopped early: that point alone, then the rest
                retry += [(stop, stop + 1), (stop + 1, b)] if stop + 1 < b else [(stop, b)]
                stops += 1
            elif stop < b:
                failures.append(result.failure or "ngspice returned no solution")
        if len(failures) > limit or stops > limit:
            raise SimulationError(
                f"ngspice did not converge at more than {limit} of {n} operating points "
                f"(first failure: {failures[0] if failures else 'a .dc sweep stopped'})"
            )
        segments = retry
    return out, failures


def operating_points(
    netlist: str,
    interface: Interface,
    inputs_v: Mapping[str, npt.ArrayLike],
    *,
    session: NgspiceSession | None = None,
    workers: int = 2,
    chunk_size: int = 500,
    allow_nonconvergence: bool = False,
    timeout_s: float = 300.0,
    fixture: Fixture | None = None,
) -> dict[str, FloatArray]:
    """DC operating points of the subcircuit for N input vectors.

    Args:
        netlist: text defining ``.subckt`` as named in ``interface`` (models included).
        interface: the subcircuit's pin contract.
        inputs_v: input pin -> voltages, shape (N,), one entry per input pin.
        session: an open ``NgspiceSession`` to reuse; by default a temporary one is started.
        workers: worker processes of the temporary session.
        chunk_size: points per ``.dc`` sweep.
        allow_nonconvergence: return NaN at points that did not converge instead of raising.
        timeout_s: longest time one chunk may take.
        fixture: source resistances in series with the inputs and loads on outputs (the
            input values are the sources' open-circuit voltages).

    Returns:
        Output pin -> voltages, shape (N,).

    Raises:
        CircuitError: the interface or inputs do not fit the contract.
        NgspiceMissingError: ngspice cannot be loaded.
        SimulationError: the netlist was rejected, ngspice crashed or timed out, or some point
            did not converge (unless ``allow_nonconvergence``).
    """
    values = _input_matrix(interface, inputs_v)
    order = _continuation_order(values)
    with _using(session, workers, timeout_s) as active:
        solved, failures = _solve_dc(
            active, netlist, interface, values[order], max(2, chunk_size), fixture or Fixture()
        )
    out = np.empty_like(solved)
    out[order] = solved
    failed = np.flatnonzero(np.isnan(out).any(axis=1))
    if len(failed) and not allow_nonconvergence:
        first = {p: float(values[failed[0], j]) for j, p in enumerate(interface.input_names)}
        raise SimulationError(
            f"ngspice did not converge at {len(failed)} of {len(out)} operating points "
            f"(first: index {failed[0]}, inputs {first}: {failures[0] if failures else '?'})"
        )
    return {pin: out[:, j].copy() for j, pin in enumerate(interface.output_names)}


def _check_times(time_s: FloatArray, t_stop_s: float, max_step_s: float) -> None:
    if time_s.ndim != 1 or len(time_s) < 2 or not np.all(np.diff(time_s) > 0):
        raise CircuitError("time_s must be a strictly increasing 1-D array of >= 2 times")
    if not (time_s[0] <= 0.0 < t_stop_s <= time_s[-1]) or not 0 < max_step_s <= t_stop_s:
        raise CircuitError(
            f"need time_s[0] <= 0 < t_stop_s <= time_s[-1] and 0 < max_step_s <= t_stop_s; "
            f"got time_s from {time_s[0]} to {time_s[-1]}, t_stop_s={t_stop_s}, "
            f"max_step_s={max_step_s}"
        )


def transient(
    netlist: str,
    interface: Interface,
    time_s: npt.ArrayLike,
    inputs_v: Mapping[str, npt.ArrayLike],
    t_stop_s: float,
    max_step_s: float,
    *,
    session: NgspiceSession | None = None,
    timeout_s: float = 600.0,
    fixture: Fixture | None = None,
) -> tuple[FloatArray, dict[str, FloatArray]]:
    """Transient response; the inputs are sampled waveforms fed by an XSPICE ``filesource``.

    Args:
        netlist: text defining the subcircuit named in ``interface``.
        interface: the subcircuit's pin contract.
        time_s: sample times of the inputs, strictly increasing, shape (M,).
        inputs_v: input pin -> voltages at ``time_s`` (linearly interpolated), shape (M,).
        t_stop_s: end of the simulation.
        max_step_s: largest time step ngspice may take.
        session: an open ``NgspiceSession`` to reuse; by default a temporary one.
        timeout_s: longest time the run may take.
        fixture: source resistances in series with the inputs and loads on outputs.

    Returns:
        (time points chosen by ngspice, output pin -> voltages at those times).

    Raises:
        CircuitError: bad interface, inputs or times.
        NgspiceMissingError: ngspice cannot be loaded.
        SimulationError: the netlist was rejected, the run failed (e.g. "timestep too small")
            or stopped before ``t_stop_s``, or ngspice crashed or timed out.
    """
    times = np.asarray(time_s, dtype=np.float64)
    values = _input_matrix(interface, inputs_v)
    _check_times(times, t_stop_s, max_step_s)
    if len(values) != len(times):
        raise CircuitError(f"inputs have {len(values)} samples but time_s has {len(times)}")
    with tempfile.TemporaryDirectory(prefix="rc_spice_") as tmp, _using(session, 1, timeout_s) as s:
        path = str(Path(tmp) / "inputs.txt")
        pins = interface.input_names
        sources = filesource_lines(pins, path, fixture) if pins else []
        text = testbench(netlist, interface, sources, _OPTIONS)
        command = f"tran {max_step_s!r} {t_stop_s!r} 0 {max_step_s!r}"
        names = ("time", *(node(p) for p in interface.output_names))
        data = filesource_text(times, list(values.T))
        (result,) = s.run([Job(text, (command,), names, ((path, data),))])
    if result.failure is not None or not all(name in result.vectors for name in names):
        raise SimulationError(f"ngspice transient failed: {result.failure or 'no data returned'}")
    t = np.real(result.vectors["time"])
    if t[-1] < t_stop_s * (1 - 1e-9):
        raise SimulationError(f"ngspice transient stopped at {t[-1]} s before t_stop_s={t_stop_s}")
    return t, {p: np.real(result.vectors[node(p)]) for p in interface.output_names}


def _corner_hz(freq: FloatArray, gain: FloatArray) -> float:
    """First -3 dB crossing of |gain| below its low-frequency value (log interpolation)."""
    if gain[0] <= 0:
        return math.nan
    below = np.flatnonzero(gain < gain[0] / math.sqrt(2))
    if not len(below):
        return math.inf
    k = int(below[0])
    target = math.log(gain[0] / math.sqrt(2))
    g0, g1 = math.log(gain[k - 1]), math.log(gain[k])
    f0, f1 = math.log(freq[k - 1]), math.log(freq[k])
    return math.exp(f0 + (target - g0) * (f1 - f0) / (g1 - g0))


def bandwidths(
    netlist: str,
    interface: Interface,
    levels_v: Mapping[str, float],
    ac_input: str,
    *,
    f_start_hz: float = 1.0,
    f_stop_hz: float = 1e9,
    session: NgspiceSession | None = None,
    timeout_s: float = 120.0,
) -> dict[str, float]:
    """-3 dB bandwidth of every output for a small signal on ``ac_input`` about a DC point.

    Args:
        netlist: text defining the subcircuit named in ``interface``.
        interface: the subcircuit's pin contract.
        levels_v: input pin -> DC level of the operating point.
        ac_input: the input pin that carries the small signal.
        f_start_hz: first frequency (its gain is the reference).
        f_stop_hz: last frequency; 50 points per decade.
        session: an open ``NgspiceSession`` to reuse; by default a temporary one.
        timeout_s: longest time the run may take.

    Returns:
        Output pin -> -3 dB frequency in Hz (``inf`` if the gain never drops by 3 dB below
        ``f_stop_hz``, ``nan`` if the output does not respond to ``ac_input``).

    Raises:
        CircuitError: bad interface, levels or input name.
        NgspiceMissingError: ngspice cannot be loaded.
        SimulationError: the run failed, or ngspice crashed or timed out.
    """
    levels = _input_matrix(interface, {p: [v] for p, v in levels_v.items()})[0]
    if ac_input not in interface.input_names or not 0 < f_start_hz < f_stop_hz:
        raise CircuitError(
            f"ac_input must be one of {list(interface.input_names)} and 0 < f_start < f_stop"
        )
    sources = ac_sources(dict(zip(interface.input_names, levels.tolist(), strict=True)), ac_input)
    text = testbench(netlist, interface, sources, _OPTIONS)
    names = ("frequency", *(node(p) for p in interface.output_names))
    with _using(session, 1, timeout_s) as s:
        (result,) = s.run([Job(text, (f"ac dec 50 {f_start_hz!r} {f_stop_hz!r}",), names)])
    if result.failure is not None or not all(name in result.vectors for name in names):
        raise SimulationError(f"ngspice ac analysis failed: {result.failure or 'no data'}")
    freq = np.real(result.vectors["frequency"])
    return {p: _corner_hz(freq, np.abs(result.vectors[node(p)])) for p in interface.output_names}
