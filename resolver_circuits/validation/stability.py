"""Loop stability of every op-amp stage of a board as built, measured in ngspice.

Method (``docs/validation.md``, "Stability"): every section runs the AC macro-model of the
circuit's family (``spice.ac_model``: datasheet GBW, a second pole for the datasheet's
unity-gain phase margin, input capacitance, open-loop output impedance), every tendon output
carries ``CABLE_F`` of cable and the external load, and each stage's loop is broken in turn by
Middlebrook voltage injection inside its op-amp (``spice.loopgain``). The operating points
make each rectifier diode conduct in turn: for every diode, the seeded input point (within
80% of full scale) that drives it hardest in the ideal evaluation of the circuit
(``circuit.ideal.nominal.evaluate_circuit``). Every stage is measured at every such point, and a
stage's figure is its worst over them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from resolver_circuits.circuit.ideal.nominal import evaluate_circuit
from resolver_circuits.circuit.interface import BIAS_PIN
from resolver_circuits.circuit.model import Circuit, Role
from resolver_circuits.circuit.passes.compensation import compensate
from resolver_circuits.circuit.passes.loop_model import CABLE_F
from resolver_circuits.circuit.passes.stage_design import PHASE_MARGIN_GOAL_DEG, stage_target_deg
from resolver_circuits.errors import CircuitError
from resolver_circuits.parts.opamps import opamp
from resolver_circuits.spice.ac_model import ac_model
from resolver_circuits.spice.loopgain import break_loop, loop_gain_job, loop_response
from resolver_circuits.spice.netlist import write_netlist
from resolver_circuits.spice.session import NgspiceSession
from resolver_circuits.spice.testbench import Fixture

MEASURE_ROUNDS = 4
CANDIDATE_POINTS = 200
DRIVE_FRACTION = 0.8


@dataclass(frozen=True, slots=True)
class StageLoop:
    """One stage's loop gain at one operating point.

    Attributes:
        stage, section: the stage and its op-amp section.
        point: the diode the operating point was chosen to make conduct.
        conducting: the stage's own conducting diode there ("" for a linear stage).
        crossover_hz: where |T| falls through 1 (``nan``: no crossover).
        phase_margin_deg: 180 deg plus the phase of T there.
    """

    stage: str
    section: str
    point: str
    conducting: str
    crossover_hz: float
    phase_margin_deg: float


@dataclass(frozen=True)
class Stability:
    """Every stage's loop at every operating point, for one op-amp family and cable."""

    opamp: str
    cable_f: float
    loops: tuple[StageLoop, ...]

    def worst(self) -> tuple[StageLoop, ...]:
        """Per stage (build order), its measurement with the smallest phase margin."""
        by_stage: dict[str, StageLoop] = {}
        for loop in self.loops:
            if math.isnan(loop.phase_margin_deg):
                continue
            held = by_stage.get(loop.stage)
            if held is None or loop.phase_margin_deg < held.phase_margin_deg:
                by_stage[loop.stage] = loop
        return tuple(by_stage.values())

    @property
    def min_phase_margin_deg(self) -> float:
        return min((w.phase_margin_deg for w in self.worst()), default=math.nan)


def operating_points(circuit: Circuit, seed: int = 0) -> dict[str, dict[str, float]]:
    """Input pin volts per rectifier diode: the seeded point that drives it hardest.

    A circuit without rectifiers gets one point, ``"linear"``, at 30% of every torque's full
    scale and half the bias range."""
    iface = circuit.interface
    pins = candidate_points(circuit, seed)
    volts = evaluate_circuit(circuit, pins)
    points: dict[str, dict[str, float]] = {}
    for stage in circuit.stages_of(Role.NODE):
        for diode, branch in zip(stage.diodes, stage.outputs[1:], strict=True):
            k = int(np.argmax(np.abs(volts[branch])))
            points[diode] = {p: float(v[k]) for p, v in pins.items()}
    if not points:
        points["linear"] = {p.name: 0.3 * p.full_scale_v for p in iface.torque_pins}
        points["linear"][BIAS_PIN] = 0.5 * iface.input(BIAS_PIN).full_scale_v
    return points


def candidate_points(circuit: Circuit, seed: int = 0) -> dict[str, np.ndarray]:
    """``CANDIDATE_POINTS`` seeded input points (pin volts): torques 20-80% of full scale of
    either sign, the bias 10-80%."""
    iface = circuit.interface
    rng = np.random.default_rng(seed)
    pins = {}
    for pin in iface.inputs:
        low = 0.2 if pin in iface.torque_pins else 0.1
        magnitude = rng.uniform(low, DRIVE_FRACTION, CANDIDATE_POINTS) * pin.full_scale_v
        sign = rng.choice((-1.0, 1.0), CANDIDATE_POINTS) if pin in iface.torque_pins else 1.0
        pins[pin.name] = magnitude * sign
    return pins


def _conducting(circuit: Circuit, levels: dict[str, float]) -> dict[str, str]:
    """Each rectifier stage's conducting diode at a point (ideal evaluation)."""
    volts = evaluate_circuit(circuit, {p: np.array([v]) for p, v in levels.items()})
    found = {}
    for stage in circuit.stages_of(Role.NODE):
        negative = abs(float(volts[stage.outputs[1]][0]))
        positive = abs(float(volts[stage.outputs[2]][0]))
        found[stage.name] = stage.diodes[0] if negative >= positive else stage.diodes[1]
    return found


def stability(circuit: Circuit, session: NgspiceSession, cable_f: float = CABLE_F) -> Stability:
    """Measure every stage's loop gain at every diode's operating point (see the module).

    Raises:
        ValueError: the circuit's op-amp has no AC figures (the ideal model).
        SimulationError: an ngspice run failed.
    """
    family = opamp(circuit.options.opamp)
    model, injected = ac_model(family), ac_model(family, loop_break=True)
    netlist = write_netlist(circuit, model=model)
    iface = circuit.interface
    outputs = tuple(p.name for p in iface.force_pins)
    fixture = Fixture(load_ohm=circuit.options.load_ohm, load_f=cable_f, loaded=outputs)
    points = operating_points(circuit)
    cases = [(label, stage) for label in points for stage in circuit.stages]
    jobs = [
        loop_gain_job(
            break_loop(netlist, stage.section, model, injected),
            iface,
            points[label],
            stage.section,
            fixture,
        )
        for label, stage in cases
    ]
    responses = loop_response(jobs, session)
    states = {label: _conducting(circuit, levels) for label, levels in points.items()}
    loops = tuple(
        StageLoop(
            stage.name,
            stage.section,
            label,
            states[label].get(stage.name, ""),
            response.crossover_hz(),
            response.phase_margin_deg(),
        )
        for (label, stage), response in zip(cases, responses, strict=True)
    )
    return Stability(family.key, cable_f, loops)


def compensated(
    circuit: Circuit, session: NgspiceSession, rounds: int = MEASURE_ROUNDS
) -> tuple[Circuit, Stability]:
    """``circuit.passes.compensation.compensate`` checked in ngspice: a stage measured below
    ``PHASE_MARGIN_GOAL_DEG`` is designed again for a larger model margin (by its shortfall
    plus 1 deg), up to ``rounds`` times. The design stays a pure pass; only the targets come
    from the measurement.

    Raises:
        CircuitError: a stage cannot reach its target with any capacitor, or a stage is still
            short after ``rounds``; one line naming it.
    """
    targets: dict[str, float] = {}
    for _ in range(rounds):
        built = compensate(circuit, targets_deg=targets)
        measured = stability(built, session)
        short = [w for w in measured.worst() if w.phase_margin_deg < PHASE_MARGIN_GOAL_DEG]
        if not short:
            return built, measured
        for w in short:
            stage = next(s for s in circuit.stages if s.name == w.stage)
            base = targets.get(w.stage, stage_target_deg(stage))
            targets[w.stage] = base + PHASE_MARGIN_GOAL_DEG - w.phase_margin_deg + 1.0
    worst = min(measured.worst(), key=lambda w: w.phase_margin_deg)
    raise CircuitError(
        f"stage {worst.stage}: {worst.phase_margin_deg:.1f} deg of phase margin measured after "
        f"{rounds} compensation rounds (goal {PHASE_MARGIN_GOAL_DEG:g}); lower its impedance "
        "level or choose an op-amp with more phase margin"
    )
