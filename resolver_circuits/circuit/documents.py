"""The documents of a build: ``circuit.json`` (counts, passes, stages with their equations,
swings, scaling, parts, nominal and tolerance error, loads) and ``equations.md`` (the
resolver's equations and the stage that computes each). Data in, text out."""

from __future__ import annotations

import math
from typing import Any

from resolver_circuits.circuit.budget import NOMINAL_SHARE, drop_limit_pct_fs, nominal_budget_pct_fs
from resolver_circuits.circuit.compile import TOLERANCE_DRAWS, Build
from resolver_circuits.circuit.model import Circuit, is_t_network
from resolver_circuits.circuit.ordering import ordered_elsewhere
from resolver_circuits.circuit.passes.compensation import (
    ERROR_FREQUENCY_HZ,
    added_error_pct_fs,
    loop_designs,
)
from resolver_circuits.circuit.passes.stage_design import PHASE_MARGIN_GOAL_DEG
from resolver_circuits.circuit.realisation.techniques import min_tension_bound_n
from resolver_circuits.jsontext import json_text
from resolver_circuits.parts.capacitors import capacitor_value


def circuit_json(result: Build) -> str:
    """``circuit.json`` of a build."""
    return json_text(_circuit_document(result))


def _round(x: float) -> float:
    return float(f"{x:.6g}")


def _limit(x: float) -> float | None:
    """A limit for JSON: null where there is none (the ideal model's infinite ones)."""
    return _round(x) if math.isfinite(x) else None


def _circuit_document(result: Build) -> dict[str, Any]:
    c, o = result.circuit, result.circuit.options
    summary = c.summary
    stages = [
        {
            "name": s.name,
            "role": s.role.value,
            "section": s.section,
            "equation": s.equation,
            "level": s.level,
            "swing_v": [_round(v) for v in s.swing_v],
            "inputs": [
                {
                    "source": net,
                    "resistors": list(group),
                    "ohm": _round(c.input_ohm(group)),
                    **({"t_network": True} if is_t_network(c, group) else {}),
                }
                for net, group in zip(s.sources, s.inputs, strict=True)
            ],
            "feedback": [
                {"resistors": list(g), "ohm": _round(sum(c.part(d).ohm for d in g))}
                for g in s.feedback
            ],
            "diodes": list(s.diodes),
            **({"series": list(s.series)} if s.series else {}),
            **({"isolation": list(s.isolation)} if s.isolation else {}),
        }
        for s in c.stages
    ]
    return {
        "name": c.name,
        "subckt": c.subckt,
        "tree": result.resolver.tree_text,
        "passes": list(result.passes),
        "counts": {
            "opamps": summary.opamps,
            "packages": summary.packages,
            "resistors": summary.resistors,
            "diodes": summary.diodes,
            "capacitors": summary.capacitors,
            "depth": summary.depth,
            "naive_opamps": summary.naive_opamps,
            "summers": summary.summers,
            "t_networks": summary.t_networks,
            "dropped_terms": len(c.dropped),
        },
        "lowering": c.lowering.value,
        "inverters": list(summary.inverters),
        "inverter_reasons": [{"stage": name, "reason": why} for name, why in c.inverter_reasons],
        "techniques": [
            {"stage": u.stage, "technique": u.technique.value, "detail": u.detail}
            for u in c.techniques
        ],
        "dropped_terms": _dropped_document(c),
        "absolute_values": [
            {"stage": stage, "forms": [f"|x{k + 1}|" for k in nodes]}
            for stage, nodes in c.absolutes
        ],
        "scaling": {
            "input_full_scale_v": o.input_full_scale_v,
            "signal_full_scale_v": o.signal_full_scale_v,
            "force_v_per_n": _round(summary.force_v_per_n),
            "max_bias_n": _round(summary.max_bias_n),
        },
        "parts": {
            "opamp_model": o.opamp.value,
            "opamp_grade": o.grade.name,
            "resistor_family": o.resistors.key,
            "package": o.package.value,
            "resistor_series": o.resistor_series.value,
            "resistor_tolerance_pct": o.resistor_tolerance_pct,
            **_elsewhere_document(c),
        },
        "nominal_error": {
            "max_pct_fs": _round(result.nominal.max_pct_fs),
            "rms_pct_fs": _round(result.nominal.rms_pct_fs),
            "points": result.nominal.points,
        },
        "tolerance_error": {
            "resistor_tolerance_pct": o.resistor_tolerance_pct,
            "p95_max_pct_fs": _round(result.tolerance_p95_pct_fs),
            "method": f"{TOLERANCE_DRAWS} Monte Carlo draws, resistors uniform within "
            "tolerance, ideal op-amps",
        },
        "stages": stages,
        "loads": _loads_document(result),
        "stability": _stability_document(c),
        "compensation_error": _compensation_error_document(c),
    }


def _elsewhere_document(circuit: Circuit) -> dict[str, Any]:
    """``parts`` -> ``ordered_elsewhere`` (only when a resistor is): the resistors ordered
    from another family than their rule's, which does not make their value."""
    elsewhere = ordered_elsewhere(circuit)
    if not elsewhere:
        return {}
    return {
        "ordered_elsewhere": [
            {"resistor": designator, "instead_of": rule, "family": family}
            for designator, rule, family in elsewhere
        ]
    }


def _stability_document(circuit: Circuit) -> list[dict[str, Any]]:
    """Per stage, its loop on the design model (``circuit.passes.compensation.loop_designs``)."""
    return [
        {
            "stage": d.stage,
            "crossover_hz": _round(d.crossover_hz) if math.isfinite(d.crossover_hz) else None,
            "phase_margin_deg": (
                _round(d.phase_margin_deg) if math.isfinite(d.phase_margin_deg) else None
            ),
            "capacitor": capacitor_value(d.farad) if d.farad > 0 else None,
            "isolation_ohm": d.isolation_ohm if d.isolation_ohm > 0 else None,
            "meets_goal": bool(d.phase_margin_deg >= PHASE_MARGIN_GOAL_DEG),
            "method": "nodal model, 200 pF on every tendon output",
        }
        for d in loop_designs(circuit)
    ]


def _compensation_error_document(circuit: Circuit) -> dict[str, Any]:
    """The 1 kHz error bound of the feedback capacitors per output, against the goal."""
    designs = {d.stage: d for d in loop_designs(circuit)}
    errors = added_error_pct_fs(circuit, designs) if designs else {}
    return {
        "frequency_hz": ERROR_FREQUENCY_HZ,
        "goal_pct_fs": circuit.options.error_goal_pct_fs,
        "bound_pct_fs": {k: _round(v) for k, v in sorted(errors.items())},
        "within_goal": all(v <= circuit.options.error_goal_pct_fs for v in errors.values()),
        "method": "delay mismatch of the capacitors, slope-bounded stage by stage "
        "(circuit.passes.delay_error)",
    }


def _loads_document(result: Build) -> dict[str, Any]:
    """``circuit.json`` -> ``loads``: every op-amp output's duty against its guarantee."""
    return {
        "external_load_ohm": result.circuit.options.load_ohm,
        "all_within_guarantee": all(x.ok for x in result.loads),
        "outputs": [
            {
                "stage": x.stage,
                "section": x.section,
                "net": x.net,
                "load_ohm": _limit(x.load_ohm),
                "peak_current_a": _round(x.peak_current_a),
                "required_swing_v": _round(x.required_swing_v),
                "guaranteed_swing_v": _limit(x.guaranteed_swing_v),
                "current_limit_a": _limit(x.current_limit_a),
                "within_guarantee": x.ok,
            }
            for x in result.loads
        ],
    }


def _dropped_document(c: Circuit) -> dict[str, Any]:
    goal = c.options.error_goal_pct_fs
    return {
        "limit_pct_fs": drop_limit_pct_fs(goal),
        "rule": "a term is left out only when the summed worst-case effect of every dropped "
        "term on each tendon output over the torque box stays below a tenth of the nominal "
        f"design budget ({nominal_budget_pct_fs(goal):g}% FS, {NOMINAL_SHARE:.0%} of the "
        f"{goal:g}% FS error goal)",
        "min_tension_bound_n": _round(min_tension_bound_n(c.dropped)),
        "terms": [
            {
                "stage": d.stage,
                "term": d.term,
                "bound_n": _round(d.bound_n),
                "bound_pct_fs": _round(d.bound_pct_fs),
            }
            for d in c.dropped
        ],
    }


def equations_markdown(result: Build) -> str:
    """``equations.md``: the resolver's equations, the stage that computes each, where each
    |x| is formed, and any term left out or technique used for a wide coefficient spread."""
    c = result.circuit
    lines = [
        result.resolver.equations("markdown"),
        "",
        f"Lowering: {c.lowering.value}.",
        "",
        "| stage | op-amp | computes | swing bound (V) |",
        "|---|---|---|---|",
    ]
    for s in c.stages:
        equation = s.equation.replace("|", "\\|")
        swing = ", ".join(f"{v:.2f}" for v in s.swing_v)
        lines.append(f"| {s.name} | {s.section} | {equation} | {swing} |")
    lines += _absolute_lines(c) + _technique_lines(c)
    return "\n".join(lines) + "\n"


def _absolute_lines(c: Circuit) -> list[str]:
    if not c.absolutes:
        return []
    lines = [
        "",
        "Where each \\|x\\| is formed (O+(x) + O-(x) = \\|x\\|, inside a summing junction):",
        "",
    ]
    by_name = {s.name: s for s in c.stages}
    for stage, nodes in c.absolutes:
        for k in nodes:
            _, neg, pos = by_name[f"X{k + 1}"].outputs  # the node's rectifier branches
            lines.append(
                f"- \\|x{k + 1}\\| at the summing junction of {stage} "
                f"({by_name[stage].section}), from the branches {neg} and {pos} of X{k + 1}"
            )
    return lines


def _technique_lines(c: Circuit) -> list[str]:
    lines = []
    if c.techniques:
        lines += ["", "Wide coefficient spreads:", ""]
        lines += [f"- {u.stage}: {u.technique.value}, {u.detail}" for u in c.techniques]
    if c.dropped:
        bound = -min_tension_bound_n(c.dropped)
        lines += [
            "",
            f"Terms left out (each below {drop_limit_pct_fs(c.options.error_goal_pct_fs):g}% FS "
            "on every output, together too):",
            "",
        ]
        lines += [
            f"- {d.stage}: {d.term}, at most {d.bound_n:.3g} N ({d.bound_pct_fs:.2g}% FS)"
            for d in c.dropped
        ]
        lines += [
            "",
            f"With zero bias a tendon force may read as low as {-bound:.3g} N instead of 0.",
        ]
    return lines
