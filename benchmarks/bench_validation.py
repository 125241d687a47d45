"""Time the DC validation of the paper's 3-DOF circuits: 10,000 points in ngspice.

Goal (issue 3): 10,000 DC points of a 3-DOF circuit validated in <= 10 s on 2 cores. The
baseline in the same run is the per-point cost of solving points one `.op` at a time
(``chunk_size=1`` on one worker, 200 points), so the table shows what the sweep-continuation
method (sorted points, one `.dc` sweep per 500-point chunk, 2 workers) buys. A second baseline
is the same sweep with the shipped netlist's model, whose input stage is a ``tanh``
(``validate`` sweeps the DC form of the real families, ``spice.models.dc_model``; the ideal
model keeps its ``tanh``, so its ratio is 1).

Run: ``.venv/bin/python benchmarks/bench_validation.py`` (``--points`` to change the count).
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

from resolver_circuits.circuit.compile import Build, build
from resolver_circuits.spec import builtin
from resolver_circuits.spice.netlist import build_netlist, probed_interface, write_netlist
from resolver_circuits.spice.runner import operating_points
from resolver_circuits.validation.dc import validate
from resolver_circuits.validation.points import validation_points

STRUCTURES = ("pseudo-triangular", "stanford-jpl", "fully-coupled")


def baseline_seconds_per_point(name: str, model: str, count: int = 200) -> float:
    """One `.op` per point on one worker: the naive way to get exact DC points."""
    spec = builtin(name)
    result = build(spec, options=replace(spec.circuit, opamp=model))
    iface = result.circuit.interface
    points = validation_points(result.resolver, spec.max_torque_nm, 1.0, count, seed=9)
    volts = iface.input_volts(points.tau, points.bias)
    started = time.perf_counter()
    operating_points(build_netlist(result), iface, volts, workers=1, chunk_size=1)
    return (time.perf_counter() - started) / count


def shipped_model_seconds(result: Build, count: int) -> float:
    """The validation's DC sweep (same points, chunks, workers) on the shipped netlist."""
    circuit, iface = result.circuit, probed_interface(result.circuit)
    box = result.request.max_torque_nm
    points = validation_points(result.resolver, box, circuit.max_bias_n, count)
    volts = iface.input_volts(points.tau, points.bias)
    started = time.perf_counter()
    operating_points(write_netlist(circuit, probes=True), iface, volts, workers=2)
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=10_000)
    args = parser.parse_args()
    print(
        "| structure | model | points | max error (% FS) | validation wall time (s) "
        "| per point (ms) | one .op per point (ms) | speed-up | goal <= 10 s "
        "| DC sweep (s) | shipped model's sweep (s) | ratio |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name in STRUCTURES:
        for model in ("tl07x", "ideal", "opa2277"):
            spec = builtin(name)
            result = build(spec, options=replace(spec.circuit, opamp=model))
            started = time.perf_counter()
            validation = validate(result, args.points, dynamics=False)
            wall = time.perf_counter() - started
            per_point = wall / validation.metrics.points
            base = baseline_seconds_per_point(name, model)
            met = "met" if wall * 10_000 / args.points <= 10.0 else "MISSED"
            sweep, shipped = validation.seconds["dc"], shipped_model_seconds(result, args.points)
            print(
                f"| {name} | {model} | {validation.metrics.points} "
                f"| {validation.metrics.max_abs_error_pct_fs:.4f} | {wall:.2f} | "
                f"{per_point * 1e3:.3f} | {base * 1e3:.2f} | {base / per_point:.0f}x | {met} "
                f"| {sweep:.2f} | {shipped:.2f} | {shipped / sweep:.1f}x |"
            )


if __name__ == "__main__":
    main()
