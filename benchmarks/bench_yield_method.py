"""Time the part choice by the linear model against the ngspice Monte Carlo, and compare picks.

Speed (issue 19): the part choice of every built-in by ``--yield-method linear`` (sensitivities
per conduction state in numpy, 100,000 boards in numpy, 200 boards confirmed in ngspice) and by
today's ``--yield-method ngspice`` with 200 boards per candidate, in the same run: wall time of
each and their ratio, and the linear choice's CPU time (this process and its ngspice workers).
Agreement: the linear choice against the 1,000-board ngspice choice on the built-ins and on
seeded random structures (``core.samples``: routings, moment arms, real matrices, n = 2..8),
with each pick's 95% lower bound (linear) and ngspice yield, so a difference can be read
against the confidence bound. Each row prints as soon as it is measured.

Run: ``.venv/bin/python benchmarks/bench_yield_method.py`` (speed, the four built-ins);
``--linear-only`` times the linear choice alone; ``--agreement N`` adds the 1,000-board
comparison on the built-ins and N random structures (minutes per structure); ``--only NAME``
limits to one built-in; ``--ngspice-draws`` changes the ngspice reference's boards.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from dataclasses import replace

from resolver_circuits.core.samples import SAMPLE_KINDS, seeded_structure
from resolver_circuits.spec import BUILTINS, Spec, builtin
from resolver_circuits.validation.choose import Choice, Study, choose_parts
from resolver_circuits.validation.draws import Distribution
from resolver_circuits.validation.linear_yield import YieldMethod

STUDY = Study(200, 0, (0.0, 70.0), Distribution.UNIFORM)


def _cpu_s() -> float:
    """CPU seconds of this process and of its children it has waited for (the ngspice
    workers of its own sessions; not the loky workers, which outlive one choice)."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def _timed(spec: Spec, study: Study) -> tuple[Choice, float]:
    choice, wall_s, _ = _timed_cpu(spec, study)
    return choice, wall_s


def _timed_cpu(spec: Spec, study: Study) -> tuple[Choice, float, float]:
    started, cpu = time.perf_counter(), _cpu_s()
    choice = choose_parts(spec, study)
    return choice, time.perf_counter() - started, _cpu_s() - cpu


def _pick(choice: Choice) -> str:
    return choice.chosen.candidate.label if choice.chosen else "none"


def _evidence(choice: Choice) -> str:
    trial = choice.best
    mc, linear = trial.monte_carlo, trial.linear
    if linear is None:
        return f"ngspice yield {mc.yield_fraction:.1%} of {mc.draws}" if mc else "-"
    check = linear.confirmation
    text = f"lower bound {linear.yield_lower_95:.3%}"
    if check is not None:
        text += f", max dev {check.max_linearisation_error_pct_fs:.3g}% FS"
    return text + (" (fell back)" if linear.fell_back else "")


def speed(names: list[str], linear_only: bool = False) -> None:
    print(
        "| structure | linear (s) | linear CPU (s) | parts | ngspice 200 (s) | parts | ratio "
        "| linear evidence | load |"
    )
    print("|---|---|---|---|---|---|---|---|---|", flush=True)
    for name in names:
        spec = builtin(name)
        linear, linear_s, cpu_s = _timed_cpu(spec, STUDY)
        if linear_only:
            print(
                f"| {name} | {linear_s:.1f} | {cpu_s:.1f} | {_pick(linear)} | - | - | - | "
                f"{_evidence(linear)} | {os.getloadavg()[0]:.1f} |",
                flush=True,
            )
            continue
        ngspice, ngspice_s = _timed(spec, replace(STUDY, yield_method=YieldMethod.NGSPICE))
        print(
            f"| {name} | {linear_s:.1f} | {cpu_s:.1f} | {_pick(linear)} | {ngspice_s:.1f} "
            f"| {_pick(ngspice)} | {ngspice_s / linear_s:.1f}x | {_evidence(linear)} "
            f"| {os.getloadavg()[0]:.1f} |",
            flush=True,
        )


def random_specs(count: int) -> list[Spec]:
    """``count`` seeded structures, n = 2..8 and the kinds in turn, with the tests' boxes."""
    specs = []
    for k in range(count):
        kind, n = SAMPLE_KINDS[k % len(SAMPLE_KINDS)], 2 + k % 7
        structure = seeded_structure(kind, k, n)
        box = tuple(5.0 * r for r in structure.radii) if kind == "routing" else (0.5,) * n
        specs.append(Spec(structure, max_torque_nm=box))
    return specs


def agreement(specs: list[Spec], draws: int) -> None:
    print(
        f"\n| structure | n | linear parts | ngspice {draws} parts | same | linear evidence "
        "| ngspice evidence | linear (s) | ngspice (s) |"
    )
    print("|---|---|---|---|---|---|---|---|---|", flush=True)
    for spec in specs:
        linear, linear_s = _timed(spec, STUDY)
        reference = replace(STUDY, draws=draws, yield_method=YieldMethod.NGSPICE)
        ngspice, ngspice_s = _timed(spec, reference)
        same = "yes" if _pick(linear) == _pick(ngspice) else "NO"
        print(
            f"| {spec.name} | {spec.structure.n_joints} | {_pick(linear)} | {_pick(ngspice)} "
            f"| {same} | {_evidence(linear)} | {_evidence(ngspice)} | {linear_s:.0f} "
            f"| {ngspice_s:.0f} |",
            flush=True,
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", choices=BUILTINS)
    parser.add_argument("--agreement", type=int, default=-1, metavar="N")
    parser.add_argument("--ngspice-draws", type=int, default=1000)
    parser.add_argument("--skip-speed", action="store_true")
    parser.add_argument("--linear-only", action="store_true", help="speed: no ngspice choice")
    parser.add_argument("--random-only", action="store_true", help="agreement: no built-ins")
    parser.add_argument("--skip", type=int, default=0, help="agreement: random ones to skip")
    args = parser.parse_args()
    names = [args.only] if args.only else list(BUILTINS)
    print(
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, load "
        f"{os.getloadavg()[0]:.1f}",
        flush=True,
    )
    if not args.skip_speed:
        speed(names, args.linear_only)
    if args.agreement >= 0:
        known = [] if args.random_only else [builtin(n) for n in names]
        agreement(known + random_specs(args.agreement)[args.skip :], args.ngspice_draws)


if __name__ == "__main__":
    main()
