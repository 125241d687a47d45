"""What the stability passes cost a build: the compile chain with and without output isolation
and compensation, on seeded structures, timed in the same run (ratio against the baseline).

For each n, ``--count`` seeded routings (``core.samples``, as ``bench_build.py`` draws them) are
built twice in-process with their default part (TL074C): with ``circuit.compile``'s
``PART_PASSES`` and ``STABILITY_PASSES``, and without output isolation and compensation. Prints
the median build time of each and their ratio (docs/performance.md).

Run: ``PYTHONPATH=$PWD .venv/bin/python benchmarks/bench_compensation.py`` (``--n 4,8,12``,
``--count 3``).
"""

from __future__ import annotations

import argparse
import statistics
import time

import resolver_circuits.circuit.compile as chain
from resolver_circuits.core.samples import sample_torque_box_nm, seeded_structure
from resolver_circuits.spec import Spec

Passes = tuple[tuple[chain.Pass, ...], tuple[chain.Pass, ...]]


def _seconds(spec: Spec, passes: Passes) -> float:
    saved = chain.PART_PASSES, chain.STABILITY_PASSES
    chain.PART_PASSES, chain.STABILITY_PASSES = passes
    try:
        start = time.perf_counter()
        chain.build(spec)
        return time.perf_counter() - start
    finally:
        chain.PART_PASSES, chain.STABILITY_PASSES = saved


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--n", default="4,8,12")
    parser.add_argument("--count", type=int, default=3)
    args = parser.parse_args()
    full: Passes = (chain.PART_PASSES, chain.STABILITY_PASSES)
    base: Passes = (tuple(p for p in full[0] if p.name != "output isolation"), ())
    print("| n | stages | build without (s) | with isolation + compensation (s) | ratio |")
    print("|---|---|---|---|---|")
    for n in (int(x) for x in args.n.split(",")):
        times: tuple[list[float], list[float]] = ([], [])
        stages = 0
        for seed in range(args.count):
            structure = seeded_structure("routing", seed, n)
            spec = Spec(structure, max_torque_nm=sample_torque_box_nm("routing", structure))
            times[0].append(_seconds(spec, base))
            times[1].append(_seconds(spec, full))
            stages = max(stages, len(chain.build(spec).circuit.stages))
        without, with_ = (statistics.median(t) for t in times)
        print(f"| {n} | {stages} | {without:.2f} | {with_:.2f} | {with_ / without:.2f} |")


if __name__ == "__main__":
    main()
