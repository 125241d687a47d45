"""The DC solution of a flattened board in numpy: modified nodal analysis, one linear circuit per
conduction state, and its first-order sensitivities.

Every diode is one of two linear companions (its conduction state): OFF, its reverse
saturation current and ngspice's ``gmin`` (``I = -Is + gmin V``); ON, the Shockley law with its
series resistance linearised at ``ON_CURRENT_A``. The op-amp macro-model is linear but for its
clamp diodes, so for one state pattern the whole board is a linear circuit ``A x = b``. A
diode's *margin* is how far its voltage lies on the side of its state:
``V - V0`` when ON, ``V0 - V`` when OFF, with ``V0`` the ON companion's zero-current voltage;
a pattern is consistent at a point when no margin is below ``-MARGIN_TOL_V`` (at a crossing's
dead zone, where the exponential diodes both carry nanoamperes, no pattern has all margins
strictly non-negative), and ``solve`` finds that pattern
by flipping the diodes whose margins are negative (Katzenelson's iteration; after
``SIMULTANEOUS_FLIPS`` rounds only the most violated one, which ends the cycles of flips that
interact).

Sensitivities: each board parameter changes some element values linearly (a resistor's ohms, a
source's volts or amperes; ``Derivative``). In one state ``dx/dp = A^-1 (db/dp - dA/dp x)``;
only the outputs and the margins are wanted, so they come by the adjoint: one solve of
``A^T w = c`` per output or margin, then ``w . (db/dp - dA/dp x)`` for every parameter.

The ON diode is a fixed companion, not the exponential: its voltage error (tens of millivolts
from 1 uA to 1 mA) sits inside an op-amp's loop and reaches the output divided by the
open-loop gain (microvolts); ``tests/test_linear_mc.py`` compares the result with ngspice.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, TypeAlias

import numpy as np
import numpy.typing as npt
from scipy import linalg, sparse

from resolver_circuits.spice.flat import GROUND, Element, ElementKind, Flat

__all__ = ["ON_CURRENT_A", "DcSystem", "Derivative", "ParameterStamps", "StateSolution"]

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]
GMIN_S = 1e-12
THERMAL_V = 0.0258642  # kT/q at ngspice's default 27 C
ON_CURRENT_A = 1e-4
MAX_FLIPS = 60
SIMULTANEOUS_FLIPS = 8
_Factors: TypeAlias = tuple[Any, "FloatArray", "FloatArray", "FloatArray"]  # LU, w, select, b_d
MARGIN_TOL_V = 1e-5  # 20 nA in an ON 1N4148: the dead zone at a crossing, not a flip


@dataclass(frozen=True, slots=True)
class Derivative:
    """How one board parameter moves the elements: element index -> d(value)/d(parameter)."""

    changes: tuple[tuple[int, float], ...]


@dataclass(frozen=True)
class StateSolution:
    """Output voltages (T, K) of K points in one state pattern, their sensitivities
    (P, T, K), and the diodes' margins (D, K) with their sensitivities (P, D, K)."""

    outputs_v: FloatArray
    doutputs_v: FloatArray
    margins_v: FloatArray
    dmargins_v: FloatArray


@dataclass(frozen=True)
class ParameterStamps:
    """Every parameter's dA/dp, stacked as (P n, n) sparse rows, and db/dp (P, n)."""

    da: sparse.csr_matrix
    db: FloatArray


class DcSystem:
    """The MNA system of a board in its testbench: supplies, driven inputs, loads.

    Args:
        flat: the flattened board (``spice.flat.flatten``).
        supplies: pin -> volts; inputs: the driven pins, in order; source_ohm: pin -> the
            series resistance of its source; loads_ohm: pin -> load to ground.
    """

    def __init__(
        self,
        flat: Flat,
        supplies: Mapping[str, float],
        inputs: Sequence[str],
        source_ohm: Mapping[str, float],
        loads_ohm: Mapping[str, float],
    ) -> None:
        bench = list(flat.elements)
        for pin, volts in supplies.items():
            bench.append(Element(ElementKind.VOLTAGE, f"vsup_{pin}", (pin, GROUND), volts))
        for pin in inputs:
            ohm = source_ohm.get(pin, 0.0)
            far = f"{pin}@src" if ohm > 0 else pin
            bench.append(Element(ElementKind.VOLTAGE, f"vin_{pin}", (far, GROUND), 0.0))
            if ohm > 0:
                bench.append(Element(ElementKind.RESISTOR, f"rsrc_{pin}", (far, pin), ohm))
        for pin, ohm in loads_ohm.items():
            bench.append(Element(ElementKind.RESISTOR, f"rload_{pin}", (pin, GROUND), ohm))
        self.elements = tuple(bench)
        nets = sorted({n for e in bench for n in e.nets if n != GROUND})
        self.net = {n: k for k, n in enumerate(nets)}
        branches = [
            k for k, e in enumerate(bench) if e.kind in (ElementKind.VOLTAGE, ElementKind.VCVS)
        ]
        self.branch = {k: len(nets) + j for j, k in enumerate(branches)}
        self.size = len(nets) + len(branches)
        self.input_rows = [self.branch[self._index(f"vin_{p}")] for p in inputs]
        self.diodes = [k for k, e in enumerate(bench) if e.kind is ElementKind.DIODE]
        self._incidence = self._diode_incidence()
        self._companions()
        self.matrix, self.rhs = self.stamp({k: e.value for k, e in enumerate(bench)})
        self._cache: dict[tuple[bytes, tuple[int, ...]], _Factors] = {}

    def _index(self, name: str) -> int:
        return next(k for k, e in enumerate(self.elements) if e.name == name)

    def row(self, net: str) -> int:
        return self.net[net.lower()]

    def _diode_incidence(self) -> FloatArray:
        inc = np.zeros((self.size, len(self.diodes)))
        for j, k in enumerate(self.diodes):
            anode, cathode = self.elements[k].nets
            if anode != GROUND:
                inc[self.net[anode], j] += 1.0
            if cathode != GROUND:
                inc[self.net[cathode], j] -= 1.0
        return inc

    def _companions(self) -> None:
        """Each diode's ON and OFF companions (conductance, current at zero volts)."""
        g_on, j_on, is_a = [], [], []
        for k in self.diodes:
            model = self.elements[k].diode
            assert model is not None
            nvt = model.n * THERMAL_V
            v_i = nvt * np.log1p(ON_CURRENT_A / model.is_a) + model.rs_ohm * ON_CURRENT_A
            g = 1.0 / (nvt / (ON_CURRENT_A + model.is_a) + model.rs_ohm)
            g_on.append(g + GMIN_S)
            j_on.append(ON_CURRENT_A - g * v_i)
            is_a.append(model.is_a)
        self.g_on, self.j_on = np.array(g_on), np.array(j_on)
        self.g_off, self.j_off = np.full(len(self.diodes), GMIN_S), -np.array(is_a)
        self.v0 = -self.j_on / np.where(self.g_on > 0, self.g_on, 1.0)

    def stamp(self, values: Mapping[int, float]) -> tuple[FloatArray, FloatArray]:
        """A and b of the linear elements with the given values (index -> value; a resistor's
        entry is its conductance when ``values`` are derivatives, see ``derivative_stamp``)."""
        a, b = np.zeros((self.size, self.size)), np.zeros(self.size)
        for k, value in values.items():
            self._stamp_one(a, b, k, value, conductance=False)
        return a, b

    def derivative_stamp(self, d: Derivative) -> tuple[FloatArray, FloatArray]:
        """dA/dp and db/dp of one parameter."""
        a, b = np.zeros((self.size, self.size)), np.zeros(self.size)
        for k, slope in d.changes:
            e = self.elements[k]
            if e.kind is ElementKind.RESISTOR:  # d(1/R)/dp = -(dR/dp) / R^2
                self._stamp_one(a, b, k, -slope / e.value**2, conductance=True)
            else:
                self._stamp_one(a, b, k, slope, conductance=False)
        return a, b

    def _stamp_one(
        self, a: FloatArray, b: FloatArray, k: int, value: float, conductance: bool
    ) -> None:
        e = self.elements[k]
        rows = [self.net[n] if n != GROUND else -1 for n in e.nets]
        if e.kind is ElementKind.RESISTOR:
            _conductance(a, rows[0], rows[1], value if conductance else 1.0 / value)
        elif e.kind is ElementKind.CURRENT:  # flows from the first net through it to the second
            _add(b, rows[0], -value)
            _add(b, rows[1], value)
        elif e.kind is ElementKind.VCCS:
            for r, sign_r in ((rows[0], 1.0), (rows[1], -1.0)):
                for c, sign_c in ((rows[2], 1.0), (rows[3], -1.0)):
                    if r >= 0 and c >= 0:
                        a[r, c] += sign_r * sign_c * value
        elif e.kind in (ElementKind.VOLTAGE, ElementKind.VCVS):
            self._stamp_branch(a, b, k, rows, value)

    def _stamp_branch(
        self, a: FloatArray, b: FloatArray, k: int, rows: list[int], value: float
    ) -> None:
        br = self.branch[k]
        for r, sign in ((rows[0], 1.0), (rows[1], -1.0)):
            if r >= 0:
                a[r, br] += sign
                a[br, r] += sign
        if self.elements[k].kind is ElementKind.VOLTAGE:
            b[br] += value
        else:  # V(n+) - V(n-) - gain (V(c+) - V(c-)) = 0
            for r, sign in ((rows[2], 1.0), (rows[3], -1.0)):
                if r >= 0:
                    a[br, r] -= sign * value

    def state_matrix(self, on: BoolArray) -> tuple[FloatArray, FloatArray]:
        """A and the diodes' share of b for one pattern (D,)."""
        g = np.where(on, self.g_on, self.g_off)
        j = np.where(on, self.j_on, self.j_off)
        return self.matrix + (self._incidence * g) @ self._incidence.T, -self._incidence @ j

    def margins(self, x: FloatArray, on: BoolArray) -> FloatArray:
        """Each diode's margin (D, K) at solutions x (n, K) in pattern ``on`` (D,) or (D, K)."""
        v = self._incidence.T @ x
        side = np.where(on, 1.0, -1.0)
        return side.reshape(len(self.diodes), -1) * (v - self.v0[:, None])

    def rhs_of(self, inputs_v: FloatArray) -> FloatArray:
        """b of the linear elements at K points (inputs (K, inputs)) -> (n, K)."""
        b = np.repeat(self.rhs[:, None], len(inputs_v), axis=1)
        for j, row in enumerate(self.input_rows):
            b[row] += inputs_v[:, j]
        return b

    def solve(self, inputs_v: FloatArray) -> tuple[FloatArray, BoolArray, BoolArray]:
        """The consistent pattern at each of K points: solutions (n, K), patterns (D, K) and
        whether each point converged (K,)."""
        count = len(inputs_v)
        on = np.zeros((len(self.diodes), count), dtype=bool)
        x = np.zeros((self.size, count))
        done = np.zeros(count, dtype=bool)
        b = self.rhs_of(inputs_v)
        for step in range(MAX_FLIPS):
            todo = np.flatnonzero(~done)
            if not len(todo):
                break
            for pattern, cols in _groups(on[:, todo]):
                a, bd = self.state_matrix(pattern)
                pts = todo[cols]
                x[:, pts] = np.linalg.solve(a, b[:, pts] + bd[:, None])
            m = self.margins(x[:, todo], on[:, todo])
            bad = m < -MARGIN_TOL_V
            done[todo[~bad.any(axis=0)]] = True
            if step >= SIMULTANEOUS_FLIPS:  # cycling: flip the most violated diode only
                bad = bad & (m == m.min(axis=0))
            on[:, todo] ^= bad
        return x, on, done

    def parameter_stamps(self, derivatives: Sequence[Derivative]) -> ParameterStamps:
        """dA/dp (sparse, stacked) and db/dp of every parameter, stamped once."""
        rows, cols, vals = [], [], []
        db = np.zeros((len(derivatives), self.size))
        for p, d in enumerate(derivatives):
            a, db[p] = self.derivative_stamp(d)
            r, c = np.nonzero(a)
            rows.append(r + p * self.size)
            cols.append(c)
            vals.append(a[r, c])
        shape = (len(derivatives) * self.size, self.size)
        cat = (np.concatenate(v) if v else np.zeros(0) for v in (rows, cols, vals))
        r_all, c_all, v_all = cat
        return ParameterStamps(sparse.csr_matrix((v_all, (r_all, c_all)), shape=shape), db)

    def sensitivities(
        self, inputs_v: FloatArray, on: BoolArray, stamps: ParameterStamps, outputs: Sequence[int]
    ) -> StateSolution:
        """The outputs (rows ``outputs``) and margins at K points in one pattern ``on`` (D,)
        and their sensitivities, by the adjoint: ``dq/dp = w_q . (db/dp - dA/dp x)`` with
        ``A^T w_q`` the selector of quantity q."""
        lu, w, select, bd = self._factors(on, tuple(outputs))
        x = linalg.lu_solve(lu, self.rhs_of(inputs_v) + bd[:, None], check_finite=False)
        count = len(stamps.db)
        r = stamps.db[:, :, None] - (stamps.da @ x).reshape(count, self.size, -1)
        dq = np.matmul(w.T, r)  # (P, T + D, K)
        q = select @ x
        q[len(outputs) :] -= (np.where(on, 1.0, -1.0) * self.v0)[:, None]
        t = len(outputs)
        return StateSolution(q[:t], dq[:, :t], q[t:], dq[:, t:])

    def _factors(self, on: BoolArray, outputs: tuple[int, ...]) -> _Factors:
        """A pattern's LU, adjoint solutions and selector (they do not depend on the point;
        kept for the other points in the same pattern)."""
        key = (on.tobytes(), outputs)
        if key not in self._cache:
            a, bd = self.state_matrix(on)
            lu = linalg.lu_factor(a, check_finite=False)
            side = np.where(on, 1.0, -1.0)
            select = np.vstack(
                [np.eye(self.size)[list(outputs)], side[:, None] * self._incidence.T]
            )
            w = linalg.lu_solve(lu, select.T, trans=1, check_finite=False)  # (n, T + D)
            self._cache[key] = (lu, w, select, bd)
        return self._cache[key]


def _conductance(a: FloatArray, i: int, j: int, g: float) -> None:
    if i >= 0:
        a[i, i] += g
    if j >= 0:
        a[j, j] += g
    if i >= 0 and j >= 0:
        a[i, j] -= g
        a[j, i] -= g


def _add(b: FloatArray, i: int, value: float) -> None:
    if i >= 0:
        b[i] += value


def _groups(on: BoolArray) -> list[tuple[BoolArray, npt.NDArray[np.intp]]]:
    """The distinct patterns among columns of ``on`` and the columns of each."""
    where: dict[bytes, list[int]] = {}
    for k, packed in enumerate(np.packbits(on.T, axis=1)):
        where.setdefault(packed.tobytes(), []).append(k)
    return [(on[:, found[0]], np.array(found, dtype=np.intp)) for found in where.values()]
