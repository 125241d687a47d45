"""Each stage's loop gain, computed from the circuit model by nodal analysis (pure numpy).

The op-amp is the AC macro-model's transfer (``spice.ac_model``): ``A(f) = A0 / ((1 + j f A0 /
GBW)(1 + j f / f2))`` behind its open-loop output impedance. The stage's network is solved for
the voltage its junction returns when the op-amp's internal source is 1 V: the junction carries
the input capacitance and every input resistance (its source end at AC ground: every source is a
low-impedance op-amp output or a driven pin); each net the stage drives carries the inputs it
feeds (their far ends at virtual grounds), and a tendon output carries the external load and
``CABLE_F`` (behind its isolation resistor, when it has one: the feedback resistor reads the
pin, the capacitor the op-amp output). A rectifier is solved with each diode conducting in turn:
the conducting diode a short (its dynamic resistance is neglected), the other its junction
capacitance. This is what ``circuit.passes.compensation`` designs with; ``validation.stability``
measures the same loops in ngspice."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from resolver_circuits.circuit.model import GROUND, Circuit, Part, Role, Stage
from resolver_circuits.circuit.passes.isolation import isolation_ohm
from resolver_circuits.parts.diodes import D1N4148
from resolver_circuits.parts.types import AcFigures, OpAmpFamily

CABLE_F = 200e-12
"""Cable capacitance on every tendon output (about 2 m of twisted pair)."""
FREQUENCIES_HZ = np.logspace(1, 9, 321)
Admittance = npt.NDArray[np.complexfloating[Any, Any]]


@dataclass(frozen=True)
class LoopResponse:
    """A loop gain ``T(f)``, complex: real and positive at low frequency for negative
    feedback."""

    frequency_hz: npt.NDArray[np.float64]
    gain: npt.NDArray[np.complexfloating[Any, Any]]

    def crossover_hz(self) -> float:
        """The first frequency at which |T| falls through 1 (log interpolation); ``nan``
        when |T| starts below 1 (no loop) or never falls through it."""
        magnitude = np.abs(self.gain)
        if magnitude[0] <= 1.0:
            return math.nan
        below = np.flatnonzero(magnitude < 1.0)
        if not len(below):
            return math.nan
        k = int(below[0])
        g0, g1 = math.log(magnitude[k - 1]), math.log(magnitude[k])
        f0, f1 = math.log(self.frequency_hz[k - 1]), math.log(self.frequency_hz[k])
        return math.exp(f0 - g0 * (f1 - f0) / (g1 - g0))

    def phase_deg(self) -> npt.NDArray[np.float64]:
        """The unwrapped phase, taken to start within 180 deg of 0."""
        phase: npt.NDArray[np.float64] = np.degrees(np.unwrap(np.angle(self.gain)))
        shifted: npt.NDArray[np.float64] = phase - 360.0 * np.round(phase[0] / 360.0)
        return shifted

    def phase_margin_deg(self) -> float:
        """180 deg plus the phase at crossover (``nan`` without a crossover)."""
        crossover = self.crossover_hz()
        if math.isnan(crossover):
            return math.nan
        phase = np.interp(math.log(crossover), np.log(self.frequency_hz), self.phase_deg())
        return float(180.0 + phase)


def second_pole_hz(gbw_hz: float, phase_margin_deg: float) -> float:
    """The second pole that gives an unloaded unity-gain follower ``phase_margin_deg``:
    with ``k = tan(90 - PM)``, crossover ``f_c = k f_2`` and ``|A(f_c)| = 1`` give
    ``f_2 = GBW / (k sqrt(1 + k^2))`` (the dominant pole's phase at f_c is taken as 90)."""
    k = math.tan(math.radians(90.0 - phase_margin_deg))
    return gbw_hz / (k * math.sqrt(1.0 + k * k))


def _ac(family: OpAmpFamily) -> AcFigures:
    if family.ac is None or math.isinf(family.gbw_hz):
        raise ValueError(f"op-amp {family.key} has no AC figures for a loop-gain analysis")
    return family.ac


def open_loop(family: OpAmpFamily, f_hz: npt.NDArray[np.float64]) -> Admittance:
    """The AC macro-model's open-loop gain ``A(f)``."""
    a0, pole = (
        family.open_loop_gain.typ,
        second_pole_hz(family.gbw_hz, _ac(family).phase_margin_deg),
    )
    s = 1j * np.asarray(f_hz, dtype=np.complex128)
    gain: Admittance = a0 / ((1 + s * a0 / family.gbw_hz) * (1 + s / pole))
    return gain


def _from_junction_ohm(parts: tuple[Part, ...]) -> float:
    """An input group seen from its junction end, source end grounded: the series sum, or
    ``R2 + R1 || R3`` for a T-network."""
    if len(parts) >= 3 and GROUND in parts[-1].nets:
        r1, r2, r3 = parts[0].ohm, parts[1].ohm, sum(p.ohm for p in parts[2:])
        return r2 + r1 * r3 / (r1 + r3)
    return sum(p.ohm for p in parts)


def _net_load_s(circuit: Circuit, net: str) -> float:
    """Conductance to (virtual) ground of the inputs that read ``net``."""
    total = 0.0
    for stage in circuit.stages:
        for source, group in zip(stage.sources, stage.inputs, strict=True):
            if source == net:
                total += 1.0 / circuit.load_ohm(group)
    if net in circuit.interface.output_names and math.isfinite(circuit.options.load_ohm):
        total += 1.0 / circuit.options.load_ohm
    return total


def _source_ohm(circuit: Circuit, net: str, group: tuple[str, ...]) -> float:
    """What drives an input at AC: 0 for a pin or a summer's output; for a rectifier branch,
    the branch taken as off (its worst case: the highest feedback factor), whose only paths
    to (virtual) ground are its feedback resistor and the other inputs it feeds."""
    for other in circuit.stages_of(Role.NODE):
        if net in other.outputs[1:]:
            k = other.outputs.index(net) - 1
            feedback_s = 1.0 / sum(circuit.part(d).ohm for d in other.feedback[k])
            return 1.0 / (feedback_s + _net_load_s(circuit, net) - 1.0 / circuit.load_ohm(group))
    return 0.0


@dataclass(frozen=True)
class _Network:
    """A stage's admittances to (virtual) ground at ``FREQUENCIES_HZ``."""

    junction: Admittance
    feedback: tuple[Admittance, ...]
    """Each feedback resistor's admittance, with its capacitor's (``capacitors``) added."""
    loads: tuple[Admittance, ...]
    """Of the op-amp output (a summer's output net), then a rectifier's two branches."""
    capacitors: tuple[Admittance, ...]
    """Each feedback capacitor's admittance alone."""


@dataclass(frozen=True, slots=True)
class Conductances:
    """A stage's resistive network, computed once per stage and reused for every capacitor a
    design tries: the junction's input conductance, each feedback group's, and the load of
    each net it drives (a summer's output, a rectifier's op-amp output then its branches) with
    whether that net is a cabled tendon output."""

    junction_s: float
    feedback_s: tuple[float, ...]
    loads_s: tuple[float, ...]
    cabled: tuple[bool, ...]


def conductances(circuit: Circuit, stage: Stage) -> Conductances:
    """The stage's ``Conductances`` (see ``_source_ohm`` for what drives each input)."""
    junction = sum(
        1.0 / (_from_junction_ohm(tuple(circuit.part(d) for d in g)) + _source_ohm(circuit, net, g))
        for net, g in zip(stage.sources, stage.inputs, strict=True)
    )
    feedback = tuple(1.0 / sum(circuit.part(d).ohm for d in g) for g in stage.feedback)
    nets = stage.outputs if stage.role is Role.NODE else stage.outputs[:1]
    pins = set(circuit.interface.output_names)
    loads = tuple(_net_load_s(circuit, n) for n in nets)
    return Conductances(junction, feedback, loads, tuple(n in pins for n in nets))


def _network(base: Conductances, ac: AcFigures, feedback_f: tuple[float, ...]) -> _Network:
    w = 2j * np.pi * FREQUENCIES_HZ
    capacitors = tuple(w * c for c in feedback_f)
    feedback = tuple(g + y_c for g, y_c in zip(base.feedback_s, capacitors, strict=True))
    loads = tuple(
        g + w * (CABLE_F if cabled else 0.0)
        for g, cabled in zip(base.loads_s, base.cabled, strict=True)
    )
    junction = base.junction_s + w * (ac.input_cm_f + ac.input_diff_f)
    return _Network(junction, feedback, loads, capacitors)


def stage_loops(
    circuit: Circuit,
    stage: Stage,
    family: OpAmpFamily,
    feedback_f: tuple[float, ...],
    base: Conductances | None = None,
) -> tuple[LoopResponse, ...]:
    """The stage's loop gain with capacitors ``feedback_f`` across its feedback groups (one
    per group, 0 for none): one response for a summer or a buffer, one per conducting diode
    for a rectifier (branch order). ``base``: the stage's ``conductances``, if already known."""
    ac, f = _ac(family), FREQUENCIES_HZ
    net = _network(base or conductances(circuit, stage), ac, feedback_f)
    a, fb, loads, junction = open_loop(family, f), net.feedback, net.loads, net.junction
    if stage.role is Role.BUFFER:  # a follower: its junction is its output
        follows = _series_input(circuit, stage, ac, f)
        return (LoopResponse(f, a * follows * _solve(ac.output_ohm, [[loads[0] + junction]])),)
    if stage.isolation:
        return (LoopResponse(f, a * _solve(ac.output_ohm, _isolated_rows(circuit, stage, net))),)
    if stage.role is not Role.NODE:
        rows = [[loads[0] + fb[0], -fb[0]], [-fb[0], junction + fb[0]]]
        return (LoopResponse(f, a * _solve(ac.output_ohm, rows)),)
    c_off = 2j * np.pi * f * D1N4148.junction_f
    found = []
    for on in (0, 1):
        off = 1 - on
        rows = [
            [loads[0] + loads[1 + on] + fb[on] + c_off, -c_off, -fb[on]],
            [-c_off, loads[1 + off] + fb[off] + c_off, -fb[off]],
            [-fb[on], -fb[off], junction + fb[0] + fb[1]],
        ]
        found.append(LoopResponse(f, a * _solve(ac.output_ohm, rows)))
    return tuple(found)


def _isolated_rows(circuit: Circuit, stage: Stage, net: _Network) -> list[list[Admittance]]:
    """A summer behind its isolation resistor (``Stage.isolation``): nodes op-amp output, pin,
    junction; the feedback resistor reads the pin, its capacitor the op-amp output."""
    g_iso = np.full(len(FREQUENCIES_HZ), 1.0 / isolation_ohm(circuit, stage), dtype=np.complex128)
    y_c = net.capacitors[0] if net.capacitors else np.zeros_like(g_iso)
    y_r = net.feedback[0] - y_c
    return [
        [g_iso + y_c, -g_iso, -y_c],
        [-g_iso, net.loads[0] + g_iso + y_r, -y_r],
        [-y_c, -y_r, net.junction + y_r + y_c],
    ]


def _series_input(
    circuit: Circuit, stage: Stage, ac: AcFigures, f: npt.NDArray[np.float64]
) -> Admittance:
    """A follower's + input behind its series resistor ``R`` (``Stage.series``): the output's
    swing reaches the + input through the differential input capacitance, so the error the
    op-amp sees is ``1 - jwRCd / (1 + jwR(Cd + Ccm))`` of the output's (1 without a resistor)."""
    r = sum(circuit.part(d).ohm for d in stage.series)
    w = 2j * np.pi * f
    coupled = 1.0 - w * r * ac.input_diff_f / (1.0 + w * r * (ac.input_diff_f + ac.input_cm_f))
    return np.asarray(coupled, dtype=np.complex128)


def _solve(output_ohm: float, rows: Sequence[Sequence[Admittance]]) -> Admittance:
    """The last node's voltage when a 1 V source drives node 0 through ``output_ohm``."""
    n, count = len(rows), len(FREQUENCIES_HZ)
    y = np.zeros((count, n, n), dtype=np.complex128)
    for i in range(n):
        for k in range(n):
            y[:, i, k] = rows[i][k]
    g_out = 1.0 / max(output_ohm, 1e-3)
    y[:, 0, 0] += g_out
    rhs = np.zeros((count, n, 1), dtype=np.complex128)
    rhs[:, 0, 0] = g_out
    solved: Admittance = np.linalg.solve(y, rhs)[:, -1, 0]
    return solved
