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
netlist/schematic writers: ``drawing_files``), so the ratio says what ``--pcb`` adds.

Run: ``PYTHONPATH=. .venv/bin/python benchmarks/bench_pcb.py`` (``--only fully-coupled one-dof``,
``--skip-hand``, ``--layers 4``).
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np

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


def _children_cpu_s() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def measure(name: str, spec: Spec, layers: int) -> str:
    t0 = time.perf_counter()
    board = board_of_build(build(spec, options=board_options(spec)), extras=True)
    drawing_files(board)
    t1, c1 = time.perf_counter(), time.process_time()
    layout = layout_board(board, layers)
    t2, c2, k2 = time.perf_counter(), time.process_time(), _children_cpu_s()
    checked = run_pcbnew(plan_json(layout), board.name, {})
    t3, k3 = time.perf_counter(), _children_cpu_s()
    o = layout.outline
    return (
        f"| {name} | {len(layout.placed)} | {o.width_mm:g} x {o.height_mm:g} | "
        f"{layout.spread:g} | {t1 - t0:.1f} | {t2 - t1:.1f} ({c2 - c1:.1f}) | "
        f"{t3 - t2:.1f} ({k3 - k2:.1f}) | {(t3 - t1) / (t1 - t0):.1f} | "
        f"{len(layout.routing.unrouted)} | {checked.drc_errors} | {checked.unconnected} |"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="*", help="cases by name (default: all)")
    parser.add_argument("--skip-hand", action="store_true")
    parser.add_argument("--layers", type=int, default=2, choices=(2, 4))
    args = parser.parse_args()
    print(
        "| board | parts | mm | gaps x | build s (baseline) | place+route s (CPU s) | "
        "KiCad s (CPU s) | "
        "pcb / build | unrouted nets | DRC errors | unconnected |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, spec in cases(args.skip_hand):
        if args.only and name not in args.only:
            continue
        try:
            print(measure(name, spec, args.layers), flush=True)
        except ResolverCircuitsError as error:
            print(f"| {name} | failed: {error} |", flush=True)


if __name__ == "__main__":
    main()
