"""``compensate(Circuit) -> Circuit``: C0G feedback capacitors for a phase margin of 60 deg.

Each stage is designed by ``circuit.passes.stage_design.design_stage`` on the nodal model of
``circuit.passes.loop_model``: the smallest E12 C0G capacitor across each of its feedback groups
that reaches its target (``DESIGN_MARGIN_DEG``, ``RECTIFIER_MARGIN_DEG``). A tendon output
(``Stage.isolation``) chooses its isolation resistor with its capacitor
(``circuit.passes.isolation``): the capacitor then reads the op-amp's own output.
``validation.stability`` measures the result in ngspice.

What the capacitors cost at ``ERROR_FREQUENCY_HZ``: each stage delays its signal by about
``R_f C_f``; the mismatch of those delays, bounded by ``circuit.passes.delay_error``, is
aimed at the error goal, with junctions brought a decade lower
(``circuit.passes.impedance``) where that helps.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import replace

from resolver_circuits.circuit.model import Circuit, Part, PartKind, Role
from resolver_circuits.circuit.passes.delay_error import delay_error_pct_fs
from resolver_circuits.circuit.passes.impedance import lowered_junctions
from resolver_circuits.circuit.passes.isolation import (
    isolation_ohm,
    with_isolation,
)
from resolver_circuits.circuit.passes.stage_design import (
    StageDesign,
    design_stage,
    feedback_ohm,
    stage_margin,
    stage_target_deg,
)
from resolver_circuits.errors import CircuitError
from resolver_circuits.parts.capacitors import capacitor_value
from resolver_circuits.parts.opamps import opamp
from resolver_circuits.parts.types import OpAmpFamily

ERROR_FREQUENCY_HZ = 1e3
MAX_LOWERINGS = 8


def loop_designs(circuit: Circuit) -> tuple[StageDesign, ...]:
    """Every stage's loop as built (its own capacitors, if any) on the design model, with
    ``CABLE_F`` on the outputs; empty for a family without AC figures (the ideal model)."""
    family = opamp(circuit.options.opamp)
    if family.ac is None:
        return ()
    found = []
    for stage in circuit.stages:
        farad = circuit.part(stage.capacitors[0]).farad if stage.capacitors else 0.0
        margin, crossover = stage_margin(circuit, stage, family, farad)
        ohm, r_iso = feedback_ohm(circuit, stage), isolation_ohm(circuit, stage)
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

    def design_all(c: Circuit) -> dict[str, StageDesign]:
        return _designs(c, family, targets, strict)

    circuit, designs = _within_budget(circuit, design_all(circuit), design_all, budget)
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


Designs = dict[str, StageDesign]


def _within_budget(
    circuit: Circuit, designs: Designs, design_all: Callable[[Circuit], Designs], budget: float
) -> tuple[Circuit, Designs]:
    """One junction a decade lower at a time, the slowest first whose lowering shrinks the
    worst output's bound, while that bound exceeds ``budget`` (``MAX_LOWERINGS`` at most)."""
    for _ in range(MAX_LOWERINGS):
        cost = _worst_error(circuit, designs)[1]
        if cost <= budget:
            break
        slowest = sorted(designs.values(), key=lambda d: -d.delay_s)
        trials = lowered_junctions(circuit, [d.stage for d in slowest if d.delay_s > 0])
        redesigned = ((trial, design_all(trial)) for trial in trials)
        step = next((t for t in redesigned if _worst_error(*t)[1] < cost), None)
        if step is None:
            break
        circuit, designs = step
    return circuit, designs


def _designs(
    circuit: Circuit, family: OpAmpFamily, targets: Mapping[str, float], strict: bool
) -> dict[str, StageDesign]:
    return {
        s.name: design_stage(circuit, s, family, targets.get(s.name, stage_target_deg(s)), strict)
        for s in circuit.stages
    }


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
