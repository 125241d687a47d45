"""The parts ``simulate``, ``replay`` and ``validate`` use: by default those ``build``
chooses (from the parts record for a recorded request, else by running the choice),
``--parts-from`` a build's, or forced; all without ngspice here but for one validate run (the
record is checked in test_generated.py)."""

from __future__ import annotations

import json
import shutil
from dataclasses import replace
from pathlib import Path

import pytest

from resolver_circuits.cli import main
from resolver_circuits.commands import chosen_parts
from resolver_circuits.commands.artifacts import recorded_targets
from resolver_circuits.commands.chosen_parts import (
    build_defaults,
    command_parts,
    default_parts,
    parts_from,
    parts_record,
)
from resolver_circuits.errors import CircuitError
from resolver_circuits.parts.types import OpAmpKey
from resolver_circuits.spec import builtin
from resolver_circuits.validation.parts_record import PartsRecord, RecordEntry
from resolver_circuits.validation.picked_parts import ChosenParts

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("name", list(recorded_targets()))
def test_a_recorded_spec_gets_the_recorded_parts_and_says_so(name: str) -> None:
    spec, board = recorded_targets()[name]
    options, line = default_parts(spec, board)
    entry = parts_record().entry(name)
    assert ChosenParts.of(options) == entry.parts
    assert options.input_buffers is board
    assert line.startswith(f"parts: {entry.parts.label}, the part choice of `build ")
    assert "\n" not in line


def test_an_unrecorded_spec_runs_the_part_choice_as_build_does(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    spec = builtin("one-dof")
    base, _ = build_defaults(spec)
    calls: list[tuple[str, bool]] = []
    picked = ChosenParts(OpAmpKey("opa2277"), "OPA4277UA", "thin-0.05-10")

    def fake_choice(name: str, spec_: object, board: bool, report: object) -> RecordEntry:
        calls.append((name, board))
        return RecordEntry(name, "x", "y", picked, True)

    monkeypatch.setattr(chosen_parts, "parts_record", lambda: PartsRecord(()))
    monkeypatch.setattr(chosen_parts, "choose_entry", fake_choice)
    reports: list[str] = []
    options, line = default_parts(spec, report=reports.append)
    assert calls == [("one-dof", False)]
    assert options == picked.options(base)
    assert line == "parts: OPA4277UA + thin-0.05-10, chosen as `build one-dof` chooses them"
    assert len(reports) == 1 and "not in parts_chosen.json" in reports[0]


def _build_folder(tmp_path: Path, grade: str, family: str) -> Path:
    """A folder holding a build's circuit.json with these TL07x parts (the committed one-dof's
    circuit.json otherwise)."""
    folder = tmp_path / "built"
    folder.mkdir()
    document = json.loads((ROOT / "netlists" / "one-dof.circuit.json").read_text())
    document["parts"].update(opamp_model="tl07x", opamp_grade=grade, resistor_family=family)
    (folder / "circuit.json").write_text(json.dumps(document))
    return folder


def test_parts_from_a_build_folder_or_its_circuit_json(tmp_path: Path) -> None:
    folder = _build_folder(tmp_path, "TL074BC", "thin-0.1-10")
    spec = builtin("one-dof")
    for given in (folder, folder / "circuit.json"):
        options, line = parts_from(str(given), spec)
        assert ChosenParts.of(options) == ChosenParts(OpAmpKey("tl07x"), "TL074BC", "thin-0.1-10")
        assert options.resistor_tolerance_pct == 0.1
        assert line == f"parts: TL074BC + thin-0.1-10, from {folder / 'circuit.json'}"


@pytest.mark.parametrize(
    ("case", "message"),
    [
        ("other-structure", "is a build of 'one-dof', not of 'fully-coupled'"),
        ("unknown-grade", "names no listed parts"),
        ("no-file", "circuit.json"),
        ("not-json", "is not valid JSON"),
    ],
)
def test_parts_from_refuses_what_is_not_a_build_of_the_spec(
    tmp_path: Path, case: str, message: str
) -> None:
    folder = _build_folder(tmp_path, "TL074XX" if case == "unknown-grade" else "TL074C", "thick-1")
    if case == "no-file":
        shutil.rmtree(folder)
    if case == "not-json":
        (folder / "circuit.json").write_text("{")
    name = "fully-coupled" if case == "other-structure" else "one-dof"
    with pytest.raises(CircuitError, match=message) as raised:
        parts_from(str(folder), builtin(name))
    assert "\n" not in str(raised.value)


@pytest.mark.parametrize(
    "extra",
    [
        ["--parts-from", "{d}", "--opamp", "tl07x"],
        ["--parts-from", "{d}", "--grade", "TL074C"],
        ["--netlist", "{d}/x.cir", "--interface", "{d}/x.json", "--grade", "TL074C"],
    ],
)
def test_replay_takes_one_source_of_parts(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str]
) -> None:
    log = tmp_path / "log.csv"
    log.write_text("t_s,tau_q0\n0,0\n0.001,0.1\n")
    argv = ["replay", "one-dof", str(log), "-o", str(tmp_path / "out")]
    assert main([*argv, *(a.format(d=tmp_path) for a in extra)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "give one of --netlist" in err
    assert not (tmp_path / "out").exists()


def test_a_forced_grade_of_another_family_than_opamp_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["simulate", "finger2", "-o", str(tmp_path / "o"), "--opamp", "tl07x"]
    assert main([*argv, "--grade", "OPA4277UA"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "OPA4277UA is a opa2277 part, not tl07x" in err


def test_a_record_entry_applies_to_its_request_and_study_only() -> None:
    _, study = build_defaults(builtin("one-dof"))
    record = parts_record()
    entry = record.entry("one-dof")
    assert record.lookup(entry.request_sha256, study) == entry
    assert record.lookup(entry.request_sha256, replace(study, seed=1)) is None
    assert record.lookup(entry.request_sha256, replace(study, temperature_c=(-40, 85))) is None
    assert record.lookup(entry.request_sha256, replace(study, jobs=1)) == entry  # how, not what
    assert PartsRecord.from_json(record.to_json()) == record


@pytest.mark.parametrize(
    "text",
    ["{", "[]", '{"entries": [{"name": "x"}]}', '{"entries": [{"name": "x", "opamp": "nope"}]}'],
)
def test_a_broken_record_is_one_line(text: str) -> None:
    with pytest.raises(CircuitError, match="is not a parts record") as raised:
        PartsRecord.from_json(text, "parts_chosen.json")
    assert "\n" not in str(raised.value)


@pytest.mark.spice
def test_validate_checks_the_parts_build_chooses_or_a_build_folders(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``validate SPEC`` validates the board ``build SPEC`` writes (the record's parts here),
    ``--parts-from`` a build folder's; one line on stderr says which."""
    entry = parts_record().entry("one-dof")
    folder = _build_folder(tmp_path, "TL074BC", "thin-0.1-10")
    document = json.loads((folder / "circuit.json").read_text(encoding="utf-8"))
    document["passes"] = ["input buffers", *document.get("passes", [])]  # a --board build's
    (folder / "circuit.json").write_text(json.dumps(document), encoding="utf-8")
    runs = {
        "default": ([], entry.parts.grade, 4),
        "folder": (["--parts-from", str(folder)], "TL074BC", 6),
    }
    for label, (extra, grade, opamps) in runs.items():
        out = tmp_path / label
        argv = ["validate", "one-dof", "-o", str(out), "--points", "40", "--dc-only", *extra]
        assert main(argv) == 0, label
        metrics = json.loads((out / "metrics.json").read_text(encoding="utf-8"))
        err = capsys.readouterr().err
        assert metrics["grade"] == grade, label
        assert metrics["opamps"] == opamps, label  # the folder's build buffers both inputs
        assert f"validate: parts: {grade} + " in err, err


def test_forced_resistors_keep_the_chosen_op_amp_a_forced_op_amp_the_spec_resistors() -> None:
    spec = builtin("one-dof")
    recorded = parts_record().entry("one-dof").parts
    base, _ = build_defaults(spec)
    resistors = replace(base, resistor_family="thick-1")
    options, line = command_parts(spec, resistors, (None, None, "thick-1"))
    assert ChosenParts.of(options) == ChosenParts(recorded.opamp, recorded.grade, "thick-1")
    assert line.startswith(f"parts: {recorded.grade} + thick-1, the resistors forced, the op-amp ")
    graded = replace(base, opamp=OpAmpKey("tl07x"), opamp_grade="TL074BC")
    options, line = command_parts(spec, graded, (OpAmpKey("tl07x"), "TL074BC", None))
    assert options == graded and line == f"parts: TL074BC + {base.resistors.key}, forced"


def test_validate_takes_one_source_of_parts(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["validate", "one-dof", "-o", str(tmp_path / "out"), "--parts-from", str(tmp_path)]
    assert main([*argv, "--grade", "TL074C"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--parts-from takes a build's parts" in err
    assert not (tmp_path / "out").exists()
