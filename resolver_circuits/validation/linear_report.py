"""The yield method's part of ``metrics.json`` (``monte_carlo``), ``report.md`` and the figure
of the linear against the ngspice error distribution (``validation.linear_yield``)."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from resolver_circuits.figures import svg_bytes
from resolver_circuits.validation.choose import Trial
from resolver_circuits.validation.linear_yield import AGREEMENT_PCT_FS, YieldMethod
from resolver_circuits.validation.yield_bound import yield_lower_bound

COMPARISON = "monte-carlo-linear-vs-ngspice.svg"


def _r(x: float) -> float | None:
    return float(f"{x:.6g}") if math.isfinite(x) else None


def method_section(trial: Trial) -> dict[str, object]:
    """``method``, ``linear_boards``, ``confirmed_boards``, ``max_linearisation_error_pct_fs``,
    ``yield_lower_95`` (and whether it fell back) of a trial's Monte Carlo."""
    evidence, mc = trial.linear, trial.monte_carlo
    if evidence is None:
        bound = yield_lower_bound(mc.draws - mc.failures, mc.draws) if mc and mc.draws else 0.0
        return {
            "method": YieldMethod.NGSPICE.value,
            "linear_boards": 0,
            "confirmed_boards": 0,
            "max_linearisation_error_pct_fs": None,
            "yield_lower_95": _r(bound),
            "fell_back_to_ngspice": False,
        }
    check = evidence.confirmation
    return {
        "method": YieldMethod.LINEAR.value,
        "linear_boards": evidence.linear.draws,
        "confirmed_boards": len(check.indices) if check else 0,
        "max_linearisation_error_pct_fs": _r(check.max_linearisation_error_pct_fs)
        if check
        else None,
        "max_linearisation_error_worst_boards_pct_fs": _r(check.error_pct_fs(worst=True))
        if check
        else None,
        "max_linearisation_error_random_boards_pct_fs": _r(check.error_pct_fs(worst=False))
        if check
        else None,
        "confirmed_yield": _r(check.yield_fraction) if check else None,
        "missed_by_linear": check.missed if check else None,
        "yield_lower_95": _r(evidence.yield_lower_95),
        "sensitivity_boards": evidence.sensitivity_boards,
        "sensitivity_method": evidence.sensitivity_method,
        "crossing_points_per_state": evidence.critical_points,
        "fell_back_to_ngspice": evidence.fell_back,
    }


def method_note(trial: Trial) -> str:
    """A clause for the verdict: how the yield was found."""
    evidence = trial.linear
    if evidence is None:
        return ""
    check = evidence.confirmation
    note = f" (linear model, 95% lower bound {evidence.yield_lower_95:.2%}"
    if check is not None:
        note += (
            f"; {len(check.indices)} boards confirmed in ngspice, max |linear - ngspice| "
            f"{check.max_linearisation_error_pct_fs:.2g}% FS"
        )
    if evidence.fell_back:
        note += (
            f", above {AGREEMENT_PCT_FS:g}% FS or a board missed: the yield is the ngspice Monte "
            "Carlo's"
        )
    return note + ")"


def method_lines(trial: Trial) -> list[str]:
    """The report's paragraph on the method."""
    evidence = trial.linear
    if evidence is None:
        return ["Yield method: ngspice (every board drawn in ngspice).", ""]
    check = evidence.confirmation
    found = (
        "per conduction state in numpy, "
        f"{evidence.critical_points} points near a crossing modelled per pattern"
        if evidence.sensitivity_method == "numpy"
        else "measured in ngspice by finite differences"
    )
    lines = [
        f"Yield method: linear. {evidence.linear.draws} boards scored by the linear model "
        f"(sensitivities {found}, shared by candidates with identical values); "
        f"Clopper-Pearson 95% lower bound on the yield {evidence.yield_lower_95:.2%}.",
    ]
    if check is not None:
        lines.append(
            f"Confirmation: the {len(check.indices)} boards (worst by the linear model and "
            f"random ones) again in ngspice: max |linear - ngspice| "
            f"{check.max_linearisation_error_pct_fs:.3g}% FS (limit {AGREEMENT_PCT_FS:g}% FS; "
            f"{check.error_pct_fs(worst=True):.3g} on the worst, "
            f"{check.error_pct_fs(worst=False):.3g} on the random boards), "
            f"{check.missed} passed by the linear model and failed in ngspice, yield in ngspice "
            f"{check.yield_fraction:.1%}"
            + (" - fell back to ngspice." if evidence.fell_back else ".")
        )
    return [*lines, "", f"![{COMPARISON}]({COMPARISON})", ""]


def method_figures(trial: Trial) -> dict[str, bytes]:
    """The linear and the ngspice error distributions side by side (linear method only)."""
    evidence = trial.linear
    if evidence is None or evidence.confirmation is None:
        return {}
    check = evidence.confirmation
    linear = evidence.linear.max_error_pct_fs
    ngspice = check.ngspice_pct_fs[np.isfinite(check.ngspice_pct_fs)]
    fig = Figure(figsize=(10.0, 4.0))
    left, right = fig.subplots(1, 2, sharex=True)
    bins = np.linspace(0.0, max(float(np.max(linear)), float(np.max(ngspice, initial=0.0))), 41)
    left.hist(linear, bins=bins, color="tab:blue")
    left.set(title=f"linear model: {len(linear)} boards", ylabel="boards")
    right.hist(check.linear_pct_fs, bins=bins, color="tab:blue", alpha=0.5, label="linear")
    right.hist(ngspice, bins=bins, color="tab:orange", alpha=0.5, label="ngspice")
    right.set(title=f"the {len(check.indices)} confirmed boards: linear and ngspice")
    for ax in (left, right):
        ax.axvline(check.goal_pct_fs, color="tab:red", lw=1.2, label="goal")
        ax.set(xlabel="max error of a board over the point set (% FS)")
    right.legend()
    return {COMPARISON: svg_bytes(fig)}
