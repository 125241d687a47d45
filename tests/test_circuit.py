"""Lowering: op-amp counts, scaling, values, the netlist contract (no ngspice here)."""

from __future__ import annotations

import json
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from resolver_circuits import CircuitError, Structure
from resolver_circuits.circuit.compile import build
from resolver_circuits.circuit.ideal.nominal import evaluate_circuit
from resolver_circuits.circuit.interface import Interface
from resolver_circuits.circuit.model import PartKind, Role
from resolver_circuits.commands.artifacts import text_files
from resolver_circuits.spec import BUILTINS, Spec, builtin
from resolver_circuits.spice.netlist import build_netlist
from resolver_circuits.validation.points import SATURATION_MARGIN_V, dc_metrics
from tests.conftest import seeded_routing

THREE_DOF = ("pseudo-triangular", "stanford-jpl", "fully-coupled")


def _spec(structure: Structure) -> Spec:
    return Spec(structure, max_torque_nm=(0.05,) * structure.n_joints)


@pytest.mark.parametrize("name", THREE_DOF)
def test_paper_structures_fit_two_quad_packages(name: str) -> None:
    summary = build(builtin(name)).circuit.summary
    assert summary.opamps <= 8
    assert summary.packages == 2
    assert summary.opamps < summary.naive_opamps


@pytest.mark.slow
@pytest.mark.parametrize(("seed", "n"), [(11, 2), (12, 3), (13, 4), (14, 5), (15, 6), (16, 8)])
def test_opamps_are_one_per_node_and_tendon_plus_proven_inverters(seed: int, n: int) -> None:
    structure = seeded_routing(seed, n)
    result = build(_spec(structure))
    summary = result.circuit.summary
    nodes, tendons = len(result.resolver.nodes), structure.n_tendons
    assert nodes == n  # a full binary tree over n + 1 tendons has n internal nodes
    assert "n_inv_delta" in summary.inverters
    assert summary.opamps == nodes + tendons + len(summary.inverters)
    assert len(result.circuit.stages_of(Role.NODE)) == nodes
    assert len(result.circuit.stages_of(Role.OUTPUT)) == tendons
    assert summary.opamps <= 2 * n + 1 + len(summary.inverters)


@pytest.mark.parametrize("name", BUILTINS)
def test_nominal_design_error_meets_the_goal(name: str) -> None:
    assert build(builtin(name)).nominal.max_pct_fs <= 0.05


@pytest.mark.parametrize("name", BUILTINS)
def test_every_stage_swing_fits_inside_the_rails(name: str) -> None:
    circuit = build(builtin(name)).circuit
    assert all(s.swing_v[0] <= circuit.supply_v - circuit.headroom_v for s in circuit.stages)


def test_ideal_circuit_never_exceeds_the_bound_over_the_box() -> None:
    spec = builtin("stanford-jpl")
    circuit = build(spec).circuit
    rng = np.random.default_rng(3)
    tau = rng.choice([-1.0, 1.0], (4000, 3)) * rng.uniform(0.5, 1.0, (4000, 3)) * 0.05
    bias = rng.uniform(0, circuit.max_bias_n, 4000)
    volts = evaluate_circuit(circuit, circuit.interface.input_volts(tau, bias))
    for stage in circuit.stages:
        skip = 1 if stage.role is Role.NODE else 0
        for net, bound in zip(stage.outputs[skip:], stage.swing_v[skip:], strict=True):
            assert np.max(np.abs(volts[net])) <= bound + 1e-9, (stage.name, net)


def test_low_rails_fail_naming_the_stage() -> None:
    spec = builtin("fully-coupled")
    with pytest.raises(CircuitError, match=r"stage \w+ would swing to .* beyond the rails"):
        build(spec, options=replace(spec.circuit, supply_v=11.0))


def test_too_wide_resistor_range_fails_naming_the_stage() -> None:
    spec = builtin("pseudo-triangular")
    with pytest.raises(CircuitError, match=r"stage \S+ needs a \d+:1 resistor ratio"):
        build(spec, options=replace(spec.circuit, resistor_target_ohm=1e3, resistor_max_ohm=2e3))


@pytest.mark.parametrize("name", BUILTINS)
def test_netlist_honours_the_interface_contract(name: str) -> None:
    result = build(builtin(name))
    netlist = build_netlist(result)
    iface = json.loads(result.circuit.interface.to_json())
    s = result.request.structure
    expected = [f"tau_{j}" for j in s.joints] + ["delta"] + [f"f_{t}" for t in s.tendons]
    expected += [f"xi_{t}" for t in s.tendons] if result.request.motors else []
    assert iface["pins"] == [*expected, "vcc", "vee"]
    (subckt,) = [line for line in netlist.splitlines() if line.startswith(".subckt resolver")]
    assert subckt.split()[2:] == iface["pins"]
    assert iface["file"] == f"{name}.cir" and iface["supplies"] == {"vcc": 15.0, "vee": -15.0}
    assert set(iface["inputs"]) == {*expected[: s.n_joints + 1]}
    assert Interface.from_document(iface).to_json() == result.circuit.interface.to_json()
    for line in netlist.splitlines():
        assert line.startswith(
            ("*", "R", "D", "C", "X", "VLINK", ".subckt", ".ends", ".model")
        ) or re.match(r"^[a-z]", line), line
        assert not line.lower().startswith((".control", ".shell", ".include", ".lib"))


@pytest.mark.parametrize("name", BUILTINS)
def test_element_names_are_the_designators(name: str) -> None:
    result = build(builtin(name))
    body = build_netlist(result).split(".ends")[0]
    elements = {line.split()[0] for line in body.splitlines() if line and line[0] in "RDCX"}
    parts = {p.designator for p in result.circuit.parts if p.kind is not PartKind.OPAMP}
    sections = {f"X{s.designator}" for s in result.circuit.sections}
    assert elements == parts | sections


def test_output_is_deterministic() -> None:
    first, second = build(builtin("fully-coupled")), build(builtin("fully-coupled"))
    assert text_files(first) == text_files(second)


def test_comment_text_cannot_start_a_card() -> None:
    from resolver_circuits.spice.netlist import comment

    assert "\n" not in comment("x\n.control\nshell rm -rf /\n.endc")


@pytest.mark.spice
def test_missing_ngspice_is_one_line_with_the_install_command(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from resolver_circuits.cli import main

    monkeypatch.setenv("NGSPICE_LIBRARY_PATH", "/nonexistent/libngspice.so.0")
    status = main(["validate", "one-dof", "-o", f"{tmp_path}/out", "--points", "10", "--dc-only"])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2
    assert (
        err[-1].startswith("resolver-circuits: error:")
        and "apt-get install ngspice libngspice0" in err[-1]
    )
    assert "Traceback" not in "\n".join(err)
    assert not (tmp_path / "out").exists()


@pytest.mark.spice
@pytest.mark.slow
def test_validate_writes_metrics_and_report(tmp_path: Path) -> None:
    from resolver_circuits.cli import main

    out = tmp_path / "v"
    assert main(["validate", "one-dof", "-o", str(out), "--points", "300"]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    for key in ("max_abs_error_pct_fs", "rms_error_pct_fs", "points", "opamps", "clipping"):
        assert key in metrics
    assert metrics["points"] >= 300 and metrics["opamps"] == 4 and metrics["clipping"] is False
    assert metrics["max_abs_error_pct_fs"] <= metrics["goal_max_error_pct_fs"]
    assert set(metrics["bandwidth_hz"]) == {"f_f1", "f_f2"}
    report = (out / "report.md").read_text()
    assert "PASSED" in report and "circuit-vs-reference.svg" in report
    assert (out / "one-dof.cir").is_file() and (out / "error-map.svg").is_file()


def test_interface_json_order_of_keys_carries_no_meaning() -> None:
    """JSON objects are unordered: the pins list alone orders the contract's pins."""
    interface = build(builtin("fully-coupled")).circuit.interface
    document = json.loads(interface.to_json())
    for group in ("inputs", "outputs", "supplies"):
        document[group] = dict(reversed(list(document[group].items())))
    assert Interface.from_document(document) == Interface.from_json(interface.to_json())


def test_an_output_a_few_mv_short_of_its_rail_limit_counts_as_clipping() -> None:
    """A saturated output sits a few mV below its limit (its output resistance), so the
    clipping check allows ``SATURATION_MARGIN_V``; a peak well inside the swing is no clip."""
    errors, forces = {"f1": np.array([0.01, -0.02])}, np.array([[1.0], [2.0]])
    limit = 13.5
    saturated = dc_metrics(errors, forces, limit - 0.018, limit)  # TL07x measured at 2.5x
    inside = dc_metrics(errors, forces, limit - 2 * SATURATION_MARGIN_V, limit)
    assert saturated.clipping and not inside.clipping
    assert saturated.rail_limit_v == limit and saturated.peak_opamp_v == limit - 0.018
