"""The two lowerings side by side for the paper's structures (the table of docs/circuit.md).

For each built-in and each lowering (``folded``, the default, and ``direct``, the equations as
written): op-amps, resistors, the nominal design error, the tolerance Monte Carlo (p95 with
0.1% resistors), and the ngspice validation at ``--points`` DC points with the ideal and the
TL07x-class model, plus the TL07x bandwidth of the slowest output.

Run: ``.venv/bin/python benchmarks/bench_lowerings.py`` (``--points`` to change the count).
"""

from __future__ import annotations

import argparse
from dataclasses import replace

from resolver_circuits.hardware.bundle import build
from resolver_circuits.spec import BUILTINS, builtin
from resolver_circuits.validation.dc import validate

LOWERINGS = ("folded", "direct")


def row(name: str, lowering: str, points: int) -> str:
    spec = builtin(name)
    errors = {}
    bandwidth = ""
    for model in ("ideal", "tl07x"):
        result = build(spec, options=replace(spec.circuit, opamp=model, lowering=lowering))
        validation = validate(result, points, dynamics=model == "tl07x")
        errors[model] = validation.metrics.max_abs_error_pct_fs
        if validation.bandwidth_hz:
            bandwidth = f"{min(validation.bandwidth_hz.values()) / 1e6:.2f} MHz"
    summary = result.circuit.summary
    return (
        f"| {name} | {lowering} | {summary.opamps} | {summary.packages} | {summary.resistors} "
        f"| {result.nominal.max_pct_fs:.4f} | {result.tolerance_p95_pct_fs:.2f} "
        f"| {errors['ideal']:.4f} | {errors['tl07x']:.3f} | {bandwidth} |"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=10_000)
    args = parser.parse_args()
    print(
        "| structure | lowering | op-amps | packages | resistors | nominal error (% FS) "
        "| p95 error, 0.1% resistors (% FS) | DC error ideal (% FS) | DC error TL07x (% FS) "
        "| bandwidth TL07x (slowest output) |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name in BUILTINS:
        for lowering in LOWERINGS:
            print(row(name, lowering, args.points), flush=True)


if __name__ == "__main__":
    main()
