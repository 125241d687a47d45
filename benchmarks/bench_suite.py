"""The test suite's time against a baseline checkout, in the same run.

Runs ``pytest -q -p no:cacheprovider`` (the pyproject's options: two xdist workers) with a
marker expression (``--marker``, default ``not slow``: the fast loop; ``""``: every test) in
this checkout and in ``--baseline``, alternating ``--repeat`` times so that both see the same
machine, and reports per run the wall time, the CPU time of pytest and everything it started
(its workers, ngspice, compilers), and the tests that passed. The issue-16 goals are on wall
time (fast loop <= 60 s, ``make test`` <= 5 min from a fresh clone); on a shared machine the
ratio is the comparable figure. With ``--marker ""`` both checkouts fail
``test_packaging.py::test_wheel_installs_and_runs_outside_the_checkout``: the checkout on
``PYTHONPATH`` is exactly what that test must not see (``make test`` passes it).

Run: ``.venv/bin/python benchmarks/bench_suite.py --baseline ../base`` (``git worktree add
../base <commit>``); ``--marker ""`` for the whole suite, ``--repeat 2``.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import time
from pathlib import Path

from checkout import checkout_env, children_cpu_s

ROOT = Path(__file__).resolve().parent.parent


def run_suite(checkout: Path, marker: str) -> tuple[float, float, str]:
    """(wall s, CPU s, pytest's summary line) of one run of ``checkout``'s suite."""
    argv = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"]
    argv += ["-m", marker] if marker else []
    cpu, started = children_cpu_s(), time.perf_counter()
    done = subprocess.run(
        argv, cwd=checkout, env=checkout_env(checkout), capture_output=True, text=True
    )
    wall, used = time.perf_counter() - started, children_cpu_s() - cpu
    lines = [x for x in done.stdout.splitlines() if re.search(r"\d+ (passed|failed)", x)]
    return wall, used, lines[-1].strip("= ") if lines else f"exit {done.returncode}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", type=Path, required=True, help="another checkout")
    parser.add_argument("--marker", default="not slow", help='pytest -m expression ("": all)')
    parser.add_argument("--repeat", type=int, default=1, help="runs per checkout")
    args = parser.parse_args()
    print("| run | checkout | wall (s) | CPU (s) | pytest |")
    print("|---|---|---|---|---|")
    walls: dict[str, list[float]] = {"baseline": [], "this": []}
    for k in range(args.repeat):
        for label, checkout in (("baseline", args.baseline.resolve()), ("this", ROOT)):
            wall, cpu, summary = run_suite(checkout, args.marker)
            walls[label].append(wall)
            print(f"| {k + 1} | {label} | {wall:.1f} | {cpu:.1f} | {summary} |", flush=True)
    ratio = sum(walls["baseline"]) / sum(walls["this"])
    print(f"\nwall-time ratio baseline / this: {ratio:.2f}x (marker {args.marker!r})")


if __name__ == "__main__":
    main()
