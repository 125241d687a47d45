"""Seeded structures of every kind up to eight joints in ngspice against the digital resolver
(DC), ideal and TL07x-class models: apart from test_circuit_spice.py so that the two halves
of the DC suite run on different workers."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from resolver_circuits.core.samples import SAMPLE_KINDS
from resolver_circuits.spice.runner import NgspiceSession
from tests.conftest import sample_spec
from tests.test_circuit_spice import _meets_the_goals

pytestmark = pytest.mark.spice


@pytest.fixture(scope="module")
def session() -> Iterator[NgspiceSession]:
    with NgspiceSession(workers=2) as s:
        yield s


@pytest.mark.slow
@pytest.mark.parametrize("n", [2, 4, 6, 8])
@pytest.mark.parametrize("kind", SAMPLE_KINDS)
def test_seeded_structures_up_to_eight_joints_meet_the_dc_goals(
    kind: str, n: int, session: NgspiceSession
) -> None:
    for seed in (10 + n, 20 + n)[: 1 if n == 8 else 2]:  # one eight-joint structure per kind
        _meets_the_goals(sample_spec(kind, seed, n), session)
