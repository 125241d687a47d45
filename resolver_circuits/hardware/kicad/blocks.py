"""One block of the KiCad schematic per stage, package, connector group (pure).

Blocks are drawn in local grid coordinates and read like the SVG schematic: source labels on
the left of each input row, a vertical summing-junction bus, the op-amp section (mirrored so
its inverting input is on top) with its + input grounded, the feedback above, a rectifier's
two branches with their diodes on the right, and output labels. Stages meet only through net
labels, so blocks can be placed anywhere.
"""

from __future__ import annotations

import itertools
import textwrap
from dataclasses import dataclass, field

from resolver_circuits.circuit.model import GROUND, VCC, VEE, Role, Stage
from resolver_circuits.hardware.kicad.grid import GridPoint, Item, Label, Note, Placed, Wire
from resolver_circuits.hardware.kicad.grid import pin_point as _pin_point
from resolver_circuits.hardware.kicad.library import library_symbol
from resolver_circuits.hardware.physical import Physical

ROW = 20
"""Length of an input or feedback row (room for a series pair)."""
PITCH = 6
BYPASS = 4
"""Grid rows between a feedback resistor and the capacitor across it."""
ISOLATION_ROW = 10
"""Length of a tendon output's isolation-resistor row."""
POWER_LIB = {GROUND: "power:GND", VCC: "power:VCC", VEE: "power:VEE"}


@dataclass(frozen=True, slots=True)
class Block:
    items: tuple[Item, ...]
    width: int
    height: int


def label_room(net: str) -> int:
    """Grid steps a label's text needs (1.27 mm font, generous)."""
    return len(net) + 3


@dataclass
class Builder:
    """Items of one block under construction (local to one block function)."""

    parts: dict[str, Physical]
    items: list[Item] = field(default_factory=list)

    def unit(
        self,
        ref: str,
        unit: int,
        at: GridPoint,
        angle: int = 0,
        mirror: str = "",
        texts: tuple[GridPoint, GridPoint] | None = None,
        left: bool = False,
    ) -> dict[str, GridPoint]:
        """Place one unit of a part (or a power symbol: ``ref`` is its lib id); returns the
        grid point of each of its pins by number."""
        lib_id = self.parts[ref].symbol if ref in self.parts else ref
        symbol = library_symbol(lib_id)
        if texts is None:
            texts, left = ((at[0] + 2, at[1] - 1), (at[0] + 2, at[1] + 1)), True
        self.items.append(Placed(ref, lib_id, unit, at, angle, mirror, *texts, left))
        return {p.number: _pin_point(p, at, angle, mirror) for p in symbol.unit_pins(unit)}

    def pin(self, ref: str, net: str, pins: dict[str, GridPoint]) -> GridPoint:
        """The point of the part's pin that carries ``net``."""
        number = next(p.number for p in self.parts[ref].pins if p.net == net)
        return pins[number]

    def wire(self, *points: GridPoint) -> None:
        for a, b in itertools.pairwise(points):
            if a != b:
                self.items.append(Wire(a, b))

    def label(self, net: str, at: GridPoint, angle: int = 0) -> None:
        self.items.append(Label(net, at, angle))

    def power(self, net: str, at: GridPoint, angle: int = 0) -> None:
        """A power symbol (body below for ground, above for the rails, at angle 0)."""
        turn = angle if net != GROUND else (angle + 180) % 360
        self.unit(POWER_LIB[net], 1, at, angle, texts=(at, _value_at(at, turn, len(net))))

    def flag(self, at: GridPoint, angle: int = 0) -> None:
        self.unit("power:PWR_FLAG", 1, at, angle, texts=(at, _value_at(at, angle, 8)))

    def two(self, ref: str, center: GridPoint, angle: int) -> dict[str, GridPoint]:
        """A two-pin part; texts above/below when horizontal, to the right when vertical."""
        x, y = center
        pins = library_symbol(self.parts[ref].symbol).unit_pins(1)
        horizontal = len({_pin_point(p, center, angle, "")[1] for p in pins}) == 1
        texts = ((x, y - 2), (x, y + 2)) if horizontal else ((x + 6, y - 1), (x + 6, y + 1))
        return self.unit(ref, 1, center, angle, texts=texts)

    def oriented(
        self, ref: str, center: GridPoint, net: str, toward: GridPoint
    ) -> dict[str, GridPoint]:
        """A two-pin part turned (0, 90, 180 or 270 degrees) so that the pin carrying ``net``
        points toward ``toward`` (a unit step, e.g. (-1, 0) for left)."""
        symbol = library_symbol(self.parts[ref].symbol)
        number = next(p.number for p in self.parts[ref].pins if p.net == net)

        def reach(angle: int) -> int:
            x, y = _pin_point(symbol.pin(number), (0, 0), angle, "")
            return x * toward[0] + y * toward[1]

        return self.two(ref, center, max((0, 90, 180, 270), key=reach))

    def row(self, group: tuple[str, ...], y: int, x0: int, x1: int) -> None:
        """Resistors in series from (x0, y) to (x1, y), the first touching x0."""
        slot = (x1 - x0) // len(group)
        point = (x0, y)
        for k, ref in enumerate(group):
            pins = self.two(ref, (x0 + slot * k + slot // 2, y), 90)
            self.wire(point, pins["1"])
            point = pins["2"]
        self.wire(point, (x1, y))

    def title(self, lines: list[str]) -> int:
        for k, line in enumerate(lines):
            self.items.append(Note(line, (0, 1 + 2 * k)))
        return 2 * len(lines) + 2

    def block(self, width: int, height: int) -> Block:
        return Block(tuple(self.items), width, height)


def _value_at(at: GridPoint, body: int, chars: int) -> GridPoint:
    """Where a power symbol's name stands: beyond its body (``body``: 0 the body is above
    the pin, 90 left, 180 below, 270 right, as the symbol turns)."""
    x, y = at
    return {
        0: (x, y - 3),
        90: (x - 4 - chars // 2, y),
        180: (x, y + 3),
        270: (x + 4 + chars // 2, y),
    }[body % 360]


def _title(stage: Stage) -> list[str]:
    head = f"{stage.name} ({stage.section}, level {stage.level})"
    return [head, *textwrap.wrap(stage.equation.split(";")[0], 60)[:3]]


def _opamp(b: Builder, package: str, unit: int, at: GridPoint) -> dict[str, GridPoint]:
    """A section mirrored (- on top), its + input grounded; returns its pins."""
    x, y = at
    pins = b.unit(package, unit, at, 0, "x", texts=((x + 1, y - 5), (x + 1, y + 5)))
    plus = next(p for n, p in pins.items() if p[1] > y and p[0] < x)
    b.wire(plus, (plus[0] - 2, plus[1]), (plus[0] - 2, plus[1] + 2))
    b.power(GROUND, (plus[0] - 2, plus[1] + 2))
    return pins


def _tee(b: Builder, group: tuple[str, ...], y: int, left: int, bus: int) -> int:
    """A T-network input row: R1 and R2 in series from the label to the bus, the shunt down
    from their mid node to ground; returns the lowest grid row it uses."""
    slot = (bus - left) // 2
    first = b.two(group[0], (left + slot // 2, y), 90)
    second = b.two(group[1], (left + slot + slot // 2, y), 90)
    b.wire((left, y), first["1"])
    b.wire(first["2"], second["1"])
    b.wire(second["2"], (bus, y))
    point = first["2"]
    for k, ref in enumerate(group[2:]):
        net = b.parts[ref].pins[0].net
        pins = b.oriented(ref, (point[0], y + 5 + 6 * k), net, (0, -1))
        top = b.pin(ref, net, pins)
        b.wire(point, top)
        point = next(p for p in pins.values() if p != top)
    b.wire(point, (point[0], point[1] + 1))
    b.power(GROUND, (point[0], point[1] + 1))
    return point[1] + 3


def _inputs(b: Builder, stage: Stage, left: int, bus: int, y0: int) -> tuple[int, int]:
    """Input rows from ``y0`` down; returns the last row's y and the lowest y drawn."""
    y = row = lowest = y0
    for group, source in zip(stage.inputs, stage.sources, strict=True):
        b.label(source, (left, y), 180)
        row = lowest = y
        if len(group) >= 3 and GROUND in {p.net for p in b.parts[group[-1]].pins}:
            lowest = _tee(b, group, y, left, bus)
        else:
            b.row(group, y, left, bus)
        y = lowest + PITCH
    return row, lowest


def _bypass(b: Builder, capacitor: str, y: int, y_cap: int, x0: int, x1: int) -> None:
    """A feedback capacitor on row ``y_cap``, across the row ``y`` from x0 to x1."""
    b.wire((x0, y), (x0, y_cap))
    b.row((capacitor,), y_cap, x0, x1)
    b.wire((x1, y_cap), (x1, y))


def stage_block(b: Builder, stage: Stage, package: str, unit: int) -> Block:
    """A summer, inverter or rectifier stage (a feedback capacitor ``BYPASS`` rows above a
    feedback resistor, or below a rectifier's positive branch)."""
    left = max(label_room(s) for s in stage.sources)
    bus, x_op = left + ROW, left + ROW + 10
    lift = BYPASS if stage.capacitors else 0
    top = b.title(_title(stage)) + lift
    y_op = top + 10
    pins = _opamp(b, package, unit, (x_op, y_op))
    minus = next(p for p in pins.values() if p[1] < y_op)
    out = next(p for p in pins.values() if p[0] > x_op)
    x_right = out[0] + 4
    b.wire((bus, minus[1]), minus)
    y_row, y_low = _inputs(b, stage, left, bus, top)
    outputs = stage.outputs
    if stage.role is Role.NODE:
        oa, neg, pos = outputs
        y_pos = y_op + 10
        b.row(stage.feedback[0], top, bus, x_right)
        b.row(stage.feedback[1], y_pos, bus, x_right)
        d_neg = b.two(stage.diodes[0], (x_right, y_op - 5), 90)
        d_pos = b.two(stage.diodes[1], (x_right, y_op + 5), 90)
        b.wire((x_right, top), b.pin(stage.diodes[0], neg, d_neg))
        b.wire(
            b.pin(stage.diodes[0], oa, d_neg), (x_right, y_op), b.pin(stage.diodes[1], oa, d_pos)
        )
        b.wire(b.pin(stage.diodes[1], pos, d_pos), (x_right, y_pos))
        b.wire(out, (x_right, y_op))
        for cap, y, dy in zip(stage.capacitors, (top, y_pos), (-lift, lift), strict=False):
            _bypass(b, cap, y, y + dy, bus, x_right)
        for net, y in ((neg, top), (pos, y_pos)):
            b.wire((x_right, y), (x_right + 4, y))
            b.label(net, (x_right + 4, y))
        names: tuple[str, ...] = (neg, pos)
        y_end = max(y_pos + lift + (2 if lift else 0), y_low)
        bus_end = max(y_pos, y_row)
    elif stage.isolation:
        x_right = _isolated(b, stage, (bus, top, lift), out, y_op)
        names, y_end = outputs, max(y_op + 6, y_low)
        bus_end = y_row
    else:
        b.row(stage.feedback[0], top, bus, x_right)
        for cap in stage.capacitors:
            _bypass(b, cap, top, top - lift, bus, x_right)
        b.wire((x_right, top), (x_right, y_op))
        b.wire(out, (x_right, y_op), (x_right + 4, y_op))
        b.label(outputs[0], (x_right + 4, y_op))
        names, y_end = outputs, max(y_op + 6, y_low)
        bus_end = y_row
    b.wire((bus, top), (bus, max(bus_end, minus[1])))
    return b.block(x_right + 4 + max(label_room(n) for n in names), y_end + 4)


def _isolated(
    b: Builder, stage: Stage, rows: tuple[int, int, int], out: GridPoint, y_op: int
) -> int:
    """A tendon output behind its isolation resistor: the feedback resistor ``lift`` rows
    above ``top`` reads the pin, the capacitor on ``top`` the op-amp's output; returns the
    x of the pin label."""
    bus, top, lift = rows
    x_tap = out[0] + 2
    x_pin = x_tap + ISOLATION_ROW
    b.row(stage.feedback[0], top - lift, bus, x_pin)
    if stage.capacitors:
        b.wire((bus, top - lift), (bus, top))
        b.row(stage.capacitors, top, bus, x_tap)
        b.wire((x_tap, top), (x_tap, y_op))
    b.wire(out, (x_tap, y_op))
    b.row(stage.isolation, y_op, x_tap, x_pin)
    b.wire((x_pin, top - lift), (x_pin, y_op), (x_pin + 4, y_op))
    b.label(stage.outputs[0], (x_pin + 4, y_op))
    return x_pin


def _follower_loop(b: Builder, out: GridPoint, minus: GridPoint, y: int) -> None:
    """The output wired back over the section's body to its - input (a unity-gain follower)."""
    b.wire(
        out,
        (out[0] + 2, out[1]),
        (out[0] + 2, y - 6),
        (minus[0] - 2, y - 6),
        (minus[0] - 2, minus[1]),
        minus,
    )


def buffer_block(
    b: Builder, stage: Stage, pin: str, package: str, unit: int, protected: str = ""
) -> Block:
    """A unity-gain input buffer: ``pin`` on the + input (through its series resistor), the
    output back to the - input."""
    top = b.title([f"{stage.name} ({stage.section}): unity-gain input buffer"])
    left = label_room(pin)
    x, y = left + 6 + (ROW if stage.series else 0), top + 8
    pins = b.unit(package, unit, (x, y), 0, "x", texts=((x + 1, y - 5), (x + 1, y + 5)))
    plus = next(p for p in pins.values() if p[1] > y and p[0] < x)
    minus = next(p for p in pins.values() if p[1] < y)
    out = next(p for p in pins.values() if p[0] > x)
    if stage.series:  # pin -> series resistor -> + input, the protected net labelled below
        tap = (plus[0] - 2, plus[1])
        b.row(stage.series, plus[1], left, tap[0])
        b.wire(tap, plus)
        b.wire(tap, (tap[0], tap[1] + 3))
        b.label(protected, (tap[0], tap[1] + 3), 180)
    else:
        b.wire((left, plus[1]), plus)
    b.label(pin, (left, plus[1]), 180)
    _follower_loop(b, out, minus, y)
    net = stage.outputs[0]
    b.wire((out[0] + 2, out[1]), (out[0] + 4, out[1]))
    b.label(net, (out[0] + 4, out[1]))
    return b.block(out[0] + 4 + label_room(net), y + 8)


def tie_block(b: Builder, section: str, package: str, unit: int) -> Block:
    """An unused section as a grounded follower."""
    top = b.title([f"{section} unused: grounded follower"])
    x, y = 12, top + 8
    pins = _opamp(b, package, unit, (x, y))
    minus = next(p for p in pins.values() if p[1] < y)
    out = next(p for p in pins.values() if p[0] > x)
    _follower_loop(b, out, minus, y)
    return b.block(out[0] + 10, y + 8)


def power_block(b: Builder, package: str, unit: int, caps: tuple[str, str]) -> Block:
    """A package's power unit wired to VCC and VEE, and its two decoupling capacitors."""
    top = b.title([f"{package} power, decoupling"])
    x, y = 6, top + 10
    pins = b.unit(package, unit, (x, y), texts=((x + 2, y - 1), (x + 2, y + 1)))
    high = min(pins.values(), key=lambda p: p[1])
    low = max(pins.values(), key=lambda p: p[1])
    b.wire(high, (high[0], high[1] - 2))
    b.power(VCC, (high[0], high[1] - 2))
    b.wire(low, (low[0], low[1] + 2))
    b.power(VEE, (low[0], low[1] + 2), 180)
    for k, cap in enumerate(caps):
        cx = 16 + 8 * k
        part = b.parts[cap]
        rail = next(p.net for p in part.pins if p.net != GROUND)
        cpins = b.two(cap, (cx, y), 0)
        top_pin, bottom_pin = cpins["1"], cpins["2"]
        first = next(p.net for p in part.pins if p.number == "1")
        b.wire((cx, y - 5), top_pin)
        b.wire(bottom_pin, (cx, y + 5))
        b.power(first, (cx, y - 5))
        b.power(GROUND if first == rail else rail, (cx, y + 5))
    return b.block(16 + 8 * len(caps) + 4, y + 12)
