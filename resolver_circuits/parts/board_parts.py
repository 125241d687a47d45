"""Board-interface parts of ``build --board``: rail TVS, output ESD, the delta reference and its
trim, the supply supervisor's comparator and the 1% resistors around them.

Each part cites where its figures come from; what was not checked against a datasheet says
``unverified``. The values the board uses (reference current, supervisor thresholds) are
derived in ``hardware.interfaces`` from the figures here.
"""

from __future__ import annotations

from dataclasses import dataclass

from resolver_circuits.parts.passives import (
    RESISTOR_FOOTPRINT,
    RESISTOR_PINS,
    RESISTOR_SYMBOL,
    THICK_1,
    THIN_10,
    CatalogPart,
)

RAIL_TVS = CatalogPart(
    "SMBJ18A",
    "Littelfuse",
    "SMBJ18A",
    "TVS diode unidirectional 600 W, V_RWM 18 V, SMB: clamps one rail to ground",
    "Diode_SMD:D_SMB",
    "Device:D_Zener",
    "Littelfuse SMBJ series datasheet: SMBJ18A V_RWM 18 V, V_BR 20.0 V min, V_C 29.2 V at "
    "20.6 A (10/1000 us); figures from memory, unverified. Device:D_Zener: pin 1 = K, 2 = A",
    pins=("2", "1"),
)
"""Stand-off 18 V: above a +-15 V rail at +5% (15.75 V), so it leaks only microamps in use."""

OUTPUT_ESD = CatalogPart(
    "SMAJ15CA",
    "Littelfuse",
    "SMAJ15CA",
    "TVS diode bidirectional 400 W, V_RWM 15 V, SMA: ESD and cable surge on one output",
    "Diode_SMD:D_SMA",
    "Device:D_TVS",
    "Littelfuse SMAJ series datasheet: SMAJ15CA V_RWM 15 V, V_BR 16.7 V min, I_R 1 uA max at "
    "V_RWM; figures from memory, unverified. Device:D_TVS: pins A1, A2",
    pins=("1", "2"),
)
"""Bidirectional, stand-off 15 V: above the outputs' swing (< 14 V), below the op-amps'
absolute maximum (36 V across the rails)."""

REFERENCE = CatalogPart(
    "LM4040B10",
    "Texas Instruments",
    "LM4040B10IDBZR",
    "shunt voltage reference 10.0 V +-0.2% 100 ppm/C, SOT-23-3",
    "Package_TO_SOT_SMD:SOT-23",
    "Reference_Voltage:LM4040DBZ-10",
    "TI LM4040 datasheet SLOS456Q (April 2026), section 1 Features: fixed 10 V option, "
    "B grade 0.2% max and 100 ppm/C max, operating current 45 uA typ to 15 mA; the 10 V "
    "version's minimum operating current (table 6.21) about 100 uA, unverified. The ordering "
    "code LM4040B10IDBZR follows the datasheet's naming, unverified. Pin 1 = K, 2 = A; pin 3 "
    "left open, as LM4040 datasheets of TI (SNOS633), Maxim (19-1787) and Diodes Inc. allow "
    "('must be left floating or connected to pin 2'; SLOS456's own table not read)",
    pins=("1", "2"),
)
REFERENCE_V = 10.0
"""The reference's nominal voltage (SLOS456Q)."""
REFERENCE_TOLERANCE = 0.002
"""B grade initial tolerance (SLOS456Q, Features)."""
REFERENCE_MIN_A = 100e-6
"""Minimum operating current assumed for the 10 V version (unverified, see ``REFERENCE``)."""

TRIMMER = CatalogPart(
    "10k trim",
    "Bourns",
    "3314J-1-103E",
    "trimming potentiometer 10 kOhm, 4 mm SMD, single turn",
    "Potentiometer_SMD:Potentiometer_Bourns_3314J_Vertical",
    "Device:R_Potentiometer_Trim",
    "Bourns 3314 series (4 mm SMD trimmer), 3314J-1-103E = J-hook, 10 kOhm; from distributor "
    "listings, unverified. Pins 1 and 3 the track, 2 the wiper",
    pins=("1", "2", "3"),
    tolerance="20%",
)
TRIMMER_OHM = 10e3

COMPARATOR = CatalogPart(
    "LM393",
    "Texas Instruments",
    "LM393DR",
    "dual comparator, open collector, 2-36 V, SOIC-8: the supply supervisor",
    "Package_SO:SOIC-8_3.9x4.9mm_P1.27mm",
    "Comparator:LM393",
    "TI LM393 datasheet SLCS005: supply 2-36 V, input common mode from V- to V+ - 1.5 V, "
    "input bias 250 nA max, output sink >= 6 mA; figures from memory, unverified. "
    "Pins: 1 out A, 2 -A, 3 +A, 4 V-, 5 +B, 6 -B, 7 out B, 8 V+",
    pins=("1", "2", "3", "4", "5", "6", "7", "8"),
)
QUAD_COMPARATOR = CatalogPart(
    "LM339",
    "Texas Instruments",
    "LM339DR",
    "quad comparator, open collector, 2-36 V, SOIC-14: the inputs' overrange detectors",
    "Package_SO:SOIC-14_3.9x8.7mm_P1.27mm",
    "Comparator:LM339",
    "TI LM339 datasheet SLCS006: supply 2-36 V, input common mode from V- to V+ - 1.5 V, "
    "output sink >= 6 mA; figures from memory, unverified. Pins: 1 out 2, 2 out 1, 3 V+, "
    "4 -1, 5 +1, 6 -2, 7 +2, 8 -3, 9 +3, 10 -4, 11 +4, 12 V-, 13 out 4, 14 out 3",
    pins=tuple(str(k) for k in range(1, 15)),
)
COMPARATOR_MARGIN_V = 1.5
"""The LM393's inputs must stay this far below V+ (SLCS005, unverified)."""


@dataclass(frozen=True, slots=True)
class Supervisor:
    """The supervisor's dividers (ohm) and the rail thresholds they give (volts).

    Comparator A releases driver-enable when ``vcc * bottom / (top + bottom)`` exceeds the
    reference; comparator B when the midpoint of ``n_ref -- r_ref_side -- n_sup_n --
    r_vee_side -- vee`` falls below ground. Either one low holds driver-enable low (wired-AND
    open collectors), and without vcc the pull-up has nothing to pull up to.
    """

    vcc_top_ohm: float = 34.8e3
    vcc_bottom_ohm: float = 100e3
    ref_side_ohm: float = 133e3
    vee_side_ohm: float = 100e3
    pullup_ohm: float = 10e3
    pulldown_ohm: float = 4.7e3
    reference_ohm: float = 1.5e3

    @property
    def vcc_threshold_v(self) -> float:
        return REFERENCE_V * (self.vcc_top_ohm + self.vcc_bottom_ohm) / self.vcc_bottom_ohm

    @property
    def vee_threshold_v(self) -> float:
        return -REFERENCE_V * self.ref_side_ohm / self.vee_side_ohm

    def enable_high_v(self, vcc_v: float) -> float:
        """Driver-enable when released: the pull-up divider from vcc."""
        return vcc_v * self.pulldown_ohm / (self.pullup_ohm + self.pulldown_ohm)


SUPERVISOR = Supervisor()


@dataclass(frozen=True, slots=True)
class Overrange:
    """Each input's overrange detector: two comparators on its follower's output that pull
    driver-enable low beyond ``ratio`` of the reference (10 V, the inputs' full scale).

    High side: ``n_buf * bottom / (top + bottom)`` against the reference; low side: the
    midpoint of ``n_buf -- buf_side -- mid -- ref_side -- n_ref`` against ground. The low
    side's ratio is the threshold itself, so its resistors are 0.1% (threshold within 0.2%,
    plus the reference's 0.2%); the high side's small top resistor makes 1% parts move its
    threshold by only 0.04%.
    """

    top_ohm: float = 2.0e3
    bottom_ohm: float = 100e3
    buf_side_ohm: float = 102e3
    ref_side_ohm: float = 100e3

    @property
    def high_threshold_v(self) -> float:
        return REFERENCE_V * (self.top_ohm + self.bottom_ohm) / self.bottom_ohm

    @property
    def low_threshold_v(self) -> float:
        return -REFERENCE_V * self.buf_side_ohm / self.ref_side_ohm

    def within(self, sensed_v: float) -> bool:
        """Whether a follower output leaves driver-enable released."""
        return self.low_threshold_v < sensed_v < self.high_threshold_v


OVERRANGE = Overrange()


def board_resistor(ohm: float, value: str, precise: bool = False) -> CatalogPart:
    """A resistor of the board extras: 1% thick film (Yageo RC0603, ``THICK_1``), or with
    ``precise`` 0.1% thin film (``THIN_10``) where a ratio sets a threshold tightly."""
    family = THIN_10 if precise else THICK_1
    return CatalogPart(
        value,
        family.manufacturer,
        family.mpn(ohm),
        family.description,
        RESISTOR_FOOTPRINT,
        RESISTOR_SYMBOL,
        family.source,
        pins=RESISTOR_PINS,
        tolerance=f"{family.tolerance_pct:g}%",
    )


BOARD_PARTS = (RAIL_TVS, OUTPUT_ESD, REFERENCE, TRIMMER, COMPARATOR, QUAD_COMPARATOR)
"""Every fixed part of this module (the KiCad symbol library vendors their symbols)."""
