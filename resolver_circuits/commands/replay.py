"""``resolver-circuits replay SPEC TORQUES.csv -o DIR``: a recorded torque log through the
circuit in ngspice, compared with the digital resolver sample by sample."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from tqdm import tqdm

from resolver_circuits.commands import SPEC_HELP
from resolver_circuits.commands.circuits import add_circuit_options, chosen_circuit
from resolver_circuits.commands.files import check_output_folder, write_files
from resolver_circuits.core.input_ranges import BIAS_N
from resolver_circuits.errors import InputError
from resolver_circuits.spec import resolve_spec
from resolver_circuits.textfiles import read_text
from resolver_circuits.validation.replay import check_full_scale, replay
from resolver_circuits.validation.replay_files import replay_files
from resolver_circuits.validation.torque_log import parse_torque_log


def register(sub: Any) -> None:
    p = sub.add_parser(
        "replay", help="drive the circuit in ngspice with a recorded torque log and compare"
    )
    p.add_argument("spec", help=SPEC_HELP)
    p.add_argument(
        "torques",
        help="CSV: a t_s column (s), one tau_<joint> column per joint (N*m), optional bias_n (N)",
    )
    p.add_argument("-o", "--output", required=True, help="output folder")
    p.add_argument("--bias", type=float, default=0.0, help="bias in N when the log has none")
    add_circuit_options(p, "replay through")
    p.set_defaults(run=run)


def _progress(message: str) -> None:
    print(f"replay: {message}", file=sys.stderr, flush=True)


def run(args: argparse.Namespace) -> int:
    check_output_folder(args.output)
    BIAS_N.check(args.bias, "--bias")
    spec = resolve_spec(args.spec)
    text = read_text(args.torques, "torque log", InputError)
    log = parse_torque_log(text, spec.structure.joints, args.bias, Path(args.torques).name)
    label, bundle = chosen_circuit(args, spec, _progress)
    check_full_scale(log, bundle.interface)
    with tqdm(total=len(log.t_s), unit="sample", file=sys.stderr, disable=None) as bar:
        result = replay(spec, (label, bundle), log, bar.update)
    paths = write_files(args.output, replay_files(result))
    print(
        f"replay: {len(log.t_s)} samples through {label}: max {result.max_error_pct_fs:.3g} % FS, "
        f"RMS {result.rms_error_pct_fs:.3g} % FS ({result.runtime_s:.1f} s in ngspice)",
        file=sys.stderr,
    )
    for path in paths:
        print(path)
    return 0
