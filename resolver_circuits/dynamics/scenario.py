"""Scenario files for the dynamics (TOML, SI units): manipulator, rotors, gains, reference.

See ``sim/paper-3dof.toml`` for the layout. Every problem is reported in one line as a
:class:`~resolver_circuits.errors.SpecError` naming the key, what was received and what was
expected.
"""

from __future__ import annotations

import math
import re
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from resolver_circuits.dynamics.control import Gains, QuinticReference, Reference, StepReference
from resolver_circuits.dynamics.rotors import Rotors
from resolver_circuits.errors import SpecError

FloatArray = NDArray[np.float64]
ROTOR_KEYS = (
    "spool_radius_m",
    "gear_ratio",
    "rotor_inertia_kg_m2",
    "viscous_friction_nm_s_per_rad",
)
TOP_KEYS = {
    "name",
    "mjcf",
    "joints",
    "structure",
    "radii",
    "rotors",
    "controller",
    "reference",
    "simulation",
}


@dataclass(frozen=True, slots=True)
class Scenario:
    """A validated dynamics scenario (see module doc)."""

    name: str
    mjcf_path: Path
    joints: tuple[str, ...]
    structure: FloatArray
    radii_m: FloatArray
    rotors: Rotors
    gains: Gains
    reference: Reference
    rate_hz: float
    t_stop_s: float


def _numbers(value: Any, key: str, length: int | None = None) -> tuple[float, ...]:
    items = value if isinstance(value, list) else None
    if items is None or not all(
        isinstance(v, int | float) and not isinstance(v, bool) for v in items
    ):
        raise SpecError(f"{key} must be a list of numbers, got {value!r}")
    if length is not None and len(items) != length:
        raise SpecError(f"{key} needs {length} numbers (one per joint/tendon), got {len(items)}")
    if not all(math.isfinite(v) for v in items):
        raise SpecError(f"{key} must be finite, got {items}")
    return tuple(float(v) for v in items)


def _positive(value: Any, key: str) -> float:
    if not isinstance(value, int | float) or isinstance(value, bool) or not value > 0:
        raise SpecError(f"{key} must be a number > 0, got {value!r}")
    return float(value)


def _table(doc: dict[str, Any], key: str, allowed: set[str]) -> dict[str, Any]:
    table = doc.get(key)
    if not isinstance(table, dict):
        raise SpecError(f"missing table [{key}]; see sim/paper-3dof.toml for the layout")
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise SpecError(f"unknown key(s) {unknown} in [{key}]; allowed: {sorted(allowed)}")
    return table


def _rotors(doc: dict[str, Any], n_tendons: int) -> Rotors:
    table = _table(doc, "rotors", set(ROTOR_KEYS))
    values = []
    for key in ROTOR_KEYS:
        if key not in table:
            raise SpecError(f"[rotors] needs {key} (a number or a list of {n_tendons})")
        raw = table[key]
        if isinstance(raw, list):
            values.append(_numbers(raw, f"rotors.{key}", n_tendons))
        else:
            values.append(_numbers([raw], f"rotors.{key}") * n_tendons)
    return Rotors(*values)


def _gains(doc: dict[str, Any], n: int) -> tuple[Gains, float]:
    table = _table(doc, "controller", {"kp_per_s2", "kv_per_s", "rate_hz"})
    kp = _numbers(table.get("kp_per_s2"), "controller.kp_per_s2", n)
    rate_hz = _positive(table.get("rate_hz", 1000.0), "controller.rate_hz")
    if "kv_per_s" not in table:
        return Gains.critically_damped(kp), rate_hz
    return Gains(kp, _numbers(table["kv_per_s"], "controller.kv_per_s", n)), rate_hz


def _reference(doc: dict[str, Any], n: int) -> Reference:
    allowed = {"kind", "start_rad", "goal_rad", "t_start_s", "duration_s"}
    table = _table(doc, "reference", allowed)
    start = _numbers(table.get("start_rad"), "reference.start_rad", n)
    goal = _numbers(table.get("goal_rad"), "reference.goal_rad", n)
    t_start = table.get("t_start_s", 0.0)
    if not isinstance(t_start, int | float) or t_start < 0:
        raise SpecError(f"reference.t_start_s must be a number >= 0, got {t_start!r}")
    kind = table.get("kind")
    if kind == "step":
        return StepReference(start, goal, float(t_start))
    if kind == "quintic":
        duration = _positive(table.get("duration_s"), "reference.duration_s")
        return QuinticReference(start, goal, float(t_start), duration)
    raise SpecError(f"reference.kind must be 'step' or 'quintic', got {kind!r}")


def _structure(doc: dict[str, Any]) -> tuple[tuple[str, ...], FloatArray, FloatArray]:
    joints = doc.get("joints")
    if not isinstance(joints, list) or not all(
        isinstance(j, str) and re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", j) for j in joints
    ):
        raise SpecError(f"joints must be a list of names [A-Za-z][A-Za-z0-9_]*, got {joints!r}")
    rows = doc.get("structure")
    if not isinstance(rows, list) or len(rows) != len(joints):
        raise SpecError(f"structure needs one row per joint ({len(joints)}), got {rows!r}")
    matrix = np.array([_numbers(row, "structure row", len(joints) + 1) for row in rows])
    radii = np.array(_numbers(doc.get("radii"), "radii", len(joints)))
    if np.min(radii) <= 0:
        raise SpecError(f"radii must be > 0 (m), got {radii.tolist()}")
    return tuple(joints), matrix, radii


def parse_scenario(doc: dict[str, Any], base_dir: Path) -> Scenario:
    """Validate a parsed TOML document; ``mjcf`` is resolved against ``base_dir``.

    Raises:
        SpecError: Anything missing, unknown, of the wrong type, shape or range.
    """
    unknown = sorted(set(doc) - TOP_KEYS)
    if unknown:
        raise SpecError(f"unknown top-level key(s) {unknown}; allowed: {sorted(TOP_KEYS)}")
    name = doc.get("name")
    if not isinstance(name, str) or not re.fullmatch(r"[a-z0-9_-]+", name):
        raise SpecError(f"name must match [a-z0-9_-]+, got {name!r}")
    mjcf = doc.get("mjcf")
    if not isinstance(mjcf, str) or not (base_dir / mjcf).is_file():
        raise SpecError(f"mjcf must name an existing MJCF file next to the scenario, got {mjcf!r}")
    joints, matrix, radii = _structure(doc)
    gains, rate_hz = _gains(doc, len(joints))
    simulation = _table(doc, "simulation", {"t_stop_s"})
    t_stop_s = _positive(simulation.get("t_stop_s"), "simulation.t_stop_s")
    return Scenario(
        name=name,
        mjcf_path=base_dir / mjcf,
        joints=joints,
        structure=matrix,
        radii_m=radii,
        rotors=_rotors(doc, len(joints) + 1),
        gains=gains,
        reference=_reference(doc, len(joints)),
        rate_hz=rate_hz,
        t_stop_s=t_stop_s,
    )


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario TOML file.

    Raises:
        SpecError: The file cannot be read, is not TOML, or is invalid.
    """
    path = Path(path)
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise SpecError(f"cannot read scenario {str(path)!r}: {exc.strerror}") from exc
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"scenario {str(path)!r} is not valid TOML: {exc}") from exc
    return parse_scenario(doc, path.parent)


def default_scenario_path() -> Path:
    """``sim/paper-3dof.toml`` of the repository."""
    return Path(__file__).resolve().parents[2] / "sim" / "paper-3dof.toml"
