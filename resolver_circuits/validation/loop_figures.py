"""Figures of the circuit-in-the-loop comparison and of a replayed log (data in, ``Figure``
out; no pyplot)."""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from resolver_circuits.dynamics.closed_loop import Trajectory
from resolver_circuits.validation.circuit_loop import CircuitLoop
from resolver_circuits.validation.replay import Replay
from resolver_circuits.validation.transient import TransientCheck

ENVELOPE_BINS = 1500

FIGSIZE_IN = (8.0, 9.0)


def _overlay(ax: Axes, digital: Trajectory, circuit: Trajectory, tendons: tuple[str, ...]) -> None:
    for i, name in enumerate(tendons):
        (line,) = ax.plot(digital.t_s, digital.tension_actual_n[:, i], linewidth=1.0, label=name)
        ax.plot(circuit.t_s, circuit.tension_actual_n[:, i], "--", color=line.get_color())
    ax.axhline(0.0, color="black", linewidth=0.6)
    ax.set_ylabel("actual tension (N)")


def plot_circuit_loop(loop: CircuitLoop, tendons: tuple[str, ...], title: str) -> Figure:
    """Digital loop (solid) against circuit in the loop (dashed): tracking error, actual
    tensions (eq. 4) with and without pretension, and the force difference in % FS."""
    fig = Figure(figsize=FIGSIZE_IN)
    error_ax, with_ax, without_ax, diff_ax = fig.subplots(4, 1, sharex=True)
    fig.suptitle(f"{title}: digital resolver (solid) vs {loop.label} circuit in the loop (dashed)")
    digital, circuit = loop.with_bias.digital, loop.with_bias.circuit
    for j, joint in enumerate(digital.joints):
        (line,) = error_ax.plot(digital.t_s, digital.error_rad[:, j], linewidth=1.0, label=joint)
        error_ax.plot(circuit.t_s, circuit.error_rad[:, j], "--", color=line.get_color())
    error_ax.set_ylabel("e = theta_d - theta (rad)")
    error_ax.set_title("tracking error (with pretension)", fontsize=9)
    _overlay(with_ax, digital, circuit, tendons)
    low = circuit.metrics().min_tension_actual_n
    with_ax.set_title(
        f"with pretension {digital.bias_n:.3g} N; circuit loop min {low:.3g} N", fontsize=9
    )
    _overlay(without_ax, loop.without_bias.digital, loop.without_bias.circuit, tendons)
    low = loop.without_bias.circuit.metrics().min_tension_actual_n
    without_ax.set_title(f"no pretension; circuit loop min {low:.3g} N", fontsize=9)
    for i, name in enumerate(tendons):
        diff_ax.plot(
            circuit.t_s, loop.with_bias.force_difference_pct[:, i], linewidth=0.8, label=name
        )
    diff_ax.set_ylabel("circuit - digital (% FS)")
    diff_ax.set_title(
        f"commanded force difference (with pretension); worst of both runs "
        f"{loop.max_force_difference_pct_fs:.3g} % FS",
        fontsize=9,
    )
    diff_ax.set_xlabel("time (s)")
    for ax in (error_ax, with_ax, without_ax, diff_ax):
        ax.grid(True, linewidth=0.3)
        ax.legend(fontsize=7, loc="upper right", ncol=3)
    return fig


def _envelope(t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-bin min and max of a long series (so an SVG of 10^5 samples keeps its peaks)."""
    if len(t) <= 2 * ENVELOPE_BINS:
        return t, y, y
    edges = np.linspace(0, len(t), ENVELOPE_BINS + 1).astype(int)
    starts = edges[:-1]
    return t[starts], np.minimum.reduceat(y, starts), np.maximum.reduceat(y, starts)


def plot_replay(result: Replay) -> Figure:
    """The circuit's forces over the log (digital dashed) and the error in % FS (envelopes)."""
    fig = Figure(figsize=(8.0, 6.0))
    top, bottom = fig.subplots(2, 1, sharex=True)
    fig.suptitle(f"replay of {result.log.source} through {result.label} ({result.spec_name})")
    t = result.log.t_s
    for i, pin in enumerate(result.pins):
        times, low, high = _envelope(t, result.circuit_n[:, i])
        (line,) = top.plot(times, high, linewidth=0.8, label=pin.name)
        if low is not high:
            top.fill_between(times, low, high, color=line.get_color(), alpha=0.3, linewidth=0)
        times, low, high = _envelope(t, result.error_pct[:, i])
        bottom.fill_between(times, low, high, color=line.get_color(), alpha=0.5, linewidth=0.6)
    top.set_ylabel("circuit force (N)")
    bottom.set_ylabel("circuit - digital (% FS)")
    bottom.set_xlabel("time (s)")
    bottom.set_title(
        f"{len(t)} samples: max {result.max_error_pct_fs:.3g} % FS, RMS "
        f"{result.rms_error_pct_fs:.3g} % FS",
        fontsize=9,
    )
    for ax in (top, bottom):
        ax.grid(True, linewidth=0.3)
    top.legend(fontsize=7, loc="upper right", ncol=3)
    return fig


def plot_transient_errors(check: TransientCheck, title: str) -> Figure:
    """Error of every circuit output over time (% FS), against the digital resolver."""
    fig = Figure(figsize=(8.0, 4.5))
    ax = fig.subplots()
    for error in check.errors:
        ax.plot(check.t_s, check.error_pct[error.pin], linewidth=0.8, label=error.pin)
    ax.set_title(f"{title}; worst {check.max_error_pct_fs:.3g} % FS", fontsize=9)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("circuit - digital (% full scale)")
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize=7, loc="upper right", ncol=2)
    return fig
