"""Explicit boards of one bench in ngspice, one loaded testbench per message
(``spice.sweeps``): what ``linear_yield.confirm`` runs its 200 boards with.

Locally, one ``NgspiceSession`` with a worker per job runs every board: no loky process and no
session per task (each a fresh interpreter importing this package). A board the sweeps leave
unsolved (a sweep that stopped, a point without a solution) is solved again alone, exactly as
``montecarlo.board_errors`` solves each board (``Bench.errors``: retries with ``op``, NaN rows
where none converges). With a Dask scheduler the boards go through ``board_errors``.
"""

from __future__ import annotations

import contextlib
from collections.abc import Sequence

from resolver_circuits.spice.runner import NgspiceSession
from resolver_circuits.spice.sweeps import BOARDS_PER_MESSAGE, swept_operating_points
from resolver_circuits.validation.montecarlo import Bench, FloatArray, board_errors
from resolver_circuits.validation.parallel import local_workers


def swept_board_errors(
    bench: Bench,
    boards: Sequence[tuple[FloatArray, float]],
    jobs: int = 2,
    scheduler: str | None = None,
    session: NgspiceSession | None = None,
) -> list[FloatArray]:
    """The signed error arrays (N, tendons) of boards (values, temperature), in order, in
    ``session`` (its workers) when given, else in a session of ``jobs`` workers."""
    if scheduler is not None:
        return board_errors(bench, boards, jobs, scheduler)
    workers = session.workers if session is not None else local_workers(jobs, len(boards))
    with contextlib.ExitStack() as stack:
        if session is None:
            session = stack.enter_context(NgspiceSession(workers=workers, timeout_s=600.0))
        return _errors(bench, boards, session, workers)


def _errors(
    bench: Bench, boards: Sequence[tuple[FloatArray, float]], session: NgspiceSession, workers: int
) -> list[FloatArray]:
    messages = min(len(boards), max(2 * workers, -(-len(boards) // BOARDS_PER_MESSAGE)))
    per_message = -(-len(boards) // max(messages, 1))  # two messages a worker, or more
    netlists = [bench.netlist(values, temperature) for values, temperature in boards]
    found = swept_operating_points(
        netlists,
        bench.circuit.interface,
        bench.inputs_v,
        session=session,
        fixture=bench.fixture,
        boards_per_message=per_message,
    )
    return [
        bench.errors(session, values, temperature) if out is None else bench.errors_of(out)
        for (values, temperature), out in zip(boards, found, strict=True)
    ]
