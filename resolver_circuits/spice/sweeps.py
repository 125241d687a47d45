"""DC operating points of many boards of one circuit: one loaded testbench per message.

Boards that differ only in element values (a Monte Carlo's draws: resistors, offset and bias
sources, diode leakage) are solved at the same points with the same ``.dc`` sweep
``spice.runner.operating_points`` runs, but ngspice parses the testbench once per message:
the first board's testbench is loaded, each later board is reached by ``alter`` commands
(``board_alters``: the resistors and DC sources whose values differ, read from the
flattened netlists, ``spice.flat``), and each board's vectors come from its own sweep. The
messages run in parallel on the session's workers (``SweepBoards``, ``spice.sweep_worker``).

Every board keeps the checks of ``operating_points`` (the applied inputs, the bound on every
net); a board whose sweep stopped early or that has a point without a solution is returned as
``None``, and the caller solves it alone with ``operating_points`` (its retries with ``op``).
A netlist outside the flattened subset, or boards that differ in more than those values, give
``None`` for every board (the caller then solves each alone). Measured (docs/performance.md,
issue 19): one-dof's board at 500 points took about 100 ms loaded afresh, 50 ms altered.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import numpy.typing as npt

from resolver_circuits.circuit.interface import Interface
from resolver_circuits.spice.flat import ElementKind, Flat, UnsupportedNetlist, flatten
from resolver_circuits.spice.runner import (
    _continuation_order,
    _dc_job,
    _input_matrix,
    _rows,
)
from resolver_circuits.spice.session import JobResult, NgspiceSession, SweepBoards
from resolver_circuits.spice.testbench import Fixture

__all__ = ["BOARDS_PER_MESSAGE", "board_alters", "swept_operating_points"]

FloatArray = npt.NDArray[np.float64]
BOARDS_PER_MESSAGE = 50
INSTANCE = "x_dut"  # the testbench's instance of the board (``spice.testbench.testbench``)
_ALTERABLE = {ElementKind.RESISTOR: "", ElementKind.VOLTAGE: " dc", ElementKind.CURRENT: " dc"}


def board_alters(before: Flat, after: Flat) -> tuple[str, ...] | None:
    """The ``alter`` commands that turn the loaded board ``before`` into ``after``; None when
    they differ in anything but the values of resistors and DC sources."""
    if len(before.elements) != len(after.elements):
        return None
    commands = []
    for old, new in zip(before.elements, after.elements, strict=True):
        if (old.kind, old.name, old.nets, old.diode) != (new.kind, new.name, new.nets, new.diode):
            return None
        if old.value == new.value:
            continue
        if old.kind not in _ALTERABLE:
            return None
        leaf = new.name.rsplit(".", 1)[-1]
        device = f"{leaf[0]}.{INSTANCE}.{new.name}"
        commands.append(f"alter {device}{_ALTERABLE[new.kind]} = {new.value!r}")
    return tuple(commands)


def _messages(
    netlists: Sequence[str],
    flats: Sequence[Flat],
    iface: Interface,
    values: FloatArray,
    fixture: Fixture,
    size: int,
) -> list[SweepBoards] | None:
    """The boards cut into messages of at most ``size``; None when some board cannot be
    reached from the one before it by ``alter``."""
    messages = []
    for a in range(0, len(netlists), size):
        job = _dc_job(netlists[a], iface, values, fixture)
        alters: list[tuple[str, ...]] = [()]
        for k in range(a + 1, min(a + size, len(netlists))):
            step = board_alters(flats[k - 1], flats[k])
            if step is None:
                return None
            alters.append(step)
        messages.append(SweepBoards(job.circuit, tuple(alters), job.commands[0], job.vectors))
    return messages


def _board(
    result: JobResult,
    iface: Interface,
    values: FloatArray,
    fixture: Fixture,
    order: npt.NDArray[np.intp],
) -> dict[str, FloatArray] | None:
    if not result.loaded:
        return None
    rows = _rows(result, iface, values, fixture)
    if len(rows) < len(values) or np.isnan(rows).any():
        return None
    out = np.empty_like(rows)
    out[order] = rows
    return {pin: out[:, j].copy() for j, pin in enumerate(iface.output_names)}


def swept_operating_points(
    netlists: Sequence[str],
    interface: Interface,
    inputs_v: Mapping[str, npt.ArrayLike],
    *,
    session: NgspiceSession,
    fixture: Fixture | None = None,
    boards_per_message: int = BOARDS_PER_MESSAGE,
) -> list[dict[str, FloatArray] | None]:
    """Each board's output pin -> voltages (N,), as ``operating_points`` gives them; None
    for a board to solve alone (its sweep stopped early or left a point unsolved, or the
    boards cannot be altered into one another: then every board is None).

    Raises:
        CircuitError: the interface or inputs do not fit the contract.
        SimulationError: ngspice crashed or timed out.
    """
    fixture = fixture or Fixture()
    values = _input_matrix(interface, inputs_v)
    order = _continuation_order(values)
    swept = values[order]
    try:
        flats = [flatten(text, interface.subckt) for text in netlists]
    except UnsupportedNetlist:
        return [None] * len(netlists)
    size = max(1, boards_per_message)
    messages = _messages(netlists, flats, interface, swept, fixture, size)
    if messages is None:
        return [None] * len(netlists)
    return [
        _board(result, interface, swept, fixture, order)
        for results in session.run_sweeps(messages)
        for result in results
    ]
