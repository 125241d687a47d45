"""Committed generated files are current (regenerate with ``make generated``)."""

from __future__ import annotations

from pathlib import Path

import pytest

from resolver_circuits.commands.artifacts import shipped_netlists

ROOT = Path(__file__).resolve().parent.parent
NETLISTS = shipped_netlists()


@pytest.mark.parametrize("name", sorted(NETLISTS))
def test_shipped_netlist_is_current(name: str) -> None:
    path = ROOT / "netlists" / name
    assert path.is_file(), f"netlists/{name} is missing: run `make generated`"
    assert path.read_text(encoding="utf-8") == NETLISTS[name], (
        f"netlists/{name} is stale: run `make generated`"
    )


def test_no_stray_files_in_netlists() -> None:
    present = {p.name for p in (ROOT / "netlists").iterdir() if p.is_file()}
    assert present <= set(NETLISTS), f"unexpected files: {sorted(present - set(NETLISTS))}"


@pytest.mark.slow
@pytest.mark.spice
def test_dynamics_figures_in_docs_are_current(tmp_path: Path) -> None:
    """docs/dynamics.md's and docs/robots.md's paper-3dof figures: `simulate paper-3dof
    --circuit-in-loop` with its default circuit (the parts build chooses)."""
    from resolver_circuits.cli import main

    assert main(["simulate", "paper-3dof", "-o", str(tmp_path), "--circuit-in-loop"]) == 0
    assert (tmp_path / "paper-3dof-circuit-in-loop.svg").is_file()
    for svg in sorted(tmp_path.glob("*.svg")):
        committed = ROOT / "docs" / "images" / svg.name
        assert committed.read_bytes() == svg.read_bytes(), f"{svg.name} is stale: make generated"


@pytest.mark.slow
@pytest.mark.spice
def test_robots_figures_in_docs_are_current() -> None:
    """docs/robots.md's figures (finger model, the fingers' circuits in the loop, replay)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "update_generated", ROOT / "scripts" / "update_generated.py"
    )
    assert spec is not None and spec.loader is not None
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    figures = script.robots_figures()  # the paper-3dof figures: test_circuit_loop.py
    for name in ("finger2-model.svg", "finger4-circuit-in-loop.svg", "finger2-replay.svg"):
        assert name in figures
    for name, data in sorted(figures.items()):
        committed = ROOT / "docs" / "images" / name
        assert committed.read_bytes() == data, f"{name} is stale: make generated"


def test_kicad_example_project_and_doc_images_are_current() -> None:
    from resolver_circuits.commands.artifacts import doc_files

    docs = doc_files(image_formats=("svg",))  # PNG rasterisation differs across freetype builds
    for name, data in docs["kicad"].items():
        path = ROOT / "docs" / "kicad" / name
        assert path.is_file() and path.read_bytes() == data, f"docs/kicad/{name}: make generated"
    for name, data in docs["images"].items():
        path = ROOT / "docs" / "images" / name
        assert path.read_bytes() == data, f"docs/images/{name}: make generated"
        png = path.with_suffix(".png")
        assert png.is_file(), f"docs/images/{png.name}: make generated"


def test_interface_example_in_docs_is_the_shipped_file() -> None:
    text = (ROOT / "docs" / "circuit.md").read_text(encoding="utf-8")
    example = text.split("```json\n", 1)[1].split("```", 1)[0]
    shipped = (ROOT / "netlists" / "one-dof.interface.json").read_text(encoding="utf-8")
    assert example == shipped, "update the interface.json example in docs/circuit.md"


def test_the_docs_quote_the_spec_hash_of_the_files_they_show() -> None:
    """docs/hardware.md's title-block example names the hash the committed KiCad files carry,
    and that hash is the documented build's (computed here, not read from the files)."""
    import re

    from resolver_circuits.commands.artifacts import doc_build
    from resolver_circuits.hardware.assembly import spec_hash

    expected = spec_hash(doc_build().request)
    quoted = re.findall(r"spec sha256 ([0-9a-f]+)", (ROOT / "docs" / "hardware.md").read_text())
    sheet = (ROOT / "docs" / "kicad" / "fully-coupled.kicad_sch").read_text(encoding="utf-8")
    assert quoted and set(quoted) == {expected}, "docs/hardware.md quotes a stale spec hash"
    assert f'"spec sha256 {expected}"' in sheet, "docs/kicad is stale: make generated"


def test_the_parts_record_is_of_todays_builtins() -> None:
    """specs/parts_chosen.json holds one entry per built-in spec, the documented board and
    built-in scenario, each for today's request and study (else: make generated)."""
    from resolver_circuits.commands.artifacts import recorded_targets
    from resolver_circuits.commands.chosen_parts import (
        build_defaults,
        parts_record,
        request_sha256,
    )
    from resolver_circuits.validation.parts_record import study_sha256

    record, targets = parts_record(), recorded_targets()
    assert [e.name for e in record.entries] == list(targets), "make generated"
    for name, (spec, board) in targets.items():
        options, study = build_defaults(spec, board)
        entry = record.entry(name)
        assert entry.request_sha256 == request_sha256(spec, options), f"{name}: make generated"
        assert entry.study_sha256 == study_sha256(study), f"{name}: make generated"
        assert record.lookup(request_sha256(spec, options), study) is not None


@pytest.mark.slow
@pytest.mark.spice
def test_the_recorded_part_choice_is_what_build_chooses_today() -> None:
    """The part choice rerun for one-dof (the cheapest built-in) picks the recorded parts, and
    the board it validated is the committed netlist."""
    from resolver_circuits.commands.chosen_parts import build_defaults, parts_record, request_sha256
    from resolver_circuits.spec import builtin
    from resolver_circuits.spice.netlist import build_netlist
    from resolver_circuits.validation.choose import choose_parts
    from resolver_circuits.validation.parts_record import RecordEntry

    spec = builtin("one-dof")
    options, study = build_defaults(spec)
    choice = choose_parts(spec, study, None, options)
    rerun = RecordEntry.of_choice("one-dof", request_sha256(spec, options), study, choice)
    assert rerun == parts_record().entry("one-dof"), "the part choice changed: make generated"
    committed = (ROOT / "netlists" / "one-dof.cir").read_text(encoding="utf-8")
    assert build_netlist(choice.best.build) == committed
