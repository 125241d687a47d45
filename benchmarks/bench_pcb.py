"""PCB benchmark: place, route, check (KiCad DRC) and plot boards, with the time of each.

Boards: the four built-ins, seeded random routings for n = 2..8 (``core.samples``, seed 0,
5 N at each t_j as ``tests/conftest.py`` ``sample_spec``) and the 16-joint hand of four
4-joint moment-arm fingers (``tests/test_lowering.py``). Each is built as
``build NAME --pcb --grade TL074C`` builds it (inputs buffered, the grade forced, no Monte
Carlo), then laid out (``board_layout.layout_board``) and checked (``pcbnew_edge``); the
table gives parts, board size, the factor of the placement gaps the first complete routing
needed (``board_layout.SPREADS``), routing time (pure Python), KiCad time (zone fill, DRC,
plots), nets left unrouted, KiCad's DRC errors and unconnected items. Times are wall
clock with the CPU time in brackets (this process's for place and route, the pcbnew
subprocess's for KiCad): on a shared, loaded machine the CPU time is what an idle one takes.

The baseline in the same run is the build alone (``circuit.compile.build`` plus the KiCad
netlist/schematic writers: ``drawing_files``), so the ratio says what ``--pcb`` adds. With
``--baseline DIR`` (a checkout of older code, e.g. ``git archive 0b03156 | tar -x -C DIR``)
each board is also placed and routed by that code, in a subprocess of the same run, right
before this code's; the last columns give its place+route time, its nets left unrouted, and
the speed-up (its CPU time over this code's).

Run: ``PYTHONPATH=. .venv/bin/python benchmarks/bench_pcb.py`` (``--only fully-coupled one-dof``,
``--skip-hand``, ``--layers 4``, ``--baseline DIR``).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from checkout import children_cpu_s, run_in

from resolver_circuits.circuit.compile import build
from resolver_circuits.circuit.options import CircuitOptions
from resolver_circuits.core.samples import seeded_structure
from resolver_circuits.core.structure import Structure
from resolver_circuits.errors import ResolverCircuitsError
from resolver_circuits.hardware.assembly import board_of_build
from resolver_circuits.hardware.pcb.board_layout import layout_board
from resolver_circuits.hardware.pcb.pcb_plan import plan_json
from resolver_circuits.hardware.pcb.pcbnew_edge import run_pcbnew
from resolver_circuits.hardware.schematic.drawing_files import drawing_files
from resolver_circuits.spec import BUILTINS, Spec, builtin


def hand_spec() -> Spec:
    fingers = [seeded_structure("moment-arms", seed, 4) for seed in range(4)]
    matrix = np.zeros((16, 20))
    for k, finger in enumerate(fingers):
        matrix[4 * k : 4 * k + 4, 5 * k : 5 * k + 5] = finger.as_array()
    return Spec(Structure(matrix.tolist(), name="hand"), max_torque_nm=(0.3,) * 16)


def routing_spec(n: int) -> Spec:
    s = seeded_structure("routing", 0, n)
    return Spec(
        Structure(s.matrix, s.radii, name=f"routing-n{n}"),
        max_torque_nm=tuple(5.0 * r for r in s.radii),
    )


def cases(skip_hand: bool) -> list[tuple[str, Spec]]:
    out = [(name, builtin(name)) for name in BUILTINS]
    out += [(f"routing-n{n}", routing_spec(n)) for n in range(2, 9)]
    if not skip_hand:
        out.append(("hand-16", hand_spec()))
    return out


def board_options(spec: Spec) -> CircuitOptions:
    """The options ``build --pcb --grade TL074C`` builds with: inputs buffered (``--board``),
    the grade forced (no part choice by Monte Carlo)."""
    return spec.circuit.overridden(input_buffers=True, opamp="tl07x", opamp_grade="TL074C")


BASELINE_SCRIPT = """
import sys, time
sys.path.insert(0, "benchmarks")
import bench_pcb as b
name, layers = sys.argv[1], int(sys.argv[2])
spec = dict(b.cases(False))[name]
board = b.board_of_build(b.build(spec, options=b.board_options(spec)), extras=True)
t, c = time.perf_counter(), time.process_time()
layout = b.layout_board(board, layers)
print(time.perf_counter() - t, time.process_time() - c, len(layout.routing.unrouted))
"""
"""Place and route one board with the baseline checkout's code (run in its folder)."""


def baseline(folder: Path, name: str, layers: int) -> tuple[float, float, int]:
    """The baseline code's place+route of a board: wall s, CPU s, nets left unrouted."""
    out = run_in(folder, ["-c", BASELINE_SCRIPT, name, str(layers)], cwd=folder).split()
    return float(out[-3]), float(out[-2]), int(out[-1])


def measure(name: str, spec: Spec, layers: int, folder: Path | None) -> str:
    old = baseline(folder, name, layers) if folder else None
    t0 = time.perf_counter()
    board = board_of_build(build(spec, options=board_options(spec)), extras=True)
    drawing_files(board)
    t1, c1 = time.perf_counter(), time.process_time()
    layout = layout_board(board, layers)
    t2, c2, k2 = time.perf_counter(), time.process_time(), children_cpu_s()
    checked = run_pcbnew(plan_json(layout), board.name, {})
    t3, k3 = time.perf_counter(), children_cpu_s()
    o = layout.outline
    row = (
        f"| {name} | {len(layout.placed)} | {o.width_mm:g} x {o.height_mm:g} | "
        f"{layout.spread:g} | {t1 - t0:.1f} | {t2 - t1:.1f} ({c2 - c1:.1f}) | "
        f"{t3 - t2:.1f} ({k3 - k2:.1f}) | {(t3 - t1) / (t1 - t0):.1f} | "
        f"{len(layout.routing.unrouted)} | {checked.drc_errors} | {checked.unconnected} |"
    )
    if old is None:
        return row
    return row + f" {old[0]:.1f} ({old[1]:.1f}) | {old[2]} | {old[1] / (c2 - c1):.1f} |"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="*", help="cases by name (default: all)")
    parser.add_argument("--skip-hand", action="store_true")
    parser.add_argument("--layers", type=int, default=2, choices=(2, 4))
    parser.add_argument("--baseline", type=Path, help="a checkout of older code to compare")
    args = parser.parse_args()
    extra = " old place+route s (CPU s) | old unrouted | CPU speed-up |" if args.baseline else ""
    print(
        "| board | parts | mm | gaps x | build s (baseline) | place+route s (CPU s) | "
        "KiCad s (CPU s) | "
        "pcb / build | unrouted nets | DRC errors | unconnected |" + extra
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|" + "---|" * extra.count("|"))
    for name, spec in cases(args.skip_hand):
        if args.only and name not in args.only:
            continue
        try:
            print(measure(name, spec, args.layers, args.baseline), flush=True)
        except ResolverCircuitsError as error:
            print(f"| {name} | failed: {error} |", flush=True)


if __name__ == "__main__":
    main()
