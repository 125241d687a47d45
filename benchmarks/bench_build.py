"""Build benchmark: per resistor family and n, how many seeded structures build, and their cost.

For each family (``--families``: default the catalogue's cheapest and tightest, ``all`` for
every one) and each n, ``--count`` structures (default 100, so 1,100 for n = 2..12) from
``resolver_circuits.core.samples``, cycling the kinds by seed (``routing``: paper-like
-1/0/+1 routings with random pulley radii; ``moment-arms``: such routings with measured
moment arms of 6-14 mm, radii 1; ``real``: real matrices rounded to two decimals, h_min /
h_max >= 0.05; ``finger-arms``: moment arms as measured fingers give them, 4-15 mm of both
signs, a third zero, no radii). Each is written as a spec file and built with the very
command users run, in-process: ``resolver-circuits build SPEC -o DIR --grade TL074C
--resistors FAMILY`` (the netlist, circuit.json, the drawings, the BOM and the KiCad project;
the grade is forced so no ngspice part choice runs). A structure counts as built only when
the command succeeds and ``bom.csv`` orders every resistor of ``circuit.json`` by a part
number. The table gives the build success rate, op-amps against 2n + 1 (the inverters are the
difference: needed, as no plan works without them, or for accuracy, as they relieve
cancellation; ``circuit.json`` -> ``inverter_reasons``), resistors, how often each technique
was used (``orderable``: a value first realised outside its family's range, realised again,
or ordered from another family as precise),
the nominal design error and the build time (median and worst; ``--jobs`` joblib (loky)
worker processes, each importing the package once).

With ``--spice K`` the first K structures of every n are then validated in ngspice at
``--points`` DC points, with the ideal and with the TL07x-class model (typical parameters):
a second table gives per n the largest DC error of each model and whether any output clipped.

Run: ``.venv/bin/python benchmarks/bench_build.py`` (``--quick``: 10 structures per n up to
n = 8; ``--jobs`` worker processes, default 2; ``--n 2-12``; ``--families thick-1,thin-0.05-5``
or ``all``; ``--first-seed 100``: other structures; ``--spice 10 --points 2000``).
``--baseline PATH`` builds the same structures (this checkout's generators) with the package
of another checkout, for example the parent commit (``git worktree add ../base <commit>``):
its failures are printed per kind.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import importlib.util
import io
import json
import os
import statistics
import sys
import tempfile
import time
from collections import Counter
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from types import ModuleType
from typing import Any

import joblib

TECHNIQUES = ("t-network", "scaled", "replanned", "dropped", "orderable")
GRADE = "TL074C"


@dataclass(frozen=True)
class Row:
    """One structure's build: zero fields when it failed (``reason`` says why)."""

    kind: str
    n: int
    seed: int
    reason: str
    opamps: int
    inverters: int
    accuracy_inverters: int
    resistors: int
    techniques: tuple[tuple[str, int], ...]
    nominal_pct_fs: float
    seconds: float


def _samples() -> ModuleType:
    """This checkout's ``core.samples``, loaded from its file (so a baseline package can build
    the very same structures)."""
    path = Path(__file__).resolve().parent.parent / "resolver_circuits" / "core" / "samples.py"
    spec = importlib.util.spec_from_file_location("bench_samples", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def sample_spec(kind: str, seed: int, n: int) -> Any:
    """The benchmark's spec of one seeded structure, with ``sample_torque_box_nm``."""
    from resolver_circuits.spec import Spec

    samples = _samples()
    structure = samples.seeded_structure(kind, seed, n)
    return Spec(structure, max_torque_nm=samples.sample_torque_box_nm(kind, structure))


def _number(x: Any) -> str:
    if isinstance(x, Fraction) and x.denominator == 1:
        return str(x.numerator)
    return repr(float(x))


def spec_toml(kind: str, seed: int, n: int) -> str:
    """The spec file of one seeded structure as a user would write it (radii only for the
    routings, whose entries are not moment arms)."""
    spec = sample_spec(kind, seed, n)
    s = spec.structure
    rows = ",\n  ".join("[" + ", ".join(_number(x) for x in row) + "]" for row in s.matrix)
    lines = [f'name = "{s.name}"', f"structure = [\n  {rows}\n]"]
    if kind == "routing":
        lines.append("radii = [" + ", ".join(_number(r) for r in s.radii) + "]")
    lines.append("max_torque = [" + ", ".join(_number(t) for t in spec.max_torque_nm) + "]")
    return "\n".join(lines) + "\n"


def _ordered_resistors(bom_csv: str) -> int:
    """Resistors the BOM orders by a part number (each row's quantity)."""
    rows = csv.DictReader(io.StringIO(bom_csv))
    return sum(
        int(r["Quantity"])
        for r in rows
        if r["Designators"].lstrip('"').startswith("R") and r["MPN"].strip()
    )


def build_one(job: tuple[str, int, int, str]) -> Row:
    """``resolver-circuits build`` of one seeded structure with one resistor family."""
    from resolver_circuits.cli import main

    kind, seed, n, family = job
    failed = Row(kind, n, seed, "", 0, 0, 0, 0, (), 0.0, 0.0)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "spec.toml"
        path.write_text(spec_toml(kind, seed, n), encoding="utf-8")
        argv = ["build", str(path), "-o", f"{folder}/out", "--grade", GRADE, "--resistors", family]
        err = io.StringIO()
        started = time.perf_counter()
        try:
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
                status = main(argv)
        except Exception as error:  # a crash of the command is a failure to report, not to stop
            reason = f"crashed: {type(error).__name__}: {error}"
            return _failed(failed, reason, time.perf_counter() - started)
        seconds = time.perf_counter() - started
        if status != 0:
            last = (err.getvalue().strip().splitlines() or ["(no message)"])[-1]
            return _failed(failed, f"exit {status}: {last}", seconds)
        document = json.loads((Path(folder) / "out" / "circuit.json").read_text("utf-8"))
        ordered = _ordered_resistors((Path(folder) / "out" / "bom.csv").read_text("utf-8"))
    counts = document["counts"]
    if ordered != counts["resistors"]:
        reason = f"bom.csv orders {ordered} of {counts['resistors']} resistors"
        return _failed(failed, reason, seconds)
    used = Counter(u["technique"] for u in document.get("techniques", ()))
    reasons = [r["reason"] for r in document.get("inverter_reasons", ())]
    return Row(
        kind,
        n,
        seed,
        "",
        counts["opamps"],
        len(document["inverters"]),
        sum(1 for why in reasons if why.startswith("accuracy")),
        counts["resistors"],
        tuple(sorted(used.items())),
        document["nominal_error"]["max_pct_fs"],
        seconds,
    )


def _failed(row: Row, reason: str, seconds: float) -> Row:
    return Row(row.kind, row.n, row.seed, reason, 0, 0, 0, 0, (), 0.0, seconds)


def spice_row(n: int, jobs: list[tuple[str, int, int]], points: int) -> str:
    """ngspice DC validation of seeded structures with the ideal and the TL07x-class model."""
    from dataclasses import replace

    from resolver_circuits.circuit.compile import build
    from resolver_circuits.validation.dc import validate

    worst = {"ideal": 0.0, "tl07x": 0.0}
    clipped = 0
    for kind, seed, size in jobs:
        spec = sample_spec(kind, seed, size)
        for model in worst:
            result = build(spec, options=replace(spec.circuit, opamp=model))
            metrics = validate(result, points, dynamics=False).metrics
            worst[model] = max(worst[model], metrics.max_abs_error_pct_fs)
            clipped += metrics.clipping
    return (
        f"| {n} | {len(jobs)} | {worst['ideal']:.4f} | {worst['tl07x']:.3f} | {clipped or 'none'} |"
    )


def _use_checkout(root: str) -> None:
    """Import ``resolver_circuits`` from ``root`` rather than the editable install (here and,
    through ``PYTHONPATH``, in the worker processes)."""
    sys.meta_path[:] = [f for f in sys.meta_path if "editable" not in repr(f).lower()]
    sys.path.insert(0, root)
    os.environ["PYTHONPATH"] = os.pathsep.join([root, os.environ.get("PYTHONPATH", "")])


def _line(n: int, rows: list[Row], kinds: tuple[str, ...]) -> str:
    built = [r for r in rows if not r.reason]
    per_kind = ", ".join(
        f"{k} {sum(1 for r in built if r.kind == k)}/{sum(1 for r in rows if r.kind == k)}"
        for k in kinds
    )
    if not built:
        return f"| {n} | 0 of {len(rows)} ({per_kind}) | | | | | | |"
    used = Counter[str]()
    for row in built:
        used.update({t: 1 for t, _ in row.techniques})
    techniques = ", ".join(f"{t} {used[t]}" for t in TECHNIQUES if used[t]) or "none"
    times = [r.seconds for r in built]
    return (
        f"| {n} | {len(built)} of {len(rows)} ({per_kind}) "
        f"| {statistics.mean(r.opamps for r in built):.1f} "
        f"(max {max(r.opamps for r in built)}) vs {2 * n + 1} "
        f"| {statistics.mean(r.inverters for r in built):.1f} "
        f"({statistics.mean(r.inverters - r.accuracy_inverters for r in built):.1f} + "
        f"{statistics.mean(r.accuracy_inverters for r in built):.1f}) "
        f"| {statistics.mean(r.resistors for r in built):.0f} "
        f"| {techniques} "
        f"| {max(r.nominal_pct_fs for r in built):.4f} "
        f"| {statistics.median(times):.2f} / {max(times):.1f} |"
    )


def families(text: str) -> list[str]:
    """``all``, a comma-separated list, or ``cheapest,tightest`` (by price; by tolerance, then
    temperature coefficient) of the catalogue."""
    from resolver_circuits.parts.passives import RESISTORS

    if text == "all":
        return list(RESISTORS)
    named = {
        "cheapest": min(RESISTORS.values(), key=lambda f: f.price_usd).key,
        "tightest": min(RESISTORS.values(), key=lambda f: (f.tolerance_pct, f.tcr_ppm_per_k)).key,
    }
    return [named.get(k.strip(), k.strip()) for k in text.split(",")]


def _family_table(
    family: str, pool: joblib.Parallel, ns: range, seeds: range, kinds: tuple[str, ...]
) -> list[Row]:
    from resolver_circuits.parts.passives import RESISTORS

    f = RESISTORS[family]
    print(
        f"\nResistor family {family} ({f.manufacturer} {f.prefix}, {f.tolerance_pct:g}%, "
        f"{f.tcr_ppm_per_k:g} ppm/K, {f.min_ohm:g}..{f.max_ohm:g} Ohm), grade {GRADE}:\n"
    )
    print(
        "| n | built | op-amps (mean, max) vs 2n+1 | inverters (needed + for accuracy) "
        "| resistors "
        "| structures using each technique | nominal error max (% FS) | build s (median / max) |"
    )
    print("|---|---|---|---|---|---|---|---|")
    failures: list[Row] = []
    for n in ns:
        jobs = [(kinds[seed % len(kinds)], seed, n, family) for seed in seeds]
        rows = list(pool(joblib.delayed(build_one)(job) for job in jobs))
        failures += [r for r in rows if r.reason]
        print(_line(n, rows, kinds), flush=True)
    return failures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="10 structures per n, n <= 8")
    parser.add_argument("--count", type=int, default=100, help="structures per n")
    parser.add_argument("--first-seed", type=int, default=0, help="seeds first-seed.. (0)")
    parser.add_argument("--jobs", type=int, default=2, help="worker processes")
    parser.add_argument("--n", default="2-12", help="range of n, e.g. 2-12")
    parser.add_argument("--families", default="cheapest,tightest", help="resistor families")
    parser.add_argument("--baseline", help="another checkout whose package builds")
    parser.add_argument("--spice", type=int, default=0, help="structures per n in ngspice")
    parser.add_argument("--points", type=int, default=2000, help="ngspice DC points")
    args = parser.parse_args()
    if args.baseline:
        _use_checkout(args.baseline)
    kinds = _samples().SAMPLE_KINDS
    low, high = (int(x) for x in args.n.split("-"))
    count = 10 if args.quick else args.count
    high = min(high, 8) if args.quick else high
    started = time.perf_counter()
    failures: list[tuple[str, Row]] = []
    with joblib.Parallel(n_jobs=args.jobs, backend="loky") as pool:
        for family in families(args.families):
            seeds = range(args.first_seed, args.first_seed + count)
            rows = _family_table(family, pool, range(low, high + 1), seeds, kinds)
            failures += [(family, r) for r in rows]
    for family, row in failures:
        print(f"failed: {family} {row.kind} n={row.n} seed={row.seed}: {row.reason}")
    if args.spice:
        print(
            f"\n| n | structures in ngspice ({args.points} DC points) "
            "| DC error ideal, max (% FS) | DC error TL07x, max (% FS) | clipping |"
        )
        print("|---|---|---|---|---|")
        for n in range(low, high + 1):
            jobs = [(kinds[seed % len(kinds)], seed, n) for seed in range(args.spice)]
            print(spice_row(n, jobs, args.points), flush=True)
    import resolver_circuits

    print(f"built with {Path(resolver_circuits.__file__).parent}")
    print(f"wall time {time.perf_counter() - started:.0f} s, {args.jobs} worker processes")


if __name__ == "__main__":
    main()
