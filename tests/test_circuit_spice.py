"""The built netlists in ngspice against the digital resolver (DC), for every model preset."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import replace

import numpy as np
import pytest

from resolver_circuits.circuit.compile import Build, build
from resolver_circuits.parts.opamps import OPAMP_NAMES
from resolver_circuits.spec import BUILTINS, Spec, builtin
from resolver_circuits.spice.models import dc_model, opamp_model
from resolver_circuits.spice.netlist import (
    build_netlist,
    probe_nets,
    probed_interface,
    write_netlist,
)
from resolver_circuits.spice.runner import NgspiceSession, operating_points
from resolver_circuits.validation.points import SATURATION_MARGIN_V, Points, validation_points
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
    steps need about a fifteenth of the time on an eight-joint board. (``spice.models.dc_model``
    keeps the ideal model's ``tanh``: this linear form has no current limit for the clamp, so
    it is right only while no op-amp saturates, as at these tests' points inside the box.)"""
    if not result.circuit.family.is_ideal:
        return build_netlist(result)
    model = replace(opamp_model(result.circuit.family), dc_only=True)
    return write_netlist(result.circuit, model=model)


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


def test_the_ideal_models_dc_form_gives_the_same_operating_points(
    session: NgspiceSession,
) -> None:
    """``dc_netlist``'s linear input stage against the shipped ideal model's ``tanh``: the
    same operating points inside the torque box on a five-joint real structure."""
    spec = sample_spec("real", 1, 5)
    result = build(spec, options=replace(spec.circuit, opamp="ideal"))
    volts, iface = _input_v(result, _points(result, 60)), result.circuit.interface
    shipped = operating_points(build_netlist(result), iface, volts, session=session)
    linear = operating_points(dc_netlist(result), iface, volts, session=session)
    assert dc_netlist(result) != build_netlist(result)
    for pin, v in shipped.items():
        assert np.max(np.abs(linear[pin] - v)) < 1e-7, pin


@pytest.mark.parametrize("opamp", ["tl07x", "opa2277"])
def test_the_dc_model_gives_the_shipped_models_operating_points(
    opamp: str, session: NgspiceSession
) -> None:
    """``dc_model``'s linear input stage (``validate``'s DC sweep) against the shipped model's
    ``tanh`` on a five-joint real structure (T-networks, folded nodes), at every op-amp output
    as validate probes them: the same operating points inside the torque box, and at 2.5
    times it, where op-amps saturate, the same peak output and clipping verdict."""
    spec = sample_spec("real", 1, 5)
    result = build(spec, options=replace(spec.circuit, opamp=opamp))
    circuit, iface = result.circuit, probed_interface(result.circuit)
    shipped_netlist = write_netlist(circuit, probes=True)
    linear_netlist = write_netlist(circuit, probes=True, model=dc_model(circuit.family))
    assert linear_netlist != shipped_netlist
    points = _points(result, 40)
    nets = (*probe_nets(circuit), *(p.name for p in iface.force_pins))
    limit = circuit.supply_v - circuit.headroom_v
    peaks = []
    pins = {p.name for p in iface.force_pins}
    # in the box: the pins within 0.1 uV, an op-amp output within 10 uV (a rectifier's output
    # crosses the diodes' dead band open-loop at a zero crossing); overdriven: 5 mV
    for scale, tolerance_v in ((1.0, (1e-7, 1e-5)), (2.5, (5e-3, 5e-3))):
        volts = iface.input_volts(points.tau * scale, points.bias)
        shipped = operating_points(shipped_netlist, iface, volts, session=session)
        linear = operating_points(linear_netlist, iface, volts, session=session)
        for net in nets:
            allowed = tolerance_v[0] if net in pins else tolerance_v[1]
            assert np.max(np.abs(linear[net] - shipped[net])) < allowed, (scale, net)
        peak = [max(float(np.max(np.abs(out[n]))) for n in nets) for out in (shipped, linear)]
        assert abs(peak[0] - peak[1]) < tolerance_v[1]
        peaks.append(peak[0])
    assert peaks[0] < limit - SATURATION_MARGIN_V <= peaks[1]  # in the box no op-amp clips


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
