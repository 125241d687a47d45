"""Every value the compiler realises is orderable from the family the BOM orders it from.

The rule (``parts.orderable``) is shared by the values pass and the BOM; the builds here are
the very ``build`` command users run (BOM, KiCad project, drawings), with a forced grade so no
ngspice part choice runs.
"""

from __future__ import annotations

import csv
import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from resolver_circuits.circuit.compile import build
from resolver_circuits.circuit.model import PartKind
from resolver_circuits.circuit.passes.loads import OutputLoad
from resolver_circuits.circuit.realisation.values import realise, t_network
from resolver_circuits.cli import main
from resolver_circuits.core.samples import measured_arm_matrix, seeded_structure
from resolver_circuits.parts.orderable import Ordering, substitute
from resolver_circuits.parts.passives import RESISTORS, THIN_25
from resolver_circuits.spec import builtin
from tests.conftest import sample_spec

#: The catalogue's cheapest family and its tightest (tolerance, then temperature coefficient).
CHEAPEST = min(RESISTORS.values(), key=lambda f: f.price_usd).key
TIGHTEST = min(RESISTORS.values(), key=lambda f: (f.tolerance_pct, f.tcr_ppm_per_k)).key

C13 = """name = "c13"
structure = [[-0.0093, 0.0101, 0.0, 0.0, -0.0147, 0.0, 0.0, 0.0, -0.0074, 0.005, 0.0],
             [-0.0078, 0.0079, 0.0, 0.0, -0.0094, 0.0, -0.0093, 0.0, 0.0, 0.0, 0.0],
             [0.011, -0.0059, 0.0, 0.0, 0.0, -0.0142, 0.0102, -0.0058, 0.0139, -0.012, 0.0],
             [0.0138, 0.0, 0.0055, 0.0, 0.0133, -0.0124, 0.0, -0.014, -0.0124, 0.0052, 0.0],
             [0.0, 0.0, 0.0, -0.0072, 0.0112, 0.0138, 0.0094, 0.0079, 0.0, -0.0059, 0.0],
             [-0.0064, 0.012, -0.0073, -0.013, 0.0, -0.0148, 0.0, -0.0058, 0.0096, 0.0, -0.0083],
             [0.0, 0.0125, 0.0, 0.0, 0.0, 0.0133, -0.0087, -0.0055, 0.0, -0.0148, 0.0104],
             [0.013, 0.0071, -0.0101, 0.0, -0.0121, 0.0, 0.0057, -0.0104, -0.0104, 0.0111, 0.0],
             [0.0108, -0.0078, 0.0, -0.0105, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0086],
             [-0.0086, 0.0081, 0.0142, -0.0122, 0.0, 0.0, 0.0, -0.0117, 0.0, 0.0, -0.0128]]
max_torque = [0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05]
"""


def _orderings() -> list[Ordering]:
    return [Ordering(f, f.tolerance_pct) for f in RESISTORS.values()]


@pytest.mark.parametrize("ordering", _orderings(), ids=lambda o: o.main.key)
def test_the_vectorised_trim_rule_is_the_bom_rule(ordering: Ordering) -> None:
    rng = np.random.default_rng(4)
    main = 10 ** rng.uniform(2.0, 6.0, 3000)
    trim = main * 10 ** rng.uniform(-6.0, -0.1, 3000)
    vectorised = ordering.trims_in_range(trim, main + trim)
    scalar = [
        ordering.group_families((m, t), t_network=False)[1].makes(t)
        for m, t in zip(main, trim, strict=True)
    ]
    assert vectorised.tolist() == scalar
    assert 0 < sum(scalar) < len(scalar)  # both outcomes occur on this grid


@pytest.mark.parametrize("ordering", _orderings(), ids=lambda o: o.main.key)
def test_realised_values_and_t_networks_are_orderable(ordering: Ordering) -> None:
    rng = np.random.default_rng(9)
    targets = 10 ** rng.uniform(3.0, 6.0, 150)
    for target in targets:
        parts = realise("E96", float(target), 2.5e-5, True, ordering).parts_ohm
        families = ordering.group_families(parts, t_network=False)
        assert all(f.makes(ohm) for f, ohm in zip(families, parts, strict=True)), parts
    for target in 10 ** rng.uniform(6.5, 8.5, 50):
        network = t_network("E96", float(target), 1e6, 1e3, 2.5e-5, ordering)
        assert network is not None
        parts = (*network.series_ohm, *network.shunt.parts_ohm)
        assert all(ordering.main.makes(ohm) for ohm in parts), parts


def test_without_an_ordering_a_t_shunt_may_take_an_unorderable_trim() -> None:
    """The case of issue 22: a triple in a T shunt whose fine trim is below 10 Ohm."""
    ordering = Ordering(THIN_25, THIN_25.tolerance_pct)
    free = [t_network("E96", float(x), 1e6, 1e3, 2.5e-5) for x in np.geomspace(3e6, 3e7, 150)]
    shunts = [n.shunt.parts_ohm for n in free if n is not None]
    assert any(min(s) < THIN_25.min_ohm for s in shunts)
    ranged = [
        t_network("E96", float(x), 1e6, 1e3, 2.5e-5, ordering) for x in np.geomspace(3e6, 3e7, 150)
    ]
    assert all(min(n.shunt.parts_ohm) >= THIN_25.min_ohm for n in ranged if n is not None)


def _build(tmp_path: Path, spec_text: str, *extra: str) -> tuple[int, Path]:
    spec = tmp_path / "spec.toml"
    spec.write_text(spec_text, encoding="utf-8")
    out = tmp_path / "out"
    return main(["build", str(spec), "-o", str(out), "--grade", "TL074C", *extra]), out


def _assert_every_resistor_ordered(out: Path) -> dict[str, object]:
    """bom.csv orders every resistor of circuit.json by a part number of its family."""
    document: dict[str, object] = json.loads((out / "circuit.json").read_text("utf-8"))
    with (out / "bom.csv").open(encoding="utf-8") as handle:
        rows = [r for r in csv.DictReader(handle) if r["Designators"].startswith("R")]
    assert all(r["MPN"] for r in rows)
    counts = document["counts"]
    assert isinstance(counts, dict)
    assert sum(int(r["Quantity"]) for r in rows) == counts["resistors"]
    return document


@pytest.mark.slow
def test_the_c13_finger_builds_into_orderable_parts(tmp_path: Path) -> None:
    """Issue 22: a 10-joint moment-arm routing failed at the BOM with a 6.19 Ohm part."""
    status, out = _build(tmp_path, C13)
    assert status == 0
    document = _assert_every_resistor_ordered(out)
    techniques = document["techniques"]
    assert isinstance(techniques, list)
    moved = [u for u in techniques if u["technique"] == "orderable"]
    assert [u["stage"] for u in moved] == ["X8"]
    assert "6.19 Ohm part outside the Yageo RT0603BRD07" in moved[0]["detail"]
    bom = (out / "bom.csv").read_text("utf-8")
    assert "RT0603BRD076R19L" not in bom


def _spec_text(kind: str, seed: int, n: int) -> str:
    spec = sample_spec(kind, seed, n)
    rows = ", ".join(
        "[" + ", ".join(repr(float(x)) for x in r) + "]" for r in spec.structure.matrix
    )
    radii = ", ".join(repr(r) for r in spec.structure.radii)
    box = ", ".join(repr(t) for t in spec.max_torque_nm)
    name = spec.structure.name
    return f'name = "{name}"\nstructure = [{rows}]\nradii = [{radii}]\nmax_torque = [{box}]\n'


KINDS = ("routing", "moment-arms", "real", "finger-arms")


@pytest.mark.parametrize("family", sorted({CHEAPEST, TIGHTEST}))
@pytest.mark.parametrize("kind", KINDS)
def test_seeded_structures_build_into_orderable_parts(
    tmp_path: Path, kind: str, family: str
) -> None:
    status, out = _build(tmp_path, _spec_text(kind, 1, 2), "--resistors", family)
    assert status == 0
    _assert_every_resistor_ordered(out)


@pytest.mark.slow
@pytest.mark.parametrize("family", sorted({CHEAPEST, TIGHTEST}))
@pytest.mark.parametrize(("kind", "n"), [(k, n) for k in KINDS for n in (4, 7)])
def test_larger_seeded_structures_build_into_orderable_parts(
    tmp_path: Path, kind: str, n: int, family: str
) -> None:
    status, out = _build(tmp_path, _spec_text(kind, 3, n), "--resistors", family)
    assert status == 0
    _assert_every_resistor_ordered(out)


def test_a_substitute_is_as_precise_and_makes_the_value(monkeypatch: pytest.MonkeyPatch) -> None:
    """``parts.orderable.substitute``: never looser in tolerance or temperature coefficient;
    with today's catalogue no 0.1% or 0.05% family is wider than another as precise."""
    for rule in RESISTORS.values():
        for ohm in (0.5, 2.0, 5.0, 1e3, 2e6, 2e7):
            found = substitute(rule, ohm)
            if found is not None:
                assert found.makes(ohm)
                assert found.tolerance_pct <= rule.tolerance_pct
                assert found.tcr_ppm_per_k <= rule.tcr_ppm_per_k
            if rule.tolerance_pct <= 0.1 and not rule.makes(ohm):
                assert found is None
    narrow = replace(THIN_25, min_ohm=5e3)
    monkeypatch.setitem(RESISTORS, THIN_25.key, narrow)
    assert substitute(narrow, 1e3) == RESISTORS["thin-0.1-10"]  # the cheapest as precise


def _narrow_precise_families(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every family of 0.1% or better makes nothing below 5 kOhm."""
    for family in list(RESISTORS.values()):
        if family.tolerance_pct <= 0.1:
            monkeypatch.setitem(RESISTORS, family.key, replace(family, min_ohm=5e3))


def test_a_part_no_split_can_order_is_ordered_from_another_family_as_precise(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """thin-0.1-25 narrowed to 5 kOhm and up cannot make a junction's 1 kOhm resistors at any
    split; thin-0.1-10 (0.1%, 10 ppm/K: as precise) makes them, so those parts are ordered
    from it: circuit.json says so, the BOM orders them by its part numbers."""
    narrow = replace(THIN_25, min_ohm=5e3)
    monkeypatch.setitem(RESISTORS, THIN_25.key, narrow)
    text = _spec_text("routing", 1, 2) + "[circuit]\nresistor_target_ohm = 1000.0\n"
    status, out = _build(tmp_path, text, "--resistors", THIN_25.key)
    assert status == 0
    document = _assert_every_resistor_ordered(out)
    techniques = document["techniques"]
    assert isinstance(techniques, list)
    details = [u["detail"] for u in techniques if u["technique"] == "orderable"]
    assert any("ordered from thin-0.1-10 (Yageo RT0603BRB07, 0.1%, 10 ppm/K)" in d for d in details)
    parts = document["parts"]
    assert isinstance(parts, dict)
    elsewhere = {e["resistor"] for e in parts["ordered_elsewhere"]}
    assert all(e["instead_of"] == THIN_25.key for e in parts["ordered_elsewhere"])
    with (out / "bom.csv").open(encoding="utf-8") as handle:
        rows = [r for r in csv.DictReader(handle) if r["Designators"].startswith("R")]
    other = [r for r in rows if r["MPN"].startswith("RT0603BRB07")]
    assert other and all(r["Tolerance"] == "0.1%" for r in other)
    assert {d.strip() for r in other for d in r["Designators"].split(",")} == elsewhere
    scale = {"k": 1e3, "M": 1e6}
    for r in rows:
        value = r["Value"]
        ohm = float(value[:-1]) * scale[value[-1]] if value[-1] in scale else float(value)
        if r["MPN"].startswith(THIN_25.prefix):
            assert narrow.makes(ohm), r
        elif r in other:
            assert not narrow.makes(ohm), r  # only what the ordered family cannot make moved


def test_no_orderable_split_is_one_line_naming_the_stage(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """When no family of 0.1% or better makes anything below 5 kOhm, no split and no other
    family holds a junction's 1 kOhm resistors: the build stops with one line naming the stage
    and what to change, and writes nothing."""
    _narrow_precise_families(monkeypatch)
    text = _spec_text("routing", 1, 2) + "[circuit]\nresistor_target_ohm = 1000.0\n"
    status, out = _build(tmp_path, text)
    message = capsys.readouterr().err.strip()
    assert status == 2 and not out.exists()
    assert len(message.splitlines()) == 1
    assert message.startswith("resolver-circuits: error: stage ")
    assert "outside the thin-0.1-25 range 5.00k..1.00M Ohm" in message
    assert "choose a family with a wider range (--resistors: " in message
    assert "thick-1 1.00..10.0M" in message
    assert "--resistor-max-ohm" not in message  # the family makes nothing larger


def test_the_hint_offers_the_largest_resistor_only_where_the_family_makes_larger(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    _narrow_precise_families(monkeypatch)
    text = _spec_text("routing", 1, 2) + "[circuit]\nresistor_target_ohm = 1000.0\n"
    status, _ = _build(tmp_path, text, "--resistor-max-ohm", "500000")
    message = capsys.readouterr().err.strip()
    assert status == 2 and len(message.splitlines()) == 1
    assert "raise --resistor-max-ohm (circuit.resistor_max_ohm, now 500k;" in message


def _bom_ohms(out: Path) -> list[float]:
    """Every resistor value the BOM orders (its Value column: ``10.0``, ``3.74k``, ``1.00M``)."""
    scale = {"k": 1e3, "M": 1e6}
    with (out / "bom.csv").open(encoding="utf-8") as handle:
        values = [r["Value"] for r in csv.DictReader(handle) if r["Designators"].startswith("R")]
    return [float(v[:-1]) * scale[v[-1]] if v[-1] in scale else float(v) for v in values]


def test_resistor_max_ohm_caps_every_ordered_part(tmp_path: Path) -> None:
    """``--resistor-max-ohm``: the pseudo-triangular routing's 590k and 140k resistors become
    T-networks or re-scaled junctions of parts up to 100k."""
    default = build(builtin("pseudo-triangular")).circuit.parts_of(PartKind.RESISTOR)
    assert max(p.ohm for p in default) > 1e5
    argv = ["build", "pseudo-triangular", "-o", str(tmp_path / "out"), "--grade", "TL074C"]
    assert main([*argv, "--resistor-max-ohm", "100000"]) == 0
    _assert_every_resistor_ordered(tmp_path / "out")
    assert max(_bom_ohms(tmp_path / "out")) <= 1e5


def test_finger_arms_are_measured_moment_arms() -> None:
    matrix = np.array(measured_arm_matrix(np.random.default_rng(2), 12))
    arms_mm = np.abs(matrix[matrix != 0]) * 1000.0
    assert arms_mm.min() >= 4.0 and arms_mm.max() <= 15.0
    np.testing.assert_allclose(arms_mm, np.round(arms_mm, 1), atol=1e-9)
    assert 0.15 < np.mean(matrix == 0) < 0.45
    assert np.any(matrix > 0) and np.any(matrix < 0)
    structure = seeded_structure("finger-arms", 2, 12)
    assert structure.radii == (1.0,) * 12


def test_an_output_load_verdict_is_a_json_bool_for_numpy_figures() -> None:
    """bench_build found a 5-joint structure whose circuit.json crashed the build: a load's
    verdict from numpy figures was a numpy bool."""
    load = OutputLoad("X1", "U1A", "n1", 1e4, np.float64(1e-3), np.float64(9.0), 11.0, 0.02, ())
    assert type(load.ok) is bool and json.dumps({"ok": load.ok}) == '{"ok": true}'
