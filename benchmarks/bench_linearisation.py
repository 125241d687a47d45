"""How far the linear model is from ngspice, point by point and board by board.

For one structure and part choice: the linear model (per conduction state, in numpy), 100,000
boards by it, then the 20 worst of them and boards 0-19 in ngspice. Prints the max pointwise
|linear - ngspice| by kind of point (box vertices, zero crossings, random points), the max
difference of the boards' scores (their max error over every point and output), and the points
where the pointwise difference is largest (docs/validation.md, "The linear yield method").

Run: ``.venv/bin/python benchmarks/bench_linearisation.py --structure fully-coupled --grade
OPA4277UA --resistors thin-0.1-10``.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import numpy as np

from resolver_circuits.circuit.compile import build
from resolver_circuits.parts.opamps import find_grade
from resolver_circuits.spec import builtin
from resolver_circuits.validation.draws import BoardSetup
from resolver_circuits.validation.linear_mc import (
    SharedWork,
    board_draws,
    linear_monte_carlo,
)
from resolver_circuits.validation.montecarlo import bench_of, board_errors
from resolver_circuits.validation.points import validation_points


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--structure", default="fully-coupled")
    parser.add_argument("--grade", default="OPA4277UA")
    parser.add_argument("--resistors", default="thin-0.1-10")
    parser.add_argument("--boards", type=int, default=100_000)
    args = parser.parse_args()
    family, grade = find_grade(args.grade)
    spec = builtin(args.structure)
    options = replace(
        spec.circuit, opamp=family.key, opamp_grade=grade.name, resistor_family=args.resistors
    )
    result = build(spec, options=options)
    setup = BoardSetup.of(result.circuit.options, (0.0, 70.0))
    bench = bench_of(result, setup, 500)
    kinds = validation_points(
        result.resolver, spec.max_torque_nm, result.circuit.max_bias_n, 500, 0
    ).kind
    started = time.perf_counter()
    found = SharedWork().of(bench)
    model = found.model
    mc = linear_monte_carlo(model, bench, args.boards, 0, goal_pct_fs=0.25)
    print(
        f"{args.structure}, {setup.label}: model ({found.method}, {found.critical_points} "
        f"points near a crossing per pattern) and {args.boards} linear boards in "
        f"{time.perf_counter() - started:.1f} s; linear yield {mc.yield_fraction:.2%}, "
        f"p99 {mc.percentile(99):.3g}% FS"
    )
    indices = [int(k) for k in np.argsort(-mc.max_error_pct_fs)[:20]] + list(range(20))
    temperature_c, values = board_draws(bench.params, setup, 0, indices)
    linear = model.errors(values)
    ngspice = np.stack(board_errors(bench, list(zip(values, temperature_c.tolist(), strict=True))))
    gap = np.abs(linear - ngspice)
    for kind in ("vertex", "crossing", "random"):
        print(
            f"  {kind:8s} points: max pointwise |linear - ngspice| "
            f"{np.nanmax(gap[:, kinds == kind]):.3g}% FS"
        )
    scores = np.abs(linear).max(axis=(1, 2)), np.abs(ngspice).max(axis=(1, 2))
    print(
        f"  board scores: max |linear - ngspice| {np.max(np.abs(scores[0] - scores[1])):.3g}"
        f"% FS (worst 20: {np.max(np.abs(scores[0][:20] - scores[1][:20])):.3g}, "
        f"boards 0-19: {np.max(np.abs(scores[0][20:] - scores[1][20:])):.3g})"
    )
    flat = gap.reshape(len(gap), -1)
    for column in np.argsort(-np.nanmax(flat, axis=0))[:4]:
        point, output = divmod(int(column), linear.shape[2])
        print(
            f"  largest at point {point} ({kinds[point]}), output {output}: reference "
            f"{bench.reference_n[point, output]:.3g} N, |linear - ngspice| "
            f"{np.nanmax(flat[:, column]):.3g}% FS"
        )


if __name__ == "__main__":
    main()
