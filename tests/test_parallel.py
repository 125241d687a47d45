"""Bounded resources: local workers never exceed the tasks or the cores, a scheduler address
is checked up front, a scheduler that does not answer is one line, and a run planning more
control periods than the limit is refused unless the limit is raised."""

from __future__ import annotations

import os

import pytest

from resolver_circuits.core.input_ranges import control_periods
from resolver_circuits.dynamics.scenario import resolve_scenario
from resolver_circuits.errors import InputError, SimulationError
from resolver_circuits.validation import parallel
from resolver_circuits.validation.parallel import check_scheduler_address, local_workers


@pytest.mark.parametrize(("jobs", "tasks"), [(1, 1), (8, 3), (1000, 1000), (4, 0), (2, 50)])
def test_workers_never_exceed_tasks_or_cores(jobs: int, tasks: int) -> None:
    workers = local_workers(jobs, tasks)
    assert 1 <= workers <= max(1, min(jobs, tasks, os.cpu_count() or 1))
    assert workers == max(1, min(jobs, tasks, os.cpu_count() or 1))


@pytest.mark.parametrize(
    "address", ["tcp://127.0.0.1:8786", "127.0.0.1:1", "tls://sched.example.org:65535", "[::1]:9"]
)
def test_well_formed_scheduler_addresses_pass(address: str) -> None:
    assert check_scheduler_address(address) == address


@pytest.mark.parametrize(
    "address", ["", "nonsense", "tcp://h:0", "tcp://h:65536", "http://h:80", "tcp://:1", "a b:1"]
)
def test_malformed_scheduler_addresses_are_one_line(address: str) -> None:
    with pytest.raises(InputError, match="expected tcp://HOST:PORT") as caught:
        check_scheduler_address(address)
    assert "\n" not in str(caught.value)


@pytest.mark.slow
def test_a_scheduler_that_does_not_answer_is_one_line(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(parallel, "SCHEDULER_TIMEOUT_S", 1)
    runs = parallel.parallel_map(abs, [(-1,)], 1, "tcp://127.0.0.1:1")
    with pytest.raises(SimulationError, match=r"no Dask scheduler answered at .* within 1 s"):
        list(runs)


def test_the_sample_limit_refuses_and_its_override_admits() -> None:
    rate_hz = resolve_scenario("finger2").rate_hz
    with pytest.raises(InputError, match=r"plans 3000000 control periods; allowed 1\.\.1000000"):
        control_periods(3000.0, rate_hz)
    assert control_periods(3000.0, rate_hz, 3_000_000) == 3_000_000
