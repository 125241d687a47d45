"""The built netlists in ngspice against the digital resolver (DC), for every model preset."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import replace

import numpy as np
import pytest

from resolver_circuits.circuit.compile import Build, build
from resolver_circuits.parts.opamps import OPAMP_NAMES
from resolver_circuits.spec import BUILTINS, Spec, builtin
from resolver_circuits.spice.models import dc_model
from resolver_circuits.spice.netlist import build_netlist, write_netlist
from resolver_circuits.spice.runner import NgspiceSession, operating_points
from resolver_circuits.validation.points import Points, validation_points
from tests.conftest import sample_spec, seeded_routing

#: The DC error the nominal circuit with each typical macro-model must reach (% FS): a test
#: bound per model, tighter than the board's error goal (the model's offset and gain are typical).
NOMINAL_DC_PCT_FS = {
    "ideal": 0.01,
    "tl07x": 0.25,
    "opa2277": 0.05,
    "opa2140": 0.05,
    "opa2192": 0.05,
    "opa2197": 0.05,
}

pytestmark = pytest.mark.spice


@pytest.fixture(scope="module")
def session() -> Iterator[NgspiceSession]:
    with NgspiceSession(workers=2) as s:
        yield s


def dc_netlist(result: Build) -> str:
    """The netlist a DC test runs: the shipped one, except that the ideal model's input stage
    is its linear transconductance (``OpAmpModel.dc_only``) rather than the ``tanh`` that
    saturates at 10 uV. Every loop of the board is closed at DC (a rectifier's second diode
    closes it when the first is off), so the operating points are the same, within 10 nV
    (``test_the_ideal_models_dc_form_gives_the_same_operating_points``), and ngspice's Newton
    steps need about a fifteenth of the time on an eight-joint board."""
    if not result.circuit.family.is_ideal:
        return build_netlist(result)
    return write_netlist(result.circuit, model=dc_model(result.circuit.family))


def _points(result: Build, count: int) -> Points:
    return validation_points(
        result.resolver, result.request.max_torque_nm, result.circuit.max_bias_n, count, seed=1
    )


def _input_v(result: Build, points: Points) -> dict[str, np.ndarray]:
    """The validation points as input-pin voltages."""
    s, iface = result.request.structure, result.circuit.interface
    volts = {
        f"tau_{j}": iface.input(f"tau_{j}").volts_per_unit * points.tau[:, k]
        for k, j in enumerate(s.joints)
    }
    volts["delta"] = iface.input("delta").volts_per_unit * points.bias
    return volts


def dc_error_pct_fs(result: Build, session: NgspiceSession, count: int = 400) -> float:
    """Simulate ``count`` validation points in ngspice; max error over outputs in % FS."""
    s, iface = result.request.structure, result.circuit.interface
    points = _points(result, count)
    out = operating_points(dc_netlist(result), iface, _input_v(result, points), session=session)
    expected = result.resolver.tensions(points.tau) + points.bias[:, None] * s.h_array()
    worst = 0.0
    for k, t in enumerate(s.tendons):
        pin = iface.output(f"f_{t}")
        error = (out[f"f_{t}"] / pin.volts_per_unit - expected[:, k]) / pin.full_scale * 100
        worst = max(worst, float(np.max(np.abs(error))))
    return worst


@pytest.mark.parametrize("model", OPAMP_NAMES)
@pytest.mark.parametrize("name", BUILTINS)
def test_paper_circuits_meet_the_dc_goals(name: str, model: str, session: NgspiceSession) -> None:
    spec = builtin(name)
    result = build(spec, options=replace(spec.circuit, opamp=model))
    assert dc_error_pct_fs(result, session) <= NOMINAL_DC_PCT_FS[model]


@pytest.mark.parametrize("opamp", ["ideal", "tl07x"])
def test_the_dc_model_gives_the_shipped_models_operating_points(
    opamp: str, session: NgspiceSession
) -> None:
    """``dc_model``'s linear input stage (``dc_netlist`` here, ``validate``'s DC sweep) against
    the shipped model's ``tanh``: the same operating points on a five-joint real structure
    (T-networks, folded nodes), with the ideal model and with a TL07x-class one."""
    spec = sample_spec("real", 1, 5)
    result = build(spec, options=replace(spec.circuit, opamp=opamp))
    volts, iface = _input_v(result, _points(result, 60)), result.circuit.interface
    linear_netlist = write_netlist(result.circuit, model=dc_model(result.circuit.family))
    shipped = operating_points(build_netlist(result), iface, volts, session=session)
    linear = operating_points(linear_netlist, iface, volts, session=session)
    assert linear_netlist != build_netlist(result)
    for pin, v in shipped.items():
        assert np.max(np.abs(linear[pin] - v)) < 1e-7, pin


@pytest.mark.slow
@pytest.mark.parametrize(("seed", "n"), [(1, 2), (2, 4), (4, 6), (5, 8)])
def test_random_routings_meet_the_dc_goals(seed: int, n: int, session: NgspiceSession) -> None:
    structure = seeded_routing(seed, n)
    spec = Spec(structure, max_torque_nm=tuple(5.0 * r for r in structure.radii))
    for model in ("ideal", "tl07x"):
        result = build(spec, options=replace(spec.circuit, opamp=model))
        assert dc_error_pct_fs(result, session, count=300) <= NOMINAL_DC_PCT_FS[model], model


def _meets_the_goals(spec: Spec, session: NgspiceSession, lowering: str = "folded") -> None:
    """Ideal model within 0.01% FS, TL07x-class within 0.25% FS (``parts.opamps``)."""
    for model in ("ideal", "tl07x"):
        options = replace(spec.circuit, opamp=model, lowering=lowering)
        result = build(spec, options=options)
        assert dc_error_pct_fs(result, session, count=300) <= NOMINAL_DC_PCT_FS[model], model


@pytest.mark.parametrize(
    ("kind", "seed", "n"),
    [("moment-arms", 0, 3), pytest.param("real", 1, 5, marks=pytest.mark.slow)],
)
def test_measured_and_real_structures_meet_the_dc_goals(
    kind: str, seed: int, n: int, session: NgspiceSession
) -> None:
    _meets_the_goals(sample_spec(kind, seed, n), session)


@pytest.mark.slow
@pytest.mark.parametrize("name", BUILTINS)
def test_direct_lowering_meets_the_dc_goals(name: str, session: NgspiceSession) -> None:
    _meets_the_goals(builtin(name), session, lowering="direct")
