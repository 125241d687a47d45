"""One drawing cell per stage (or per package, per pin group), in local coordinates.

A cell's origin is its top-left corner; everything lies at y <= 0 and 0 <= x <= width.
Stages read the way an analog engineer draws an inverting summer: source labels on the left,
one input row each, a vertical summing-junction bus, the op-amp with its grounded + input, the
feedback above (summer) or the two rectifier branches above and below (node), outputs leaving
to the right through net labels.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass, field

from resolver_circuits.circuit.model import GROUND, Circuit, Part, Role, Stage, is_t_network
from resolver_circuits.hardware.physical import section_pins
from resolver_circuits.hardware.schematic.geometry import (
    BODY,
    CHAR_W,
    OPAMP_W,
    Ground,
    Item,
    NetLabel,
    OpampSymbol,
    Point,
    Text,
    TwoTerminal,
    Wire,
    label_width,
)

PITCH = 1.75
"""Vertical distance of two input rows."""
INPUT_SPAN = 5.0
"""Length of an input row, label tip to bus (room for a series pair)."""
TITLE_LINE = 0.45
SHUNT_SPAN = 1.3
"""Length of each shunt part of a T-network input, down from its mid node ..."""
SHUNT_DROP = 0.8
"""... after a wire this long."""
BYPASS = 1.7
"""Distance of a feedback capacitor's row from the feedback resistor it bypasses."""
ISOLATION_SPAN = 2.2
"""The length of a tendon output's isolation-resistor row."""
TAP_DROP = 1.2
"""How far below a buffer's + input row the flag of its protected net hangs."""


@dataclass(frozen=True, slots=True)
class Cell:
    items: tuple[Item, ...]
    width: float
    height: float


@dataclass
class _Items:
    """Items of one cell under construction (local to one builder call)."""

    circuit: Circuit
    items: list[Item] = field(default_factory=list)
    extras: dict[str, Part] = field(default_factory=dict)
    """Board parts that are not the circuit's (``build --board``)."""

    def wire(self, net: str, *points: Point) -> None:
        self.items.append(Wire(net, tuple(points)))

    def row(self, group: tuple[str, ...], a: Point, b: Point) -> None:
        """Parts in series from a to b, evenly spaced, each labelled."""
        count = len(group)
        for k, designator in enumerate(group):
            start = _lerp(a, b, k / count)
            end = _lerp(a, b, (k + 1) / count)
            self.part(designator, start, end)

    def bypass(self, capacitor: str, nets: tuple[str, str], a: Point, b: Point, dy: float) -> None:
        """A capacitor across the row from a to b, drawn ``dy`` above (or below) it and joined
        to its ends by wires of ``nets`` (a's, b's)."""
        a2, b2 = (a[0], round(a[1] + dy, 4)), (b[0], round(b[1] + dy, 4))
        self.wire(nets[0], a, a2)
        self.wire(nets[1], b, b2)
        self.row((capacitor,), a2, b2)

    def tee(self, group: tuple[str, ...], a: Point, b: Point) -> float:
        """A T-network input: R1 and R2 in series from a to b, the shunt from their mid node
        down to ground; returns how far below the row the shunt reaches."""
        self.row(group[:2], a, b)
        mid = _lerp(a, b, 0.5)
        top = (mid[0], round(mid[1] - SHUNT_DROP, 4))  # clear of the arms' value labels
        self.wire(self.circuit.part(group[0]).nets[1], mid, top)
        depth = SHUNT_DROP + SHUNT_SPAN * (len(group) - 2)
        bottom = (mid[0], round(mid[1] - depth, 4))
        self.row(group[2:], top, bottom)
        self.items.append(Ground(bottom))
        return depth + 0.5

    def part(self, designator: str, start: Point, end: Point) -> None:
        part = self.extras.get(designator) or self.circuit.part(designator)
        self.items.append(TwoTerminal(designator, part.kind, start, end))
        cx, cy = (start[0] + end[0]) / 2, (start[1] + end[1]) / 2
        if start[1] == end[1]:
            gap = max(0.32, BODY[part.kind][1] + 0.05)
            self.items.append(Text(designator, (cx, cy + gap), "center", "bottom"))
            self.items.append(Text(part.value, (cx, cy - gap), "center", "top"))
        else:
            dx = BODY[part.kind][1] + 0.12
            self.items.append(Text(designator, (cx + dx, cy + 0.04), "left", "bottom"))
            self.items.append(Text(part.value, (cx + dx, cy - 0.04), "left", "top"))

    def opamp(self, designator: str, inn: Point) -> OpampSymbol:
        """An op-amp section whose + input is grounded through a short lead, with the package
        pin number at each of its three pins."""
        symbol = OpampSymbol(designator, inn)
        self.items.append(symbol)
        plus, minus, out = section_pins(self.circuit, designator)
        for number, at, align in (
            (minus, symbol.inn, "right"),
            (plus, symbol.inp, "right"),
            (out, symbol.out, "left"),
        ):
            dx = -0.08 if align == "right" else 0.08
            self.items.append(Text(str(number), (at[0] + dx, at[1] + 0.06), align, "bottom", 7.5))
        lead = (symbol.inp[0] - 0.6, symbol.inp[1])
        self.wire(GROUND, symbol.inp, lead)
        self.items.append(Ground(lead))
        return symbol

    def title(self, lines: list[str]) -> float:
        """Title lines from the top; returns the y below them."""
        for k, line in enumerate(lines):
            self.items.append(Text(line, (0.0, -k * TITLE_LINE), "left", "top"))
        return -len(lines) * TITLE_LINE


def _lerp(a: Point, b: Point, t: float) -> Point:
    return (round(a[0] + (b[0] - a[0]) * t, 4), round(a[1] + (b[1] - a[1]) * t, 4))


def _inputs(
    b: _Items, stage: Stage, x_tip: float, x_bus: float, avoid: tuple[float, ...]
) -> tuple[float, float]:
    """Input rows, top down from the first row position clear of the ``avoid`` heights (where
    the bus meets feedback rows or the op-amp); returns the lowest row's y and the lowest y
    drawn (a T-network's shunt reaches below its row)."""
    y = max(avoid) - PITCH / 2
    row_y = lowest = y
    for group, source in zip(stage.inputs, stage.sources, strict=True):
        while any(abs(y - a) < 0.8 for a in avoid):
            y -= PITCH / 2
        b.items.append(NetLabel(source, (x_tip, y), label_width(source), body_left=True))
        row_y = lowest = y
        if is_t_network(b.circuit, group):
            lowest = y - b.tee(group, (x_tip, y), (x_bus, y))
        else:
            b.row(group, (x_tip, y), (x_bus, y))
        y = lowest - PITCH
    return row_y, lowest


def _title(stage: Stage, width: float) -> list[str]:
    chars = max(int(width / CHAR_W), 20)
    head = f"{stage.name} ({stage.section}, level {stage.level})"
    equation = stage.equation.split(";")[0]
    return [head, *textwrap.wrap(equation, chars)]


def summer_cell(circuit: Circuit, stage: Stage, label_w: float) -> Cell:
    """An inverting summer (tendon output or inverter): feedback above the op-amp."""
    if stage.isolation:
        return _isolated_cell(circuit, stage, label_w)
    b = _Items(circuit)
    x_bus = label_w + INPUT_SPAN
    x_op = x_bus + 1.2
    x_fb = x_op + OPAMP_W + 0.8
    x_end = x_fb + 1.0
    out = stage.outputs[0]
    width = x_end + label_width(out) + 0.4
    y_fb = b.title(_title(stage, width)) - 1.0 - (BYPASS if stage.capacitors else 0.0)
    symbol = b.opamp(stage.section, (x_op, y_fb - 1.75))
    b.row(stage.feedback[0], (x_bus, y_fb), (x_fb, y_fb))
    for cap in stage.capacitors:
        b.bypass(cap, (stage.junction, out), (x_bus, y_fb), (x_fb, y_fb), BYPASS)
    b.wire(out, (x_fb, y_fb), (x_fb, symbol.out[1]))
    b.wire(out, symbol.out, (x_end, symbol.out[1]))
    b.items.append(NetLabel(out, (x_end, symbol.out[1]), label_width(out), body_left=False))
    y_low, lowest = _inputs(b, stage, label_w, x_bus, (y_fb, symbol.inn[1]))
    b.wire(stage.junction, (x_bus, y_fb), (x_bus, min(y_low, symbol.inn[1])))
    b.wire(stage.junction, (x_bus, symbol.inn[1]), symbol.inn)
    bottom = min(lowest - 0.7, symbol.inp[1] - 1.4)
    return Cell(tuple(b.items), width, -bottom)


def _isolated_cell(circuit: Circuit, stage: Stage, label_w: float) -> Cell:
    """A tendon output behind its isolation resistor: the feedback resistor on the top row
    reads the pin, the capacitor below it the op-amp's own output (``Stage.isolation``)."""
    b = _Items(circuit)
    x_bus = label_w + INPUT_SPAN
    x_op = x_bus + 1.2
    x_tap = x_op + OPAMP_W + 0.4
    x_fb = x_tap + ISOLATION_SPAN
    x_end = x_fb + 1.0
    pin, iso = stage.outputs[0], circuit.section(stage.section).out
    width = x_end + label_width(pin) + 0.4
    y_top = b.title(_title(stage, width)) - 1.0
    y_cap = y_top - (BYPASS if stage.capacitors else 0.0)
    symbol = b.opamp(stage.section, (x_op, y_cap - 1.75))
    y_out = symbol.out[1]
    b.row(stage.feedback[0], (x_bus, y_top), (x_fb, y_top))
    if stage.capacitors:
        b.wire(stage.junction, (x_bus, y_top), (x_bus, y_cap))
        b.row(stage.capacitors, (x_bus, y_cap), (x_tap, y_cap))
        b.wire(iso, (x_tap, y_cap), (x_tap, y_out))
    b.wire(iso, symbol.out, (x_tap, y_out))
    b.row(stage.isolation, (x_tap, y_out), (x_fb, y_out))
    b.wire(pin, (x_fb, y_top), (x_fb, y_out), (x_end, y_out))
    b.items.append(NetLabel(pin, (x_end, y_out), label_width(pin), body_left=False))
    y_low, lowest = _inputs(b, stage, label_w, x_bus, (y_cap, symbol.inn[1]))
    b.wire(stage.junction, (x_bus, y_cap), (x_bus, min(y_low, symbol.inn[1])))
    b.wire(stage.junction, (x_bus, symbol.inn[1]), symbol.inn)
    bottom = min(lowest - 0.7, symbol.inp[1] - 1.4)
    return Cell(tuple(b.items), width, -bottom)


def node_cell(circuit: Circuit, stage: Stage, label_w: float) -> Cell:
    """An inverting precision rectifier: -O+(u) branch above the op-amp, +O-(u) below.

    The negative-branch diode points from its branch net down to the op-amp output, the
    positive-branch diode from the op-amp output down to its branch net (as in the netlist).
    """
    b = _Items(circuit)
    oa, neg, pos = stage.outputs
    x_bus = label_w + INPUT_SPAN
    x_op = x_bus + 1.2
    x_d = x_op + OPAMP_W + 1.6
    x_end = x_d + 1.0
    width = x_end + max(label_width(neg), label_width(pos)) + 0.4
    lift = BYPASS if stage.capacitors else 0.0
    y_neg = b.title(_title(stage, width)) - 1.0 - lift
    symbol = b.opamp(stage.section, (x_op, y_neg - 2.0))
    y_out = symbol.out[1]
    y_pos = symbol.inp[1] - 1.6
    b.row(stage.feedback[0], (x_bus, y_neg), (x_d, y_neg))
    b.row(stage.feedback[1], (x_bus, y_pos), (x_d, y_pos))
    rows = zip(stage.capacitors, (neg, pos), (y_neg, y_pos), (lift, -lift), strict=False)
    for cap, net, y, dy in rows:
        b.bypass(cap, (stage.junction, net), (x_bus, y), (x_d, y), dy)
    d_neg, d_pos = stage.diodes
    b.part(d_neg, (x_d, y_neg), (x_d, y_out))
    b.part(d_pos, (x_d, y_out), (x_d, y_pos))
    b.wire(oa, symbol.out, (x_d, y_out))
    for net, y in ((neg, y_neg), (pos, y_pos)):
        b.wire(net, (x_d, y), (x_end, y))
        b.items.append(NetLabel(net, (x_end, y), label_width(net), body_left=False))
    avoid = (y_neg, symbol.inn[1], y_pos, *((y_pos - lift,) if lift else ()))
    y_low, lowest = _inputs(b, stage, label_w, x_bus, avoid)
    b.wire(stage.junction, (x_bus, y_neg), (x_bus, min(y_low, y_pos)))
    b.wire(stage.junction, (x_bus, symbol.inn[1]), symbol.inn)
    return Cell(tuple(b.items), width, -(min(lowest, y_pos - lift) - 0.9))


def buffer_cell(circuit: Circuit, stage: Stage, label_w: float) -> Cell:
    """A unity-gain input buffer: the pin on the + input, the output back to the - input."""
    b = _Items(circuit)
    y = b.title([f"{stage.name} ({stage.section})", "unity-gain input buffer"]) - 1.6
    x_in = label_w + 1.2 + (INPUT_SPAN if stage.series else 0.0)
    symbol = OpampSymbol(stage.section, (x_in, y))
    b.items.append(symbol)
    source, out = circuit.followed(stage), stage.outputs[0]
    b.items.append(NetLabel(source, (label_w, symbol.inp[1]), label_width(source), body_left=True))
    if stage.series:  # pin -> series resistor -> + input, the protected net flagged below
        x_r, protected = label_w + INPUT_SPAN, circuit.section(stage.section).inp
        b.row(stage.series, (label_w, symbol.inp[1]), (x_r, symbol.inp[1]))
        b.wire(protected, (x_r, symbol.inp[1]), symbol.inp)
        flag = (x_r, round(symbol.inp[1] - TAP_DROP, 4))
        b.wire(protected, (x_r, symbol.inp[1]), flag)
        b.items.append(NetLabel(protected, flag, label_width(protected), body_left=True))
    else:
        b.wire(source, (label_w, symbol.inp[1]), symbol.inp)
    x_r = symbol.out[0] + 0.6
    loop = (symbol.out, (x_r, symbol.out[1]), (x_r, y + 1.0), (x_in - 0.5, y + 1.0))
    b.wire(out, *loop, (x_in - 0.5, y), symbol.inn)
    x_end = x_r + 0.8
    b.wire(out, (x_r, symbol.out[1]), (x_end, symbol.out[1]))
    b.items.append(NetLabel(out, (x_end, symbol.out[1]), label_width(out), body_left=False))
    depth = 1.3 + (TAP_DROP if stage.series else 0.0)
    return Cell(tuple(b.items), x_end + label_width(out) + 0.4, -(symbol.inp[1] - depth))


def stage_cell(circuit: Circuit, stage: Stage, label_w: float) -> Cell:
    """The cell of any stage."""
    if stage.role is Role.NODE:
        return node_cell(circuit, stage, label_w)
    if stage.role is Role.BUFFER:
        return buffer_cell(circuit, stage, label_w)
    return summer_cell(circuit, stage, label_w)


def tie_cell(circuit: Circuit, designator: str, net: str) -> Cell:
    """An unused section tied off as a grounded follower (output to - input, + to ground)."""
    b = _Items(circuit)
    y = b.title([f"{designator} unused", "grounded follower"]) - 1.6
    x_in = 1.2
    symbol = b.opamp(designator, (x_in, y))
    x_r = symbol.out[0] + 0.6
    loop = (symbol.out, (x_r, symbol.out[1]), (x_r, y + 1.0), (x_in - 0.5, y + 1.0))
    b.wire(net, *loop, (x_in - 0.5, y), symbol.inn)
    return Cell(tuple(b.items), x_r + 1.0, -(symbol.inp[1] - 1.3))
