"""The DC validation's points and metrics (pure; the ngspice run is ``validation.dc``).

Points: every vertex of the torque box (sampled when there are more than ``MAX_VERTICES``),
points on and just beside every rectifier's zero crossing (found by bisection along random
segments, where the diodes hand over), and uniform random points; biases over the bias pin's
range. The comparison is in % of each output's full scale (``SignalPin.error_pct_fs``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from resolver_circuits.core.evaluate import node_arguments
from resolver_circuits.core.resolver import Resolver

MAX_VERTICES = 1024


@dataclass(frozen=True)
class Points:
    """Validation inputs: torques (N, n) in N*m, biases (N,) in N, and what kind each is."""

    tau: np.ndarray
    bias: np.ndarray
    kind: np.ndarray


def validation_points(
    resolver: Resolver,
    max_torque_nm: tuple[float, ...],
    max_bias_n: float,
    count: int,
    seed: int = 0,
) -> Points:
    """At least ``count`` points: vertices, zero crossings, then uniform random ones."""
    rng = np.random.default_rng(seed)
    box = np.array(max_torque_nm)
    n = box.size
    vertices = _vertices(n, rng) * box
    crossings = _crossings(resolver, box, max(count // 5, 2 * len(resolver.nodes)), rng)
    rest = max(count - len(vertices) - len(crossings), 0)
    uniform = rng.uniform(-1.0, 1.0, (rest, n)) * box
    tau = np.vstack([vertices, crossings, uniform])
    kind = np.array(["vertex"] * len(vertices) + ["crossing"] * len(crossings) + ["random"] * rest)
    bias = rng.uniform(0.0, max_bias_n, len(tau))
    bias[: len(vertices)] = np.where(np.arange(len(vertices)) % 2, max_bias_n, 0.0)
    return Points(tau, bias, kind)


def _vertices(n: int, rng: np.random.Generator) -> np.ndarray:
    if 2**n <= MAX_VERTICES:
        codes = np.arange(2**n)[:, None] >> np.arange(n)[None, :] & 1
        return 2.0 * codes - 1.0
    return rng.choice([-1.0, 1.0], (MAX_VERTICES, n))


def _crossings(
    resolver: Resolver, box: np.ndarray, count: int, rng: np.random.Generator
) -> np.ndarray:
    """Points where some node argument crosses zero, and just beside them (+-0.1% of FS)."""
    nodes = len(resolver.nodes)
    per_node = max(count // (3 * nodes), 1)
    found = []
    for k in range(nodes):
        a = rng.uniform(-1.0, 1.0, (20 * per_node, box.size)) * box
        b = rng.uniform(-1.0, 1.0, (20 * per_node, box.size)) * box
        xa = node_arguments(resolver.program, a)[:, k]
        xb = node_arguments(resolver.program, b)[:, k]
        pick = np.flatnonzero(np.sign(xa) != np.sign(xb))[:per_node]
        lo, hi = np.zeros(len(pick)), np.ones(len(pick))
        for _ in range(50):
            mid = (lo + hi) / 2
            xm = node_arguments(resolver.program, a[pick] + mid[:, None] * (b[pick] - a[pick]))[
                :, k
            ]
            left = np.sign(xm) == np.sign(xa[pick])
            lo, hi = np.where(left, mid, lo), np.where(left, hi, mid)
        base = a[pick] + lo[:, None] * (b[pick] - a[pick])
        step = 1e-3 * (b[pick] - a[pick])
        found += [base, base + step, base - step]
    points = np.vstack(found) if found else np.zeros((0, box.size))
    return np.clip(points, -box, box)


@dataclass(frozen=True)
class DcMetrics:
    """Errors per output and overall, in % of full scale, plus the clipping check."""

    max_abs_error_pct_fs: float
    rms_error_pct_fs: float
    per_output: dict[str, tuple[float, float]]
    points: int
    min_tension_n: float
    clipping: bool
    peak_opamp_v: float
    rail_limit_v: float


SATURATION_MARGIN_V = 0.05
"""An op-amp output this close to its rail limit counts as clipping: a saturated output sits
at its clamp (a clamp diode's drop beyond the limit at most) less the drop across its output
resistance, which can leave it below the limit: 8 mV below on the ideal model's soft clamp,
18 mV on a TL07x-class output sourcing 0.2 mA (ngspice, 2.5 times the torque box). A heavier
load puts it lower still; this margin is a threshold, not a loop-open test."""


def dc_metrics(
    errors_pct: dict[str, np.ndarray], forces_n: np.ndarray, peak_v: float, rail_limit_v: float
) -> DcMetrics:
    """Summarise errors (output -> % FS per point) and the op-amp output peak."""
    per = {
        name: (float(np.max(np.abs(e))), float(np.sqrt(np.mean(e**2))))
        for name, e in errors_pct.items()
    }
    stacked = np.concatenate([np.abs(e) for e in errors_pct.values()])
    return DcMetrics(
        max_abs_error_pct_fs=float(stacked.max()),
        rms_error_pct_fs=float(np.sqrt(np.mean(stacked**2))),
        per_output=per,
        points=int(forces_n.shape[0]),
        min_tension_n=float(forces_n.min()),
        clipping=bool(peak_v >= rail_limit_v - SATURATION_MARGIN_V),
        peak_opamp_v=float(peak_v),
        rail_limit_v=float(rail_limit_v),
    )
