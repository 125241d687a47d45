"""Controllability report for ``resolver-circuits check``: what holds, what fails and why."""

from __future__ import annotations

from dataclasses import dataclass

from resolver_circuits.numbers import format_vector
from resolver_circuits.spec import Spec


@dataclass(frozen=True, slots=True)
class Report:
    """Lines to print for a controllable structure (an uncontrollable one fails to load)."""

    lines: tuple[str, ...]


def report(spec: Spec) -> Report:
    """Rank, blocks, pretension direction h and the tension shares of a loaded spec."""
    s = spec.structure
    lines = [f"{s.name}: {s.n_joints} joints x {s.n_tendons} tendons, matrix entries {'exact' if s.exact else 'real'}"]
    for block in s.blocks:
        joints = ", ".join(s.joints[i] for i in block.joints)
        tendons = ", ".join(s.tendons[j] for j in block.tendons)
        h = [s.h[j] for j in block.tendons]
        lines.append(f"  block joints [{joints}] tendons [{tendons}]: rank {len(block.joints)} (full), h = {format_vector(h)}")
        weakest = min(block.tendons, key=lambda j: float(s.h[j]))
        lines.append(
            f"    smallest pretension share: {s.tendons[weakest]} = {float(s.h[weakest]):.4g} of the largest"
        )
    lines.append("controllable: every joint torque can be produced with positive tensions")
    return Report(tuple(lines))
