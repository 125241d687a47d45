"""Time the circuit in the loop and the replay of a long torque log (docs/performance.md).

Goals (issue 12): the paper's 1.5 s scenario with the TL07x circuit in the loop in <= 60 s on
a 2-core machine, benchmarked against the digital loop in the same run; a 10^5-sample log
replayed in bounded memory and time. Also times ``import`` of the two example fingers.

Run: ``.venv/bin/python benchmarks/bench_robots.py`` (``--samples`` for the log length,
``--model`` for the op-amp model).
"""

from __future__ import annotations

import argparse
import resource
import time
from importlib import resources

import numpy as np

from resolver_circuits.dynamics.importer import import_mjcf
from resolver_circuits.dynamics.scenario import resolve_scenario
from resolver_circuits.spec import builtin
from resolver_circuits.validation.circuit_loop import loop_summary
from resolver_circuits.validation.replay import replay
from resolver_circuits.validation.replay_files import replay_files
from resolver_circuits.validation.simulation import simulate
from resolver_circuits.validation.torque_log import parse_torque_log
from resolver_circuits.validation.transient import circuit_for


def circuit_loop(model: str) -> None:
    scenario = resolve_scenario("paper-3dof")
    circuit = (model, circuit_for(scenario.spec, model))
    started = time.perf_counter()
    result = simulate(scenario, circuit, circuit_in_loop=True)
    total = time.perf_counter() - started
    assert result.loop is not None
    s = loop_summary(result.loop)
    print(f"paper-3dof, {model} circuit in the loop (2 runs x 1501 periods):")
    print("| | digital loop | circuit in the loop |")
    print("|---|---|---|")
    print(
        f"| final tracking error (rad) | {s.final_tracking_error_digital_rad:.3g} "
        f"| {s.final_tracking_error_rad:.3g} |"
    )
    print(
        f"| min tension with / without pretension (N) | "
        f"{s.min_tension_with_pretension_digital_N:.4g} / "
        f"{s.min_tension_without_pretension_digital_N:.4g} | "
        f"{s.min_tension_with_pretension_N:.4g} / {s.min_tension_without_pretension_N:.4g} |"
    )
    print(f"| max force difference (% FS) | | {s.max_force_difference_pct_fs:.3g} |")
    print(f"| max circuit error in the loop (% FS) | | {s.max_circuit_error_pct_fs:.3g} |")
    print(
        f"| runtime, both runs (s) | {s.digital_runtime_s:.2f} | {s.runtime_s:.2f} "
        f"({s.runtime_ratio:.1f} x) |"
    )
    print(f"| ngspice points | | {s.spice_points} |")
    print(f"whole simulate call (digital, transient check, circuit loop): {total:.1f} s\n")


def log_text(samples: int) -> str:
    t = np.arange(samples) * 1e-3
    tau = np.column_stack([0.04 * np.sin(2 * np.pi * f * t + f) for f in (0.7, 1.3, 2.1)])
    rows = "\n".join(
        f"{t[k]:.6f},{tau[k, 0]:.9g},{tau[k, 1]:.9g},{tau[k, 2]:.9g},0.2" for k in range(samples)
    )
    return "t_s,tau_q3,tau_q2,tau_q1,bias_n\n" + rows + "\n"


def long_replay(samples: int, model: str) -> None:
    spec = builtin("fully-coupled")
    text = log_text(samples)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    started = time.perf_counter()
    log = parse_torque_log(text, spec.structure.joints, 0.0, "bench.csv")
    parsed = time.perf_counter()
    result = replay(spec, (model, circuit_for(spec, model)), log)
    replayed = time.perf_counter()
    files = replay_files(result)
    written = time.perf_counter()
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"replay of {samples} samples (1 kHz, fully-coupled, {model}, 2 workers):")
    print(
        f"  parse {parsed - started:.1f} s, ngspice {result.runtime_s:.1f} s "
        f"({samples / result.runtime_s:.0f} samples/s, {result.segments} segments, "
        f"{result.spice_points} points), files {written - replayed:.1f} s"
    )
    print(
        f"  max {result.max_error_pct_fs:.3g} % FS, RMS {result.rms_error_pct_fs:.3g} % FS; "
        f"replay.csv {len(files['replay.csv']) / 1e6:.1f} MB; peak RSS {peak:.0f} MB "
        f"(before {before:.0f} MB)\n"
    )


def imports() -> None:
    folder = resources.files("resolver_circuits") / "scenarios"
    for name in ("finger2", "finger4"):
        started = time.perf_counter()
        result = import_mjcf(str(folder / f"{name}.xml"))
        samples = result.variation.samples if result.variation else 0
        print(
            f"import {name}.xml: {time.perf_counter() - started:.2f} s "
            f"({samples} configurations sampled)"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=100_000)
    parser.add_argument("--model", default="tl07x")
    args = parser.parse_args()
    imports()
    circuit_loop(args.model)
    long_replay(args.samples, args.model)


if __name__ == "__main__":
    main()
