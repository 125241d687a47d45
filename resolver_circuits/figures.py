"""Saving matplotlib figures reproducibly (fixed hash salt, text as paths, no date)."""

from __future__ import annotations

import io

import matplotlib
from matplotlib.backends.backend_svg import FigureCanvasSVG
from matplotlib.figure import Figure


def svg_bytes(fig: Figure) -> bytes:
    """The figure as deterministic SVG."""
    with matplotlib.rc_context({"svg.hashsalt": "resolver-circuits", "svg.fonttype": "path"}):
        FigureCanvasSVG(fig)
        buffer = io.BytesIO()
        fig.savefig(buffer, format="svg", metadata={"Date": None})
    return buffer.getvalue()
