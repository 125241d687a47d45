"""``resolver-circuits compare SPEC -o DIR``: the analog board against the digital chain.

The digital chain (ADC, the generated C compiled by the system compiler, DAC, sample-and-hold;
``codegen.chain``) and the board ``build SPEC`` writes (the parts its part choice picks,
``commands.chosen_parts.default_parts``, unless ``--opamp``, ``--grade`` or ``--resistors``
force them; their Monte Carlo p99 in ngspice, or the nominal board with ``--monte-carlo 0``)
are put through the same DC points and zero-crossing waveforms; ``compare.json``,
``report.md`` and ``compare.svg`` say which one meets the goal up to the bandwidth.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from resolver_circuits.circuit.compile import Build, build
from resolver_circuits.circuit.ideal.behavioral import NetlistBundle
from resolver_circuits.circuit.options import CircuitOptions
from resolver_circuits.codegen.chain import ChainOptions, DigitalChain
from resolver_circuits.codegen.native import find_compiler
from resolver_circuits.codegen.numeric import TYPE_NAMES, parse_type
from resolver_circuits.commands import SPEC_HELP
from resolver_circuits.commands.boards import add_board_arguments, board_options, board_study
from resolver_circuits.commands.chosen_parts import Forced, command_parts, forced_parts
from resolver_circuits.commands.files import check_output_folder, write_files
from resolver_circuits.core.input_ranges import BIAS_N, RATE_HZ
from resolver_circuits.core.resolver import derive
from resolver_circuits.errors import CodegenError, InputError
from resolver_circuits.parts.opamps import OPAMP_NAMES, opamp
from resolver_circuits.spec import Spec, resolve_spec
from resolver_circuits.spice.netlist import build_netlist
from resolver_circuits.spice.runner import NgspiceSession
from resolver_circuits.textfiles import read_text
from resolver_circuits.validation.chain_metrics import SweepPoint, chain_metrics, log_error
from resolver_circuits.validation.choose import Study, choose_parts
from resolver_circuits.validation.comparison import (
    BoardSide,
    Comparison,
    LogErrors,
    comparison_document,
    comparison_markdown,
)
from resolver_circuits.validation.comparison_plot import comparison_svg
from resolver_circuits.validation.crossings import ZeroCrossings, zero_crossings
from resolver_circuits.validation.replay import replay
from resolver_circuits.validation.torque_log import TorqueLog, parse_torque_log

DRAWS = 100


def register(sub: Any) -> None:
    p = sub.add_parser("compare", help="the analog board against the digital chain (ADC, C, DAC)")
    p.add_argument("spec", help=SPEC_HELP)
    p.add_argument("-o", "--output", required=True, help="output folder")
    p.add_argument("--tree", help="force the tree, e.g. '((1,2),(3,4))'")
    p.add_argument("--adc-bits", default="12", help="torque ADC resolution, 2..24 bits (12)")
    p.add_argument("--dac-bits", default="12", help="tension DAC resolution, 2..24 bits (12)")
    p.add_argument("--rate-hz", default="10000", help="sample rate of the chain (10000)")
    p.add_argument("--latency-samples", default="1", help="samples from ADC to DAC (1)")
    p.add_argument("--type", default="f32", help=f"C arithmetic: {', '.join(TYPE_NAMES)} (f32)")
    p.add_argument(
        "--torques", help="also replay this torque log (CSV as for replay) through both chains"
    )
    p.add_argument("--bias", type=float, default=0.0, help="bias in N when the log has none")
    p.add_argument(
        "--opamp", choices=OPAMP_NAMES, help="op-amp model (default: the parts build chooses)"
    )
    add_board_arguments(p, draws_default=DRAWS)
    p.set_defaults(run=run)


def integer_option(text: str, what: str) -> int:
    """An integer option (one-line ``CodegenError`` when it is none)."""
    try:
        return int(text)
    except ValueError:
        raise CodegenError(f"{what} is {text!r}; expected an integer") from None


def _chain_options(args: argparse.Namespace) -> ChainOptions:
    try:
        rate = float(args.rate_hz)
    except ValueError:
        raise CodegenError(
            f"--rate-hz is {args.rate_hz!r}; expected a sample rate > 0 Hz"
        ) from None
    return ChainOptions(
        integer_option(args.adc_bits, "--adc-bits"),
        integer_option(args.dac_bits, "--dac-bits"),
        RATE_HZ.check(rate, "--rate-hz", CodegenError),
        integer_option(args.latency_samples, "--latency-samples"),
        parse_type(args.type),
    )


def _progress(message: str) -> None:
    print(f"compare: {message}", file=sys.stderr, flush=True)


def _sweep(crossings: ZeroCrossings | None) -> tuple[SweepPoint, ...]:
    if crossings is None:
        return ()
    frequencies = sorted({r.frequency_hz for r in crossings.runs})
    return tuple(
        SweepPoint(f, max(r.peak_error_pct_fs for r in crossings.runs if r.frequency_hz == f))
        for f in frequencies
    )


def board_side(
    spec: Spec, study: Study, options: CircuitOptions, tree: str | None, forced: Forced
) -> tuple[BoardSide, Build]:
    """The board ``build SPEC`` writes (its chosen parts, one line says which; or the parts
    ``forced``): its Monte Carlo p99 (or the nominal board's error) and zero-crossing sweep."""
    draws, crossings = 0, None
    ideal = opamp(options.opamp).is_ideal
    if forced[0] is None:  # the op-amp is not forced: build's, with any forced resistors
        options, line = command_parts(spec, options, forced, _progress)
        _progress(line)
        forced = (options.opamp, options.opamp_grade, options.resistors.key)
    if study.draws > 0 and not ideal:
        family, grade, resistors = forced
        trial = choose_parts(
            spec,
            study,
            tree,
            options,
            opamp=family,
            grade=grade,
            resistors=resistors,
            report=_progress,
        ).best
        result, crossings = trial.build, trial.crossings
        draws = trial.monte_carlo.draws if trial.monte_carlo else 0
        error = trial.monte_carlo.percentile(99.0) if trial.monte_carlo else math.nan
    if draws == 0:
        result = build(spec, tree=tree, options=options)
        error = result.nominal.max_pct_fs
    if crossings is None and study.bandwidth_hz > 0:
        with NgspiceSession(workers=1, timeout_s=600.0) as session:
            goal = result.circuit.options.error_goal_pct_fs
            crossings = zero_crossings(result, study.bandwidth_hz, goal, session)
    o = result.circuit.options
    side = BoardSide(f"{o.grade.name}, {o.resistors.key}", draws, float(error), _sweep(crossings))
    return side, result


def _read_log(args: argparse.Namespace, spec: Spec) -> TorqueLog | None:
    if args.torques is None:
        return None
    text = read_text(args.torques, "torque log", InputError)
    return parse_torque_log(text, spec.structure.joints, args.bias, Path(args.torques).name)


def _log_errors(log: TorqueLog, chain: DigitalChain, spec: Spec, result: Build) -> LogErrors:
    """The log through the digital chain and, in ngspice, through the chosen board."""
    bundle = NetlistBundle(build_netlist(result), result.circuit.interface)
    board = replay(spec, ("board", bundle), log)
    return LogErrors(log.source, len(log.t_s), board.max_error_pct_fs, log_error(chain, log))


def run(args: argparse.Namespace) -> int:
    check_output_folder(args.output)
    BIAS_N.check(args.bias, "--bias")
    chain_options = _chain_options(args)
    compiler = find_compiler()
    spec = resolve_spec(args.spec)
    options = board_options(args, spec.circuit)
    study = board_study(args, options)
    log = _read_log(args, spec)
    resolver = derive(spec.structure, tree=args.tree)
    bias_n = spec.circuit.max_bias_n
    chain = DigitalChain(resolver, spec.max_torque_nm, chain_options, bias_n, compiler)
    try:
        digital = chain_metrics(chain, study.bandwidth_hz, options.error_goal_pct_fs)
        board, result = board_side(spec, study, options, args.tree, forced_parts(args, options))
        log_errors = _log_errors(log, chain, spec, result) if log is not None else None
    finally:
        chain.close()
    comparison = Comparison(
        spec.name,
        options.error_goal_pct_fs,
        study.bandwidth_hz,
        chain_options,
        digital,
        board,
        log_errors,
    )
    files: dict[str, str | bytes] = {
        "compare.json": comparison_document(comparison),
        "report.md": comparison_markdown(comparison),
        "compare.svg": comparison_svg(comparison),
    }
    for path in write_files(args.output, files):
        print(path)
    print(f"{spec.name}: {comparison.verdict}", file=sys.stderr)
    return 0
