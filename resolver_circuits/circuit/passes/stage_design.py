"""``design_stage``: one stage's feedback capacitor (and a tendon output's isolation
resistor) for its phase-margin target on the nodal model (pure).

Each stage's loop is the nodal model of ``circuit.passes.loop_model`` (the AC macro-model,
input capacitance, loads, ``CABLE_F`` on tendon outputs behind their isolation resistor; a
rectifier with each diode conducting in turn). A stage whose margin is below its target
(``DESIGN_MARGIN_DEG``, ``RECTIFIER_MARGIN_DEG``: the 60 deg goal plus the model's optimism
measured in ngspice) gets the smallest E12 C0G capacitor (``parts.capacitors``) across each of
its feedback groups that reaches it: the capacitor's zero cancels the pole of the feedback
resistance against the junction's capacitance. ``circuit.passes.compensation`` puts the
designs on the circuit.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from resolver_circuits.circuit.model import Circuit, Role, Stage
from resolver_circuits.circuit.passes.isolation import (
    ISOLATION_CHOICES_OHM,
    with_isolation,
)
from resolver_circuits.circuit.passes.loads import output_loads
from resolver_circuits.circuit.passes.loop_model import Conductances, conductances, stage_loops
from resolver_circuits.errors import CircuitError
from resolver_circuits.parts.capacitors import C0G_E12_F, capacitor_value
from resolver_circuits.parts.types import OpAmpFamily

PHASE_MARGIN_GOAL_DEG = 60.0
DESIGN_MARGIN_DEG = 62.0
"""The design model's target for a summer or inverter: the goal plus 2 deg, the most the
model was found optimistic on them (``benchmarks/bench_stability.py``)."""
RECTIFIER_MARGIN_DEG = 69.0
"""The target for a precision rectifier: ngspice measured them up to 7.4 deg below the
nodal model (fully-coupled X2 with OPA4192: 63.2 on the model, 55.8 measured; the conducting
diode's series and dynamic resistance matter there, and the model takes it as a short)."""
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


def stage_margin(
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


def feedback_ohm(circuit: Circuit, stage: Stage) -> float:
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
    ohm, base = feedback_ohm(circuit, stage), conductances(circuit, stage)
    best: StageDesign | None = None
    for r_iso in _isolation_choices(circuit, stage):
        trial = with_isolation(circuit, stage.name, r_iso) if r_iso else circuit

        def design(farad: float, r_iso: float = r_iso, trial: Circuit = trial) -> StageDesign:
            margin, crossover = stage_margin(trial, stage, family, farad, base)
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
    ohm = feedback_ohm(circuit, stage)
    isolated = f"with {best.isolation_ohm:g} Ohm of isolation, " if best and stage.isolation else ""
    return CircuitError(
        f"stage {stage.name}: no C0G feedback capacitor from 1 pF to 1 nF gives "
        f"{target_deg:.3g} deg of phase margin on the design model (goal "
        f"{PHASE_MARGIN_GOAL_DEG:g}) with {family.key}: best "
        f"{best.phase_margin_deg if best else math.nan:.1f} deg {isolated}with "
        f"{capacitor_value(best.farad) if best and best.farad else 'no capacitor'}; what would "
        "help: more noise gain at high frequency (an RC from the junction to ground, not built), "
        f"a lower impedance level (feedback {ohm / 1e3:.3g} kOhm), or an op-amp with more "
        "unity-gain phase margin (--opamp)"
    )


def stage_target_deg(stage: Stage) -> float:
    """The design model's margin target of a stage (see ``RECTIFIER_MARGIN_DEG``)."""
    return RECTIFIER_MARGIN_DEG if stage.role is Role.NODE else DESIGN_MARGIN_DEG
