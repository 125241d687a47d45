"""The assessment's figure: the Monte Carlo histogram of each board's max error (with the
linear method's comparison figures)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from resolver_circuits.figures import svg_bytes
from resolver_circuits.validation.assessment import Assessment
from resolver_circuits.validation.linear_report import method_figures

HISTOGRAM = "monte-carlo-histogram.svg"


def assessment_figures(a: Assessment) -> dict[str, bytes]:
    """The Monte Carlo histogram of max errors per board."""
    trial = a.trial
    if trial is None or trial.monte_carlo is None:
        return {}
    mc = trial.monte_carlo
    fig = Figure(figsize=(7.0, 4.0))
    ax = fig.subplots()
    finite = mc.max_error_pct_fs[np.isfinite(mc.max_error_pct_fs)]
    ax.hist(finite, bins=40, color="tab:blue")
    ax.axvline(mc.goal_pct_fs, color="tab:red", lw=1.2, label=f"goal {mc.goal_pct_fs:g}% FS")
    if a.worst is not None:
        ax.axvline(a.worst.bound_pct_fs, color="0.3", ls="--", lw=1.0, label="worst-case bound")
    ax.set(
        xlabel="max error of a board over the point set (% FS)",
        ylabel="boards",
        title=f"Monte Carlo, {trial.candidate.label}: {mc.draws} boards",
    )
    ax.legend()
    return {HISTOGRAM: svg_bytes(fig), **method_figures(trial)}
