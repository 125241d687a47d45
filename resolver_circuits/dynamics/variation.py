"""How much spatial-tendon moment arms vary over the joint ranges, and what a constant
structure matrix costs there.

A spatial tendon's moment arms are ``ten_J(q)``. The imported structure freezes them at one
configuration q0, so the resolver's tensions F(tau), exact for ``-ten_J(q0)^T F = tau``, give
``tau_actual = -ten_J(q)^T F(tau)`` elsewhere. This module samples q over the ranges of the
imported joints (a full grid when it has at most ``MAX_SAMPLES`` points, else a seeded uniform
sample) and torques over the torque box (every corner for up to ``MAX_CORNER_JOINTS`` joints,
plus seeded uniform points), and reports the worst ``|tau_actual - tau|`` in % of each joint's
``max_torque``, with no pretension.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
JacobianFn = Callable[[FloatArray], FloatArray]
TensionsFn = Callable[[FloatArray, float], FloatArray]
MAX_SAMPLES = 4096
MAX_GRID = 41
MAX_CORNER_JOINTS = 10
INTERIOR_TORQUES = 256
SEED = 0
#: Samples whose errors are computed together (about 10 MB of errors at 1,280 torques).
SWEEP_CHUNK = 128
#: Moment arms below this fraction of the largest are MuJoCo's round-off (left out).
ZERO_FRACTION = 1e-9


@dataclass(frozen=True, slots=True)
class MomentArm:
    """One moment arm (m/rad; d L / d q of an MJCF tendon) over the sampled configurations."""

    tendon: str
    joint: str
    at_import_m: float
    min_m: float
    max_m: float

    @property
    def variation_m(self) -> float:
        return self.max_m - self.min_m


@dataclass(frozen=True, slots=True)
class Variation:
    """Moment arms over the joint ranges and the worst constant-matrix resolver error.

    Attributes:
        samples: number of configurations sampled.
        ranges_rad: the sampled (low, high) of each imported joint.
        arms: every moment arm of the imported tendons on the imported joints.
        worst_error_pct_fs: max over configurations and torques of |tau_actual - tau| in % of
            that joint's max_torque.
        worst_joint: the joint where it occurs.
        worst_qpos_rad: the configuration (imported joints) where it occurs.
    """

    samples: int
    ranges_rad: tuple[tuple[float, float], ...]
    arms: tuple[MomentArm, ...]
    worst_error_pct_fs: float
    worst_joint: str
    worst_qpos_rad: tuple[float, ...]


def configurations(ranges_rad: Sequence[tuple[float, float]]) -> FloatArray:
    """The sampled configurations of the imported joints, shape (S, n)."""
    n = len(ranges_rad)
    per_joint = min(MAX_GRID, math.floor(MAX_SAMPLES ** (1.0 / n) + 1e-9))
    if per_joint >= 3:
        axes = [np.linspace(lo, hi, per_joint) for lo, hi in ranges_rad]
        return np.array(list(itertools.product(*axes)), dtype=np.float64)
    rng = np.random.default_rng(SEED)
    low = np.array([lo for lo, _ in ranges_rad])
    high = np.array([hi for _, hi in ranges_rad])
    return np.asarray(low + (high - low) * rng.random((MAX_SAMPLES, n)))


def torque_samples(max_torque_nm: Sequence[float]) -> FloatArray:
    """Torques over the box: its corners (up to 2^MAX_CORNER_JOINTS) and seeded interior points."""
    box = np.asarray(max_torque_nm, dtype=np.float64)
    n = len(box)
    rng = np.random.default_rng(SEED)
    points = [box * (2.0 * rng.random((INTERIOR_TORQUES, n)) - 1.0)]
    if n <= MAX_CORNER_JOINTS:
        corners = np.array(list(itertools.product((-1.0, 1.0), repeat=n)))
        points.append(corners * box)
    return np.vstack(points)


def _sweep(
    jacobian: JacobianFn,
    tensions: TensionsFn,
    samples: FloatArray,
    max_torque_nm: Sequence[float],
) -> tuple[FloatArray, float, int, int]:
    """Moment arms at every sample (S, m, n) and the worst error: (%, sample, joint)."""
    tau = torque_samples(max_torque_nm)
    forces = tensions(tau, 0.0)
    scale = 100.0 / np.asarray(max_torque_nm, dtype=np.float64)
    arms = np.stack([jacobian(q) for q in samples])
    worst, at_sample, at_joint = 0.0, 0, 0
    for start in range(0, len(samples), SWEEP_CHUNK):  # (chunk, T, n) errors at a time
        error = np.abs(-(forces @ arms[start : start + SWEEP_CHUNK]) - tau)
        error *= scale
        k = int(np.argmax(error))
        if error.flat[k] > worst:
            s, _, joint = np.unravel_index(k, error.shape)
            worst, at_sample, at_joint = float(error.flat[k]), start + int(s), int(joint)
    return arms, worst, at_sample, at_joint


def variation(
    jacobian: JacobianFn,
    tensions: TensionsFn,
    names: tuple[tuple[str, ...], tuple[str, ...]],
    ranges_rad: Sequence[tuple[float, float]],
    qpos_rad: Sequence[float],
    max_torque_nm: Sequence[float],
) -> Variation:
    """Sample moment arms and the constant-matrix error.

    Args:
        jacobian: imported-joint configuration (n,) -> moment arms d L / d q, (m, n).
        tensions: the resolver of the frozen structure, ``tensions(tau (T, n), bias)``.
        names: (tendon names, joint names) of the columns and rows.
        ranges_rad: (low, high) of each imported joint.
        qpos_rad: the import configuration (n,).
        max_torque_nm: the torque box (n,).
    """
    tendons, joints = names
    samples = configurations(ranges_rad)
    arms, worst, at_sample, at_joint = _sweep(jacobian, tensions, samples, max_torque_nm)
    at_import = jacobian(np.asarray(qpos_rad, dtype=np.float64))
    low, high = arms.min(axis=0), arms.max(axis=0)
    reach = np.maximum(np.maximum(np.abs(low), np.abs(high)), np.abs(at_import))
    tol = ZERO_FRACTION * float(np.max(reach))
    table = tuple(
        MomentArm(t, j, float(at_import[i, k]), float(low[i, k]), float(high[i, k]))
        for i, t in enumerate(tendons)
        for k, j in enumerate(joints)
        if reach[i, k] > tol
    )
    return Variation(
        samples=len(samples),
        ranges_rad=tuple((float(lo), float(hi)) for lo, hi in ranges_rad),
        arms=table,
        worst_error_pct_fs=worst,
        worst_joint=joints[at_joint],
        worst_qpos_rad=tuple(float(x) for x in samples[at_sample]),
    )
