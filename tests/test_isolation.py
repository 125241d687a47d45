"""Output isolation inside the loop, the compensation pass in the compile chain, and the
capacitors' 1 kHz error bound (design model: no ngspice, except the marked tests)."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import replace

import numpy as np
import pytest

from resolver_circuits.circuit.compile import build
from resolver_circuits.circuit.ideal.nominal import evaluate_circuit
from resolver_circuits.circuit.model import Circuit, PartKind, Role
from resolver_circuits.circuit.passes.compensation import (
    ERROR_FREQUENCY_HZ,
    loop_designs,
    without_compensation,
)
from resolver_circuits.circuit.passes.delay_error import delay_error_pct_fs
from resolver_circuits.circuit.passes.isolation import (
    ISOLATION_CHOICES_OHM,
    isolated_net,
    without_isolation,
)
from resolver_circuits.circuit.passes.loop_model import stage_loops
from resolver_circuits.circuit.passes.stage_design import DESIGN_MARGIN_DEG
from resolver_circuits.parts.opamps import OPAMPS, opamp
from resolver_circuits.spec import BUILTINS, builtin
from resolver_circuits.spice.netlist import write_netlist
from resolver_circuits.spice.session import NgspiceSession
from resolver_circuits.validation.stability import stability

FAMILIES = [k.value for k, f in OPAMPS.items() if f.quad]


def chain(name: str, family: str = "") -> Circuit:
    spec = builtin(name)
    options = spec.circuit if not family else replace(spec.circuit, opamp=family)
    return build(spec, options=options).circuit


@pytest.fixture(scope="module")
def coupled() -> Circuit:
    """fully-coupled with its default part (TL074C) as the chain builds it."""
    return chain("fully-coupled")


def test_every_tendon_output_drives_its_pin_through_an_isolation_resistor(
    coupled: Circuit,
) -> None:
    netlist = write_netlist(coupled)
    outputs = [s for s in coupled.stages if s.role is Role.OUTPUT]
    assert outputs and all(s.isolation for s in outputs)
    for stage in outputs:
        pin, section = stage.outputs[0], coupled.section(stage.section)
        (r_iso,) = (coupled.part(d) for d in stage.isolation)
        assert section.out == isolated_net(pin) and r_iso.nets == (section.out, pin)
        assert r_iso.ohm in ISOLATION_CHOICES_OHM
        assert f"{r_iso.designator} {section.out} {pin} " in netlist
        (feedback,) = stage.feedback
        assert pin in coupled.part(feedback[-1]).nets  # DC feedback from the far side
        for cap in stage.capacitors:  # the HF feedback from the op-amp's own output
            assert set(coupled.part(cap).nets) == {stage.junction, section.out}


def test_isolation_inside_the_loop_keeps_the_ideal_outputs(coupled: Circuit) -> None:
    pins = {p.name: np.linspace(-0.8, 0.8, 7) * p.full_scale_v for p in coupled.interface.inputs}
    pins["delta"] = np.abs(pins["delta"])
    with_iso = evaluate_circuit(coupled, pins)
    without = evaluate_circuit(without_isolation(coupled), pins)
    for pin in coupled.interface.force_pins:
        np.testing.assert_allclose(with_iso[pin.name], without[pin.name], rtol=0, atol=1e-12)


def test_without_isolation_restores_the_direct_drive(coupled: Circuit) -> None:
    bare = without_isolation(without_compensation(coupled))
    assert not any(s.isolation or s.capacitors for s in bare.stages)
    for stage in bare.stages_of(Role.OUTPUT):
        assert bare.section(stage.section).out == stage.outputs[0]
    assert len(bare.parts_of(PartKind.RESISTOR)) == len(coupled.parts_of(PartKind.RESISTOR)) - 4


def _check_margins(circuit: Circuit) -> None:
    """Every stage with feedback at the summers' design target or more on the model (a
    rectifier aims higher, ``RECTIFIER_MARGIN_DEG``, but the TL074C's reach 62-70; ngspice
    measures all of them at 62 deg or more: ``benchmarks/bench_stability.py``)."""
    for design, stage in zip(loop_designs(circuit), circuit.stages, strict=True):
        if stage.feedback:
            assert design.phase_margin_deg >= DESIGN_MARGIN_DEG, stage.name


@pytest.mark.parametrize("name", BUILTINS)
def test_every_builtin_with_its_default_part_meets_the_design_target(name: str) -> None:
    _check_margins(chain(name))


@pytest.mark.slow
@pytest.mark.parametrize("family", FAMILIES)
@pytest.mark.parametrize("name", BUILTINS)
def test_every_builtin_with_every_part_meets_the_design_target(name: str, family: str) -> None:
    _check_margins(chain(name, family))


def test_the_isolation_resistor_is_what_lets_the_tl074_outputs_reach_60_deg(
    coupled: Circuit,
) -> None:
    """The issue's finding: a feedback capacitor alone leaves a TL074C summer driving 200 pF
    below 60 deg; behind its isolation resistor the same capacitor clears it."""
    family = opamp("tl07x")
    bare = without_isolation(coupled)
    short = []
    pairs = zip(bare.stages_of(Role.OUTPUT), coupled.stages_of(Role.OUTPUT), strict=True)
    for before, after in pairs:
        best_bare = max(
            min(r.phase_margin_deg() for r in stage_loops(bare, before, family, (c,)))
            for c in (0.0, 2.2e-12, 4.7e-12, 10e-12, 22e-12, 47e-12, 100e-12)
        )
        farad = coupled.part(after.capacitors[0]).farad if after.capacitors else 0.0
        (isolated,) = stage_loops(coupled, after, family, (farad,))
        assert isolated.phase_margin_deg() >= 60.0
        if best_bare < 60.0:
            short.append(after.name)
    assert short  # F_f2, F_f4 of the review


def test_delay_error_bound_is_zero_for_a_common_delay_and_linear_in_the_delays() -> None:
    circuit = without_compensation(chain("fully-coupled", "opa2192"))
    outputs = {s.name: 10e-12 for s in circuit.stages_of(Role.OUTPUT)}
    common = delay_error_pct_fs(circuit, outputs, ERROR_FREQUENCY_HZ)
    assert set(common) == {p.name for p in circuit.interface.force_pins}
    assert all(v == pytest.approx(0.0, abs=1e-12) for v in common.values())  # aligned away
    one = {s.name: 2.2e-12 for s in circuit.stages_of(Role.NODE)}
    base = delay_error_pct_fs(circuit, one, ERROR_FREQUENCY_HZ)
    double = delay_error_pct_fs(circuit, {k: 2 * v for k, v in one.items()}, ERROR_FREQUENCY_HZ)
    assert max(base.values()) > 0
    for pin, value in base.items():
        assert double[pin] == pytest.approx(2 * value, rel=1e-9)
        assert delay_error_pct_fs(circuit, one, 2 * ERROR_FREQUENCY_HZ)[pin] == pytest.approx(
            2 * value, rel=1e-9
        )


@pytest.fixture(scope="module")
def session() -> Iterator[NgspiceSession]:
    with NgspiceSession(workers=1) as shared:
        yield shared


@pytest.mark.spice
@pytest.mark.slow
def test_the_default_boards_measure_60_deg_in_ngspice(
    coupled: Circuit, session: NgspiceSession
) -> None:
    """fully-coupled with TL074C, isolation and capacitors as built: every stage's loop, broken
    in ngspice, has 60 deg; the output summers agree with the design model within 2.5 deg."""
    family = opamp("tl07x")
    measured = {w.stage: w for w in stability(coupled, session).worst()}
    designs = {d.stage: d for d in loop_designs(coupled)}
    assert min(w.phase_margin_deg for w in measured.values()) >= 60.0
    for stage in coupled.stages_of(Role.OUTPUT):
        model = designs[stage.name].phase_margin_deg
        assert model == pytest.approx(measured[stage.name].phase_margin_deg, abs=2.5)
    assert family.ac is not None
