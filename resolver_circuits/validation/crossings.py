"""Dynamics through zero crossings: sines and ramps on each torque input, in ngspice.

At every zero crossing of a node argument a precision rectifier's op-amp output slews across
two diode drops while neither diode conducts, and the error grows with the input's rate of
change. For each torque input in turn, a sine and a triangle ramp of 95% of full scale (the
other torques held at 30% of theirs, the bias at 20% of its range) run for two periods at each
frequency of ``FREQUENCY_FRACTIONS`` x ``--bandwidth-hz`` through the chosen board's typical
model, with each input's ``max_source_ohm`` and the external load on every tendon output. The
circuit is compared with the digital resolver at every sample (``check_transient``): the raw
peak error and time above the goal, and, as a motor driver sees the outputs
(``validation.driver_view``: its first-order bandwidth ``--driver-bandwidth-hz``, the pure delay
taken out), the peak error and the largest glitch's area in uV s. The goal is judged on the
driver's view: the lowest frequency at which it is missed. The runs share the session's
workers, one thread per worker (``NgspiceSession.lanes``); each run is a fresh ngspice job, so
the results do not depend on how many workers there are.
"""

from __future__ import annotations

import math
import queue
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import TypeVar

import numpy as np

from resolver_circuits.circuit.compile import Build
from resolver_circuits.spice.netlist import build_netlist
from resolver_circuits.spice.runner import NgspiceSession
from resolver_circuits.spice.testbench import Fixture
from resolver_circuits.validation.driver_view import DRIVER_BANDWIDTH_HZ, DriverView, driver_view
from resolver_circuits.validation.transient import TransientCheck, check_transient

T = TypeVar("T")
R = TypeVar("R")
FREQUENCY_FRACTIONS = (0.1, 0.3, 1.0, 3.0)
SAMPLES_PER_PERIOD = 400
PERIODS = 2
SHAPES = ("sine", "ramp")


@dataclass(frozen=True, slots=True)
class CrossingRun:
    """One waveform on one input: its peak error and time above the goal."""

    pin: str
    shape: str
    frequency_hz: float
    peak_error_pct_fs: float
    time_above_goal_s: float
    duration_s: float
    driver_peak_pct_fs: float = math.nan
    """The peak error as the motor driver sees it (``validation.driver_view``): after its
    first-order bandwidth, with the pure delay taken out; the run's worst output."""
    glitch_area_uv_s: float = math.nan
    delay_s: float = math.nan


@dataclass(frozen=True)
class ZeroCrossings:
    """Every run, the goal and the frequency range checked."""

    runs: tuple[CrossingRun, ...]
    goal_pct_fs: float
    bandwidth_hz: float
    driver_bandwidth_hz: float = DRIVER_BANDWIDTH_HZ

    @property
    def peak_error_pct_fs(self) -> float:
        """The worst run's raw peak error up to the bandwidth."""
        within = [r.peak_error_pct_fs for r in self.runs if r.frequency_hz <= self.bandwidth_hz]
        return max(within, default=math.nan)

    @property
    def driver_peak_pct_fs(self) -> float:
        """The worst run's error as the driver sees it, up to the bandwidth."""
        within = [r.driver_peak_pct_fs for r in self.runs if r.frequency_hz <= self.bandwidth_hz]
        return max(within, default=math.nan)

    @property
    def first_missed_hz(self) -> float:
        """The lowest frequency at which some run misses the goal as the driver sees it
        (``inf``: none checked)."""
        missed = [r.frequency_hz for r in self.runs if r.driver_peak_pct_fs > self.goal_pct_fs]
        return min(missed, default=math.inf)

    @property
    def passed(self) -> bool:
        """The goal is met at every frequency up to the bandwidth."""
        return self.first_missed_hz > self.bandwidth_hz


def _waveform(shape: str, frequency_hz: float) -> tuple[np.ndarray, np.ndarray]:
    t = np.linspace(0.0, PERIODS / frequency_hz, PERIODS * SAMPLES_PER_PERIOD + 1)
    phase = frequency_hz * t
    if shape == "sine":
        return t, np.sin(2.0 * np.pi * phase)
    return t, 4.0 * np.abs(phase - np.floor(phase + 0.75) + 0.25) - 1.0  # triangle, 0 at t=0


def zero_crossings(
    result: Build,
    bandwidth_hz: float,
    goal_pct_fs: float,
    session: NgspiceSession,
    driver_bandwidth_hz: float = DRIVER_BANDWIDTH_HZ,
) -> ZeroCrossings:
    """Sines and ramps on every torque input up to (and beyond) ``bandwidth_hz``, judged as a
    driver of ``driver_bandwidth_hz`` sees them."""
    c, spec = result.circuit, result.request
    box = np.array(spec.max_torque_nm)
    fixture = Fixture(
        c.interface.source_ohm,
        c.options.load_ohm,
        c.options.load_f,
        tuple(p.name for p in c.interface.force_pins),
    )
    netlist = build_netlist(result)
    waves = [
        (j, pin.name, shape, fraction * bandwidth_hz)
        for j, pin in enumerate(c.interface.torque_pins)
        for fraction in FREQUENCY_FRACTIONS
        for shape in SHAPES
    ]

    def run(wave: tuple[int, str, str, float], lane: NgspiceSession) -> CrossingRun:
        j, pin, shape, frequency = wave
        t, unit = _waveform(shape, frequency)
        tau = np.tile(0.3 * box * np.where(np.arange(box.size) % 2, -1.0, 1.0), (len(t), 1))
        tau[:, j] = 0.95 * box[j] * unit
        check = check_transient(
            netlist,
            c.interface,
            spec,
            t,
            tau,
            0.2 * c.max_bias_n,
            resolver=result.resolver,
            max_step_s=float(t[1] - t[0]),
            session=lane,
            fixture=fixture,
        )
        wave_of = (pin, shape, frequency, float(t[-1]))
        return _crossing_run(result, check, goal_pct_fs, driver_bandwidth_hz, wave_of)

    runs = _on_lanes(session, run, waves)
    return ZeroCrossings(tuple(runs), goal_pct_fs, bandwidth_hz, driver_bandwidth_hz)


def _crossing_run(
    result: Build,
    check: TransientCheck,
    goal_pct_fs: float,
    driver_bandwidth_hz: float,
    wave: tuple[str, str, float, float],
) -> CrossingRun:
    """What one waveform's transient shows (its pin, shape, frequency and duration): raw
    peak, time above the goal, the driver's view."""
    pin, shape, frequency, duration_s = wave
    error = np.max(np.abs(np.column_stack(list(check.error_pct.values()))), axis=1)
    dt = np.gradient(check.t_s)
    above = float(np.sum(dt[error > goal_pct_fs]))
    seen = _driver_views(result, check, goal_pct_fs, driver_bandwidth_hz)
    worst = max(seen, key=lambda v: v.filtered_peak_pct_fs)
    return CrossingRun(
        pin,
        shape,
        frequency,
        float(error.max()),
        above,
        duration_s,
        worst.filtered_peak_pct_fs,
        max(v.glitch_area_uv_s for v in seen),
        worst.delay_s,
    )


def _on_lanes(
    session: NgspiceSession,
    run: Callable[[T, NgspiceSession], R],
    items: Sequence[T],
) -> list[R]:
    """``run(item, lane)`` for every item, in order, on as many threads as the session has
    workers, each thread with its own worker (``NgspiceSession.lanes``); the threads only
    wait on ngspice (each transient a process of its own) and do the little numpy between."""
    with session.lanes() as lanes:
        free: queue.SimpleQueue[NgspiceSession] = queue.SimpleQueue()
        for lane in lanes:
            free.put(lane)

        def one(item: T) -> R:
            lane = free.get()
            try:
                return run(item, lane)
            finally:
                free.put(lane)

        with ThreadPoolExecutor(max_workers=len(lanes)) as pool:
            return list(pool.map(one, items))


def _driver_views(
    result: Build, check: TransientCheck, goal_pct_fs: float, driver_bandwidth_hz: float
) -> list[DriverView]:
    """Every tendon output of one run as the driver sees it."""
    pins = result.circuit.interface.force_pins
    return [
        driver_view(
            check.t_s,
            np.asarray(check.circuit_v[p.name]),
            np.asarray(check.expected_v[p.name]),
            p.full_scale_v,
            goal_pct_fs,
            driver_bandwidth_hz,
        )
        for p in pins
        if p.name in check.expected_v
    ]
