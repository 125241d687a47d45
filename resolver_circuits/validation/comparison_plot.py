"""The comparison's figure: peak error against frequency, board and digital chain, and the goal."""

from __future__ import annotations

from matplotlib.figure import Figure

from resolver_circuits.figures import svg_bytes
from resolver_circuits.validation.comparison import Comparison


def comparison_svg(c: Comparison) -> bytes:
    """``compare.svg`` as deterministic bytes."""
    fig = Figure(figsize=(6.4, 4.0))
    ax = fig.add_subplot()
    digital = c.digital.sweep
    ax.loglog(
        [p.frequency_hz for p in digital],
        [p.peak_error_pct_fs for p in digital],
        "o-",
        label=f"digital chain ({c.chain.number.value}, {c.chain.rate_hz:g} Hz)",
    )
    if c.board.sweep:
        ax.loglog(
            [p.frequency_hz for p in c.board.sweep],
            [p.peak_error_pct_fs for p in c.board.sweep],
            "s-",
            label="analog board",
        )
    ax.axhline(c.goal_pct_fs, color="k", linestyle="--", label=f"goal {c.goal_pct_fs:g}% FS")
    if c.bandwidth_hz > 0:
        ax.axvline(c.bandwidth_hz, color="grey", linestyle=":", label="bandwidth")
    if not digital and not c.board.sweep:  # --bandwidth-hz 0: no frequency was swept
        ax.set_xscale("linear")
        ax.set_yscale("linear")
        note = "no frequency swept (--bandwidth-hz 0)"
        ax.text(0.5, 0.5, note, ha="center", transform=ax.transAxes)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("peak error (% FS)")
    ax.set_title(f"{c.spec}: error against frequency")
    ax.legend(fontsize="small")
    fig.tight_layout()
    return svg_bytes(fig)
