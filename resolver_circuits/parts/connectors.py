"""Board extras of ``build --board``: connectors, test points, power-entry protection."""

from __future__ import annotations

from resolver_circuits.parts.passives import CatalogPart


def pin_header(pins: int) -> CatalogPart:
    """A single-row 2.54 mm pin header with ``pins`` positions (Wurth WR-PHD)."""
    return CatalogPart(
        f"{pins}-pin header",
        "Wurth Elektronik",
        f"6130{pins:02d}11121",
        f"pin header 1x{pins:02d}, 2.54 mm, vertical, through hole",
        f"Connector_PinHeader_2.54mm:PinHeader_1x{pins:02d}_P2.54mm_Vertical",
        f"Connector_Generic:Conn_01x{pins:02d}",
        "Wurth WR-PHD 613 0nn 111 21 series: 61300311121 (3 pins) and 61300411121 (4 pins) "
        "from distributor listings; the drawings name the series 613 0xx 111 21 (xx = pins), "
        "other pin counts follow that rule, unverified",
        pins=tuple(str(k) for k in range(1, pins + 1)),
    )


MAX_HEADER_PINS = 20
"""The longest pin header the board uses; longer pin lists are split over several."""


TEST_POINT = CatalogPart(
    "TP",
    "Keystone",
    "5015",
    "test point, SMD micro-miniature",
    "TestPoint:TestPoint_Keystone_5015_Micro-Minature",
    "Connector:TestPoint",
    "Keystone 5015 (catalogue M55p51), from BOMs citing it",
    pins=("1",),
)
POWER_TERMINAL = CatalogPart(
    "MKDS 1,5/3-5,08",
    "Phoenix Contact",
    "1715734",
    "terminal block 3 positions, 5.08 mm, +15 V / 0 V / -15 V",
    "TerminalBlock_Phoenix:TerminalBlock_Phoenix_MKDS-1,5-3-5.08_1x03_P5.08mm_Horizontal",
    "Connector:Screw_Terminal_01x03",
    "Phoenix Contact MKDS 1,5/3-5,08, order number 1715734, from distributor listings",
    pins=("1", "2", "3"),
)
REVERSE_POLARITY = CatalogPart(
    "B140",
    "Diodes Incorporated",
    "B140-13-F",
    "Schottky diode 40 V 1 A, SMA: series reverse-polarity protection of one rail",
    "Diode_SMD:D_SMA",
    "Device:D_Schottky",
    "Diodes Inc B120-B160 datasheet DS13002 Rev. 16-2 (ordering information); V_F about "
    "0.5 V at 1 A, unverified. Device:D_Schottky and D_SMA: pin 1 = K, pin 2 = A",
    pins=("2", "1"),
)


def box_header(pins: int) -> CatalogPart:
    """A keyed (shrouded) 2-row 2.54 mm box header with ``pins`` positions (Wurth WR-BHD):
    odd pins on one row, even pins on the other, so a ribbon cable puts a ground beside every
    signal. The key (the shroud's notch) makes the plug go in one way only."""
    rows = pins // 2
    return CatalogPart(
        f"{pins}-pin box header",
        "Wurth Elektronik",
        f"6120{pins:02d}21621",
        f"box header 2x{rows:02d}, 2.54 mm, keyed shroud, vertical, through hole",
        f"Connector_IDC:IDC-Header_2x{rows:02d}_P2.54mm_Vertical",
        f"Connector_Generic:Conn_02x{rows:02d}_Odd_Even",
        "Wurth WR-BHD 612 0xx 216 21 series (xx = pins), e.g. 61201021621 for 10 pins, from "
        "distributor listings; the rule for other pin counts is unverified",
        pins=tuple(str(k) for k in range(1, pins + 1)),
    )


BOX_PAIRS = (3, 4, 5, 6, 7, 8, 10, 12, 13, 15, 17, 20)
"""The 2-row box header sizes the board uses: those KiCad 6's ``Connector_IDC`` library has a
vertical footprint for (``IDC-Header_2xNN_P2.54mm_Vertical``; there is no 2 x 9, 2 x 11, ...)."""
MIN_BOX_PAIRS = BOX_PAIRS[0]
"""The shortest box header (2 x 3)."""
MAX_BOX_PAIRS = BOX_PAIRS[-1]
"""The longest box header the board uses (2 x 20); longer pin lists are split over several."""


def box_pairs(needed: int) -> int:
    """The smallest header size of ``BOX_PAIRS`` with at least ``needed`` pairs (spare pairs
    are grounded)."""
    return next(p for p in BOX_PAIRS if p >= needed)


REVERSE_POLARITY_DROP_V = (0.2, 0.5)
"""The B140's forward drop at the board's supply current (tens of mA): about 0.2 to 0.5 V
(from the V_F curve of DS13002 as remembered, unverified); bring-up's rail bands use it."""
