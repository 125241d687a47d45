"""Build speed against a baseline checkout: the same CLI build, the same structures, CPU time.

For each n of ``--n`` and ``--count`` seeded structures (kinds cycling by seed, as in
``bench_build``), ``resolver-circuits build SPEC -o DIR --grade TL074C --resistors FAMILY``
runs in-process in one worker process per checkout, the baseline's and this one's in turn,
``--repeat`` times; each structure keeps its smallest process CPU time (``time.process_time``:
on a loaded machine wall time measures the neighbours, CPU time the build). The table gives
per n the median CPU seconds of each checkout and their ratio, and whether every output file
(netlist, circuit.json, drawings, BOM, KiCad project) is byte-identical between the two.

Run: ``.venv/bin/python benchmarks/bench_build_speed.py --baseline ../base`` where ``../base``
is another checkout (``git worktree add ../base <commit>``, or ``git archive <commit> | tar -x
-C ../base``); ``--n 4,10 --count 4 --repeat 2 --families thin-0.05-5``.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import io
import json
import statistics
import tempfile
import time
from pathlib import Path

import bench_build
from checkout import run_in

HERE = Path(__file__).resolve()


def _worker(jobs: list[tuple[str, int, int, str]]) -> list[dict[str, object]]:
    """Build each job in this process: CPU seconds, exit status and each output's digest."""
    from resolver_circuits.cli import main

    results: list[dict[str, object]] = []
    for kind, seed, n, family in jobs:
        with tempfile.TemporaryDirectory() as folder:
            spec = Path(folder) / "spec.toml"
            spec.write_text(bench_build.spec_toml(kind, seed, n), encoding="utf-8")
            out = Path(folder) / "out"
            argv = ["build", str(spec), "-o", str(out), "--grade", "TL074C", "--resistors", family]
            started = time.process_time()
            with (
                contextlib.redirect_stderr(io.StringIO()),
                contextlib.redirect_stdout(io.StringIO()),
            ):
                status = main(argv)
            seconds = time.process_time() - started
            digests = (
                {f.name: hashlib.sha256(f.read_bytes()).hexdigest() for f in sorted(out.iterdir())}
                if out.exists()
                else {}
            )
        results.append({"status": status, "cpu_s": seconds, "files": digests})
    return results


def _run(checkout: Path, jobs: list[tuple[str, int, int, str]]) -> list[dict[str, object]]:
    """``_worker`` in a fresh process that imports the package from ``checkout``."""
    result: list[dict[str, object]] = json.loads(
        run_in(checkout, [str(HERE), "--worker", json.dumps(jobs)])
    )
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", help="the checkout to compare with")
    parser.add_argument("--n", default="4,10", help="joint counts, comma-separated")
    parser.add_argument("--count", type=int, default=4, help="structures per n")
    parser.add_argument("--repeat", type=int, default=2, help="runs per checkout")
    parser.add_argument("--families", default="thin-0.05-5", help="resistor families")
    parser.add_argument("--worker", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        print(json.dumps(_worker([tuple(j) for j in json.loads(args.worker)])))
        return
    if not args.baseline:
        parser.error("--baseline is required")
    kinds = bench_build._samples().SAMPLE_KINDS
    ns = [int(x) for x in args.n.split(",")]
    jobs = [
        (kinds[seed % len(kinds)], seed, n, family)
        for family in bench_build.families(args.families)
        for n in ns
        for seed in range(args.count)
    ]
    checkouts = {"baseline": Path(args.baseline).resolve(), "this": HERE.parent.parent}
    best: dict[str, list[dict[str, object]]] = {}
    for _ in range(args.repeat):
        for name, path in checkouts.items():
            runs = _run(path, jobs)
            if name not in best:
                best[name] = runs
            for kept, run in zip(best[name], runs, strict=True):
                kept["cpu_s"] = min(float(kept["cpu_s"]), float(run["cpu_s"]))  # type: ignore[arg-type]
    print(f"baseline {checkouts['baseline']}, this {checkouts['this']}, best of {args.repeat}\n")
    print(
        "| n | structures | baseline CPU s (median) | this CPU s (median) | ratio "
        "| outputs identical |"
    )
    print("|---|---|---|---|---|---|")
    for n in ns:
        rows = [k for k, job in enumerate(jobs) if job[2] == n]
        base = [float(best["baseline"][k]["cpu_s"]) for k in rows]  # type: ignore[arg-type]
        this = [float(best["this"][k]["cpu_s"]) for k in rows]  # type: ignore[arg-type]
        same = all(
            best["baseline"][k]["files"] == best["this"][k]["files"]
            and best["this"][k]["status"] == 0
            for k in rows
        )
        b, t = statistics.median(base), statistics.median(this)
        verdict = "yes" if same else "NO"
        print(f"| {n} | {len(rows)} | {b:.2f} | {t:.2f} | {b / t:.2f} | {verdict} |")


if __name__ == "__main__":
    main()
