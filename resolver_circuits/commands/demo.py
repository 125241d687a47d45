"""``resolver-circuits demo -o DIR``: the main job of ``make demo``.

For each of the paper's four structures: derive and print the equations, choose the parts
(the cheapest listed op-amp grade and resistor family whose boards meet 0.25% FS through the
zero crossings up to 1 kHz and at a 99% yield of a small Monte Carlo, ``--monte-carlo``, 100
boards by default to keep the demo short; ``validate --monte-carlo 1000`` is the full check),
build the circuit, validate it in ngspice (10,000 DC points, bandwidth, settling); then the
Section 6 scenario with the TL07x-class circuit checked along the trajectory. Ends with a
summary table (also ``DIR/summary.md``).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from resolver_circuits.circuit.compile import Build
from resolver_circuits.commands.artifacts import text_files
from resolver_circuits.commands.files import check_output_folder, write_files
from resolver_circuits.core.input_ranges import DC_POINTS, DRAWS, Range
from resolver_circuits.dynamics.scenario import resolve_scenario
from resolver_circuits.hardware.assembly import board_of_build
from resolver_circuits.hardware.schematic.drawing_files import drawing_files
from resolver_circuits.spec import BUILTINS, builtin
from resolver_circuits.validation.assessment import Assessment
from resolver_circuits.validation.choose import Study, choose_parts
from resolver_circuits.validation.dc import validate
from resolver_circuits.validation.draws import Distribution
from resolver_circuits.validation.metrics import ValidationMetrics
from resolver_circuits.validation.report import validation_files
from resolver_circuits.validation.simulation import Simulation, simulate
from resolver_circuits.validation.simulation_files import simulation_files
from resolver_circuits.validation.transient import circuit_for

SCENARIO = "paper-3dof"
DEMO_DRAWS = 100
Row = tuple[Build, ValidationMetrics, float, float]


def register(sub: Any) -> None:
    p = sub.add_parser(
        "demo", help="the main job: build, validate and simulate the paper's structures"
    )
    p.add_argument("-o", "--output", default="out", help="output folder (default out)")
    p.add_argument("--points", type=int, default=10_000, help="DC validation points per structure")
    p.add_argument(
        "--monte-carlo", type=int, default=DEMO_DRAWS, help="boards per part choice (default 100)"
    )
    p.set_defaults(run=run)


def _progress(message: str) -> None:
    print(f"demo: {message}", file=sys.stderr, flush=True)


def run(args: argparse.Namespace) -> int:
    check_output_folder(args.output)
    DC_POINTS.check(args.points, "--points")
    Range(1, DRAWS.high, DRAWS.unit).check(args.monte_carlo, "--monte-carlo")
    out = Path(args.output)
    rows: list[Row] = []
    for name in BUILTINS:
        spec = builtin(name)
        started = time.perf_counter()
        _progress(f"{name}: choosing parts ({args.monte_carlo} boards per candidate)")
        study = Study(args.monte_carlo, 0, (0.0, 70.0), Distribution.UNIFORM)
        choice = choose_parts(spec, study, report=_progress)
        result = choice.best.build
        assessment = Assessment(choice, None, choice.best.crossings)
        sys.stdout.write(result.resolver.equations("text") + "\n")
        _progress(f"{name}: validating {args.points} DC points in ngspice")
        validation = validate(result, args.points)
        drawings = drawing_files(board_of_build(result))
        reports = validation_files(result, validation, assessment)
        write_files(out / name, {**text_files(result), **drawings, **reports})
        metrics = ValidationMetrics.of(result, validation, assessment)
        rows.append((result, metrics, time.perf_counter() - started, validation.seconds["dc"]))
    scenario = resolve_scenario(SCENARIO)
    model = scenario.spec.circuit.opamp.value
    _progress(f"simulating the Section 6 scenario with the {model} circuit in ngspice")
    circuit = (model, circuit_for(scenario.spec, model))
    simulation = simulate(scenario, circuit, progress=_progress)
    files = simulation_files(simulation)
    write_files(out / "simulate", files)
    plots = sorted(name for name in files if name.endswith(".svg"))
    table = _table(rows, simulation, plots)
    write_files(out, {"summary.md": table})
    sys.stdout.write(table)
    return 0 if all(m.passed for _, m, _, _ in rows) else 1


def _table(rows: list[Row], sim: Simulation, plots: list[str]) -> str:
    lines = [
        "| structure | tree | op-amps (naive) | resistors | depth | parts chosen | board yield "
        "(boards) | DC max error (% FS) | goal | points | DC time (s) | total (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for result, m, total, dc in rows:
        c = result.circuit.summary
        trial = m.assessment.trial if m.assessment else None
        mc = trial.monte_carlo if trial else None
        parts = trial.candidate.label if trial else result.circuit.options.grade.name
        board = f"{mc.yield_fraction:.1%} ({mc.draws})" if mc else "-"
        lines.append(
            f"| [{m.name}]({m.name}/report.md) | `{result.resolver.tree_text}` "
            f"| {c.opamps} ({c.naive_opamps}) | {c.resistors} | {c.depth} | {parts} | {board} "
            f"| {m.max_abs_error_pct_fs:.3g} | {m.goal_max_error_pct_fs:g} "
            f"| {m.points} | {dc:.1f} | {total:.1f} |"
        )
    draws = max(
        (
            m.assessment.trial.monte_carlo.planned
            for _, m, _, _ in rows
            if m.assessment and m.assessment.trial and m.assessment.trial.monte_carlo
        ),
        default=0,
    )
    lines += [
        "",
        f"Parts chosen from up to {draws} boards per candidate by the linear model "
        "(sensitivities per conduction state in numpy; the choice confirmed on 200 boards in "
        "ngspice, docs/validation.md); "
        "`resolver-circuits validate NAME -o DIR --monte-carlo 1000 --yield-method ngspice` "
        "is the deep check in ngspice.",
    ]
    with_bias = sim.experiment.with_bias.metrics()
    without = sim.experiment.without_bias.metrics()
    circuit = (
        f"{sim.circuit_label} circuit error {sim.check.max_error_pct_fs:.3g}% FS along the "
        "trajectory, "
        if sim.check is not None
        else ""
    )
    lines += [
        "",
        f"Section 6 scenario (`simulate/`): final tracking error {with_bias.final_error_rad:.3g} "
        f"rad, min tension {with_bias.min_tension_actual_n:.3g} N with pretension "
        f"({sim.experiment.bias_n:.3g} N) and {without.min_tension_actual_n:.3g} N without, "
        f"peak motor torque {with_bias.peak_motor_torque_nm * 1e3:.2f} mN*m, {circuit}"
        f"{sim.runtime_s['total']:.1f} s.",
        "",
        "Plots: " + ", ".join(f"[{name}](simulate/{name})" for name in plots),
    ]
    return "\n".join(lines) + "\n"
