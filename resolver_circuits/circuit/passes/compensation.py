"""``compensate(Circuit) -> Circuit``: C0G feedback capacitors for a phase margin of 60 deg.

Each stage's loop is designed on the nodal model of ``circuit.passes.loop_model`` (the AC
macro-model, input capacitance, loads, ``CABLE_F`` on tendon outputs; a rectifier with each
diode conducting in turn). A stage whose margin is below ``DESIGN_MARGIN_DEG`` (the 60 deg
goal plus 1 deg for the model's optimism measured on the summers) gets the smallest E12 C0G
capacitor (``parts.capacitors``) across each of its feedback groups that reaches it: the
capacitor's zero cancels the pole of the feedback resistance against the junction's
capacitance. ``validation.stability`` measures the result in ngspice.

What the capacitors cost at ``ERROR_FREQUENCY_HZ``: each stage delays its signal by about
``R_f C_f``. A common delay of every path to an output is a pure delay, which a motor driver
does not see as error; the mismatch is. The bound is ``2 pi f (tau_max - tau_min)`` of full
scale per output, with ``tau`` summed along every path from an input pin, and it must stay
within ``budget_pct_fs``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace

from resolver_circuits.circuit.model import Circuit, Part, PartKind, Role, Stage
from resolver_circuits.circuit.passes.delay_error import delay_error_pct_fs
from resolver_circuits.circuit.passes.impedance import lowered_junctions
from resolver_circuits.circuit.passes.isolation import (
    ISOLATION_CHOICES_OHM,
    isolation_ohm,
    with_isolation,
)
from resolver_circuits.circuit.passes.loads import output_loads
from resolver_circuits.circuit.passes.loop_model import stage_loops
from resolver_circuits.errors import CircuitError
from resolver_circuits.parts.capacitors import C0G_E12_F, capacitor_value
from resolver_circuits.parts.opamps import opamp
from resolver_circuits.parts.types import OpAmpFamily

PHASE_MARGIN_GOAL_DEG = 60.0
DESIGN_MARGIN_DEG = 61.0
ERROR_FREQUENCY_HZ = 1e3
MAX_LOWERINGS = 8


@dataclass(frozen=True, slots=True)
class StageDesign:
    """One stage's designed loop (the nodal model's figures, worst conducting diode).

    ``isolation_ohm`` is a tendon output's chosen isolation resistor (0: the stage has none).
    """

    stage: str
    farad: float
    crossover_hz: float
    phase_margin_deg: float
    delay_s: float
    isolation_ohm: float = 0.0


def _margin(
    circuit: Circuit, stage: Stage, family: OpAmpFamily, farad: float
) -> tuple[float, float]:
    """(worst phase margin, its crossover) with ``farad`` across every feedback group."""
    loops = stage_loops(circuit, stage, family, tuple(farad for _ in stage.feedback))
    worst = min(
        loops, key=lambda r: r.phase_margin_deg() if math.isfinite(r.phase_margin_deg()) else -1e9
    )
    return worst.phase_margin_deg(), worst.crossover_hz()


def _feedback_ohm(circuit: Circuit, stage: Stage) -> float:
    return max((sum(circuit.part(d).ohm for d in g) for g in stage.feedback), default=0.0)


def design_stage(
    circuit: Circuit, stage: Stage, family: OpAmpFamily, target_deg: float = DESIGN_MARGIN_DEG
) -> StageDesign:
    """The smallest capacitor (0: none) that gives ``stage`` ``target_deg`` on the model; for
    a tendon output, over the isolation resistors (``ISOLATION_CHOICES_OHM``) its part can
    drive, the one that needs the smallest capacitor (the smallest resistor on a tie).

    Raises:
        CircuitError: no capacitor from 1 pF to 1 nF does; one line naming the stage.
    """
    best = (-math.inf, 0.0)
    ohm = _feedback_ohm(circuit, stage)
    found: list[StageDesign] = []
    for r_iso in _isolation_choices(circuit, stage):
        trial = with_isolation(circuit, stage.name, r_iso) if r_iso else circuit
        for farad in (0.0, *C0G_E12_F) if stage.feedback else (0.0,):
            margin, crossover = _margin(trial, stage, family, farad)
            if math.isfinite(margin) and margin >= target_deg:
                found.append(StageDesign(stage.name, farad, crossover, margin, ohm * farad, r_iso))
                break
            if math.isfinite(margin) and margin > best[0]:
                best = (margin, farad)
    if found:
        return min(found, key=lambda d: (d.farad, d.isolation_ohm))
    raise _refusal(circuit, stage, family, target_deg, best)


def _isolation_choices(circuit: Circuit, stage: Stage) -> tuple[float, ...]:
    """The isolation resistors a stage may take: those that keep its output within its part's
    guarantee (the smallest always, so the loads pass's verdict stands); (0,) without one."""
    if not stage.isolation:
        return (0.0,)
    external = circuit.options.load_ohm
    fits = [
        r
        for r in ISOLATION_CHOICES_OHM[1:]
        if next(
            x for x in output_loads(with_isolation(circuit, stage.name, r), external)
            if x.stage == stage.name
        ).ok
    ]
    return (ISOLATION_CHOICES_OHM[0], *fits)


def _refusal(
    circuit: Circuit,
    stage: Stage,
    family: OpAmpFamily,
    target_deg: float,
    best: tuple[float, float],
) -> CircuitError:
    """The one line for a stage that no capacitor brings to ``target_deg``."""
    if not stage.feedback:
        return CircuitError(
            f"stage {stage.name}: a follower of {family.key} has {best[0]:.1f} deg of phase "
            f"margin (goal {PHASE_MARGIN_GOAL_DEG:g}) and no feedback resistor to compensate; "
            "choose an op-amp with more unity-gain phase margin or leave out the input buffers"
        )
    ohm = _feedback_ohm(circuit, stage)
    isolated = (
        f"with {ISOLATION_CHOICES_OHM[-1]:g} Ohm of isolation, " if stage.isolation else ""
    )
    return CircuitError(
        f"stage {stage.name}: no C0G feedback capacitor from 1 pF to 1 nF gives "
        f"{target_deg:.3g} deg of phase margin on the design model (goal "
        f"{PHASE_MARGIN_GOAL_DEG:g} plus design margin) with {family.key}: best "
        f"{best[0]:.1f} deg {isolated}with "
        f"{capacitor_value(best[1]) if best[1] else 'no capacitor'}; what would help: a lower "
        f"noise gain or impedance level (feedback {ohm / 1e3:.3g} kOhm), or an op-amp with more "
        "unity-gain phase margin (--opamp)"
    )


def loop_designs(circuit: Circuit) -> tuple[StageDesign, ...]:
    """Every stage's loop as built (its own capacitors, if any) on the design model, with
    ``CABLE_F`` on the outputs; empty for a family without AC figures (the ideal model)."""
    family = opamp(circuit.options.opamp)
    if family.ac is None:
        return ()
    found = []
    for stage in circuit.stages:
        farad = circuit.part(stage.capacitors[0]).farad if stage.capacitors else 0.0
        margin, crossover = _margin(circuit, stage, family, farad)
        ohm, r_iso = _feedback_ohm(circuit, stage), isolation_ohm(circuit, stage)
        found.append(StageDesign(stage.name, farad, crossover, margin, ohm * farad, r_iso))
    return tuple(found)


def added_error_pct_fs(circuit: Circuit, designs: dict[str, StageDesign]) -> dict[str, float]:
    """Per tendon output, the bound of the error the capacitors add at
    ``ERROR_FREQUENCY_HZ`` once the common delay is aligned (``circuit.passes.delay_error``)."""
    farads = {name: d.farad for name, d in designs.items()}
    return delay_error_pct_fs(circuit, farads, ERROR_FREQUENCY_HZ)


def compensate(
    circuit: Circuit,
    budget_pct_fs: float | None = None,
    targets_deg: Mapping[str, float] | None = None,
) -> Circuit:
    """The circuit with a C0G capacitor across every feedback group of each stage that needs
    one (``Stage.capacitors``; designators after the existing capacitors).

    Args:
        circuit: a circuit whose op-amp family has AC figures (the ideal model is returned
            unchanged: it has no poles to compensate).
        budget_pct_fs: the largest added error at 1 kHz (``added_error_pct_fs``); default
            the circuit's ``error_goal_pct_fs``.
        targets_deg: a design-model margin per stage in place of ``DESIGN_MARGIN_DEG`` (where
            a measurement found the model optimistic: ``validation.stability.compensated``).

    Raises:
        CircuitError: a stage cannot reach the margin, or the capacitors cost more than the
            budget; one line naming the stage or output and what would help.
    """
    family = opamp(circuit.options.opamp)
    if family.ac is None:
        return circuit
    circuit = without_compensation(circuit)
    targets = targets_deg or {}
    budget = circuit.options.error_goal_pct_fs if budget_pct_fs is None else budget_pct_fs
    designs = _designs(circuit, family, targets)
    for _ in range(MAX_LOWERINGS):
        cost = _worst_error(circuit, designs)
        if cost[1] <= budget:
            return _with_capacitors(circuit, designs)
        slowest = sorted(designs.values(), key=lambda d: -d.delay_s)
        names = [d.stage for d in slowest if d.delay_s > 0]
        better = []
        for trial in lowered_junctions(circuit, names):
            trial_designs = _designs(trial, family, targets)
            trial_cost = _worst_error(trial, trial_designs)[1]
            if trial_cost < cost[1]:
                better.append((trial_cost, trial, trial_designs))
                break
        if not better:
            break
        _, circuit, designs = better[0]
    worst, error = _worst_error(circuit, designs)
    if error <= budget:
        return _with_capacitors(circuit, designs)
    slowest_stage = max(designs.values(), key=lambda d: d.delay_s)
    raise CircuitError(
        f"the feedback capacitors add {error:.3g}% FS at {ERROR_FREQUENCY_HZ:g} Hz on "
        f"{worst} (budget {budget:g}% FS; {slowest_stage.stage} alone delays "
        f"{slowest_stage.delay_s * 1e9:.0f} ns, and no junction can come down a decade); "
        "choose a faster op-amp (--opamp) or a wider error goal"
    )


def _designs(
    circuit: Circuit, family: OpAmpFamily, targets: Mapping[str, float]
) -> dict[str, StageDesign]:
    return {
        s.name: design_stage(circuit, s, family, targets.get(s.name, DESIGN_MARGIN_DEG))
        for s in circuit.stages
    }


def _worst_error(circuit: Circuit, designs: dict[str, StageDesign]) -> tuple[str, float]:
    """(the output, its added error at ``ERROR_FREQUENCY_HZ``) of the worst output."""
    errors = added_error_pct_fs(circuit, designs)
    worst = max(errors, key=lambda k: errors[k], default="")
    return worst, errors.get(worst, 0.0)


def without_compensation(circuit: Circuit) -> Circuit:
    """The circuit without its feedback capacitors (a pass run again designs them anew)."""
    dropped = {d for s in circuit.stages for d in s.capacitors}
    if not dropped:
        return circuit
    return replace(
        circuit,
        parts=tuple(p for p in circuit.parts if p.designator not in dropped),
        stages=tuple(replace(s, capacitors=()) for s in circuit.stages),
    )


def _with_capacitors(circuit: Circuit, designs: dict[str, StageDesign]) -> Circuit:
    for design in designs.values():
        if design.isolation_ohm > 0:
            circuit = with_isolation(circuit, design.stage, design.isolation_ohm)
    count = len(circuit.parts_of(PartKind.CAPACITOR))
    parts, stages = list(circuit.parts), []
    for stage in circuit.stages:
        farad = designs[stage.name].farad
        if farad <= 0:
            stages.append(stage)
            continue
        ends = stage.outputs[1:] if stage.role is Role.NODE else stage.outputs[:1]
        if stage.isolation:  # from the op-amp's own output, in front of R_iso
            ends = (circuit.section(stage.section).out,)
        names = []
        for end in ends[: len(stage.feedback)]:
            count += 1
            names.append(f"C{count}")
            parts.append(
                Part(
                    f"C{count}",
                    PartKind.CAPACITOR,
                    capacitor_value(farad),
                    (stage.junction, end),
                    farad=farad,
                    owner=stage.name,
                    purpose=f"feedback compensation {stage.name}",
                )
            )
        stages.append(replace(stage, capacitors=tuple(names)))
    return replace(circuit, parts=tuple(parts), stages=tuple(stages))
