"""Controllability report for ``resolver-circuits check``: what holds, what fails and why.

An uncontrollable structure never reaches this module: ``Structure`` rejects it at load time
with a one-line reason (rank, mixed-sign null vector, a tendon that can never be pretensioned).
For a controllable one the report shows the matrix, each block's rank and pretension direction
h, how the bias delta is shared, and the minimal tensions the resolver gives for a unit torque
on each joint.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from resolver_circuits.core.numbers import format_scalar, format_vector
from resolver_circuits.core.resolver import derive
from resolver_circuits.core.structure import Structure

#: Joint torque of the per-joint example, N*m.
UNIT_TORQUE_NM = 1.0


@dataclass(frozen=True, slots=True)
class Report:
    """Lines to print for a controllable structure (an uncontrollable one fails to load)."""

    lines: tuple[str, ...]


def report(s: Structure) -> Report:
    """Matrix, rank, blocks, h, bias shares and unit-torque tensions of a structure."""
    kind = "exact" if s.exact else "real"
    joints = "joint" if s.n_joints == 1 else "joints"
    lines = [f"{s.name}: {s.n_joints} {joints} x {s.n_tendons} tendons, matrix entries {kind}"]
    lines.append("structure B^T (rows = joints, columns = tendons), radius per joint in m:")
    lines += _matrix_lines(s)
    for block in s.blocks:
        lines += _block_lines(s, block.joints, block.tendons)
    lines += _unit_torque_lines(s)
    lines.append("controllable: every joint torque can be produced with positive tensions")
    return Report(tuple(lines))


def _matrix_lines(s: Structure) -> list[str]:
    cells = [[format_scalar(x, not s.paper_style) for x in row] for row in s.matrix]
    width = max(len(c) for c in [*s.tendons, *(x for row in cells for x in row)])
    label = max(len(j) for j in s.joints)
    header = " " * (label + 3) + " ".join(t.rjust(width) for t in s.tendons) + "    radius"
    body = [
        f"  {joint.ljust(label)} " + " ".join(x.rjust(width) for x in row) + f"    {radius:g}"
        for joint, row, radius in zip(s.joints, cells, s.radii, strict=True)
    ]
    return [header, *body]


def _block_lines(s: Structure, joints: Sequence[int], tendons: Sequence[int]) -> list[str]:
    joint_names = ", ".join(s.joints[i] for i in joints)
    tendon_names = ", ".join(s.tendons[j] for j in tendons)
    h = [s.h[j] for j in tendons]
    weakest = min(tendons, key=lambda j: float(s.h[j]))
    return [
        f"block joints [{joint_names}] x tendons [{tendon_names}]: rank {len(joints)} of "
        f"{len(joints)} (full), h = {format_vector(h, not s.paper_style)} (all > 0)",
        f"  the bias adds h_i * delta to tendon i; smallest pretension share: "
        f"{s.tendons[weakest]} = {float(s.h[weakest]):.4g} of the largest",
    ]


def _unit_torque_lines(s: Structure) -> list[str]:
    resolver = derive(s)
    tau = np.eye(s.n_joints) * UNIT_TORQUE_NM
    forces = resolver.tensions(tau)
    lines = [
        f"minimal tensions (N) for {UNIT_TORQUE_NM:g} N*m on one joint, delta = 0 "
        f"(resolver tree {resolver.tree_text}):"
    ]
    label = max(len(j) for j in s.joints)
    for joint, row in zip(s.joints, forces, strict=True):
        values = ", ".join(f"{t} {_newtons(x)}" for t, x in zip(s.tendons, row, strict=True))
        lines.append(f"  tau_{joint.ljust(label)} = {UNIT_TORQUE_NM:g}: {values}")
    return lines


def _newtons(x: float) -> str:
    text = f"{x:.6g}"
    return "0" if text in ("-0", "0") or abs(x) < 1e-9 else text
