"""Feedback compensation: C0G parts, the pass, its one-line refusals, and the measured result."""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path

import pytest

from resolver_circuits.circuit.compile import build
from resolver_circuits.circuit.model import Circuit, PartKind
from resolver_circuits.circuit.passes.compensation import (
    added_error_pct_fs,
    compensate,
    without_compensation,
)
from resolver_circuits.circuit.passes.isolation import without_isolation
from resolver_circuits.circuit.passes.stage_design import design_stage, stage_target_deg
from resolver_circuits.errors import CircuitError
from resolver_circuits.parts.capacitors import (
    C0G_E12_F,
    c0g_capacitor,
    capacitor_part,
    capacitor_value,
)
from resolver_circuits.parts.opamps import opamp
from resolver_circuits.spec import builtin
from resolver_circuits.spice.netlist import write_netlist
from resolver_circuits.spice.session import NgspiceSession
from resolver_circuits.validation.stability import compensated
from resolver_circuits.validation.steps import OVERSHOOT_GOAL_PCT, step_overshoots


def built(name: str, family: str, grade: str) -> Circuit:
    """The chain's circuit without its feedback capacitors (isolation resistors kept)."""
    spec = builtin(name)
    options = replace(spec.circuit, opamp=family, opamp_grade=grade)
    return without_compensation(build(spec, options=options).circuit)


def bare(name: str, family: str, grade: str) -> Circuit:
    """The board as it was before issue 17: no isolation resistors, no capacitors."""
    return without_isolation(built(name, family, grade))


@pytest.fixture(scope="module")
def one_dof() -> Circuit:
    return built("one-dof", "opa2192", "OPA4192I")


@pytest.fixture(scope="module")
def session() -> Iterator[NgspiceSession]:
    with NgspiceSession(workers=1) as shared:
        yield shared


@pytest.mark.parametrize(
    ("farad", "value", "mpn"),
    [(1e-12, "1p", "GRM1885C1H1R0CA01D"), (4.7e-12, "4p7", "GRM1885C1H4R7CA01D"),
     (6.8e-12, "6p8", "GRM1885C1H6R8DA01D"), (22e-12, "22p", "GRM1885C1H220JA01D"),
     (820e-12, "820p", "GRM1885C1H821JA01D"), (1e-9, "1n", "GRM1885C1H102JA01D")],
)  # fmt: skip
def test_c0g_values_and_part_numbers(farad: float, value: str, mpn: str) -> None:
    assert capacitor_value(farad) == value
    part = c0g_capacitor(farad)
    assert part.mpn == mpn and capacitor_part(value) == part


def test_c0g_series_is_e12_from_1p_to_1n() -> None:
    assert len(C0G_E12_F) == 37 and C0G_E12_F[0] == 1e-12 and C0G_E12_F[-1] == 1e-9
    assert list(C0G_E12_F) == sorted(C0G_E12_F)
    assert capacitor_part("100n") is not None and capacitor_part("3p3x") is None
    with pytest.raises(ValueError, match="not an E12 C0G value"):
        c0g_capacitor(5e-12)


def test_pass_adds_capacitors_across_feedback_and_every_writer_sees_them(one_dof: Circuit) -> None:
    circuit = compensate(one_dof)
    added = [
        p
        for p in circuit.parts_of(PartKind.CAPACITOR)
        if p.owner in {s.name for s in circuit.stages}
    ]
    assert added and compensate(one_dof) == circuit  # deterministic
    netlist = write_netlist(circuit)
    for stage in circuit.stages:
        assert len(stage.capacitors) in (0, len(stage.feedback))
        for designator in stage.capacitors:
            part = circuit.part(designator)
            assert stage.junction in part.nets and part.farad in C0G_E12_F
            assert f"{designator} {part.nets[0]} {part.nets[1]} " in netlist
    designators = [p.designator for p in circuit.parts]
    assert len(designators) == len(set(designators))
    assert write_netlist(one_dof) != netlist and not stage_caps(one_dof)


def stage_caps(circuit: Circuit) -> list[str]:
    return [d for s in circuit.stages for d in s.capacitors]


def test_every_compensated_stage_reaches_the_design_margin_on_the_model(one_dof: Circuit) -> None:
    family = opamp("opa2192")
    circuit = compensate(one_dof)
    for before, after in zip(one_dof.stages, circuit.stages, strict=True):
        design = design_stage(one_dof, before, family, stage_target_deg(before))
        farad = circuit.part(after.capacitors[0]).farad if after.capacitors else 0.0
        assert design.farad == farad and design.phase_margin_deg >= stage_target_deg(before)


def test_a_stage_that_cannot_reach_60_deg_is_one_line_naming_it(one_dof: Circuit) -> None:
    family = opamp("opa2192")
    assert family.ac is not None
    poor = replace(family, ac=replace(family.ac, phase_margin_deg=30.0))  # a 30 deg follower
    stage = next(s for s in one_dof.stages if s.name == "F_f2")  # 59.8 deg at best
    with pytest.raises(CircuitError, match=r"^stage F_f2: .*499 Ohm of isolation.*what would help"):
        design_stage(one_dof, stage, poor)
    try:
        design_stage(one_dof, stage, poor)
    except CircuitError as error:
        assert "\n" not in str(error)
    kept = design_stage(one_dof, stage, poor, strict=False)  # the chain's mode: best, reported
    assert kept.phase_margin_deg < 60.0 and kept.isolation_ohm > 0


def test_added_error_is_the_delay_mismatch_and_zero_without_capacitors(one_dof: Circuit) -> None:
    family = opamp("opa2192")
    designs = {s.name: design_stage(one_dof, s, family) for s in one_dof.stages}
    errors = added_error_pct_fs(one_dof, designs)
    assert set(errors) == {p.name for p in one_dof.interface.force_pins}
    assert all(0.0 <= e < one_dof.options.error_goal_pct_fs for e in errors.values())
    none = {k: replace(d, farad=0.0) for k, d in designs.items()}
    assert all(e == 0.0 for e in added_error_pct_fs(one_dof, none).values())
    with pytest.raises(CircuitError, match=r"add .* at 1000 Hz"):
        compensate(one_dof, budget_pct_fs=1e-6)


@pytest.mark.spice
@pytest.mark.slow
def test_compensated_board_measures_60_deg_and_steps_within_10_pct(
    one_dof: Circuit, session: NgspiceSession
) -> None:
    circuit, measured = compensated(one_dof, session)
    assert all(w.phase_margin_deg >= 60.0 for w in measured.worst())
    overshoots = step_overshoots(circuit, session)
    assert overshoots and max(o.overshoot_pct for o in overshoots) <= OVERSHOOT_GOAL_PCT
    before = step_overshoots(bare("fully-coupled", "tl07x", "TL074C"), session)
    assert max(o.overshoot_pct for o in before) > 25.0  # 20 deg rings: the check can fail


def test_circuit_json_reports_every_stage_loop_and_its_capacitor(one_dof: Circuit) -> None:
    from resolver_circuits.circuit.documents import _stability_document
    from resolver_circuits.jsontext import json_text

    rows = json.loads(json_text(_stability_document(compensate(one_dof))))
    assert [r["stage"] for r in rows] == [s.name for s in one_dof.stages]
    assert all(r["phase_margin_deg"] >= 60.0 and r["crossover_hz"] > 1e5 for r in rows)
    assert any(r["capacitor"] for r in rows)
    outputs = {s.name for s in one_dof.stages if s.isolation}
    assert outputs
    assert all((r["isolation_ohm"] is not None) == (r["stage"] in outputs) for r in rows)
    uncompensated = _stability_document(bare("fully-coupled", "tl07x", "TL074C"))
    assert min(r["phase_margin_deg"] for r in uncompensated) < 25.0
    assert all(r["capacitor"] is None for r in uncompensated)


@pytest.mark.parametrize("name", ["one-dof", "fully-coupled"])
def test_drawing_bom_and_netlist_agree_with_the_capacitors(name: str) -> None:
    from tests.test_consistency import _check, _check_diodes

    circuit = compensate(built(name, "opa2192", "OPA4192I"))
    assert stage_caps(circuit)
    _check(circuit)
    _check_diodes(circuit)


@pytest.mark.slow
@pytest.mark.parametrize("extras", [False, True])
def test_kicad_schematic_and_netlist_carry_the_capacitors(extras: bool, tmp_path: Path) -> None:
    from resolver_circuits.circuit.compile import Request
    from resolver_circuits.hardware.assembly import board_of, title_block
    from tests.test_kicad import _check_against_spice, _check_library, _check_schematic

    spec = builtin("fully-coupled")
    request = Request(spec.structure, spec.max_torque_nm, spec.motors, spec.circuit)
    circuit = compensate(built("fully-coupled", "opa2192", "OPA4192I"))
    board = board_of(circuit, title_block(request, circuit, "t"), extras)
    _check_schematic(board, tmp_path)
    _check_library(board)
    if not extras:  # the SPICE netlist has no connectors or test points
        _check_against_spice(circuit, board, tmp_path)


@pytest.mark.spice
@pytest.mark.slow
def test_the_chain_design_measures_60_deg_without_a_second_round(session: NgspiceSession) -> None:
    """fully-coupled OPA4192: the per-role targets (rectifiers 69 deg on the model) make the
    first design measure 60 deg or more in ngspice; at 61 deg on the model X2 measured 56."""
    circuit = built("fully-coupled", "opa2192", "OPA4192I")
    final, measured = compensated(circuit, session)
    assert final == compensate(circuit)  # no stage was designed again
    assert min(w.phase_margin_deg for w in measured.worst()) >= 60.0
