"""The assessment's sections of ``report.md``: the candidates' Monte Carlo table, the
worst-case bound with what dominates it, and the zero crossings."""

from __future__ import annotations

import math

import numpy as np

from resolver_circuits.validation.assessment import Assessment
from resolver_circuits.validation.assessment_figures import HISTOGRAM
from resolver_circuits.validation.choose import Choice, Trial
from resolver_circuits.validation.crossings import ZeroCrossings
from resolver_circuits.validation.linear_report import method_lines
from resolver_circuits.validation.sensitivity import WorstCase


def assessment_markdown(a: Assessment) -> list[str]:
    """The report's sections."""
    lines: list[str] = []
    if a.choice is not None:
        lines += _choice_lines(a.choice, a.verdict)
    if a.worst is not None:
        lines += _worst_lines(a.worst, a.trial)
    if a.crossings is not None:
        lines += _crossing_lines(a.crossings)
    return lines


def _choice_lines(choice: Choice, verdict: str) -> list[str]:
    mc = choice.best.monte_carlo
    if mc is None:
        return ["## Monte Carlo: boards as built", "", f"{verdict}.", ""]
    lines = [
        "## Monte Carlo: boards as built",
        "",
        f"{verdict}.",
        "",
        f"Each board: resistors within tolerance and TCR at a temperature drawn uniformly in "
        f"{mc.setup.temperature_c[0]:g}..{mc.setup.temperature_c[1]:g} C, every op-amp section's "
        "offset (25 C maximum plus the drift the full-range maximum implies) and bias currents, "
        f"every diode's leakage at that temperature, all {mc.setup.distribution.value} within "
        f"their datasheet limits; each input through its max_source_ohm, each tendon output "
        f"loaded; {mc.points} DC points per board (box vertices, zero crossings, random), "
        "datasheet-limit op-amp model (minimum gain, guaranteed swing against load).",
        "",
        "Candidates, cheapest first (a run stops once a 99% yield is out of reach; with "
        "--require-bandwidth a family whose zero crossings miss the goal within the bandwidth "
        "is not drawn):",
        "",
        "| parts | part cost (USD) | zero crossings: goal missed at (Hz) | boards | yield "
        "| p50 | p95 | p99 | worst (% FS) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for t in choice.trials:
        m = t.monte_carlo
        missed = "-" if t.crossings is None else f"{t.crossings.first_missed_hz:g}"
        head = f"| {t.candidate.label} | {t.candidate.cost_usd:.2f} | {missed} "
        if m is None:
            lines.append(head + "| - | - | - | - | - | - |")
            continue
        early = " (stopped early)" if m.stopped_early else ""
        lines.append(
            head + f"| {m.draws}{early} "
            f"| {m.yield_fraction:.1%} | {m.percentile(50):.3g} | {m.percentile(95):.3g} "
            f"| {m.percentile(99):.3g} | {float(np.max(m.max_error_pct_fs)):.3g} |"
        )
    return [*lines, "", f"![{HISTOGRAM}]({HISTOGRAM})", "", *method_lines(choice.best)]


def _worst_lines(worst: WorstCase, trial: Trial | None) -> list[str]:
    mc_worst = (
        ""
        if trial is None or trial.monte_carlo is None
        else f" (Monte Carlo worst {float(np.max(trial.monte_carlo.max_error_pct_fs)):.3g}% FS)"
    )
    lines = [
        "## Worst case and what dominates",
        "",
        f"Linearised corner bound: {worst.bound_pct_fs:.3g}% FS at {worst.output}{mc_worst}; "
        f"nominal board {worst.nominal_pct_fs:.3g}% FS. Every part at its own worst corner at "
        "once: a bound no drawn board approaches. Contributions at the bound's point:",
        "",
        "| kind | % FS |",
        "|---|---|",
        *(f"| {c.kind.value} | {c.pct_fs:.3g} |" for c in worst.kinds),
        "",
        _resistor_split(trial),
        "",
        "| largest single parts | kind | % FS |",
        "|---|---|---|",
        *(f"| {c.designator} | {c.kind.value} | {c.pct_fs:.3g} |" for c in worst.parts),
        "",
    ]
    return lines


def _resistor_split(trial: Trial | None) -> str:
    """How a resistor's worst-case range divides into tolerance and TCR."""
    if trial is None or trial.monte_carlo is None:
        return ""
    setup = trial.monte_carlo.setup
    far_k = max(abs(t - 25.0) for t in setup.temperature_c)
    tol = setup.resistors.tolerance_pct
    tcr = setup.resistors.tcr_ppm_per_k * 1e-4 * far_k
    return (
        f"Each resistor's range is {tol:g}% tolerance and {tcr:.3g}% TCR drift "
        f"({setup.resistors.tcr_ppm_per_k:g} ppm/K over {far_k:g} K from 25 C): "
        f"{tol / (tol + tcr):.0%} and {tcr / (tol + tcr):.0%} of the resistor contribution."
    )


def _crossing_lines(zc: ZeroCrossings) -> list[str]:
    missed = (
        "not within the range checked"
        if math.isinf(zc.first_missed_hz)
        else f"{zc.first_missed_hz:g} Hz"
    )
    lines = [
        "## Zero crossings in transients",
        "",
        f"Sines and ramps of 95% full scale on each torque input, judged as a driver of "
        f"{zc.driver_bandwidth_hz:g} Hz bandwidth sees them (first-order, pure delay taken out); "
        f"goal first missed at: {missed} "
        f"(bandwidth asked {zc.bandwidth_hz:g} Hz: {'met' if zc.passed else 'MISSED'}).",
        "",
        "| input | shape | frequency (Hz) | driver's error (% FS) | delay (us) | raw peak (% FS) "
        "| glitch area (uV s) | raw time above goal (s) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {r.pin} | {r.shape} | {r.frequency_hz:g} | {r.driver_peak_pct_fs:.3g} "
        f"| {r.delay_s * 1e6:.3g} | {r.peak_error_pct_fs:.3g} | {r.glitch_area_uv_s:.3g} "
        f"| {r.time_above_goal_s:.3g} of {r.duration_s:.3g} |"
        for r in zc.runs
    ]
    return [*lines, ""]
