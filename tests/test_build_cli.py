"""``build`` in-process: the KiCad project and BOM it writes, ``--board``, ``--bom-format``,
``--revision``, and one-line errors with no partial files."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from resolver_circuits.cli import main


def _build(tmp_path: Path, *extra: str) -> tuple[int, set[str], str]:
    """Build with a forced grade: these tests are about the files, not the part choice (which
    runs a Monte Carlo in ngspice and is tested in tests/test_boards.py)."""
    status = main(["build", "one-dof", "-o", str(tmp_path), "--grade", "TL074C", *extra])
    return status, {p.name for p in tmp_path.iterdir()}, ""


def test_build_writes_the_kicad_project(tmp_path: Path) -> None:
    status, names, _ = _build(tmp_path)
    assert status == 0
    assert {"one-dof.net", "one-dof.kicad_sch", "one-dof.kicad_pro", "bom.csv"} <= names
    sch = (tmp_path / "one-dof.kicad_sch").read_text(encoding="utf-8")
    assert "(version 20211123)" in sch and '(rev "A")' in sch
    assert "J1" not in sch and "TP1" not in sch


@pytest.mark.slow
def test_board_extras_and_assembly_bom(tmp_path: Path) -> None:
    status, _, _ = _build(tmp_path, "--board", "--bom-format", "assembly", "--revision", "B2")
    assert status == 0
    rows = list(csv.reader((tmp_path / "bom.csv").open(encoding="utf-8")))
    assert rows[0] == ["Designator", "Quantity", "Value", "Footprint", "Manufacturer", "MPN"]
    designators = {d for r in rows[1:] for d in r[0].split(", ")}
    assert {"J1", "J2", "J3", "TP1"} <= designators
    net = (tmp_path / "one-dof.net").read_text(encoding="utf-8")
    sch = (tmp_path / "one-dof.kicad_sch").read_text(encoding="utf-8")
    for text in (net, sch):
        assert '"J3"' in text and '"TP1"' in text and '"B2"' in text
    for svg in tmp_path.glob("schematic*.svg"):
        assert b"rev B2" in svg.read_bytes()


@pytest.mark.slow
def test_same_spec_same_bytes(tmp_path: Path) -> None:
    for folder in ("a", "b"):
        assert (
            main(
                [
                    "build",
                    "stanford-jpl",
                    "-o",
                    str(tmp_path / folder),
                    "--board",
                    "--grade",
                    "TL074C",
                ]
            )
            == 0
        )
    for name in ("stanford-jpl.net", "stanford-jpl.kicad_sch", "bom.csv", "schematic.svg"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--revision", 'x"y'], "--revision"),
        (["--revision", ""], "--revision"),
        (["--opamp", "tl07x", "--bom-format", "assembly", "--revision", "A" * 17], "16"),
    ],
)
def test_bad_options_are_one_line_errors_without_files(
    extra: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    assert main(["build", "one-dof", "-o", str(out), *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0] and "Traceback" not in err[0]
    assert not out.exists() or list(out.iterdir()) == []


def test_unknown_bom_format_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["build", "one-dof", "-o", "unused", "--bom-format", "jlc"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "invalid choice: 'jlc'" in err[0]


def test_a_forced_grade_is_checked_against_the_temperature_range(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "hot"
    argv = ["build", "one-dof", "-o", str(out), "--grade", "TL074C", "--temperature", "0,150"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "rated 0..70 C, not 0..150 C" in err[0]
    assert not out.exists()


@pytest.mark.spice
def test_the_ideal_model_builds_and_validates_with_no_limits_in_its_documents(
    tmp_path: Path,
) -> None:
    """``--opamp ideal`` has no output-current or swing limit: ``circuit.json`` says null
    (JSON has no infinity) instead of failing to write, in ``build`` and in ``validate``."""
    import json

    assert main(["build", "one-dof", "-o", str(tmp_path / "b"), "--opamp", "ideal"]) == 0
    loads = json.loads((tmp_path / "b" / "circuit.json").read_text(encoding="utf-8"))["loads"]
    assert loads["outputs"] and all(x["current_limit_a"] is None for x in loads["outputs"])
    argv = ["validate", "one-dof", "-o", str(tmp_path / "v"), "--opamp", "ideal"]
    assert main([*argv, "--dc-only", "--points", "200", "--no-progress"]) == 0
    assert (tmp_path / "v" / "circuit.json").is_file()
