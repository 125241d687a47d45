"""Worker side of ``spice.sweeps``: one testbench loaded once, many boards swept in it.

Inside the usual ``python -P -m resolver_circuits.spice.worker`` process: the first board's
testbench is loaded and swept; every later board only ``alter``s the elements whose values
differ from the board before it and runs the same sweep again. Parsing the testbench (its
input ``pwl`` tables and the subcircuit expansion) is most of a small board's time in ngspice
(one-dof: 45 ms of about 100 ms per board at 500 points), and it is paid once per message.
Each board's vectors are read from its own plot, which is destroyed before the next board.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from resolver_circuits.spice.session import JobResult, SweepBoards


def serve_sweeps(
    engine: Any,
    message: SweepBoards,
    first_failure: Callable[[list[str]], str | None],
    fetch: Callable[[Any, tuple[str, ...], bool], dict[str, Any]],
) -> list[JobResult]:
    """One ``JobResult`` per board of ``message``, in order (``loaded`` False for every
    board once the netlist or an ``alter`` was refused)."""
    engine.lines = []
    engine.load_circuit(message.circuit)
    failure = first_failure(engine.lines)
    results: list[JobResult] = []
    try:
        for alters in message.alters:
            if failure is not None:
                results.append(JobResult(failure=failure, loaded=False))
                continue
            engine.lines = []
            for command in alters:
                engine.exec_command(command)
            failure = first_failure(engine.lines)
            if failure is not None:
                results.append(JobResult(failure=failure, loaded=False))
                continue
            engine.exec_command(message.command)
            found = first_failure(engine.lines)
            vectors = fetch(engine, message.vectors, True)
            results.append(JobResult(vectors, found, True, tuple(engine.lines)))
            engine.exec_command("destroy all")
    finally:
        engine.exec_command("destroy all")
        engine.exec_command("remcirc")
    return results
