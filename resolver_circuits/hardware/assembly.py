"""The board around a circuit (pure): title block, and the extras of ``build --board``.

A ``Board`` wraps the lowered ``Circuit`` without changing it (the SPICE netlist and the
validation keep reading the circuit alone) and adds, as ``Part``s of the same model with their
catalogue parts, what a board needs besides the resolver: keyed box headers for the input and output
signals (a ground beside every signal), a power terminal with a series Schottky diode in each
rail (reverse-polarity protection), a bulk capacitor and a TVS behind each diode, and test
points on both rails, the reference, driver-enable, every input, every rectifier branch, every
tendon output and ground; ``hardware.interfaces`` adds the input clamps, the on-board delta
(reference, trimmer, select jumper), the output TVS and the supply supervisor. The KiCad
netlist, the KiCad schematic, the SVG schematic and the BOM all read the board, so the extras
appear in each of them alike.
"""

from __future__ import annotations

import hashlib
from dataclasses import asdict, dataclass

from resolver_circuits.circuit.compile import Build, Request
from resolver_circuits.circuit.interface import BIAS_PIN
from resolver_circuits.circuit.model import GROUND, VCC, VEE, Circuit, Part, PartKind, Role
from resolver_circuits.hardware.interfaces import (
    DELTA_EXT,
    DRIVER_EN,
    Counter,
    Extra,
    delta_select,
    input_clamps,
    interface_test_points,
    output_protection,
    overrange,
    rail_tvs,
    reference,
    supervisor,
)
from resolver_circuits.hardware.interfaces import extra as _extra
from resolver_circuits.jsontext import canonical_json
from resolver_circuits.parts.connectors import (
    MAX_BOX_PAIRS,
    POWER_TERMINAL,
    REVERSE_POLARITY,
    TEST_POINT,
    box_header,
    box_pairs,
)
from resolver_circuits.parts.passives import BULK_10U

VCC_IN, VEE_IN = "vcc_in", "vee_in"
"""The rails at the power terminal, before the protection diodes."""
TOOL = "resolver-circuits 0.1.0"
HASH_DIGITS = 12


@dataclass(frozen=True, slots=True)
class TitleBlock:
    """What every sheet's title block says.

    Attributes:
        name: the spec's name.
        title: the drawing's title.
        revision: the board revision (``build --revision``).
        spec_hash: the first digits of the spec's SHA-256 (``spec_hash``).
        comments: further lines (tree, op-amp, tool).
    """

    name: str
    title: str
    revision: str
    spec_hash: str
    comments: tuple[str, ...]


@dataclass(frozen=True)
class Board:
    """A circuit, its title block, and the board extras (none without ``--board``)."""

    circuit: Circuit
    title: TitleBlock
    extras: tuple[Extra, ...] = ()

    @property
    def name(self) -> str:
        return self.circuit.name

    @property
    def parts(self) -> tuple[Part, ...]:
        """The circuit's parts, then the extras."""
        return (*self.circuit.parts, *(e.part for e in self.extras))

    def net(self, net: str) -> str:
        """A circuit net as it is wired: a motor-torque pin is its force net (0 V link)."""
        return dict((xi, f) for f, xi in self.circuit.links).get(net, net)


def spec_hash(spec: Request) -> str:
    """SHA-256 (first ``HASH_DIGITS`` hex digits) of what a build was asked for: structure
    (exact entries), radii, names, torque box, motors and circuit options, in a canonical
    JSON."""
    s = spec.structure
    document = {
        "name": s.name,
        "structure": [[str(x) for x in row] for row in s.matrix],
        "radii": [repr(r) for r in s.radii],
        "joints": list(s.joints),
        "tendons": list(s.tendons),
        "max_torque_nm": [repr(t) for t in spec.max_torque_nm],
        "motors": asdict(spec.motors) if spec.motors else None,
        "circuit": asdict(spec.options),
    }
    text = canonical_json(document)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:HASH_DIGITS]


def title_block(spec: Request, circuit: Circuit, tree: str, revision: str = "A") -> TitleBlock:
    """The title block of a build: name, revision, spec hash, tree, op-amp and tool."""
    return TitleBlock(
        name=spec.name,
        title=f"torque resolver '{spec.name}' ({circuit.subckt})",
        revision=revision,
        spec_hash=spec_hash(spec),
        comments=(
            f"spec sha256 {spec_hash(spec)}",
            f"tree {tree}; op-amp {circuit.options.grade.name} ({circuit.options.opamp}), "
            f"{circuit.options.package}; resistors {circuit.options.resistors.key}",
            TOOL,
        ),
    )


def bare_board(circuit: Circuit) -> Board:
    """A circuit on a board without extras and with a title block that has no spec hash (for
    drawing a circuit lowered without a spec at hand)."""
    title = f"torque resolver '{circuit.name}' ({circuit.subckt})"
    return Board(circuit, TitleBlock(circuit.name, title, "-", "", (TOOL,)))


def board_of_build(result: Build, extras: bool = False, revision: str = "A") -> Board:
    """A build on a board: its title block (name, revision, spec hash) and, with ``extras``,
    connectors, power entry and test points (``build --board``)."""
    title = title_block(result.request, result.circuit, result.resolver.tree_text, revision)
    return board_of(result.circuit, title, extras)


def board_of(circuit: Circuit, title: TitleBlock, extras: bool = False) -> Board:
    """The board of a circuit; with ``extras``, connectors, protection, the on-board delta,
    the supervisor and test points (designators continue the circuit's: ``J1``, ``TP1``, the
    next ``R``, ``D``, ``C`` and ``U``)."""
    if not extras:
        return Board(circuit, title)
    counts = Counter(circuit)
    parts = [
        *_connectors(circuit, counts),
        *_power_entry(counts),
        *rail_tvs(counts),
        *input_clamps(circuit, counts),
        *reference(counts),
        *delta_select(circuit, counts),
        *output_protection(_outputs(circuit), counts),
        *supervisor(circuit, counts),
        *overrange(circuit, counts),
        *_test_points(circuit, counts),
    ]
    return Board(circuit, title, tuple(parts))


def _headers(counts: Counter, signals: tuple[str, ...], what: str, pairs: int) -> list[Extra]:
    """Keyed box headers for ``signals``, a ground beside each (odd pins signals, even pins
    ground), at least ``pairs`` pairs (so that two groups differ); split when too long."""
    chunks = [signals[k : k + MAX_BOX_PAIRS] for k in range(0, len(signals), MAX_BOX_PAIRS)]
    out = []
    for chunk in chunks:
        wanted = box_pairs(max(len(chunk), pairs))
        nets = tuple(
            n for net in (*chunk, *[GROUND] * (wanted - len(chunk))) for n in (net, GROUND)
        )
        header = box_header(len(nets))
        out.append(_extra(counts, "J", PartKind.CONNECTOR, header, nets, f"{what} connector"))
    return out


def _outputs(circuit: Circuit) -> tuple[str, ...]:
    linked = {xi for _, xi in circuit.links}
    return tuple(p for p in circuit.interface.output_names if p not in linked)


def _connectors(circuit: Circuit, counts: Counter) -> list[Extra]:
    """The input header (delta as delta_ext: the jumper chooses), the output header with
    driver-enable last (a size larger than the inputs' when they would match, so the plugs
    cannot be swapped), and the power terminal."""
    inputs = tuple(DELTA_EXT if n == BIAS_PIN else n for n in circuit.interface.input_names)
    outputs = (*_outputs(circuit), DRIVER_EN)
    same_size = box_pairs(min(len(outputs), MAX_BOX_PAIRS)) == box_pairs(
        min(len(inputs), MAX_BOX_PAIRS)
    )
    pairs = box_pairs(min(len(inputs), MAX_BOX_PAIRS)) + 1 if same_size else 0
    return [
        *_headers(counts, inputs, "input", 0),
        *_headers(counts, outputs, "output", pairs),
        _extra(
            counts,
            "J",
            PartKind.CONNECTOR,
            POWER_TERMINAL,
            (VCC_IN, GROUND, VEE_IN),
            "power connector",
        ),
    ]


def _power_entry(counts: Counter) -> list[Extra]:
    d, c = PartKind.DIODE, PartKind.CAPACITOR
    return [
        _extra(counts, "D", d, REVERSE_POLARITY, (VCC_IN, VCC), "reverse-polarity protection vcc"),
        _extra(counts, "D", d, REVERSE_POLARITY, (VEE, VEE_IN), "reverse-polarity protection vee"),
        _extra(counts, "C", c, BULK_10U, (VCC, GROUND), "bulk vcc"),
        _extra(counts, "C", c, BULK_10U, (GROUND, VEE), "bulk vee"),
    ]


def _test_points(circuit: Circuit, counts: Counter) -> list[Extra]:
    nets = [
        net
        for stage in circuit.stages
        if stage.role in (Role.NODE, Role.OUTPUT)
        for net in stage.signal_outputs
    ]
    probed = dict.fromkeys((*interface_test_points(circuit), *nets, GROUND))
    return [
        _extra(counts, "TP", PartKind.TEST_POINT, TEST_POINT, (net,), f"test point {net}")
        for net in probed
    ]
