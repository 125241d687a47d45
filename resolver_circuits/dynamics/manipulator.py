"""The open-loop chain of eq. (1) from MuJoCo: M(theta) and h(theta, theta').

The manipulator is an MJCF file; gravity is off (the paper's eq. 1) unless asked for. Only the
rigid chain is kept: the armature and damping of tendons and actuators (the rotors, eqs. 2-5)
are zeroed, since the transmission adds them as M~ and C~. Joint damping and springs and
tendon springs stay, as passive forces in h.

Joint vectors here are in the paper's order, one entry per row of the structure matrix (e.g.
``("q3", "q2", "q1")`` for tau = (tau_3, tau_2, tau_1)); the mapping to MuJoCo's dof order is
by joint name and is kept in :class:`Manipulator`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import NDArray

from resolver_circuits.errors import SpecError
from resolver_circuits.textfiles import read_text

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class Manipulator:
    """An MJCF manipulator with hinge joints only, viewed in the paper's joint order.

    Attributes:
        xml: The MJCF text the model was compiled from (kept so variants can be built).
        joints: Joint names in the paper's order (rows of the structure matrix).
        dof_index: MuJoCo dof index of each joint in ``joints``.
        model: The compiled MuJoCo model, gravity forced to zero.
        scratch: A MuJoCo data buffer used only as scratch space by the functions below.
    """

    xml: str
    joints: tuple[str, ...]
    dof_index: tuple[int, ...]
    model: mujoco.MjModel = field(repr=False, compare=False)
    scratch: mujoco.MjData = field(repr=False, compare=False)

    @property
    def n_joints(self) -> int:
        """Number of joints n."""
        return len(self.joints)


def manipulator_from_xml(
    xml: str, joints: tuple[str, ...] | None = None, gravity: bool = False
) -> Manipulator:
    """Compile MJCF text into a :class:`Manipulator` (gravity set to zero, as in eq. 1).

    Args:
        xml: MJCF text. Every joint must be a hinge.
        joints: Joint names in the paper's order; default: MuJoCo's order reversed, so the
            base joint q1 comes last as in tau = (tau_n, ..., tau_1).
        gravity: keep the model's gravity (h then holds the gravity torques).

    Returns:
        The manipulator.

    Raises:
        SpecError: The MJCF does not compile, has a non-hinge joint, or a name is unknown.
    """
    try:
        model = mujoco.MjModel.from_xml_string(xml)
    except ValueError as exc:
        first_line = str(exc).strip().splitlines()[0] if str(exc).strip() else "unknown error"
        raise SpecError(f"MJCF does not compile: {first_line}") from exc
    return _manipulator(xml, model, joints, gravity)


def rigid_chain(model: mujoco.MjModel, gravity: bool) -> None:
    """Strip a compiled model to eq. (1): no rotor armature or damping, gravity as asked."""
    if not gravity:
        model.opt.gravity[:] = 0.0
    model.tendon_armature[:] = 0.0
    model.tendon_damping[:] = 0.0
    for name in ("actuator_armature", "actuator_damping"):
        if hasattr(model, name):  # MuJoCo >= 4
            getattr(model, name)[:] = 0.0


def _manipulator(
    xml: str,
    model: mujoco.MjModel,
    joints: tuple[str, ...] | None,
    gravity: bool,
    passive: tuple[str, ...] = (),
) -> Manipulator:
    rigid_chain(model, gravity)
    every = tuple(mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(model.njnt))
    names = tuple(name for name in every if name not in passive)
    for j, name in enumerate(every):
        if name in names and model.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE:
            raise SpecError(f"joint {name!r} is not a hinge; the torque model needs hinges only")
    order = tuple(reversed(names)) if joints is None else tuple(joints)
    unknown = [name for name in order if name not in names]
    if unknown or len(set(order)) != len(order) or len(order) != len(names):
        raise SpecError(
            f"joints {list(order)} must name each MJCF joint {list(names)} exactly once"
        )
    names = every
    dof_index = tuple(int(model.jnt_dofadr[names.index(name)]) for name in order)
    return Manipulator(xml, order, dof_index, model, mujoco.MjData(model))


def load_manipulator(
    path: str | Path,
    joints: tuple[str, ...] | None = None,
    gravity: bool = False,
    passive: tuple[str, ...] = (),
) -> Manipulator:
    """Load an MJCF file (its assets and includes relative to it); see
    :func:`manipulator_from_xml`. ``passive`` joints are no rows: the torque model holds them
    at ``qpos0`` (joints the imported tendons cross that are accepted as no rows, and joints
    that follow a row through an ``<equality><joint>``).

    Raises:
        SpecError: The file cannot be read or the model is unusable.
    """
    xml = read_text(path, "MJCF file", SpecError)
    try:
        model = mujoco.MjModel.from_xml_path(str(path))
    except ValueError as exc:
        first_line = str(exc).strip().splitlines()[0] if str(exc).strip() else "unknown error"
        raise SpecError(f"MJCF does not compile: {first_line}") from exc
    return _manipulator(xml, model, joints, gravity, passive)


def _set_state(manip: Manipulator, theta: FloatArray, theta_dot: FloatArray) -> None:
    data = manip.scratch
    index = list(manip.dof_index)
    data.qpos[index] = theta
    data.qvel[index] = theta_dot


def dynamics_terms(
    manip: Manipulator, theta_rad: FloatArray, theta_dot_rad_s: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """M(theta) and h(theta, theta') of eq. (1), in the paper's joint order.

    Args:
        manip: The manipulator.
        theta_rad: Joint angles, shape (n,).
        theta_dot_rad_s: Joint rates, shape (n,).

    Returns:
        ``(M, h)``: inertia matrix (n, n) in kg*m^2 and the torques (n,) in N*m the drive must
        balance: Coriolis/centrifugal (and gravity, when kept) minus the passive joint and
        tendon-spring forces (``qfrc_bias - qfrc_passive``).
    """
    model, data = manip.model, manip.scratch
    _set_state(manip, theta_rad, theta_dot_rad_s)
    mujoco.mj_fwdPosition(model, data)
    mujoco.mj_fwdVelocity(model, data)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    rows, columns = _block(manip.dof_index)
    index = columns[0]
    return full[rows, columns], np.array(data.qfrc_bias[index] - data.qfrc_passive[index])


@functools.cache
def _block(dof_index: tuple[int, ...]) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """``np.ix_`` of the joints' dofs, once per manipulator (the closed loop asks every step)."""
    rows, columns = np.ix_(dof_index, dof_index)
    return rows, columns


def mass_matrix(manip: Manipulator, theta_rad: FloatArray) -> FloatArray:
    """M(theta) of eq. (1), (n, n) in kg*m^2, in the paper's joint order."""
    mass, _ = dynamics_terms(manip, theta_rad, np.zeros(manip.n_joints))
    return mass
