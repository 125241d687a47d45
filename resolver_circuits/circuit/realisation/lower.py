"""``design`` and ``lower``: a resolver to an op-amp circuit, stage by stage (the compile chain's
lowering steps, run by ``circuit.compile``).

design: plan (polarity, junction weights; ``circuit.planning.polarity`` or the literal
``circuit.planning.direct``) -> scaling (volts per newton) -> spread techniques (drop, replan, joint
scaling) ; then realise: junction values (E-series, series pairs, T-networks) -> parts with
designators and nets -> op-amp sections packed into packages.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from resolver_circuits.circuit.interface import (
    BIAS_PIN,
    Interface,
    SignalPin,
    force_pin,
    motor_pin,
    torque_pin,
)
from resolver_circuits.circuit.model import VCC, VEE, Circuit, Role, Stage
from resolver_circuits.circuit.options import CircuitOptions, Lowering
from resolver_circuits.circuit.planning.bounds import bounds_of
from resolver_circuits.circuit.planning.direct import direct_plan
from resolver_circuits.circuit.planning.plan import Junction, Plan
from resolver_circuits.circuit.planning.polarity import plan
from resolver_circuits.circuit.planning.signals import basis_of
from resolver_circuits.circuit.planning.sources import Source, SourceKind, source_net, source_text
from resolver_circuits.circuit.realisation.junctions import junction_values
from resolver_circuits.circuit.realisation.packages import allocate
from resolver_circuits.circuit.realisation.scaling import Scaling, scale
from resolver_circuits.circuit.realisation.spread import fit
from resolver_circuits.circuit.realisation.stages import Parts, build_stage
from resolver_circuits.circuit.realisation.techniques import DroppedTerm, Technique, TechniqueUse
from resolver_circuits.circuit.realisation.values import format_ohm
from resolver_circuits.core.motors import Motors
from resolver_circuits.core.render import TEXT, equation_lines
from resolver_circuits.core.resolver import Resolver
from resolver_circuits.errors import CircuitError
from resolver_circuits.parts.opamps import opamp

#: Plans kept by ``design`` (the polarity plan solves one LP per junction and candidate).
PLANS_KEPT = 32

EquationLines = tuple[list[tuple[str, str]], list[tuple[str, str]]]


@dataclass(frozen=True)
class Design:
    """What a lowering decides before any value is realised: the plan, the scaling, and the
    techniques used for wide spreads. Realising values (``lower``) can be repeated with
    tighter matching options without re-planning."""

    plan: Plan
    scaling: Scaling
    techniques: tuple[TechniqueUse, ...]
    dropped: tuple[DroppedTerm, ...]
    absolutes: dict[str, tuple[int, ...]]


def design(resolver: Resolver, max_torque_nm: tuple[float, ...], options: CircuitOptions) -> Design:
    """Plan, scale and fit a resolver's circuit for the torque box ``max_torque_nm``.

    Raises:
        CircuitError: no plan or scaling fits; the message names the stage.
    """
    basis = basis_of(resolver)
    t_max = np.array(max_torque_nm) / resolver.structure.radii_array()
    bounds = bounds_of(basis, t_max)
    lowering = options.lowering
    if lowering is Lowering.DIRECT:
        the_plan = direct_plan(resolver, basis)
    else:
        the_plan = _folded_plan(resolver, tuple(max_torque_nm))
    scaling = scale(resolver, basis, bounds, the_plan, max_torque_nm, options)
    fitted = fit(resolver.structure, basis, bounds, the_plan, scaling, options)
    n = basis.n_joints
    absolutes = {
        j.name: tuple(
            int(k)
            for k in np.flatnonzero(np.abs(basis.arguments[j.index][n : n + basis.n_nodes]) > 1e-12)
        )
        for j in fitted.plan.junctions
        if j.role is Role.NODE and lowering is Lowering.FOLDED
    }
    return Design(fitted.plan, fitted.scaling, fitted.techniques, fitted.dropped, absolutes)


@lru_cache(maxsize=PLANS_KEPT)
def _folded_plan(resolver: Resolver, max_torque_nm: tuple[float, ...]) -> Plan:
    """The default lowering's plan: a pure function of the resolver and the torque box, so the
    part choice's candidates (which differ in parts, not in the box) share it."""
    basis = basis_of(resolver)
    t_max = np.array(max_torque_nm) / resolver.structure.radii_array()
    return plan(resolver, basis, bounds_of(basis, t_max))


def lower(
    resolver: Resolver, options: CircuitOptions, motors: Motors | None, designed: Design
) -> Circuit:
    """Realise a design's values, parts and packages (``motors``: add motor-torque pins).

    Raises:
        CircuitError: a stage would swing beyond the rails; the message names the stage.
    """
    the_plan, scaling = designed.plan, designed.scaling
    structure = resolver.structure
    family = opamp(options.opamp)
    headroom = family.headroom_v
    parts = Parts()
    stages, uses = _stages(resolver, designed, options, parts)
    _check_swing(stages, options.supply_v, headroom)
    sections, packaged = allocate(stages, parts.parts, options.package, family)
    links = tuple((force_pin(t), motor_pin(t)) for t in structure.tendons) if motors else ()
    order = {j.name: k for k, j in enumerate(the_plan.junctions)}
    return Circuit(
        name=structure.name,
        interface=_interface(resolver, motors, scaling, options),
        parts=tuple(packaged),
        sections=sections,
        stages=tuple(
            replace(s, section=sec.designator) for s, sec in zip(stages, sections, strict=False)
        ),
        links=links,
        options=options,
        family=family,
        max_bias_n=scaling.max_bias_n,
        force_v_per_n=scaling.force_v_per_n,
        headroom_v=headroom,
        lowering=options.lowering,
        naive_opamps=3 * len(resolver.nodes) + structure.n_tendons + 1,
        techniques=tuple(sorted(uses, key=lambda u: (order[u.stage], u.technique.value))),
        dropped=designed.dropped,
        absolutes=tuple((name, nodes) for name, nodes in designed.absolutes.items() if nodes),
        inverter_reasons=_reasons(the_plan),
    )


def _stages(
    resolver: Resolver, designed: Design, options: CircuitOptions, parts: Parts
) -> tuple[list[Stage], list[TechniqueUse]]:
    """Every junction's values, parts and stage, with the T-networks used on the way."""
    structure, scaling = resolver.structure, designed.scaling
    lines = equation_lines(resolver, TEXT, inline=False)
    levels = _levels(designed.plan)
    stages, uses = [], list(designed.techniques)
    gains: dict[Source, float] = {}
    for junction in designed.plan.junctions:
        values = junction_values(junction, scaling, options, gains)
        gains.update(zip(junction.outputs, values.output_gains(), strict=True))
        stage = build_stage(structure, junction, values, scaling, parts, levels[junction.name])
        text = _equation(resolver, junction, lines, designed.absolutes.get(junction.name, ()))
        stages.append(replace(stage, equation=text, block=_block(resolver, junction)))
        for source, network in values.t_networks:
            detail = f"input {source_net(structure, source)}: R_eq {format_ohm(network.ohm)}"
            uses.append(TechniqueUse(junction.name, Technique.T_NETWORK, detail))
        for detail in values.range_details(structure):
            uses.append(TechniqueUse(junction.name, Technique.ORDERABLE, detail))
    return stages, uses


def _block(resolver: Resolver, junction: Junction) -> int | None:
    """The structure block whose signals a junction computes (None: the bias inverter)."""
    blocks = resolver.structure.blocks
    source = junction.outputs[0]
    if junction.role is Role.OUTPUT:
        tendon = junction.index
    elif junction.role is Role.INVERTER and source.kind.is_bias:
        return None
    elif junction.role is Role.INVERTER and source.kind.is_torque:
        return next(b for b, block in enumerate(blocks) if source.index in block.joints)
    else:  # a rectifier, summer or absolute-value stage, or an inverter of one of its signals
        node = resolver.nodes[source.index if junction.role is Role.INVERTER else junction.index]
        tendon = (*node.low, *node.high)[0]
    return next(b for b, block in enumerate(blocks) if tendon in block.tendons)


def _reasons(the_plan: Plan) -> tuple[tuple[str, str], ...]:
    """Why each inverter is there, in stage order (the literal lowering's by construction)."""
    given = dict(the_plan.reasons)
    return tuple(
        (j.name, given.get(j.name, "the equation as written needs this sign"))
        for j in the_plan.junctions
        if j.role is Role.INVERTER
    )


def _levels(the_plan: Plan) -> dict[str, int]:
    """Rectifiers in series from the input pins up to and including each junction."""
    by_signal: dict[object, int] = {}
    levels: dict[str, int] = {}
    for junction in the_plan.junctions:
        below = [by_signal[s] for s, _ in junction.inputs if s in by_signal]
        own = max(below, default=0) + (1 if junction.role is Role.NODE else 0)
        levels[junction.name] = own
        for out in junction.outputs:
            by_signal[out] = own
    return levels


def _equation(
    resolver: Resolver, junction: Junction, lines: EquationLines, absolutes: tuple[int, ...]
) -> str:
    """What the junction's op-amp computes, in the resolver's notation."""
    nodes, outputs = lines
    structure = resolver.structure
    k = junction.index
    if junction.role is Role.OUTPUT:
        tendon = structure.tendons[k]
        return f"{tendon} = " + dict(outputs)[tendon]
    if junction.role is Role.INVERTER:
        return source_text(structure, junction.outputs[0])
    name, expr = nodes[k]
    if junction.outputs[0].kind is SourceKind.RECT_NEG:  # a node of the default lowering
        u = name if junction.sigma == 1 else f"-{name}"
        formed = ", ".join(f"|x{c + 1}|" for c in absolutes)
        where = f" ({formed} formed here)" if formed else ""
        return f"{name} = {expr}; u = {u}{where}; outputs -O+(u), +O-(u)"
    if junction.role is Role.NODE:
        u = name if junction.sigma == 1 else f"-{name}"
        half = "O+" if junction.sigma == 1 else "O-"
        return f"{half}({name}); u = {u}; outputs -O+(u), +O-(u)"
    if junction.outputs[0].kind is SourceKind.ABS:  # the literal lowering's |x| stage
        return f"|{name}|; from {name} and its rectifier; output +|{name}|"
    sign = "+" if junction.sigma == 1 else "-"
    return f"{name} = {expr}; output {sign}{name}"


def _check_swing(stages: list[Stage], supply_v: float, headroom_v: float) -> None:
    limit = supply_v - headroom_v
    for stage in stages:
        if stage.swing_v[0] > limit + 1e-9:
            raise CircuitError(
                f"stage {stage.name} would swing to {stage.swing_v[0]:.2f} V, beyond the rails "
                f"(+-{supply_v:g} V less {headroom_v:g} V headroom): lower "
                "circuit.signal_full_scale_v or raise circuit.supply_v"
            )


def _interface(
    resolver: Resolver, motors: Motors | None, scaling: Scaling, options: CircuitOptions
) -> Interface:
    """The pin contract: torques, bias, tendon forces, motor torques, supplies."""
    s = resolver.structure
    in_fs, out_fs = options.input_full_scale_v, options.signal_full_scale_v
    inputs = [
        SignalPin(torque_pin(j), "N*m", v, in_fs / v)
        for j, v in zip(s.joints, scaling.torque_v_per_nm, strict=True)
    ]
    inputs.append(SignalPin(BIAS_PIN, "N", scaling.bias_v_per_n, in_fs / scaling.bias_v_per_n))
    k_f = scaling.force_v_per_n
    outputs = [SignalPin(force_pin(t), "N", k_f, out_fs / k_f) for t in s.tendons]
    if motors:
        per_newton = motors.torque_per_newton_m()
        outputs += [
            SignalPin(motor_pin(t), "N*m", k_f / k, out_fs / (k_f / k))
            for t, k in zip(s.tendons, per_newton, strict=True)
        ]
    pins = (*(p.name for p in inputs), *(p.name for p in outputs), VCC, VEE)
    return Interface(
        subckt=f"resolver_{s.name.replace('-', '_')}",
        file=f"{s.name}.cir",
        pins=pins,
        inputs=tuple(inputs),
        outputs=tuple(outputs),
        supplies=((VCC, options.supply_v), (VEE, -options.supply_v)),
    )
