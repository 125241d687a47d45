"""Many boards in one loaded testbench (``spice.sweeps``): the alter commands between boards,
and the same errors as one fresh ngspice run per board."""

from __future__ import annotations

import numpy as np
import pytest

from resolver_circuits.circuit.compile import build
from resolver_circuits.spec import builtin
from resolver_circuits.spice.flat import Flat, flatten
from resolver_circuits.spice.runner import NgspiceSession
from resolver_circuits.spice.sweeps import board_alters
from resolver_circuits.validation.draws import BoardSetup, Distribution
from resolver_circuits.validation.linear_mc import board_draws
from resolver_circuits.validation.montecarlo import Bench, bench_of
from resolver_circuits.validation.swept_boards import swept_board_errors


@pytest.fixture(scope="module")
def bench() -> Bench:
    result = build(builtin("one-dof"))
    setup = BoardSetup.of(result.circuit.options, (0.0, 70.0), Distribution.UNIFORM)
    return bench_of(result, setup, 24)


def _flat(bench: Bench, index: int) -> tuple[str, Flat]:
    temperature_c, values = board_draws(bench.params, bench.setup, 0, [index])
    text = bench.netlist(values[0], float(temperature_c[0]))
    return text, flatten(text, bench.circuit.interface.subckt)


def test_a_board_is_reached_from_another_by_altering_resistors_and_dc_sources(
    bench: Bench,
) -> None:
    (_, first), (_, second) = _flat(bench, 0), _flat(bench, 1)
    commands = board_alters(first, second)
    assert commands is not None and len(commands) > 0
    devices = {c.split()[1] for c in commands}
    # a resistor of the board, an op-amp section's offset source, a diode's leakage source
    assert "r.x_dut.r1" in devices and "v.x_dut.xu1a.vos" in devices
    assert any(d.startswith("i.x_dut.ilk_") for d in devices)
    assert all(c.startswith("alter ") and " = " in c for c in commands)
    assert board_alters(first, first) == ()
    fewer = Flat(first.elements[1:], first.pins)
    assert board_alters(first, fewer) is None


@pytest.mark.spice
@pytest.mark.slow  # about 1 s idle, several seconds on a loaded machine
def test_swept_boards_give_the_errors_of_one_fresh_run_per_board(bench: Bench) -> None:
    temperature_c, values = board_draws(bench.params, bench.setup, 0, range(5))
    boards = list(zip(values, temperature_c.tolist(), strict=True))
    with NgspiceSession(workers=1, timeout_s=120.0) as session:
        fresh = [bench.errors(session, v, t) for v, t in boards]
        swept = swept_board_errors(bench, boards, session=session)
    # the same sweep from the neighbour board's solution: within ngspice's tolerances
    np.testing.assert_allclose(np.stack(swept), np.stack(fresh), rtol=0, atol=1e-9)
    assert not np.array_equal(swept[0], swept[1])  # each board its own values
