"""``resolver-circuits simulate SCENARIO -o DIR``: the closed loop with and without the heuristic
pretension, and the resolver circuit (by default with the parts ``build`` chooses for the
scenario's spec) in ngspice along the trajectory."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from resolver_circuits.circuit.ideal.behavioral import NetlistBundle
from resolver_circuits.codegen.chain import ChainOptions
from resolver_circuits.codegen.native import find_compiler
from resolver_circuits.codegen.numeric import TYPE_NAMES, parse_type
from resolver_circuits.commands import SPEC_HELP
from resolver_circuits.commands.circuits import add_circuit_options, chosen_circuit
from resolver_circuits.commands.compare import integer_option
from resolver_circuits.commands.files import check_output_folder, write_files
from resolver_circuits.core.input_ranges import MAX_SAMPLES, control_periods
from resolver_circuits.dynamics.scenario import (
    PLANTS,
    Scenario,
    builtin_scenarios,
    resolve_scenario,
)
from resolver_circuits.errors import CircuitError
from resolver_circuits.spec import resolve_spec
from resolver_circuits.validation.simulation import simulate, with_duration
from resolver_circuits.validation.simulation_files import simulation_files


def register(sub: Any) -> None:
    p = sub.add_parser(
        "simulate", help="closed loop with and without pretension, and the circuit along it"
    )
    p.add_argument(
        "scenario", help=f"scenario TOML file or built-in name ({', '.join(builtin_scenarios())})"
    )
    p.add_argument("-o", "--output", required=True, help="output folder")
    p.add_argument("--structure", help=f"routing to use instead of the scenario's; {SPEC_HELP}")
    add_circuit_options(p, "check")
    p.add_argument("--no-circuit", action="store_true", help="skip the circuit check")
    p.add_argument(
        "--circuit-in-loop",
        action="store_true",
        help="also run the loop through the circuit in ngspice, in lockstep, and compare",
    )
    p.add_argument(
        "--digital-in-loop",
        action="store_true",
        help="also run the loop through the generated C (ADC, C, DAC at the control rate)",
    )
    p.add_argument("--adc-bits", default="12", help="digital in the loop: ADC bits (12)")
    p.add_argument("--dac-bits", default="12", help="digital in the loop: DAC bits (12)")
    p.add_argument("--latency-samples", default="1", help="digital in the loop: latency (1)")
    p.add_argument("--type", default="f32", help=f"digital in the loop: {', '.join(TYPE_NAMES)}")
    p.add_argument("--t-stop", type=float, help="override the scenario's duration (s)")
    p.add_argument(
        "--max-samples",
        type=int,
        default=MAX_SAMPLES,
        help=f"most control periods (t_stop_s * rate_hz) a run may plan (default {MAX_SAMPLES})",
    )
    p.add_argument("--plant", choices=PLANTS, help="the plant (default: the scenario's)")
    p.set_defaults(run=run)


def _progress(message: str) -> None:
    print(f"simulate: {message}", file=sys.stderr, flush=True)


def circuit_to_check(
    args: argparse.Namespace, scenario: Scenario
) -> tuple[str, NetlistBundle] | None:
    """(label, circuit) from --netlist/--interface, --parts-from or --opamp/--grade (default:
    the parts ``build`` chooses for the scenario's spec); None with --no-circuit.

    Raises:
        CircuitError: conflicting or incomplete options, or unreadable files.
    """
    given = [args.netlist, args.interface, args.opamp, args.model, args.grade, args.parts_from]
    if args.no_circuit:
        if any(g is not None for g in given):
            raise CircuitError(
                "--no-circuit cannot be combined with --netlist, --interface, --parts-from, "
                "--opamp or --grade"
            )
        return None
    return chosen_circuit(args, scenario.spec, _progress)


def _chain_options(args: argparse.Namespace, rate_hz: float) -> ChainOptions:
    """The digital chain of ``--digital-in-loop`` (checked before anything runs)."""
    find_compiler()
    return ChainOptions(
        integer_option(args.adc_bits, "--adc-bits"),
        integer_option(args.dac_bits, "--dac-bits"),
        rate_hz,
        integer_option(args.latency_samples, "--latency-samples"),
        parse_type(args.type),
    )


def run(args: argparse.Namespace) -> int:
    check_output_folder(args.output)
    scenario = with_duration(resolve_scenario(args.scenario), args.t_stop)
    control_periods(scenario.t_stop_s, scenario.rate_hz, args.max_samples)
    if args.structure is not None:
        scenario = scenario.with_spec(resolve_spec(args.structure))
    digital = _chain_options(args, scenario.rate_hz) if args.digital_in_loop else None
    circuit = circuit_to_check(args, scenario)
    if args.circuit_in_loop and circuit is None:
        raise CircuitError("--circuit-in-loop needs a circuit; drop --no-circuit")
    result = simulate(scenario, circuit, args.plant, _progress, args.circuit_in_loop, digital)
    paths = write_files(args.output, simulation_files(result))
    _progress(f"wrote {len(paths)} files into {args.output} ({result.runtime_s['total']:.1f} s)")
    return 0
