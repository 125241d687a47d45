"""The assessment's sections of ``metrics.json``: ``monte_carlo``, ``worst_case`` and
``zero_crossings``."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from resolver_circuits.validation.assessment import Assessment
from resolver_circuits.validation.choose import Choice, Trial
from resolver_circuits.validation.crossings import ZeroCrossings
from resolver_circuits.validation.linear_report import method_section
from resolver_circuits.validation.sensitivity import WorstCase


def _r(x: float) -> float | None:
    return float(f"{x:.6g}") if math.isfinite(x) else None


def assessment_document(a: Assessment) -> dict[str, object]:
    """The ``metrics.json`` sections of an assessment."""
    document: dict[str, object] = {}
    if a.choice is not None and a.trial is not None and a.trial.monte_carlo is not None:
        document["monte_carlo"] = _monte_carlo_section(a, a.choice, a.trial)
    if a.worst is not None:
        document["worst_case"] = _worst_section(a.worst)
    if a.crossings is not None:
        document["zero_crossings"] = _crossings_section(a.crossings)
    return document


def _monte_carlo_section(a: Assessment, choice: Choice, trial: Trial) -> dict[str, Any]:
    mc = trial.monte_carlo
    assert mc is not None
    return {
        "draws": mc.draws,
        "planned_draws": mc.planned,
        "yield": _r(mc.yield_fraction),
        "p50_max_error_pct_fs": _r(mc.percentile(50)),
        "p95_max_error_pct_fs": _r(mc.percentile(95)),
        "p99_max_error_pct_fs": _r(mc.percentile(99)),
        "worst_max_error_pct_fs": _r(float(np.max(mc.max_error_pct_fs))),
        "temperature_c": list(mc.setup.temperature_c),
        "grade": trial.candidate.grade,
        "opamp": trial.candidate.opamp,
        "resistors": trial.candidate.resistors,
        "distribution": mc.setup.distribution.value,
        "goal_pct_fs": mc.goal_pct_fs,
        "points_per_draw": mc.points,
        "seed": mc.seed,
        "passed": a.passed,
        "verdict": a.verdict,
        "candidates": [_candidate_entry(t) for t in choice.trials],
        **method_section(trial),
    }


def _candidate_entry(t: Trial) -> dict[str, Any]:
    m = t.monte_carlo
    return {
        "parts": t.candidate.label,
        "cost_usd": round(t.candidate.cost_usd, 2),
        "zero_crossings_missed_hz": _r(t.crossings.first_missed_hz) if t.crossings else None,
        "draws": m.draws if m else 0,
        "yield": _r(m.yield_fraction) if m else None,
        "stopped_early": m.stopped_early if m else None,
    }


def _worst_section(worst: WorstCase) -> dict[str, Any]:
    return {
        "bound_pct_fs": _r(worst.bound_pct_fs),
        "nominal_pct_fs": _r(worst.nominal_pct_fs),
        "output": worst.output,
        "by_kind_pct_fs": {c.kind.value: _r(c.pct_fs) for c in worst.kinds},
        "largest_parts": [
            {"part": c.designator, "kind": c.kind.value, "pct_fs": _r(c.pct_fs)}
            for c in worst.parts
        ],
    }


def _crossings_section(zc: ZeroCrossings) -> dict[str, Any]:
    return {
        "bandwidth_hz": zc.bandwidth_hz,
        "driver_bandwidth_hz": zc.driver_bandwidth_hz,
        "driver_peak_pct_fs": _r(zc.driver_peak_pct_fs),
        "peak_error_pct_fs": _r(zc.peak_error_pct_fs),
        "first_missed_hz": _r(zc.first_missed_hz),
        "passed": zc.passed,
        "runs": [
            {
                "input": r.pin,
                "shape": r.shape,
                "frequency_hz": r.frequency_hz,
                "peak_error_pct_fs": _r(r.peak_error_pct_fs),
                "driver_peak_pct_fs": _r(r.driver_peak_pct_fs),
                "delay_s": _r(r.delay_s),
                "glitch_area_uv_s": _r(r.glitch_area_uv_s),
                "time_above_goal_s": _r(r.time_above_goal_s),
            }
            for r in zc.runs
        ],
    }
