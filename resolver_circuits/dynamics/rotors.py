"""Rotors and tendons, eqs. (2)-(5): spools, gears, reflected inertia and damping, tensions.

Notation of the paper: B^T is the n x (n+1) structure matrix (rows = joints in the paper's
order, columns = tendons), R = diag(radii), R_m = diag(r_m / n_gear), J_m = diag(j_m),
C_m = diag(c_m). Tendon displacements s = B R theta (3.b), rotor angles R_m theta_m = B R theta.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from resolver_circuits.errors import SpecError

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class Rotors:
    """Motor-spool data of eq. (2.a), one entry per tendon.

    Attributes:
        spool_radius_m: r_m, radius of the spool the tendon winds on.
        gear_ratio: n_i = r_g / r_p >= 1 of the reducer between motor and spool.
        rotor_inertia_kg_m2: j_m, rotor (plus gear) inertia seen at the motor shaft.
        viscous_friction_nm_s_per_rad: c_m, viscous friction at the motor shaft.
    """

    spool_radius_m: tuple[float, ...]
    gear_ratio: tuple[float, ...]
    rotor_inertia_kg_m2: tuple[float, ...]
    viscous_friction_nm_s_per_rad: tuple[float, ...]

    def __post_init__(self) -> None:
        fields = {
            "spool_radius_m": self.spool_radius_m,
            "gear_ratio": self.gear_ratio,
            "rotor_inertia_kg_m2": self.rotor_inertia_kg_m2,
            "viscous_friction_nm_s_per_rad": self.viscous_friction_nm_s_per_rad,
        }
        lengths = {name: len(values) for name, values in fields.items()}
        if len(set(lengths.values())) != 1:
            raise SpecError(f"rotor fields need one value per tendon each, got lengths {lengths}")
        for name, values in fields.items():
            if not all(np.isfinite(v) for v in values):
                raise SpecError(f"rotors.{name} = {list(values)} must be finite numbers")
        if min(self.spool_radius_m) <= 0 or min(self.gear_ratio) < 1:
            raise SpecError(
                f"rotors need spool_radius_m > 0 and gear_ratio >= 1, got "
                f"{list(self.spool_radius_m)} and {list(self.gear_ratio)}"
            )
        if min(self.rotor_inertia_kg_m2) < 0 or min(self.viscous_friction_nm_s_per_rad) < 0:
            raise SpecError("rotor inertia and viscous friction must be >= 0")

    @classmethod
    def identical(
        cls,
        n_tendons: int,
        spool_radius_m: float,
        gear_ratio: float,
        inertia: float,
        friction: float,
    ) -> Rotors:
        """The same motor on every tendon (inertia in kg*m^2, friction in N*m*s/rad)."""
        return cls(
            (spool_radius_m,) * n_tendons,
            (gear_ratio,) * n_tendons,
            (inertia,) * n_tendons,
            (friction,) * n_tendons,
        )

    @property
    def n_tendons(self) -> int:
        """Number of tendons (motors)."""
        return len(self.spool_radius_m)

    @property
    def effective_radius_m(self) -> FloatArray:
        """Diagonal of R_m: r_m / n per tendon (m)."""
        return np.asarray(
            np.asarray(self.spool_radius_m, dtype=np.float64) / np.asarray(self.gear_ratio)
        )


@dataclass(frozen=True, slots=True)
class Transmission:
    """Structure matrix, pulley radii and rotors: everything between motors and joints.

    Attributes:
        structure: B^T, shape (n, n+1), rows = joints in the paper's order.
        radii_m: Pulley radius per joint row (diagonal of R), shape (n,).
        rotors: The n+1 motor-spool systems.
        tendon_jacobian: B R, (n+1, n): s = B R theta (3.b); derived.
        motor_jacobian: R_m^-1 B R, (n+1, n): theta_m = R_m^-1 B R theta; derived.
        reflected_inertia_kg_m2: M~ = R^T B^T R_m^-1 J_m R_m^-1 B R (eq. 5); derived.
        reflected_damping_nm_s: C~_m = R^T B^T R_m^-1 C_m R_m^-1 B R (eq. 5); derived.
    """

    structure: FloatArray
    radii_m: FloatArray
    rotors: Rotors
    tendon_jacobian: FloatArray = field(init=False, repr=False, compare=False)
    motor_jacobian: FloatArray = field(init=False, repr=False, compare=False)
    reflected_inertia_kg_m2: FloatArray = field(init=False, repr=False, compare=False)
    reflected_damping_nm_s: FloatArray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        n, m = self.structure.shape
        if m != n + 1 or self.radii_m.shape != (n,) or self.rotors.n_tendons != m:
            raise SpecError(
                f"need structure (n, n+1), radii (n,) and n+1 rotors; got structure "
                f"{self.structure.shape}, radii {self.radii_m.shape}, "
                f"{self.rotors.n_tendons} rotors"
            )
        if min(self.radii_m) <= 0:
            raise SpecError(f"pulley radii must be > 0, got {self.radii_m.tolist()}")
        tendon_jac = self.structure.T * self.radii_m[np.newaxis, :]
        motor_jac = tendon_jac / self.rotors.effective_radius_m[:, np.newaxis]
        inertia = np.asarray(self.rotors.rotor_inertia_kg_m2)
        friction = np.asarray(self.rotors.viscous_friction_nm_s_per_rad)
        derived = {
            "tendon_jacobian": tendon_jac,
            "motor_jacobian": motor_jac,
            "reflected_inertia_kg_m2": motor_jac.T @ (inertia[:, None] * motor_jac),
            "reflected_damping_nm_s": motor_jac.T @ (friction[:, None] * motor_jac),
        }
        for name, value in derived.items():
            object.__setattr__(self, name, value)


def transmission(structure: FloatArray, radii_m: FloatArray, rotors: Rotors) -> Transmission:
    """Build a :class:`Transmission` from array-likes (copied to float arrays)."""
    return Transmission(
        np.array(structure, dtype=float), np.array(radii_m, dtype=float).reshape(-1), rotors
    )


def joint_torques(trans: Transmission, tensions_n: FloatArray) -> FloatArray:
    """tau = R^T B^T F (3.a); works on (n+1,) or (N, n+1) tensions."""
    return np.asarray(tensions_n @ trans.tendon_jacobian)


def motor_torques(trans: Transmission, tensions_n: FloatArray) -> FloatArray:
    """xi = R_m F: motor torques (N*m) that produce commanded tensions F when the rotors are
    taken as massless (the resolver output of Section 6, before rotor effects)."""
    return np.asarray(tensions_n * trans.rotors.effective_radius_m)


def actual_tensions(
    trans: Transmission, xi_nm: FloatArray, theta_ddot: FloatArray, theta_dot: FloatArray
) -> FloatArray:
    """Eq. (4): F = R_m^-1 [xi - J_m R_m^-1 B R theta'' - C_m R_m^-1 B R theta'].

    Works row-wise on (N, ...) arrays too. Units: N*m, rad/s^2, rad/s -> N.
    """
    jac_t = trans.motor_jacobian.T
    rotor = trans.rotors
    inertia = np.asarray(rotor.rotor_inertia_kg_m2) * (theta_ddot @ jac_t)
    friction = np.asarray(rotor.viscous_friction_nm_s_per_rad) * (theta_dot @ jac_t)
    return np.asarray((xi_nm - inertia - friction) / rotor.effective_radius_m)


def plant_acceleration(
    mass: FloatArray,
    bias: FloatArray,
    trans: Transmission,
    xi_nm: FloatArray,
    theta_dot: FloatArray,
) -> FloatArray:
    """Solve eq. (5) for theta'': (M + M~) theta'' + C~ theta' + h = R^T B^T R_m^-1 xi.

    Args:
        mass: M(theta), (n, n).
        bias: h(theta, theta'), (n,).
        trans: The transmission.
        xi_nm: Motor torques, (n+1,).
        theta_dot: Joint rates, (n,).
    """
    drive = (xi_nm / trans.rotors.effective_radius_m) @ trans.tendon_jacobian
    rhs = drive - trans.reflected_damping_nm_s @ theta_dot - bias
    return np.asarray(np.linalg.solve(mass + trans.reflected_inertia_kg_m2, rhs))
