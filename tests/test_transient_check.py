"""Transient check of a circuit along a closed-loop trajectory, on the behavioural netlist."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

from resolver_circuits import derive
from resolver_circuits.circuit.interface import Interface
from resolver_circuits.dynamics import (
    Trajectory,
    load_manipulator,
    resolve_scenario,
    simulate_closed_loop,
)
from resolver_circuits.errors import CircuitError
from resolver_circuits.spec import builtin
from resolver_circuits.spice.runner import NgspiceSession
from resolver_circuits.validation.loop_figures import plot_transient_errors
from resolver_circuits.validation.transient import check_transient, circuit_for

# its module fixture is costly: every test of this file runs on one xdist worker (loadgroup)
pytestmark = [pytest.mark.spice, pytest.mark.xdist_group("test_transient_check")]

SPEC = builtin("fully-coupled")


@pytest.fixture(scope="module")
def session() -> Iterator[NgspiceSession]:
    with NgspiceSession(workers=1) as s:
        yield s


@pytest.fixture(scope="module")
def trajectory() -> Trajectory:
    """0.2 s of the default scenario with the heuristic-sized bias (201 samples)."""
    scenario = dataclasses.replace(resolve_scenario("paper-3dof"), t_stop_s=0.2)
    manip = load_manipulator(scenario.mjcf_path, scenario.joints)
    resolver = derive(SPEC.structure)
    return simulate_closed_loop(
        manip,
        scenario.structure,
        scenario.radii_m,
        scenario.motors,
        scenario.gains,
        scenario.reference,
        resolver.tensions,
        0.17,
        scenario.rate_hz,
        scenario.t_stop_s,
    )


def run_check(
    trajectory: Trajectory,
    session: NgspiceSession,
    netlist: str | None = None,
    interface: Interface | None = None,
) -> Any:
    circuit = circuit_for(SPEC, "behavioral")
    return check_transient(
        netlist or circuit.netlist,
        interface or circuit.interface,
        SPEC,
        trajectory.t_s,
        trajectory.tau_cm_nm,
        trajectory.bias_n,
        session=session,
    )


def test_behavioural_circuit_tracks_the_digital_resolver(
    trajectory: Trajectory, session: NgspiceSession
) -> None:
    check = run_check(trajectory, session)
    pins = [f"f_f{i}" for i in range(1, 5)] + [f"xi_f{i}" for i in range(1, 5)]
    assert [e.pin for e in check.errors] == pins
    assert check.max_error_pct_fs < 0.01
    assert all(e.rms_error_pct_fs <= e.max_error_pct_fs for e in check.errors)
    assert check.spice_points >= len(trajectory.t_s)
    vpu = circuit_for(SPEC, "behavioral").interface.output("f_f2").volts_per_unit
    np.testing.assert_allclose(
        check.circuit_v["f_f2"], vpu * trajectory.tension_cmd_n[:, 1], rtol=0, atol=1e-4 * 9.99
    )
    assert check.inputs_v["delta"].shape == trajectory.t_s.shape


def test_a_gain_error_is_detected(trajectory: Trajectory, session: NgspiceSession) -> None:
    circuit = circuit_for(SPEC, "behavioral")
    vpu = circuit.interface.output("f_f3").volts_per_unit
    wrong = circuit.netlist.replace(f"f_f3 0 v={vpu!r}*", f"f_f3 0 v={1.01 * vpu!r}*")
    assert wrong != circuit.netlist
    check = run_check(trajectory, session, wrong)
    errors = {e.pin: e.max_error_pct_fs for e in check.errors}
    peak = float(np.abs(trajectory.tension_cmd_n[:, 2]).max())
    assert errors["f_f3"] == pytest.approx(
        100 * 0.01 * peak / circuit.interface.output("f_f3").full_scale, rel=1e-3
    )
    assert errors["f_f1"] < 0.01


def test_an_interface_without_full_scales_is_refused() -> None:
    document = circuit_for(SPEC, "behavioral").interface.document()
    for entry in document["outputs"].values():
        del entry["full_scale"]
    with pytest.raises(CircuitError, match="full_scale"):
        Interface.from_document(document)


def test_interface_that_does_not_fit_the_spec_is_rejected(
    trajectory: Trajectory, session: NgspiceSession
) -> None:
    circuit = circuit_for(SPEC, "behavioral")
    iface = circuit.interface
    no_bias = dataclasses.replace(
        iface,
        inputs=iface.torque_pins,
        pins=tuple(p for p in iface.pins if p != "delta"),
    )
    with pytest.raises(CircuitError, match="expected"):
        run_check(trajectory, session, interface=no_bias)
    with pytest.raises(CircuitError, match="shape"):
        check_transient(circuit.netlist, circuit.interface, SPEC, [0.0, 1e-3], np.zeros((2, 2)), 0)


def test_op_amp_models_come_from_the_build_pipeline() -> None:
    bundle = circuit_for(SPEC, "tl07x")
    assert "opamp_tl07x" in bundle.netlist
    assert bundle.interface.pins[-2:] == ("vcc", "vee")
    with pytest.raises(CircuitError, match="unknown circuit model"):
        circuit_for(SPEC, "lm741")


def test_error_plot_has_one_line_per_output(
    trajectory: Trajectory, session: NgspiceSession
) -> None:
    check = run_check(trajectory, session)
    fig = plot_transient_errors(check, "test")
    (ax,) = fig.axes
    assert len(ax.lines) == len(check.errors)
