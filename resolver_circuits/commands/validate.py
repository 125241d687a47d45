"""``resolver-circuits validate SPEC -o DIR``: the circuit in ngspice against the resolver."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from resolver_circuits.circuit.options import LOWERINGS
from resolver_circuits.commands import SPEC_HELP
from resolver_circuits.commands.files import write_files
from resolver_circuits.errors import InputError
from resolver_circuits.hardware.bundle import build
from resolver_circuits.parts.opamps import OPAMP_NAMES
from resolver_circuits.spec import resolve_spec
from resolver_circuits.validation.dc import validate
from resolver_circuits.validation.report import ValidationMetrics, validation_files

EXIT_GOAL_MISSED = 1


def register(sub: Any) -> None:
    p = sub.add_parser("validate", help="DC and dynamic validation of the circuit in ngspice")
    p.add_argument("spec", help=SPEC_HELP)
    p.add_argument("-o", "--output", required=True, help="output folder")
    p.add_argument("--opamp", choices=OPAMP_NAMES, help="op-amp model (default: spec or tl07x)")
    p.add_argument(
        "--lowering",
        choices=LOWERINGS,
        help="folded (default: one rectifier op-amp per tree node) or direct (the equations "
        "as written: a summer per node argument, a rectifier per O+/O-, a stage per |x|)",
    )
    p.add_argument("--points", type=int, default=10_000, help="DC points (default 10000)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random points")
    p.add_argument("--tree", help="force the tree, e.g. '((1,2),(3,4))'")
    p.add_argument("--dc-only", action="store_true", help="skip bandwidth and step settling")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if args.points < 1:
        raise InputError(f"--points is {args.points}; give the number of DC points, at least 1")
    spec = resolve_spec(args.spec)
    options = spec.circuit.overridden(opamp=args.opamp, lowering=args.lowering)
    result = build(spec, tree=args.tree, options=options)
    print(
        f"validate: {spec.name}: {args.points} DC points in ngspice ...",
        file=sys.stderr,
        flush=True,
    )
    validation = validate(result, args.points, args.seed, dynamics=not args.dc_only)
    files = {**result.files(), **validation_files(result, validation)}
    files["timing.json"] = (
        json.dumps({k: round(v, 3) for k, v in validation.seconds.items()}) + "\n"
    )
    for path in write_files(args.output, files):
        print(path)
    m = ValidationMetrics.of(result, validation)
    line = (
        f"{spec.name} ({m.model}): max error {m.max_abs_error_pct_fs:.3g}% FS "
        f"(goal {m.goal_max_error_pct_fs:g}%), RMS {m.rms_error_pct_fs:.3g}% FS, "
        f"{m.points} points in {validation.seconds['dc']:.1f} s, clipping {m.clipping}"
    )
    if not m.passed:
        print(f"resolver-circuits: validation failed: {line}", file=sys.stderr)
        return EXIT_GOAL_MISSED
    print(f"validate: {line}", file=sys.stderr)
    return 0
