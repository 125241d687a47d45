"""``ChosenParts``: what the part choice (``validation.choose``) decides for a board, an op-amp
family and grade and a resistor family, and the circuit options that order them."""

from __future__ import annotations

from dataclasses import dataclass, replace

from resolver_circuits.circuit.options import CircuitOptions
from resolver_circuits.errors import CircuitError
from resolver_circuits.parts.opamps import find_grade
from resolver_circuits.parts.passives import RESISTORS
from resolver_circuits.parts.types import OpAmpKey


@dataclass(frozen=True, slots=True)
class ChosenParts:
    """What the part choice decides: an op-amp family and grade, and a resistor family."""

    opamp: OpAmpKey
    grade: str
    resistors: str

    def __post_init__(self) -> None:
        family, grade = find_grade(self.grade)
        if family.key != self.opamp or grade.name != self.grade:
            raise CircuitError(f"op-amp grade {self.grade!r} is not a {self.opamp} grade")
        if self.resistors not in RESISTORS:
            known = ", ".join(RESISTORS)
            raise CircuitError(f"resistor family {self.resistors!r}; expected one of {known}")

    @property
    def label(self) -> str:
        return f"{self.grade} + {self.resistors}"

    def options(self, base: CircuitOptions) -> CircuitOptions:
        """``base`` with these parts (the resistor tolerance is the family's)."""
        return replace(
            base,
            opamp=self.opamp,
            opamp_grade=self.grade,
            resistor_family=self.resistors,
            resistor_tolerance_pct=RESISTORS[self.resistors].tolerance_pct,
        )

    @classmethod
    def of(cls, options: CircuitOptions) -> ChosenParts:
        """The parts a build's options name."""
        return cls(options.opamp, options.grade.name, options.resistors.key)
