"""Scenario files for the dynamics (TOML, SI units): manipulator, routing, motors, control.

A scenario names its MJCF manipulator, the spec whose routing drives it (a built-in name or a
spec file beside the scenario, or ``tendons`` to import from the MJCF as
``resolver-circuits import`` does), the motors (its own ``[motors]`` table, else the spec's),
the computed-torque gains, the reference, the duration, gravity on or off and the default
plant (docs/robots.md). The built-in scenarios ship inside the
package (``resolver_circuits/scenarios``, also reachable as ``sim/`` in the repository). Every
problem is reported in one line as a :class:`~resolver_circuits.errors.SpecError`.
"""

from __future__ import annotations

import dataclasses
import math
import re
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from resolver_circuits.core.input_ranges import DURATION_S, RATE_HZ, T_START_S, T_STOP_S
from resolver_circuits.core.motors import Motors
from resolver_circuits.dynamics.control import Gains, QuinticReference, Reference, StepReference
from resolver_circuits.dynamics.importer import scenario_spec
from resolver_circuits.errors import SpecError
from resolver_circuits.spec import BUILTINS, Spec, builtin, load_spec, parse_motors
from resolver_circuits.textfiles import read_text

FloatArray = NDArray[np.float64]
TOP_KEYS: tuple[str, ...] = ("name", "mjcf", "spec", "tendons", "max_torque_nm", "qpos_rad")
TOP_KEYS += ("max_tension_n", "pretension_n", "accept_torques", "fit_range")
TOP_KEYS += ("joints", "motors", "controller", "reference", "simulation")
IMPORT_OPTIONS: tuple[str, ...] = ("max_torque_nm", "qpos_rad", "max_tension_n", "pretension_n")
IMPORT_OPTIONS += ("accept_torques", "fit_range")
PLANTS = ("eq5", "mujoco-tendons", "mjcf")
SCENARIO_FOLDER = "scenarios"


@dataclass(frozen=True, slots=True)
class Scenario:
    """A validated dynamics scenario.

    Attributes:
        name: file-safe name.
        mjcf_path: the manipulator's MJCF file.
        joints: the MJCF joint of each structure row.
        spec: the routing (structure, radii, torque box) the resolver and its circuit serve.
        motors: the n+1 motors that pull the tendons.
        gains: computed-torque gains.
        reference: the desired trajectory.
        rate_hz: control rate (zero-order hold).
        t_stop_s: duration.
        tendons: the MJCF tendon of each structure column (the ``mjcf`` plant pulls them).
        gravity: keep the MJCF's gravity (else zero, the paper's eq. 1).
        plant: the default plant, one of ``PLANTS``.
    """

    name: str
    mjcf_path: Path
    joints: tuple[str, ...]
    spec: Spec
    motors: Motors
    gains: Gains
    reference: Reference
    rate_hz: float
    t_stop_s: float
    tendons: tuple[str, ...] = ()
    gravity: bool = False
    plant: str = "eq5"

    @property
    def structure(self) -> FloatArray:
        """B^T as a float array, (n, n+1)."""
        return self.spec.structure.as_array()

    @property
    def radii_m(self) -> FloatArray:
        return self.spec.structure.radii_array()

    def with_spec(self, spec: Spec) -> Scenario:
        """The same manipulator and motors driven through another routing.

        Raises:
            SpecError: the spec's joint count differs from the manipulator's.
        """
        n = len(self.joints)
        if spec.structure.n_joints != n:
            raise SpecError(
                f"structure {spec.name!r} has {spec.structure.n_joints} joints but scenario "
                f"{self.name!r} has {n}; choose a spec with {n} joint rows"
            )
        tendons = spec.mjcf.tendons if spec.mjcf is not None else spec.structure.tendons
        return dataclasses.replace(self, spec=spec, tendons=tendons)


def _numbers(value: Any, key: str, length: int) -> tuple[float, ...]:
    items = value if isinstance(value, list) else None
    if items is None or not all(
        isinstance(v, int | float) and not isinstance(v, bool) for v in items
    ):
        raise SpecError(f"{key} must be a list of numbers, got {value!r}")
    if len(items) != length:
        raise SpecError(f"{key} needs {length} numbers (one per joint), got {len(items)}")
    if not all(math.isfinite(v) for v in items):
        raise SpecError(f"{key} must be finite, got {items}")
    return tuple(float(v) for v in items)


def _table(doc: dict[str, Any], key: str, allowed: set[str]) -> dict[str, Any]:
    table = doc.get(key)
    if not isinstance(table, dict):
        raise SpecError(f"missing table [{key}]; see sim/paper-3dof.toml for the layout")
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise SpecError(f"unknown key(s) {unknown} in [{key}]; allowed: {sorted(allowed)}")
    return table


def _gains(doc: dict[str, Any], n: int) -> tuple[Gains, float]:
    table = _table(doc, "controller", {"kp_per_s2", "kv_per_s", "rate_hz"})
    kp = _numbers(table.get("kp_per_s2"), "controller.kp_per_s2", n)
    rate_hz = RATE_HZ.check(table.get("rate_hz", 1000.0), "controller.rate_hz", SpecError)
    if "kv_per_s" not in table:
        return Gains.critically_damped(kp), rate_hz
    return Gains(kp, _numbers(table["kv_per_s"], "controller.kv_per_s", n)), rate_hz


def _reference(doc: dict[str, Any], n: int) -> Reference:
    allowed = {"kind", "start_rad", "goal_rad", "t_start_s", "duration_s"}
    table = _table(doc, "reference", allowed)
    start = _numbers(table.get("start_rad"), "reference.start_rad", n)
    goal = _numbers(table.get("goal_rad"), "reference.goal_rad", n)
    t_start = T_START_S.check(table.get("t_start_s", 0.0), "reference.t_start_s", SpecError)
    kind = table.get("kind")
    if kind == "step":
        return StepReference(start, goal, float(t_start))
    if kind == "quintic":
        duration = DURATION_S.check(table.get("duration_s"), "reference.duration_s", SpecError)
        return QuinticReference(start, goal, float(t_start), duration)
    raise SpecError(f"reference.kind must be 'step' or 'quintic', got {kind!r}")


def _spec(doc: dict[str, Any], base_dir: Path) -> Spec:
    if "tendons" in doc:
        if "spec" in doc:
            raise SpecError(
                "give either spec (a spec file or built-in) or tendons (import), not both"
            )
        return scenario_spec(doc, base_dir / str(doc.get("mjcf")))
    extra = sorted(set(IMPORT_OPTIONS) & set(doc))
    if extra:
        raise SpecError(
            f"{extra[0]} is an import option: it needs tendons (the MJCF tendons to import)"
        )
    name = doc.get("spec")
    if not isinstance(name, str):
        raise SpecError(
            f"spec must name a built-in ({', '.join(BUILTINS)}) or a spec file beside the "
            f"scenario, got {name!r}"
        )
    if (base_dir / name).is_file():
        return load_spec(base_dir / name)
    if name in BUILTINS:
        return builtin(name)
    raise SpecError(f"spec {name!r} is neither a spec file beside the scenario nor a built-in")


def _joints(doc: dict[str, Any], spec: Spec) -> tuple[str, ...]:
    default = spec.mjcf.joints if spec.mjcf is not None else spec.structure.joints
    joints = doc.get("joints", list(default))
    if not isinstance(joints, list) or not all(
        isinstance(j, str) and re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", j) for j in joints
    ):
        raise SpecError(f"joints must be a list of names [A-Za-z][A-Za-z0-9_]*, got {joints!r}")
    if len(joints) != spec.structure.n_joints:
        raise SpecError(
            f"joints lists {len(joints)} MJCF joints; spec {spec.name!r} has "
            f"{spec.structure.n_joints} rows"
        )
    return tuple(joints)


def _simulation(doc: dict[str, Any]) -> tuple[float, bool, str]:
    """``[simulation]``: duration, gravity on or off, the default plant."""
    table = _table(doc, "simulation", {"t_stop_s", "gravity", "plant"})
    gravity, plant = table.get("gravity", False), table.get("plant", "eq5")
    if not isinstance(gravity, bool) or plant not in PLANTS:
        raise SpecError(
            f"simulation.gravity must be true or false and simulation.plant one of "
            f"{', '.join(PLANTS)}; got {gravity!r}, {plant!r}"
        )
    t_stop_s = T_STOP_S.check(table.get("t_stop_s"), "simulation.t_stop_s", SpecError)
    return t_stop_s, gravity, str(plant)


def parse_scenario(doc: dict[str, Any], base_dir: Path) -> Scenario:
    """Validate a parsed TOML document; ``mjcf`` and ``spec`` resolve against ``base_dir``.

    Raises:
        SpecError: Anything missing, unknown, of the wrong type, shape or range.
    """
    unknown = sorted(set(doc) - set(TOP_KEYS))
    if unknown:
        raise SpecError(f"unknown top-level key(s) {unknown}; allowed: {list(TOP_KEYS)}")
    name = doc.get("name")
    if not isinstance(name, str) or not re.fullmatch(r"[a-z0-9_-]+", name):
        raise SpecError(f"name must match [a-z0-9_-]+, got {name!r}")
    mjcf = doc.get("mjcf")
    if not isinstance(mjcf, str) or not (base_dir / mjcf).is_file():
        raise SpecError(f"mjcf must name an existing MJCF file next to the scenario, got {mjcf!r}")
    spec = _spec(doc, base_dir)
    joints = _joints(doc, spec)
    motors = parse_motors(doc.get("motors"), spec.structure.n_tendons, "scenario") or spec.motors
    if motors is None:
        raise SpecError(
            f"scenario {name!r} needs motors: add a [motors] table, or use a spec that has one"
        )
    gains, rate_hz = _gains(doc, len(joints))
    t_stop_s, gravity, plant = _simulation(doc)
    return Scenario(
        name=name,
        mjcf_path=base_dir / mjcf,
        joints=joints,
        spec=spec,
        motors=motors,
        gains=gains,
        reference=_reference(doc, len(joints)),
        rate_hz=rate_hz,
        t_stop_s=t_stop_s,
        tendons=spec.mjcf.tendons if spec.mjcf is not None else spec.structure.tendons,
        gravity=gravity,
        plant=plant,
    )


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario TOML file.

    Raises:
        SpecError: The file cannot be read, is not TOML, or is invalid.
    """
    path = Path(path)
    text = read_text(path, "scenario", SpecError)
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"scenario {str(path)!r} is not valid TOML: {exc}") from exc
    return parse_scenario(doc, path.parent)


def builtin_scenarios() -> tuple[str, ...]:
    """Names of the scenarios shipped in the package."""
    folder = resources.files("resolver_circuits") / SCENARIO_FOLDER
    return tuple(sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml")))


def scenario_path(name: str) -> Path:
    """Where a built-in scenario file lies (inside the installed package).

    Raises:
        SpecError: no built-in of that name.
    """
    if name not in builtin_scenarios():
        raise SpecError(
            f"no built-in scenario {name!r}; choose one of {', '.join(builtin_scenarios())}"
        )
    return Path(str(resources.files("resolver_circuits") / SCENARIO_FOLDER / f"{name}.toml"))


def resolve_scenario(name_or_path: str) -> Scenario:
    """A scenario file, or the name of a built-in scenario.

    Raises:
        SpecError: neither, or the file is invalid.
    """
    if Path(name_or_path).is_file():
        return load_scenario(name_or_path)
    if name_or_path in builtin_scenarios():
        return load_scenario(scenario_path(name_or_path))
    raise SpecError(
        f"scenario {name_or_path!r} is neither a file nor a built-in "
        f"({', '.join(builtin_scenarios())})"
    )
