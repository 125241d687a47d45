"""``resolver-circuits validate SPEC -o DIR``: the circuit in ngspice against the resolver.

By default it validates the board ``build SPEC`` writes: the parts its part choice picks
(``commands.chosen_parts.default_parts``: the committed record for the built-ins, else the
choice itself; one line says which). ``--parts-from DIR`` takes a build folder's parts;
``--opamp``, ``--grade`` and ``--resistors`` force them.

With ``--monte-carlo N``: the cheapest listed parts whose boards meet ``--error-goal`` at a
99% yield (``validation.choose``), the worst-case bound and the ranking of what dominates
(``validation.sensitivity``); unless ``--dc-only``, the zero-crossing transients
(``validation.crossings``) up to ``--bandwidth-hz``.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from typing import Any

from resolver_circuits.circuit.compile import Build, build
from resolver_circuits.circuit.options import CircuitOptions, Lowering
from resolver_circuits.commands import SPEC_HELP
from resolver_circuits.commands.artifacts import text_files
from resolver_circuits.commands.boards import (
    add_board_arguments,
    board_options,
    board_study,
)
from resolver_circuits.commands.chosen_parts import (
    Forced,
    command_parts,
    forced_parts,
    parts_from,
)
from resolver_circuits.commands.files import check_output_folder, write_files
from resolver_circuits.core.input_ranges import DC_POINTS
from resolver_circuits.errors import InputError
from resolver_circuits.jsontext import json_text
from resolver_circuits.parts.opamps import OPAMP_NAMES, opamp
from resolver_circuits.spec import Spec, resolve_spec
from resolver_circuits.spice.runner import NgspiceSession
from resolver_circuits.validation.assessment import Assessment
from resolver_circuits.validation.choose import Choice, Study, choose_parts
from resolver_circuits.validation.crossings import zero_crossings
from resolver_circuits.validation.dc import validate
from resolver_circuits.validation.draws import BoardSetup
from resolver_circuits.validation.metrics import ValidationMetrics
from resolver_circuits.validation.montecarlo import bench_of
from resolver_circuits.validation.picked_parts import ChosenParts
from resolver_circuits.validation.report import validation_files
from resolver_circuits.validation.sensitivity import worst_case

EXIT_GOAL_MISSED = 1


def register(sub: Any) -> None:
    p = sub.add_parser("validate", help="DC and dynamic validation of the circuit in ngspice")
    p.add_argument("spec", help=SPEC_HELP)
    p.add_argument("-o", "--output", required=True, help="output folder")
    p.add_argument(
        "--opamp", choices=OPAMP_NAMES, help="op-amp model (default: the parts build chooses)"
    )
    p.add_argument(
        "--lowering",
        choices=[m.value for m in Lowering],
        help="folded (default: one rectifier op-amp per tree node) or direct (the equations "
        "as written: a summer per node argument, a rectifier per O+/O-, a stage per |x|)",
    )
    p.add_argument("--points", type=int, default=10_000, help="DC points (default 10000)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random points")
    p.add_argument("--tree", help="force the tree, e.g. '((1,2),(3,4))'")
    p.add_argument("--dc-only", action="store_true", help="skip bandwidth, settling, transients")
    p.add_argument("--worst-case", action="store_true", help="the linearised worst-case bound")
    p.add_argument(
        "--parts-from",
        metavar="DIR",
        help="validate with the parts (op-amp grade, resistor family) of this build folder or "
        "its circuit.json (default: the parts build chooses for the spec)",
    )
    add_board_arguments(p, draws_default=0)
    p.set_defaults(run=run)


def _progress(message: str) -> None:
    print(f"validate: {message}", file=sys.stderr, flush=True)


def _parts(
    args: argparse.Namespace, spec: Spec, options: CircuitOptions, forced: Forced
) -> CircuitOptions:
    """The options with the parts to validate: those of ``build SPEC`` but for what the
    command line forces (``commands.chosen_parts.command_parts``), or a build folder's
    (``--parts-from``: its op-amp, resistors and input buffers)."""
    if args.parts_from is not None:
        chosen, line = parts_from(args.parts_from, spec)
        buffered = options.input_buffers or chosen.input_buffers
        options = replace(ChosenParts.of(chosen).options(options), input_buffers=buffered)
    else:
        options, line = command_parts(spec, options, forced, report=_progress)
    _progress(line)
    return options


def _chosen(
    args: argparse.Namespace, study: Study, spec: Spec, options: CircuitOptions
) -> tuple[Build, Choice | None]:
    forced = forced_parts(args, options)
    if args.parts_from is not None and (any(forced) or study.draws > 0):
        raise InputError(
            "--parts-from takes a build's parts; give it without --opamp, --grade, "
            "--resistors and --monte-carlo"
        )
    if study.draws == 0:
        return build(spec, tree=args.tree, options=_parts(args, spec, options, forced)), None
    if opamp(options.opamp).is_ideal:
        raise InputError("--monte-carlo draws boards of orderable parts; --opamp ideal has none")
    family, grade, resistors = forced
    choice = choose_parts(
        spec,
        study,
        args.tree,
        options,
        opamp=family,
        grade=grade,
        resistors=resistors,
        report=_progress,
    )
    return choice.best.build, choice


def _assess(
    args: argparse.Namespace, study: Study, result: Build, choice: Choice | None
) -> Assessment | None:
    bandwidth = study.bandwidth_hz
    worst = None
    if choice is not None or args.worst_case:
        setup = BoardSetup.of(result.circuit.options, study.temperature_c, study.distribution)
        evidence = choice.best.linear if choice is not None else None
        known = evidence.sensitivities if evidence is not None else None
        if known is None:
            _progress("worst case: one ngspice run per part")
        bench = bench_of(result, setup, study.points)
        worst = worst_case(bench, study.jobs, study.scheduler, known)
    crossings = choice.best.crossings if choice is not None else None
    if crossings is None and not args.dc_only and bandwidth > 0:
        _progress(f"zero crossings: sines and ramps up to {bandwidth:g} Hz")
        with NgspiceSession(workers=1, timeout_s=600.0) as session:
            crossings = zero_crossings(
                result,
                bandwidth,
                result.circuit.options.error_goal_pct_fs,
                session,
                study.driver_bandwidth_hz,
            )
    if choice is None and worst is None and crossings is None:
        return None
    return Assessment(choice, worst, crossings)


def run(args: argparse.Namespace) -> int:
    check_output_folder(args.output)
    DC_POINTS.check(args.points, "--points")
    spec = resolve_spec(args.spec)
    options = board_options(args, spec.circuit.overridden(lowering=args.lowering))
    study = board_study(args, options)
    result, choice = _chosen(args, study, spec, options)
    assessment = _assess(args, study, result, choice)
    _progress(f"{spec.name}: {args.points} DC points in ngspice ...")
    validation = validate(result, args.points, args.seed, dynamics=not args.dc_only)
    files = {**text_files(result), **validation_files(result, validation, assessment)}
    files["timing.json"] = json_text({k: round(v, 3) for k, v in validation.seconds.items()})
    for path in write_files(args.output, files):
        print(path)
    m = ValidationMetrics.of(result, validation, assessment)
    line = (
        f"{spec.name} ({m.model}, {m.grade}): max error {m.max_abs_error_pct_fs:.3g}% FS "
        f"(goal {m.goal_max_error_pct_fs:g}%), RMS {m.rms_error_pct_fs:.3g}% FS, "
        f"{m.points} points in {validation.seconds['dc']:.1f} s, clipping {m.clipping}"
    )
    if assessment is not None:
        line += "; " + assessment.verdict
    if not m.passed:
        print(f"resolver-circuits: validation failed: {line}", file=sys.stderr)
        return EXIT_GOAL_MISSED
    _progress(line)
    return 0
