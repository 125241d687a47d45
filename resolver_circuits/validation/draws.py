"""Boards drawn from the datasheet limits: the parameters that vary, their distributions and
their worst-case ranges (pure; the ngspice runs are ``validation.montecarlo``).

Every varying quantity of a board is one ``Parameter``: a resistor's relative deviation (its
tolerance and its TCR at the board's temperature), an op-amp section's offset and its two input
bias currents, a diode's reverse leakage. A board is a temperature and one value per parameter.

Draw model (``draw_values``), with ``u`` a unit deviate on [-1, 1] from the ``Distribution``:

* temperature uniform in the range (``--temperature MIN,MAX``);
* resistor: ``(1 + tol*u1) * (1 + tcr*u2*(T - 25)) - 1`` with the tolerance and TCR of the part
  the BOM orders (the chosen family; a series trim's looser part, ``hardware.physical``);
* offset: ``Vos25*u1 + drift*u2*(T - 25)``, ``Vos25`` the grade's 25 C maximum and ``drift``
  the bound its full-range maximum implies (``OpAmpGrade.offset_drift_bound_v_per_k``), so the
  offset stays within the datasheet's full-range maximum at every temperature of the range;
* bias currents: ``Ib_max(T)*u`` per input (``OpAmpGrade.bias_current_bound_a``);
* diode leakage: ``I_R,max(T)*|u|`` (``Leakage.at``), flowing cathode to anode.

``UNIFORM`` (the default) spreads ``u`` evenly up to the datasheet maximum: no part is assumed
better than its guarantee, which is pessimistic for real lots. ``NORMAL`` takes the datasheet
maximum as 3 sigma and truncates there (the usual reading of a production-tested limit).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from resolver_circuits.circuit.drawn_board import DrawnBoard, SectionValues
from resolver_circuits.circuit.model import Circuit, PartKind
from resolver_circuits.circuit.options import CircuitOptions
from resolver_circuits.circuit.ordering import resistor_part_family, resistor_tolerances
from resolver_circuits.errors import InputError
from resolver_circuits.parts.diodes import D1N4148
from resolver_circuits.parts.opamps import opamp
from resolver_circuits.parts.passives import ResistorFamily
from resolver_circuits.parts.types import OpAmpFamily, OpAmpGrade

FloatArray = npt.NDArray[np.float64]
ROOM_C = 25.0


class Distribution(enum.Enum):
    """How a part's deviation is spread within its datasheet limit."""

    UNIFORM = "uniform"
    NORMAL = "normal"

    def deviates(self, rng: np.random.Generator, count: int) -> FloatArray:
        """``count`` unit deviates on [-1, 1]."""
        if self is Distribution.UNIFORM:
            return rng.uniform(-1.0, 1.0, count)
        return np.clip(rng.normal(0.0, 1.0 / 3.0, count), -1.0, 1.0)


class ParameterKind(enum.Enum):
    """What one board parameter is."""

    RESISTOR = "resistor"
    OFFSET = "offset"
    BIAS_P = "bias+"
    BIAS_N = "bias-"
    LEAKAGE = "leakage"


@dataclass(frozen=True, slots=True)
class Parameter:
    """One varying quantity of a board and its worst-case range over the temperature range
    (relative for resistors, volts for offsets, amperes for currents); a resistor also carries
    the tolerance and TCR of the part the BOM orders for it (relative, per kelvin)."""

    kind: ParameterKind
    designator: str
    low: float
    high: float
    tolerance: float = 0.0
    tcr_per_k: float = 0.0


@dataclass(frozen=True, slots=True)
class BoardSetup:
    """What boards are drawn from: the parts and the ambient temperature range."""

    family: OpAmpFamily
    grade: OpAmpGrade
    resistors: ResistorFamily
    temperature_c: tuple[float, float]
    distribution: Distribution = Distribution.UNIFORM

    def __post_init__(self) -> None:
        low, high = self.temperature_c
        if not low <= high:
            raise InputError(
                f"temperature range {low:g},{high:g} C is inverted; give MIN,MAX with MIN <= MAX"
            )

    @classmethod
    def of(
        cls,
        options: CircuitOptions,
        temperature_c: tuple[float, float],
        distribution: Distribution = Distribution.UNIFORM,
    ) -> BoardSetup:
        """The setup of a circuit's options (family, grade, resistor family)."""
        family = opamp(options.opamp)
        return cls(family, options.grade, options.resistors, temperature_c, distribution)

    @property
    def rated(self) -> bool:
        """Whether the grade is specified over the whole temperature range."""
        return all(self.grade.rated_at(t) for t in self.temperature_c)

    @property
    def label(self) -> str:
        """``TL074BC + thin-0.1-25``: the parts, for reports."""
        return f"{self.grade.name} + {self.resistors.key}"


def parameters(circuit: Circuit, setup: BoardSetup) -> tuple[Parameter, ...]:
    """Every board parameter of a circuit, with its range at the worst temperature."""
    far_k = max(abs(t - ROOM_C) for t in setup.temperature_c)
    hot_c = setup.temperature_c[1]
    offset = (setup.grade.offset_v.worst or 0.0) + setup.grade.offset_drift_bound_v_per_k * far_k
    bias = setup.grade.bias_current_bound_a(hot_c, setup.family.bias_doubling_k)
    leak = D1N4148.leakage.at(hot_c)
    found = []
    for designator, (tol, tcr) in resistor_limits(circuit).items():
        spread = (1.0 + tol) * (1.0 + tcr * far_k) - 1.0
        found.append(Parameter(ParameterKind.RESISTOR, designator, -spread, spread, tol, tcr))
    for section in (s for s in circuit.sections if s.stage is not None):
        found += [
            Parameter(ParameterKind.OFFSET, section.designator, -offset, offset),
            Parameter(ParameterKind.BIAS_P, section.designator, -bias, bias),
            Parameter(ParameterKind.BIAS_N, section.designator, -bias, bias),
        ]
    found += [
        Parameter(ParameterKind.LEAKAGE, p.designator, 0.0, leak)
        for p in circuit.parts_of(PartKind.DIODE)
    ]
    return tuple(found)


def resistor_limits(circuit: Circuit) -> dict[str, tuple[float, float]]:
    """Resistor designator -> (tolerance, TCR per kelvin) of the part the BOM orders for it:
    the circuit's family, or a looser one for a series trim (``hardware.physical``)."""
    limits = {}
    for designator, tol_pct in resistor_tolerances(circuit).items():
        family = resistor_part_family(circuit, tol_pct, circuit.part(designator).ohm)
        limits[designator] = (family.tolerance_pct / 100.0, family.tcr_ppm_per_k * 1e-6)
    return limits


def draw_values(
    params: tuple[Parameter, ...], setup: BoardSetup, rng: np.random.Generator
) -> tuple[float, FloatArray]:
    """One board: (temperature in C, one value per parameter), drawn as the module says."""
    temperature = float(rng.uniform(*setup.temperature_c))
    u1 = setup.distribution.deviates(rng, len(params))
    u2 = setup.distribution.deviates(rng, len(params))
    values = values_of(params, setup, np.array([temperature]), u1[None, :], u2[None, :])
    return temperature, values[0]


def values_of(
    params: tuple[Parameter, ...],
    setup: BoardSetup,
    temperature_c: FloatArray,
    u1: FloatArray,
    u2: FloatArray,
) -> FloatArray:
    """Boards' values (B, P) from their temperatures (B,) and unit deviates (B, P), as the
    module says (``draw_values`` is one board; ``validation.linear_mc`` draws many)."""
    dt_k = (temperature_c - ROOM_C)[:, None]
    tol = np.array([p.tolerance for p in params])
    tcr = np.array([p.tcr_per_k for p in params])
    offset_25 = setup.grade.offset_v.worst or 0.0
    drift = setup.grade.offset_drift_bound_v_per_k
    doubling = setup.family.bias_doubling_k
    bias = np.array([setup.grade.bias_current_bound_a(t, doubling) for t in temperature_c])
    leak = np.array([D1N4148.leakage.at(t) for t in temperature_c])[:, None]
    kinds = np.array([p.kind.value for p in params])
    values = np.zeros(u1.shape)
    r = kinds == ParameterKind.RESISTOR.value
    values[:, r] = (1.0 + tol[r] * u1[:, r]) * (1.0 + tcr[r] * u2[:, r] * dt_k) - 1.0
    o = kinds == ParameterKind.OFFSET.value
    values[:, o] = offset_25 * u1[:, o] + drift * u2[:, o] * dt_k
    b = (kinds == ParameterKind.BIAS_P.value) | (kinds == ParameterKind.BIAS_N.value)
    values[:, b] = bias[:, None] * u1[:, b]
    d = kinds == ParameterKind.LEAKAGE.value
    values[:, d] = leak * np.abs(u1[:, d])
    return values


def board_of(
    circuit: Circuit, params: tuple[Parameter, ...], values: FloatArray, temperature_c: float
) -> DrawnBoard:
    """The ``DrawnBoard`` of one value per parameter."""
    resistors: dict[str, float] = {}
    sections: dict[str, list[float]] = {}
    leakage: dict[str, float] = {}
    slot = {ParameterKind.OFFSET: 0, ParameterKind.BIAS_P: 1, ParameterKind.BIAS_N: 2}
    for param, value in zip(params, values.tolist(), strict=True):
        if param.kind is ParameterKind.RESISTOR:
            resistors[param.designator] = circuit.part(param.designator).ohm * (1.0 + value)
        elif param.kind is ParameterKind.LEAKAGE:
            leakage[param.designator] = value
        else:
            sections.setdefault(param.designator, [0.0, 0.0, 0.0])[slot[param.kind]] = value
    return DrawnBoard(
        temperature_c,
        resistors,
        {name: SectionValues(*v) for name, v in sections.items()},
        leakage,
    )


def draw_board(circuit: Circuit, setup: BoardSetup, seed: np.random.SeedSequence) -> DrawnBoard:
    """One board drawn with its own seed (``numpy.random.SeedSequence``)."""
    params = parameters(circuit, setup)
    temperature, values = draw_values(params, setup, np.random.default_rng(seed))
    return board_of(circuit, params, values, temperature)
