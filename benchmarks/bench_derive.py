"""Resolver derivation against a baseline checkout: the tree search of seeded structures, CPU
time, and the part choice's repeated derivations.

For each n of ``--n``, ``--count`` seeded structures (``resolver_circuits.core.samples``, the
kinds cycling by seed) are derived in one process per checkout (this one and ``--baseline``),
``derive(structure)`` timed with ``time.process_time`` (on a loaded machine wall time
measures the neighbours). Each structure is derived three times in a row, as a build, the
part choice's next candidate and a test with another op-amp do: the first call is the tree
search, the later ones show what a repeated search costs. The table gives per n the median
CPU seconds of the first and of the repeated calls, per checkout, their ratio, and whether
both checkouts derive the same resolver (its equations as text).

Run: ``.venv/bin/python benchmarks/bench_derive.py --baseline ../base`` where ``../base`` is
another checkout (``git worktree add ../base <commit>``); ``--n 4,6,8,10 --count 4``.
"""

from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path

from checkout import run_in

ROOT = Path(__file__).resolve().parent.parent
KINDS = ("routing", "moment-arms", "real", "finger-arms")

WORKER = """
import json, sys, time
from resolver_circuits.core.resolver import derive
from resolver_circuits.core.samples import seeded_structure
out = []
for n, seed in json.loads(sys.argv[1]):
    kind = %r[seed %% 4]
    structure = seeded_structure(kind, seed, n)
    times = []
    for _ in range(3):
        start = time.process_time()
        resolver = derive(structure)
        times.append(time.process_time() - start)
    out.append({"n": n, "seed": seed, "first": times[0], "again": max(times[1:]),
                "text": resolver.equations("text")})
print(json.dumps(out))
"""


def _run(checkout: Path, jobs: list[tuple[int, int]]) -> list[dict[str, object]]:
    code = WORKER % (KINDS,)
    result: list[dict[str, object]] = json.loads(
        run_in(checkout, ["-c", code, json.dumps(jobs)], cwd=checkout)
    )
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--baseline", type=Path, required=True, help="another checkout")
    parser.add_argument("--n", default="4,6,8,10", help="joint counts, e.g. 4,6,8,10")
    parser.add_argument("--count", type=int, default=4, help="structures per n")
    args = parser.parse_args()
    sizes = [int(x) for x in args.n.split(",")]
    jobs = [(n, seed) for n in sizes for seed in range(args.count)]
    base, this = _run(args.baseline.resolve(), jobs), _run(ROOT, jobs)
    print(
        "| n | baseline first (s) | this first (s) | ratio | baseline again (s) | this again (s)"
        " | same resolvers |"
    )
    print("|---|---|---|---|---|---|---|")
    for n in sizes:
        b = [r for r in base if r["n"] == n]
        t = [r for r in this if r["n"] == n]
        first_b = statistics.median(float(str(r["first"])) for r in b)
        first_t = statistics.median(float(str(r["first"])) for r in t)
        again_b = statistics.median(float(str(r["again"])) for r in b)
        again_t = statistics.median(float(str(r["again"])) for r in t)
        same = all(x["text"] == y["text"] for x, y in zip(b, t, strict=True))
        print(
            f"| {n} | {first_b:.3f} | {first_t:.3f} | {first_b / first_t:.1f}x | {again_b:.3f} "
            f"| {again_t:.5f} | {'yes' if same else 'NO'} |"
        )


if __name__ == "__main__":
    main()
