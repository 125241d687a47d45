"""The types of the parts catalogue: datasheet limits, op-amp families, grades, packages.

Typical figures drive the typical SPICE model; guaranteed limits (``Limit.worst``, the
``OutputSwing`` table, the grades' offsets and bias currents) are what a board built from the
BOM can be held to.
"""

from __future__ import annotations

from dataclasses import dataclass

from resolver_circuits.errors import SpecError


@dataclass(frozen=True, slots=True)
class Limit:
    """A datasheet parameter: its typical value and its guaranteed bound.

    ``worst`` is the datasheet maximum for an error (offset, bias current) and the minimum for a
    merit (gain, slew rate); None where the datasheet guarantees nothing.
    """

    typ: float
    worst: float | None = None


@dataclass(frozen=True, slots=True)
class OutputSwing:
    """The guaranteed output swing into a load: the output reaches within ``headroom_v`` of
    each rail (+-15 V supplies) when loaded by ``load_ohm`` or more."""

    load_ohm: float
    headroom_v: float


@dataclass(frozen=True, slots=True)
class OpAmpGrade:
    """One orderable grade of a family (the part the BOM names).

    Attributes:
        name: the grade's part name, e.g. ``TL074BC``.
        quad_mpn: the orderable quad part (reel, SOIC-14), e.g. ``TL074BCDR``.
        dual_mpn: the orderable dual part (SOIC-8).
        offset_v: |V_OS| at 25 C: typical and datasheet maximum.
        offset_full_range_v: maximum |V_OS| over the grade's temperature range.
        bias_current_a: input bias current at 25 C: typical and maximum.
        bias_current_hot_a: maximum input bias current over the temperature range.
        temperature_c: the specified (min, max) ambient temperature.
        source: where the figures come from.
    """

    name: str
    quad_mpn: str | None
    dual_mpn: str | None
    offset_v: Limit
    offset_full_range_v: float
    bias_current_a: Limit
    bias_current_hot_a: float
    temperature_c: tuple[float, float]
    source: str


@dataclass(frozen=True, slots=True)
class Package:
    """A package's pins: per section (non-inverting in, inverting in, output), then power."""

    sections: tuple[tuple[int, int, int], ...]
    v_plus: int
    v_minus: int
    footprint: str


QUAD = Package(
    ((3, 2, 1), (5, 6, 7), (10, 9, 8), (12, 13, 14)), 4, 11, "Package_SO:SOIC-14_3.9x8.7mm_P1.27mm"
)
DUAL = Package(((3, 2, 1), (5, 6, 7)), 8, 4, "Package_SO:SOIC-8_3.9x4.9mm_P1.27mm")
"""The industry-standard quad and dual op-amp pinouts (TL074/TL072, OPA4277/OPA2277,
OPA4140/OPA2140 alike: TI SLOS080, SBOS079, SBOS498 pin configuration tables)."""
PACKAGES = {"quad": QUAD, "dual": DUAL}
"""The pinout of each ``CircuitOptions.package``."""


@dataclass(frozen=True, slots=True)
class OpAmpFamily:
    """One op-amp family: typical and guaranteed figures at 25 C, +-15 V, and its grades.

    Attributes:
        key: the registry name (``tl07x``), used on the command line and in specs.
        title: what it is, for people.
        quad: the quad part family (four sections), e.g. ``TL074``; None if simulation only.
        dual: the dual part family, e.g. ``TL072``.
        quad_symbol, dual_symbol: KiCad library symbols (standard pinouts, see ``QUAD``).
        open_loop_gain: DC open-loop gain A_ol, V/V (typical; ``worst`` the minimum).
        gbw_hz: gain-bandwidth product, typical (``inf``: no pole).
        slew_rate_v_per_s: slew rate, typical (``inf``: none; ``worst`` the minimum).
        headroom_v: typical distance of the output from either rail, 10 kOhm load.
        swing: guaranteed headroom by load, lightest load first.
        short_circuit_a: typical output short-circuit current (None: not specified).
        offset_v: typical input offset of the default grade (the typical SPICE model's).
        offset_drift_v_per_k: typical offset drift (no datasheet maximum unless ``worst``).
        bias_current_a: typical input bias current.
        output_resistance_ohm: open-loop output resistance (an assumption, see ``source``).
        input_resistance_ohm: differential input resistance (``inf``: none).
        grades: the orderable grades, cheapest first.
        dc_goal_pct_fs: the DC error a circuit built with it must meet, % of full scale.
        source: where the figures come from.
        manufacturer: who makes the grades (empty for a simulation-only family).
    """

    key: str
    title: str
    quad: str | None
    dual: str | None
    quad_symbol: str
    dual_symbol: str
    open_loop_gain: Limit
    gbw_hz: float
    slew_rate_v_per_s: Limit
    headroom_v: float
    swing: tuple[OutputSwing, ...]
    short_circuit_a: float | None
    offset_v: float
    offset_drift_v_per_k: Limit
    bias_current_a: float
    output_resistance_ohm: float
    input_resistance_ohm: float
    grades: tuple[OpAmpGrade, ...]
    dc_goal_pct_fs: float
    source: str
    manufacturer: str = ""

    def part_number(self, sections: int) -> str:
        """The part family of a package with ``sections`` op-amps (4: quad, 2: dual)."""
        part = self.quad if sections == 4 else self.dual
        return part or f"{self.title} (simulation only)"

    def grade(self, name: str | None = None) -> OpAmpGrade:
        """A grade by name (case-insensitive), or the first (cheapest) one.

        Raises:
            SpecError: no grade of that name; the message lists the family's grades.
        """
        if name is None:
            return self.grades[0]
        for grade in self.grades:
            if grade.name.lower() == name.strip().lower():
                return grade
        names = ", ".join(g.name for g in self.grades)
        raise SpecError(f"op-amp {self.key} has no grade {name!r}; choose one of {names}")

    def guaranteed_headroom_v(self, load_ohm: float) -> float | None:
        """The guaranteed headroom into ``load_ohm`` (the nearest tabulated load at or below
        it), or None when the datasheet guarantees nothing at so heavy a load."""
        fitting = [s for s in self.swing if s.load_ohm <= load_ohm]
        return max(fitting, key=lambda s: s.load_ohm).headroom_v if fitting else None
