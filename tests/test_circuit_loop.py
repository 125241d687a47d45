"""The circuit in the loop against the digital loop: the ideal behavioural circuit reproduces
it; the TL07x board on the paper's scenario agrees within its error budget, and the joint
offset it leaves is the one its static force error predicts."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from resolver_circuits.circuit.options import CircuitOptions
from resolver_circuits.cli import main
from resolver_circuits.core.resolver import derive
from resolver_circuits.dynamics.experiment import scenario_manipulator
from resolver_circuits.dynamics.manipulator import dynamics_terms
from resolver_circuits.dynamics.scenario import resolve_scenario
from resolver_circuits.dynamics.transmission import transmission
from resolver_circuits.validation.simulation import simulate
from resolver_circuits.validation.transient import circuit_for

pytestmark = pytest.mark.spice


def test_behavioural_circuit_in_the_loop_reproduces_the_digital_loop() -> None:
    scenario = dataclasses.replace(resolve_scenario("paper-3dof"), t_stop_s=0.08)
    circuit = ("behavioral", circuit_for(scenario.spec, "behavioral"))
    loop = simulate(scenario, circuit, circuit_in_loop=True).loop
    assert loop is not None
    assert loop.max_force_difference_pct_fs < 1e-6
    for run in (loop.with_bias, loop.without_bias):
        np.testing.assert_allclose(run.circuit.theta_rad, run.digital.theta_rad, atol=1e-9)
        assert run.circuit.t_s.shape == run.digital.t_s.shape
    assert loop.spice_points > 2 * len(loop.with_bias.circuit.t_s)


@pytest.mark.slow
def test_finger_scenario_circuit_in_the_loop_from_the_command_line(tmp_path: Path) -> None:
    out = tmp_path / "sim"
    argv = ["simulate", "finger2", "-o", str(out), "--circuit-in-loop", "--opamp", "behavioral"]
    assert main([*argv, "--t-stop", "0.05"]) == 0
    names = {p.name for p in out.iterdir()}
    assert {
        "finger2-circuit-in-loop.svg",
        "finger2-circuit-in-loop-with-pretension.csv",
        "finger2-circuit-in-loop-without-pretension.csv",
    } <= names
    loop = json.loads((out / "summary.json").read_text())["circuit_in_loop"]
    for key in (
        "final_tracking_error_rad",
        "min_tension_with_pretension_N",
        "min_tension_without_pretension_N",
        "max_force_difference_pct_fs",
        "runtime_s",
    ):
        assert isinstance(loop[key], float), key
    assert loop["source"] == "behavioral"


def test_circuit_in_loop_without_a_circuit_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    status = main(
        ["simulate", "finger2", "-o", str(tmp_path / "x"), "--no-circuit", "--circuit-in-loop"]
    )
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1 and "--circuit-in-loop needs a circuit" in err
    assert not (tmp_path / "x").exists()


@pytest.mark.slow
def test_paper_scenario_tl07x_in_the_loop_agrees_within_its_error_budget() -> None:
    scenario = resolve_scenario("paper-3dof")
    circuit = ("tl07x", circuit_for(scenario.spec, "tl07x"))
    result = simulate(scenario, circuit, circuit_in_loop=True)
    loop = result.loop
    assert loop is not None
    goal = CircuitOptions().error_goal_pct_fs
    assert loop.max_circuit_error_pct_fs <= goal
    assert loop.max_force_difference_pct_fs <= goal
    assert loop.with_bias.circuit.metrics().min_tension_actual_n > 0.0
    assert loop.without_bias.circuit.metrics().min_tension_actual_n < 0.0
    # At rest at the end, the circuit's static force error dF (the same torques through the
    # circuit and the digital resolver) is a torque disturbance R B^T dF that the PD loop
    # balances with a joint offset: (M + M~) Kp e = R B^T dF.
    run = loop.with_bias.circuit
    reference = derive(scenario.spec.structure).tensions(run.tau_cm_nm[-1], run.bias_n)
    trans = transmission(scenario.structure, scenario.radii_m, scenario.motors)
    disturbance = trans.tendon_jacobian.T @ (run.tension_cmd_n[-1] - reference)
    mass, _ = dynamics_terms(scenario_manipulator(scenario), run.theta_rad[-1], np.zeros(3))
    kp = np.diag(scenario.gains.kp_per_s2)
    predicted = np.linalg.solve((mass + trans.reflected_inertia_kg_m2) @ kp, disturbance)
    offset = loop.with_bias.digital.theta_rad[-1] - run.theta_rad[-1]
    np.testing.assert_allclose(-offset, predicted, rtol=0.05, atol=2e-5)
    assert np.max(np.abs(offset)) > 1e-3  # a real effect: far above the digital loop's 4e-6
    # docs/dynamics.md's and docs/robots.md's figures show the default circuit (the parts
    # build chooses), not this forced TL07x one: test_generated.py checks them.


@pytest.mark.slow
def test_import_build_simulate_circuit_in_the_loop_chain(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The issue's acceptance chain: import the finger, build its circuit, put that circuit
    (the files build wrote) in the finger scenario's loop."""
    from importlib import resources

    monkeypatch.chdir(tmp_path)
    model = str(resources.files("resolver_circuits") / "scenarios" / "finger2.xml")
    assert main(["import", model, "-o", "finger.toml"]) == 0
    assert main(["build", "finger.toml", "-o", "out", "--grade", "OPA4277UA"]) == 0
    argv = ["simulate", "finger2", "--circuit-in-loop", "-o", "sim-out", "--t-stop", "0.3"]
    files = ["--netlist", "out/finger2.cir", "--interface", "out/interface.json"]
    assert main([*argv, *files]) == 0
    loop = json.loads((tmp_path / "sim-out" / "summary.json").read_text())["circuit_in_loop"]
    assert loop["source"] == "out/finger2.cir"
    assert loop["max_force_difference_pct_fs"] < CircuitOptions().error_goal_pct_fs


@pytest.mark.slow
def test_circuit_in_the_loop_outputs_are_deterministic(tmp_path: Path) -> None:
    """Every file byte for byte, the summary but for its timings."""
    runs = []
    for name in ("a", "b"):
        out = tmp_path / name
        argv = ["simulate", "finger4", "-o", str(out), "--circuit-in-loop", "--t-stop", "0.05"]
        assert main(argv) == 0
        files = {p.name: p.read_bytes() for p in out.iterdir() if p.name != "summary.json"}
        summary = json.loads((out / "summary.json").read_text())
        del summary["runtime_s"]
        for key in ("runtime_s", "digital_runtime_s", "runtime_ratio"):
            del summary["circuit_in_loop"][key]
        runs.append((files, summary))
    assert runs[0] == runs[1]
