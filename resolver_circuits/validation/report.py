"""What ``validate`` writes: ``metrics.json`` and ``report.md`` from the metrics (data in, text
out), with the figures of ``validation.report_figures``."""

from __future__ import annotations

import math

from resolver_circuits.circuit.compile import Build
from resolver_circuits.jsontext import json_text
from resolver_circuits.validation.assessment import Assessment
from resolver_circuits.validation.assessment_document import assessment_document
from resolver_circuits.validation.assessment_figures import assessment_figures
from resolver_circuits.validation.assessment_markdown import assessment_markdown
from resolver_circuits.validation.dc import Validation
from resolver_circuits.validation.metrics import ValidationMetrics
from resolver_circuits.validation.report_figures import FIGURES, figures


def _r(x: float) -> float | None:
    return float(f"{x:.6g}") if math.isfinite(x) else None


def metrics_json(m: ValidationMetrics) -> str:
    """``metrics.json`` text (6 significant digits, deterministic)."""
    document = {
        "name": m.name,
        "model": m.model,
        "max_abs_error_pct_fs": _r(m.max_abs_error_pct_fs),
        "rms_error_pct_fs": _r(m.rms_error_pct_fs),
        "goal_max_error_pct_fs": m.goal_max_error_pct_fs,
        "points": m.points,
        "opamps": m.opamps,
        "clipping": m.clipping,
        "peak_opamp_output_v": _r(m.peak_opamp_output_v),
        "rail_limit_v": _r(m.rail_limit_v),
        "min_tension_n": _r(m.min_tension_n),
        "nominal_error_pct_fs": _r(m.nominal_error_pct_fs),
        "per_output": {
            p: {"max_pct_fs": _r(a), "rms_pct_fs": _r(b)} for p, (a, b) in m.per_output.items()
        },
        "bandwidth_hz": {p: _r(v) for p, v in m.bandwidth_hz.items()},
        "settling_time_s": {p: _r(v) for p, v in m.settling_time_s.items()},
        "grade": m.grade,
        **(assessment_document(m.assessment) if m.assessment else {}),
        "passed": m.passed,
    }
    return json_text(document)


def _number(x: float) -> str:
    value = _r(x)
    return "-" if value is None else f"{value:g}"


def report_markdown(
    result: Build, validation: Validation, assessment: Assessment | None = None
) -> str:
    """``report.md``: verdict, per-output table, dynamics, and the figures."""
    m = ValidationMetrics.of(result, validation, assessment)
    verdict = "PASSED" if m.passed else "FAILED"
    lines = [
        f"# Validation of `{m.name}` ({m.model} op-amps, {m.grade}): {verdict}",
        "",
        f"{m.points} DC operating points in ngspice (box vertices, rectifier zero crossings, "
        "uniform random), compared with the digital resolver. "
        f"Goal: max error <= {m.goal_max_error_pct_fs:g}% FS.",
        "",
        f"- max error {_number(m.max_abs_error_pct_fs)}% FS, RMS {_number(m.rms_error_pct_fs)}% "
        f"FS (nominal design error from E-series rounding: {_number(m.nominal_error_pct_fs)}% FS)",
        f"- op-amps {m.opamps}; peak op-amp output {_number(m.peak_opamp_output_v)} V against a "
        f"{_number(m.rail_limit_v)} V limit: {'CLIPPING' if m.clipping else 'no clipping'}",
        f"- minimum tension {_number(m.min_tension_n)} N",
        "",
        "| output | max error (% FS) | RMS error (% FS) | bandwidth (Hz) "
        "| settling to 0.1% FS (s) |",
        "|---|---|---|---|---|",
    ]
    for pin, (worst, rms) in m.per_output.items():
        bandwidth = _number(m.bandwidth_hz[pin]) if pin in m.bandwidth_hz else "-"
        settling = _number(m.settling_time_s[pin]) if pin in m.settling_time_s else "-"
        lines.append(f"| {pin} | {_number(worst)} | {_number(rms)} | {bandwidth} | {settling} |")
    lines += ["", *(f"![{name}]({name})" for name in FIGURES), ""]
    if assessment is not None:
        lines += assessment_markdown(assessment)
    return "\n".join(lines)


def validation_files(
    result: Build, validation: Validation, assessment: Assessment | None = None
) -> dict[str, str | bytes]:
    """``metrics.json``, ``report.md`` and the report's figures."""
    files: dict[str, str | bytes] = {
        "metrics.json": metrics_json(ValidationMetrics.of(result, validation, assessment)),
        "report.md": report_markdown(result, validation, assessment),
    }
    files.update(figures(result, validation))
    if assessment is not None:
        files.update(assessment_figures(assessment))
    return files
