"""The board options ``build`` and ``validate`` share: the error goal, the part choice's Monte
Carlo, temperatures, loads, and how to run it. Every value is checked before any work starts,
so a bad option is one line and no files."""

from __future__ import annotations

import argparse
import math
from dataclasses import replace
from typing import Any

from resolver_circuits.circuit.options import CircuitOptions
from resolver_circuits.core.input_ranges import (
    DC_POINTS,
    DRAWS,
    JOBS,
    LINEAR_DRAWS,
    TEMPERATURE_C,
)
from resolver_circuits.errors import InputError
from resolver_circuits.parts.opamps import find_grade
from resolver_circuits.parts.passives import named_resistor_family
from resolver_circuits.validation.choose import Study
from resolver_circuits.validation.draws import Distribution
from resolver_circuits.validation.driver_view import DRIVER_BANDWIDTH_HZ
from resolver_circuits.validation.linear_mc import LINEAR_BOARDS
from resolver_circuits.validation.linear_yield import YieldMethod
from resolver_circuits.validation.parallel import check_scheduler_address

#: Boards per candidate of ``build``'s part choice in ngspice (``--monte-carlo``'s default).
BUILD_DRAWS = 200


def add_board_arguments(p: Any, draws_default: int) -> None:
    """Register the shared options on a subcommand parser."""
    p.add_argument(
        "--error-goal",
        help="max error a board may show, %% FS (default: the spec's circuit.error_goal_pct_fs, "
        f"else {CircuitOptions().error_goal_pct_fs:g})",
    )
    p.add_argument(
        "--monte-carlo",
        default=str(draws_default),
        metavar="N",
        help="boards per candidate in ngspice (--yield-method ngspice, or when the linear "
        f"model's confirmation disagrees); 0: no part choice here (validate and compare then "
        f"take the parts build chooses) (default {draws_default})",
    )
    p.add_argument(
        "--yield-method",
        default=YieldMethod.LINEAR.value,
        metavar="|".join(m.value for m in YieldMethod),
        help="linear (default): sensitivities per conduction state in numpy, --linear-boards "
        "boards in numpy, the choice confirmed on 200 boards in ngspice; ngspice: "
        "--monte-carlo boards in ngspice",
    )
    p.add_argument(
        "--linear-boards",
        default=str(LINEAR_BOARDS),
        metavar="N",
        help=f"boards of the linear Monte Carlo per candidate (default {LINEAR_BOARDS})",
    )
    p.add_argument("--grade", help="force an op-amp grade (TL074C, TL074BC, OPA4277UA, ...)")
    p.add_argument("--resistors", help="force a resistor family (thin-0.1-25, thin-0.05-10, ...)")
    p.add_argument(
        "--resistor-max-ohm",
        metavar="OHM",
        help="no resistor above this (default: the spec's circuit.resistor_max_ohm, else "
        f"{CircuitOptions().resistor_max_ohm:g}; at most the family's largest value)",
    )
    p.add_argument(
        "--temperature", default="0,70", metavar="MIN,MAX", help="ambient range, C (e.g. -40,85)"
    )
    p.add_argument("--distribution", choices=[d.value for d in Distribution], default="uniform")
    p.add_argument(
        "--bandwidth-hz", default="1000", help="controller bandwidth: zero crossings up to it"
    )
    p.add_argument(
        "--driver-bandwidth-hz",
        default=f"{DRIVER_BANDWIDTH_HZ:g}",
        help="motor driver bandwidth: zero-crossing errors are judged after a first-order "
        f"low-pass at it, pure delay taken out (default {DRIVER_BANDWIDTH_HZ:g})",
    )
    p.add_argument(
        "--require-bandwidth",
        action="store_true",
        help="choose only parts that meet the goal through the zero crossings up to it",
    )
    p.add_argument("--load-ohm", default="10000", help="external load per tendon output (Ohm)")
    p.add_argument("--mc-points", default="500", help="DC points per board (default 500)")
    p.add_argument("--mc-seed", default="0", help="root seed of the board draws")
    p.add_argument("--jobs", default="2", help="local worker processes (default 2)")
    p.add_argument("--scheduler", help="run the draws on the Dask scheduler at this address")
    p.add_argument(
        "--input-buffers", action="store_true", help="a unity-gain buffer on every input pin"
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def number(
    text: str, what: str, low: float, integer: bool = False, high: float = math.inf
) -> float:
    """Parse a number option (one-line ``InputError`` when it is no number or not in
    ``low..high``)."""
    try:
        value = int(text) if integer else float(text)
    except ValueError:
        kind = "an integer" if integer else "a number"
        raise InputError(f"{what} is {text!r}; expected {kind} >= {low:g}") from None
    if not (math.isfinite(value) and low <= value <= high):
        span = f">= {low:g}" if math.isinf(high) else f"in {low:g}..{high:g}"
        raise InputError(f"{what} is {text!r}; expected a value {span}")
    return value


def _temperature(text: str) -> tuple[float, float]:
    parts = text.split(",")
    if len(parts) != 2:
        raise InputError(f"--temperature is {text!r}; expected MIN,MAX in C, e.g. 0,70")
    low, high = (
        TEMPERATURE_C.check(number(p.strip(), "--temperature", -math.inf), "--temperature")
        for p in parts
    )
    if low > high:
        raise InputError(f"--temperature {text!r} is inverted; give MIN,MAX with MIN <= MAX")
    return low, high


def _yield_method(text: str) -> YieldMethod:
    known = [m.value for m in YieldMethod]
    if text not in known:
        raise InputError(f"--yield-method is {text!r}; expected one of {', '.join(known)}")
    return YieldMethod(text)


def board_study(args: argparse.Namespace, options: CircuitOptions) -> Study:
    """The Monte Carlo study the options ask for (``draws`` 0: none); boards are judged
    against the circuit options' one error goal (``board_options`` sets it from
    ``--error-goal``)."""
    return Study(
        draws=int(DRAWS.check(number(args.monte_carlo, "--monte-carlo", 0, True), "--monte-carlo")),
        seed=int(number(args.mc_seed, "--mc-seed", 0, integer=True)),
        temperature_c=_temperature(args.temperature),
        distribution=Distribution(args.distribution),
        points=int(number(args.mc_points, "--mc-points", 20, integer=True, high=DC_POINTS.high)),
        bandwidth_hz=number(args.bandwidth_hz, "--bandwidth-hz", 0.0),
        driver_bandwidth_hz=number(args.driver_bandwidth_hz, "--driver-bandwidth-hz", 1.0),
        require_dynamics=args.require_bandwidth,
        jobs=int(JOBS.check(number(args.jobs, "--jobs", 1, integer=True), "--jobs")),
        scheduler=None if args.scheduler is None else check_scheduler_address(args.scheduler),
        progress=not args.no_progress,
        yield_method=_yield_method(args.yield_method),
        linear_boards=int(
            LINEAR_DRAWS.check(
                number(args.linear_boards, "--linear-boards", 1, integer=True), "--linear-boards"
            )
        ),
    )


def board_options(args: argparse.Namespace, base: CircuitOptions) -> CircuitOptions:
    """The circuit options with the goal, load, family and (forced) grade of the options."""
    goal = base.error_goal_pct_fs
    if args.error_goal is not None:
        goal = number(args.error_goal, "--error-goal", 1e-9)
    options = replace(
        base,
        error_goal_pct_fs=goal,
        load_ohm=number(args.load_ohm, "--load-ohm", 1.0),
        input_buffers=base.input_buffers or args.input_buffers,
    )
    if args.opamp:
        options = replace(options, opamp=args.opamp, opamp_grade="")
    if args.resistor_max_ohm is not None:
        options = replace(options, resistor_max_ohm=_resistor_max_ohm(args.resistor_max_ohm, base))
    if args.resistors:
        family_r = named_resistor_family(args.resistors, base.resistor_tolerance_pct)
        options = replace(
            options, resistor_family=family_r.key, resistor_tolerance_pct=family_r.tolerance_pct
        )
    if args.grade:
        family, grade = find_grade(args.grade)
        if args.opamp and family.key != args.opamp:
            raise InputError(f"--grade {grade.name} is a {family.key} part, not {args.opamp}")
        low, high = _temperature(args.temperature)
        if not (grade.rated_at(low) and grade.rated_at(high)):
            rated = f"{grade.temperature_c[0]:g}..{grade.temperature_c[1]:g} C"
            raise InputError(
                f"--grade {grade.name} is rated {rated}, not {low:g}..{high:g} C; force a grade "
                "rated over the range, or leave --grade out to let the part choice pick one"
            )
        options = replace(options, opamp=family.key, opamp_grade=grade.name)
    return options


def _resistor_max_ohm(text: str, base: CircuitOptions) -> float:
    """``--resistor-max-ohm``: above the junctions' target resistor, at most 10 MOhm."""
    value = number(text, "--resistor-max-ohm", 1.0, high=10e6)
    if value <= base.resistor_target_ohm:
        raise InputError(
            f"--resistor-max-ohm is {text!r}; expected more than the target resistor "
            f"circuit.resistor_target_ohm ({base.resistor_target_ohm:g} Ohm), at most 10e6"
        )
    return value
