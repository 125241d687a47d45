"""``compensate(Circuit) -> Circuit``: C0G feedback capacitors for a phase margin of 60 deg.

Each stage's loop is designed on the nodal model of ``circuit.passes.loop_model`` (the AC
macro-model, input capacitance, loads, ``CABLE_F`` on tendon outputs; a rectifier with each
diode conducting in turn). A stage whose margin is below its target (``DESIGN_MARGIN_DEG``,
``RECTIFIER_MARGIN_DEG``: the 60 deg goal plus the model's optimism measured in ngspice) gets
the smallest E12 C0G capacitor (``parts.capacitors``) across each of its feedback groups that
reaches it: the capacitor's zero cancels the pole of the feedback resistance against the
junction's capacitance. A tendon output (``Stage.isolation``) chooses its isolation resistor
with its capacitor (``circuit.passes.isolation``): the capacitor then reads the op-amp's own
output. ``validation.stability`` measures the result in ngspice.

What the capacitors cost at ``ERROR_FREQUENCY_HZ``: each stage delays its signal by about
``R_f C_f``; the mismatch of those delays, bounded by ``circuit.passes.delay_error``, is
aimed at the error goal, with junctions brought a decade lower
(``circuit.passes.impedance``) where that helps.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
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
from resolver_circuits.circuit.passes.loop_model import Conductances, conductances, stage_loops
from resolver_circuits.errors import CircuitError
from resolver_circuits.parts.capacitors import C0G_E12_F, capacitor_value
from resolver_circuits.parts.opamps import opamp
from resolver_circuits.parts.types import OpAmpFamily

PHASE_MARGIN_GOAL_DEG = 60.0
DESIGN_MARGIN_DEG = 62.0
"""The design model's target for a summer or inverter: the goal plus 2 deg, the most the
model was found optimistic on them (``benchmarks/bench_stability.py``)."""
RECTIFIER_MARGIN_DEG = 69.0
"""The target for a precision rectifier: ngspice measured them up to 7.4 deg below the
nodal model (fully-coupled X2 with OPA4192: 63.2 on the model, 55.8 measured; the conducting
diode's series and dynamic resistance matter there, and the model takes it as a short)."""
ERROR_FREQUENCY_HZ = 1e3
MAX_LOWERINGS = 8
COARSE_STEP = 3
"""The capacitor search's stride through the E12 values (four per decade) before it refines."""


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
    circuit: Circuit,
    stage: Stage,
    family: OpAmpFamily,
    farad: float,
    base: Conductances | None = None,
) -> tuple[float, float]:
    """(worst phase margin, its crossover) with ``farad`` across every feedback group
    (a margin that cannot be computed counts as -inf)."""
    loops = stage_loops(circuit, stage, family, tuple(farad for _ in stage.feedback), base)
    found = [(r.phase_margin_deg(), r) for r in loops]
    margin, worst = min(found, key=lambda m: m[0] if math.isfinite(m[0]) else -math.inf)
    return margin, worst.crossover_hz()


def _feedback_ohm(circuit: Circuit, stage: Stage) -> float:
    return max((sum(circuit.part(d).ohm for d in g) for g in stage.feedback), default=0.0)


def design_stage(
    circuit: Circuit,
    stage: Stage,
    family: OpAmpFamily,
    target_deg: float = DESIGN_MARGIN_DEG,
    strict: bool = True,
) -> StageDesign:
    """The smallest capacitor (0: none) that gives ``stage`` ``target_deg`` on the model; for
    a tendon output, with the smallest isolation resistor (``ISOLATION_CHOICES_OHM``, those
    its part can drive) that allows it: a larger one than needed leaves the cable's pole-zero
    pair inside the closed loop's band, and the step rings (measured: 31% overshoot on one-dof
    with OPA4192 and 499 Ohm, 1% with 100 Ohm). A follower has no feedback to compensate: its
    own margin is reported, never refused.

    Raises:
        CircuitError: with ``strict``, no capacitor from 1 pF to 1 nF does; one line naming
            the stage (without ``strict``, the design with the best margin is returned).
    """
    ohm, base = _feedback_ohm(circuit, stage), conductances(circuit, stage)
    best: StageDesign | None = None
    for r_iso in _isolation_choices(circuit, stage):
        trial = with_isolation(circuit, stage.name, r_iso) if r_iso else circuit

        def design(farad: float, r_iso: float = r_iso, trial: Circuit = trial) -> StageDesign:
            margin, crossover = _margin(trial, stage, family, farad, base)
            return StageDesign(stage.name, farad, crossover, margin, ohm * farad, r_iso)

        found, tried = _smallest(design, target_deg, stage.feedback != ())
        if found is not None:
            return found
        best = max((d for d in (best, *tried) if d is not None), key=_margin_of, default=None)
    if best is not None and (not strict or not stage.feedback):
        return best
    raise _refusal(circuit, stage, family, target_deg, best)


def _margin_of(design: StageDesign) -> float:
    return design.phase_margin_deg if math.isfinite(design.phase_margin_deg) else -math.inf


def _smallest(
    design: Callable[[float], StageDesign], target_deg: float, has_feedback: bool
) -> tuple[StageDesign | None, list[StageDesign]]:
    """The design with the smallest capacitor (none first) that reaches ``target_deg``, and
    every design tried: every third E12 value first, then the two below the first that
    reaches it, or the four around the best when none does (the margin rises with the
    capacitor up to a single peak)."""
    tried = [design(0.0)]
    if _margin_of(tried[0]) >= target_deg or not has_feedback:
        return (tried[0] if _margin_of(tried[0]) >= target_deg else None), tried
    values = C0G_E12_F
    for k in range(0, len(values), COARSE_STEP):
        coarse = design(values[k])
        tried.append(coarse)
        if _margin_of(coarse) >= target_deg:
            for fine in values[max(k - COARSE_STEP + 1, 0) : k]:
                tried.append(design(fine))
                if _margin_of(tried[-1]) >= target_deg:
                    return tried[-1], tried
            return coarse, tried
    peak = values.index(max(tried[1:], key=_margin_of).farad)  # none reaches it: refine the peak
    for k in range(max(peak - COARSE_STEP + 1, 0), min(peak + COARSE_STEP, len(values))):
        if k != peak:
            tried.append(design(values[k]))
    return None, tried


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
            x
            for x in output_loads(with_isolation(circuit, stage.name, r), external)
            if x.stage == stage.name
        ).ok
    ]
    return (ISOLATION_CHOICES_OHM[0], *fits)


def _refusal(
    circuit: Circuit,
    stage: Stage,
    family: OpAmpFamily,
    target_deg: float,
    best: StageDesign | None,
) -> CircuitError:
    """The one line for a stage that no capacitor brings to ``target_deg``."""
    ohm = _feedback_ohm(circuit, stage)
    isolated = f"with {best.isolation_ohm:g} Ohm of isolation, " if best and stage.isolation else ""
    return CircuitError(
        f"stage {stage.name}: no C0G feedback capacitor from 1 pF to 1 nF gives "
        f"{target_deg:.3g} deg of phase margin on the design model (goal "
        f"{PHASE_MARGIN_GOAL_DEG:g}) with {family.key}: best "
        f"{best.phase_margin_deg if best else math.nan:.1f} deg {isolated}with "
        f"{capacitor_value(best.farad) if best and best.farad else 'no capacitor'}; what would "
        "help: a lower "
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
    strict: bool = True,
) -> Circuit:
    """The circuit with a C0G capacitor across every feedback group of each stage that needs
    one (``Stage.capacitors``; designators after the existing capacitors), each tendon
    output's isolation resistor chosen with it, and junctions a decade lower where that
    brings the capacitors' 1 kHz error within the budget. Stability is not traded: where no
    lowering is possible the capacitors stay, and ``circuit.json`` reports the error they add
    against the goal (``added_error_pct_fs``); only an explicit ``budget_pct_fs`` refuses.

    Args:
        circuit: a circuit whose op-amp family has AC figures (the ideal model is returned
            unchanged: it has no poles to compensate).
        budget_pct_fs: the largest added error at 1 kHz (``added_error_pct_fs``), refused
            beyond; None: the circuit's ``error_goal_pct_fs``, aimed at but not refused.
        targets_deg: a design-model margin per stage in place of ``DESIGN_MARGIN_DEG`` (where
            a measurement found the model optimistic: ``validation.stability.compensated``).
        strict: refuse a stage that cannot reach its margin; without it, such a stage gets
            the capacitor (and isolation) with its best margin, which ``circuit.json`` ->
            ``stability`` reports below the goal (the compile chain's mode, see
            ``docs/hardware.md``).

    Raises:
        CircuitError: a stage cannot reach the margin, or the capacitors cost more than an
            explicit budget; one line naming the stage or output and what would help.
    """
    family = opamp(circuit.options.opamp)
    if family.ac is None:
        return circuit
    circuit = without_compensation(circuit)
    targets = targets_deg or {}
    budget = circuit.options.error_goal_pct_fs if budget_pct_fs is None else budget_pct_fs
    designs = _designs(circuit, family, targets, strict)
    for _ in range(MAX_LOWERINGS):
        cost = _worst_error(circuit, designs)
        if cost[1] <= budget:
            return _with_capacitors(circuit, designs)
        slowest = sorted(designs.values(), key=lambda d: -d.delay_s)
        names = [d.stage for d in slowest if d.delay_s > 0]
        better = []
        for trial in lowered_junctions(circuit, names):
            trial_designs = _designs(trial, family, targets, strict)
            trial_cost = _worst_error(trial, trial_designs)[1]
            if trial_cost < cost[1]:
                better.append((trial_cost, trial, trial_designs))
                break
        if not better:
            break
        _, circuit, designs = better[0]
    worst, error = _worst_error(circuit, designs)
    if error <= budget or budget_pct_fs is None:
        return _with_capacitors(circuit, designs)
    slowest_stage = max(designs.values(), key=lambda d: d.delay_s)
    raise CircuitError(
        f"the feedback capacitors add {error:.3g}% FS at {ERROR_FREQUENCY_HZ:g} Hz on "
        f"{worst} (budget {budget:g}% FS; {slowest_stage.stage} alone delays "
        f"{slowest_stage.delay_s * 1e9:.0f} ns, and no junction can come down a decade); "
        "choose a faster op-amp (--opamp) or a wider error goal"
    )


def _designs(
    circuit: Circuit, family: OpAmpFamily, targets: Mapping[str, float], strict: bool
) -> dict[str, StageDesign]:
    return {
        s.name: design_stage(circuit, s, family, targets.get(s.name, stage_target_deg(s)), strict)
        for s in circuit.stages
    }


def stage_target_deg(stage: Stage) -> float:
    """The design model's margin target of a stage (see ``RECTIFIER_MARGIN_DEG``)."""
    return RECTIFIER_MARGIN_DEG if stage.role is Role.NODE else DESIGN_MARGIN_DEG


def _worst_error(circuit: Circuit, designs: dict[str, StageDesign]) -> tuple[str, float]:
    """(the output, its added error at ``ERROR_FREQUENCY_HZ``) of the worst output."""
    errors = added_error_pct_fs(circuit, designs)
    worst = max(errors, key=lambda k: errors[k], default="")
    return worst, errors.get(worst, 0.0)


def compensate_in_chain(circuit: Circuit) -> Circuit:
    """The compile chain's pass: ``compensate`` without refusing (``strict=False``). A stage
    whose best design stays below the goal keeps it, and ``circuit.json`` -> ``stability``
    marks it (``meets_goal``): with the TL074C a few structures have such a stage (a summer
    whose noise gain is near 1 meets the part's own 56 deg), and refusing them would refuse
    the default part there (docs/validation.md, "Stability")."""
    return compensate(circuit, strict=False)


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
