"""MuJoCo model queries behind ``resolver-circuits import``: loading with MuJoCo's own message,
the tendon Jacobian in either storage layout and fixed-tendon coefficients (the actuators of
each tendon: :mod:`resolver_circuits.dynamics.tendon_actuators`).

Conventions (MuJoCo 3.x and 4.x): a tendon's length L is its physical length; an actuator on
a tendon applies ``qfrc = ten_J^T (gear x actuator_force)``, so a positive tendon force
*lengthens* the tendon. A cable tension T >= 0 shortens it: ``tau = -ten_J^T T``.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from resolver_circuits.core.input_ranges import TIMESTEP_S
from resolver_circuits.errors import SpecError
from resolver_circuits.textfiles import read_text

FloatArray = NDArray[np.float64]
FIXED, SPATIAL = "fixed", "spatial"
#: A moment arm below this fraction of the largest one is MuJoCo's round-off, taken as 0.
ZERO_FRACTION = 1e-9
SNAP_DENOMINATOR = 64


@dataclass(frozen=True, slots=True)
class LoadedModel:
    """A compiled MJCF model and what had to be left out to compile it.

    Attributes:
        model: the compiled model.
        path: the file it came from.
        dropped_actuators: MuJoCo's message when the actuators had to be removed to compile
            (e.g. a muscle whose length range does not converge), else "".
    """

    model: mujoco.MjModel
    path: Path
    dropped_actuators: str = ""


def whole_steps(duration_s: float, timestep_s: float, timestep: str, fix: str = "") -> int:
    """The MuJoCo timesteps in one control period; a period that is not a whole number of
    them is a ``SpecError`` naming the ``timestep`` and, if given, how to ``fix`` it."""
    TIMESTEP_S.check(timestep_s, timestep, SpecError)
    steps = round(duration_s / timestep_s)
    if steps < 1 or abs(steps * timestep_s - duration_s) > 1e-9 * duration_s:
        raise SpecError(
            f"control period {duration_s} s is not a multiple of {timestep} {timestep_s} s{fix}"
        )
    return steps


def forward_qacc(model: mujoco.MjModel, data: mujoco.MjData, dofs: Sequence[int]) -> FloatArray:
    """MuJoCo's joint accelerations of the loaded state and controls (``mj_forward``)."""
    mujoco.mj_forward(model, data)
    return np.array(data.qacc[list(dofs)])


def step_state(
    model: mujoco.MjModel, data: mujoco.MjData, dofs: Sequence[int], steps: int
) -> tuple[FloatArray, FloatArray]:
    """(qpos, qvel) of the joints after ``steps`` MuJoCo steps from the loaded state."""
    mujoco.mj_step(model, data, nstep=steps)
    index = list(dofs)
    return np.array(data.qpos[index]), np.array(data.qvel[index])


MESH_FILE = re.compile(r"'([^']+\.(?:stl|obj|msh))'", re.IGNORECASE)


def _one_line(exc: BaseException) -> str:
    text = " ".join(line.strip() for line in str(exc).splitlines() if line.strip())
    found = MESH_FILE.search(text)
    if found:
        text += (
            f" (the mesh {found.group(1)} is missing: meshes change no tendon length or moment "
            "arm, so copy the model's mesh assets beside it, or delete its <mesh> assets and "
            "the geoms that use them)"
        )
    return text or type(exc).__name__


def load_mjcf(path: str | Path) -> LoadedModel:
    """Compile an MJCF file (assets and includes relative to it, as MuJoCo resolves them).

    A model that parses but whose actuators do not compile is compiled without them, and
    the reason is kept in ``dropped_actuators``.

    Raises:
        SpecError: the file is missing, or MuJoCo cannot parse or compile it (its message).
    """
    path = Path(path)
    if not path.is_file():
        raise SpecError(f"cannot read MJCF file {str(path)!r}: no such file")
    read_text(path, "MJCF file", SpecError)  # one line for a binary or mis-encoded file
    try:
        return LoadedModel(mujoco.MjModel.from_xml_path(str(path)), path)
    except ValueError as exc:
        first = _one_line(exc)
    try:
        spec = mujoco.MjSpec.from_file(str(path))
    except ValueError as exc:
        raise SpecError(f"MuJoCo cannot parse {path}: {_one_line(exc)}") from None
    if not spec.actuators:
        raise SpecError(f"MuJoCo cannot compile {path}: {first}")
    for actuator in list(spec.actuators):
        spec.delete(actuator)
    try:
        model = spec.compile()
    except ValueError:
        raise SpecError(f"MuJoCo cannot compile {path}: {first}") from None
    return LoadedModel(model, path, first)


def name_of(model: mujoco.MjModel, kind: Any, index: int) -> str:
    """The name of a joint, tendon or actuator (``kind`` a ``mujoco.mjtObj``), or ``#index``."""
    return mujoco.mj_id2name(model, kind, index) or f"#{index}"


def joint_names(model: mujoco.MjModel) -> tuple[str, ...]:
    return tuple(name_of(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(model.njnt))


def tendon_names(model: mujoco.MjModel) -> tuple[str, ...]:
    return tuple(name_of(model, mujoco.mjtObj.mjOBJ_TENDON, i) for i in range(model.ntendon))


def tendon_kind(model: mujoco.MjModel, tendon: int) -> str:
    """``fixed`` (joint coefficients) or ``spatial`` (a path through sites and wraps)."""
    first = int(model.tendon_adr[tendon])
    return FIXED if int(model.wrap_type[first]) == int(mujoco.mjtWrap.mjWRAP_JOINT) else SPATIAL


def fixed_coefficients(model: mujoco.MjModel, tendon: int) -> dict[int, float]:
    """dof -> coefficient of a fixed tendon, exactly as the MJCF gives them (L = sum c q)."""
    adr, count = int(model.tendon_adr[tendon]), int(model.tendon_num[tendon])
    out: dict[int, float] = {}
    for w in range(adr, adr + count):
        dof = int(model.jnt_dofadr[int(model.wrap_objid[w])])
        out[dof] = out.get(dof, 0.0) + float(model.wrap_prm[w])
    return out


def tendon_jacobian(model: Any, data: Any) -> FloatArray:
    """``ten_J`` as a dense (ntendon, nv) array, whatever MuJoCo's storage.

    MuJoCo >= 3.6 always stores it as CSR with the sparsity on the model
    (``model.ten_J_rownnz/rowadr/colind``); older versions store it dense, or as CSR packed
    into the same buffer with the sparsity on the data when ``mj_isSparse(model)``.
    """
    if hasattr(model, "ten_J_rownnz"):
        nnz, adr, col = model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind
    elif bool(mujoco.mj_isSparse(model)):
        nnz, adr, col = data.ten_J_rownnz, data.ten_J_rowadr, data.ten_J_colind
    else:
        return np.array(data.ten_J, dtype=np.float64).reshape(model.ntendon, model.nv)
    out = np.zeros((model.ntendon, model.nv))
    values, columns = np.ravel(data.ten_J), np.ravel(col)
    if not (model.ntendon and model.nv):
        return out
    if hasattr(mujoco, "mju_sparse2dense"):  # MuJoCo's own conversion, 4x faster than the loop
        mujoco.mju_sparse2dense(out, values, nnz, adr, columns)
        return out
    for i in range(model.ntendon):
        start, count = int(adr[i]), int(nnz[i])
        out[i, columns[start : start + count]] = values[start : start + count]
    return out


def jacobian_at(model: mujoco.MjModel, data: mujoco.MjData, qpos: FloatArray) -> FloatArray:
    """Dense ``ten_J`` at a full configuration ``qpos`` (nq,)."""
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    mujoco.mj_tendon(model, data)
    return tendon_jacobian(model, data)


def snap_entry(x: float) -> float:
    """A normalised entry: MuJoCo's round-off removed where a small fraction is within 1e-9."""
    if abs(x) <= ZERO_FRACTION:
        return 0.0
    near = Fraction(x).limit_denominator(SNAP_DENOMINATOR)
    return float(near) if abs(float(near) - x) <= ZERO_FRACTION * abs(x) else x


def spec_names(names: Sequence[str], kind: str) -> tuple[str, ...]:
    """MJCF names as spec names ``[A-Za-z][A-Za-z0-9_]*`` (other characters become ``_``)."""
    out = []
    for name in names:
        clean = re.sub(r"[^A-Za-z0-9_]", "_", name)
        out.append(clean if re.match(r"[A-Za-z]", clean) else f"{kind[0]}_{clean}")
    folded = [x.lower() for x in out]
    for raw, clean in zip(names, out, strict=True):
        if folded.count(clean.lower()) > 1:
            raise SpecError(
                f"MJCF {kind} names {', '.join(repr(n) for n in names)} clash as spec names "
                f"({clean!r} twice, ignoring case as SPICE does); rename {raw!r} in the model"
            )
    return tuple(out)


def file_name(path: Path) -> str:
    stem = re.sub(r"[^a-z0-9_-]+", "-", path.stem.lower()).strip("-")
    return stem or "imported"
