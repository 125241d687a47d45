"""``resolver-circuits simulate`` in-process: files, summary numbers, atomicity, bad inputs."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from resolver_circuits.cli import main
from resolver_circuits.spec import builtin
from resolver_circuits.validation.transient import circuit_for

pytestmark = pytest.mark.spice

SUMMARY_KEYS = {
    "final_tracking_error_rad",
    "min_tension_with_pretension_N",
    "min_tension_without_pretension_N",
    "peak_motor_torque_Nm",
    "circuit_max_error_pct_fs",
    "bias_N",
    "runtime_s",
}


def summary(out: Path) -> dict[str, object]:
    data: dict[str, object] = json.loads((out / "summary.json").read_text())
    return data


@pytest.mark.slow
def test_default_scenario_with_the_behavioural_circuit(tmp_path: Path) -> None:
    out = tmp_path / "run"
    argv = ["simulate", "paper-3dof", "-o", str(out), "--t-stop", "0.3", "--opamp", "behavioral"]
    assert main(argv) == 0
    names = sorted(p.name for p in out.iterdir())
    assert names == [
        "paper-3dof-circuit-error.svg",
        "paper-3dof-joints.svg",
        "paper-3dof-motor-torques.svg",
        "paper-3dof-tendon-forces.svg",
        "paper-3dof-with-pretension.csv",
        "paper-3dof-without-pretension.csv",
        "summary.json",
    ]
    data = summary(out)
    assert set(data) >= SUMMARY_KEYS
    assert data["min_tension_with_pretension_N"] >= 0.0  # type: ignore[operator]
    assert data["min_tension_without_pretension_N"] < 0.0  # type: ignore[operator]
    assert data["circuit_max_error_pct_fs"] < 0.01  # type: ignore[operator]
    assert data["bias_N"] == pytest.approx(0.1674, abs=5e-4)
    unit_style = re.compile(r"[a-z0-9_]+(_N|_Nm|_rad|_rad_s|_rad_s2|_s|_V|_pct_fs)?")
    assert all(unit_style.fullmatch(key) for key in _keys(data)), sorted(_keys(data))
    rows = (out / "paper-3dof-with-pretension.csv").read_text().splitlines()
    assert len(rows) == 1 + 301
    assert rows[0].startswith("t_s,theta_rad_q3,") and "motor_torque_nm_f4" in rows[0]


def _keys(document: object) -> set[str]:
    """Every key of a JSON document, at any depth (pin names excluded)."""
    if not isinstance(document, dict):
        return set()
    keys = set()
    for key, value in document.items():
        if not key.startswith(("f_", "xi_")):
            keys.add(key)
        keys |= _keys(value)
    return keys


@pytest.mark.slow
def test_the_circuit_is_checked_by_default(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """By default with the parts ``build`` chooses for the scenario's spec, said in one line."""
    from resolver_circuits.commands.chosen_parts import parts_record

    out = tmp_path / "default"
    assert main(["simulate", "paper-3dof", "-o", str(out), "--t-stop", "0.05"]) == 0
    data = summary(out)
    label = parts_record().entry("scenario paper-3dof").parts.label
    assert data["circuit"]["source"] == label  # type: ignore[index]
    assert f"simulate: parts: {label}, the part choice of `build fully-coupled`" in (
        capsys.readouterr().err
    )
    assert data["circuit_max_error_pct_fs"] < 0.25  # type: ignore[operator]
    assert (out / "paper-3dof-circuit-error.svg").is_file()


def test_outputs_are_deterministic_and_no_circuit_gives_null(tmp_path: Path) -> None:
    runs = [tmp_path / "a", tmp_path / "b"]
    for out in runs:
        argv = ["simulate", "paper-3dof", "-o", str(out), "--t-stop", "0.05", "--no-circuit"]
        assert main(argv) == 0
    for path in sorted(runs[0].iterdir()):
        other = runs[1] / path.name
        if path.name == "summary.json":
            first, second = summary(path.parent), summary(other.parent)
            first.pop("runtime_s"), second.pop("runtime_s")
            assert first == second
            assert first["circuit_max_error_pct_fs"] is None
        else:
            assert path.read_bytes() == other.read_bytes(), path.name


def test_structure_override(tmp_path: Path) -> None:
    out = tmp_path / "pt"
    argv = ["simulate", "paper-3dof", "-o", str(out), "--t-stop", "0.05"]
    assert main([*argv, "--structure", "pseudo-triangular", "--opamp", "behavioral"]) == 0
    data = summary(out)
    assert data["tree"] == "(((f1,f2),f3),f4)"
    assert data["circuit_max_error_pct_fs"] < 0.01  # type: ignore[operator]


def test_netlist_and_interface_files(tmp_path: Path) -> None:
    circuit = circuit_for(builtin("fully-coupled"), "behavioral")
    (tmp_path / "r.cir").write_text(circuit.netlist)
    (tmp_path / "r.json").write_text(circuit.interface.to_json())
    out = tmp_path / "files"
    argv = ["simulate", "paper-3dof", "-o", str(out), "--t-stop", "0.05"]
    argv += ["--netlist", str(tmp_path / "r.cir"), "--interface", str(tmp_path / "r.json")]
    assert main(argv) == 0
    assert summary(out)["circuit_max_error_pct_fs"] < 0.01  # type: ignore[operator]


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--structure", "one-dof"], "has 1 joints but scenario"),
        (["--structure", "no-such-spec"], "neither a spec file nor a built-in"),
        (["--netlist", "x.cir"], "--interface"),
        (["--t-stop", "-1"], "--t-stop"),
        (["--no-circuit", "--opamp", "ideal"], "--no-circuit cannot be combined"),
    ],
)
def test_bad_inputs_give_one_line_and_status_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str
) -> None:
    out = tmp_path / "bad"
    assert main(["simulate", "paper-3dof", "-o", str(out), *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
    assert not out.exists()


def test_missing_scenario(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", str(tmp_path / "none.toml"), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "neither a file nor a built-in" in err[0]


def test_a_failing_circuit_leaves_no_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    circuit = circuit_for(builtin("fully-coupled"), "behavioral")
    broken = circuit.netlist.replace("b_x0 x0 0 v=", "b_x0 x0 0 v=nosuchfunction(1)+")
    (tmp_path / "r.cir").write_text(broken)
    (tmp_path / "r.json").write_text(circuit.interface.to_json())
    out = tmp_path / "out"
    argv = ["simulate", "paper-3dof", "-o", str(out), "--t-stop", "0.05"]
    argv += ["--netlist", str(tmp_path / "r.cir"), "--interface", str(tmp_path / "r.json")]
    assert main(argv) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) >= 1
    assert not out.exists() or not any(out.iterdir())


def test_model_is_an_alias_of_opamp_with_a_notice(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from argparse import Namespace

    from resolver_circuits.commands.circuits import opamp_choice

    assert opamp_choice(Namespace(model="behavioral", opamp=None)) == "behavioral"
    assert capsys.readouterr().err == "resolver-circuits: note: --model is an alias of --opamp\n"
    assert opamp_choice(Namespace(model=None, opamp="ideal")) == "ideal"
    assert capsys.readouterr().err == ""
    argv = ["simulate", "paper-3dof", "-o", str(tmp_path / "a"), "--t-stop", "0.05"]
    assert main([*argv, "--model", "behavioral", "--opamp", "ideal"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "disagree" in err[0]
    assert not (tmp_path / "a").exists()
