"""Loop stability: the AC macro-model's phase margin, the loop-gain arithmetic, the method
checked against the independent review of issue 17 (fully-coupled, TL074C)."""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import replace

import numpy as np
import pytest

from resolver_circuits.circuit.compile import build
from resolver_circuits.circuit.interface import Interface
from resolver_circuits.circuit.model import Circuit
from resolver_circuits.circuit.passes.compensation import without_compensation
from resolver_circuits.circuit.passes.isolation import without_isolation
from resolver_circuits.circuit.passes.loop_model import LoopResponse, second_pole_hz, stage_loops
from resolver_circuits.parts.opamps import OPAMP_NAMES, opamp
from resolver_circuits.spec import builtin
from resolver_circuits.spice.ac_model import ac_model
from resolver_circuits.spice.loopgain import break_loop, loop_gain_job, loop_response
from resolver_circuits.spice.session import NgspiceSession
from resolver_circuits.spice.testbench import Fixture
from resolver_circuits.validation.stability import operating_points, stability

ORDERABLE = [n for n in OPAMP_NAMES if n != "ideal"]


@pytest.fixture(scope="module")
def session() -> Iterator[NgspiceSession]:
    with NgspiceSession(workers=1) as shared:
        yield shared


def two_pole(gbw_hz: float, pole_hz: float, beta: float) -> LoopResponse:
    f = np.logspace(1, 9, 321)
    s = 1j * f
    gain = beta * 1e5 / ((1 + s * 1e5 / gbw_hz) * (1 + s / pole_hz))
    return LoopResponse(f, gain)


@pytest.mark.parametrize("margin_deg", [45.0, 56.0, 60.0, 70.0])
def test_second_pole_gives_the_follower_its_phase_margin(margin_deg: float) -> None:
    pole = second_pole_hz(3e6, margin_deg)
    loop = two_pole(3e6, pole, beta=1.0)
    assert loop.phase_margin_deg() == pytest.approx(margin_deg, abs=0.3)


def test_crossover_and_margin_of_a_known_loop() -> None:
    loop = two_pole(1e6, 1e6, beta=1.0)  # |T| = 1 where f sqrt(1 + f^2) = 1 (MHz)
    crossover = math.sqrt((math.sqrt(5.0) - 1.0) / 2.0) * 1e6
    assert loop.crossover_hz() == pytest.approx(crossover, rel=2e-3)
    expected = 180.0 - 90.0 - math.degrees(math.atan(crossover / 1e6))
    assert loop.phase_margin_deg() == pytest.approx(expected, abs=0.3)
    assert math.isnan(two_pole(1e6, 1e6, beta=1e-6).crossover_hz())  # no loop to speak of


def test_ideal_model_has_no_ac_figures() -> None:
    with pytest.raises(ValueError, match="no AC figures"):
        ac_model(opamp("ideal"))


@pytest.fixture(scope="module")
def coupled() -> Circuit:
    """fully-coupled built with TL074C as the review saw it: no feedback capacitors, no
    isolation resistors (the compile chain adds both now)."""
    spec = builtin("fully-coupled")
    options = replace(spec.circuit, opamp="tl07x", opamp_grade="TL074C")
    return without_isolation(without_compensation(build(spec, options=options).circuit))


def test_operating_points_make_every_rectifier_diode_conduct(coupled: Circuit) -> None:
    circuit = coupled
    points = operating_points(circuit)
    assert sorted(points) == sorted(d for s in circuit.stages for d in s.diodes)
    assert points == operating_points(circuit)  # seeded


def follower(name: str) -> tuple[str, Interface]:
    model = ac_model(opamp(name))
    netlist = f"{model.subckt_text()}.subckt dut x y vcc vee\nXU1A x y y vcc vee {model.name}\n"
    volts = {"units": "V", "volts_per_unit": 1.0, "full_scale": 1.0}
    iface = Interface.from_document(
        {
            "subckt": "dut",
            "pins": ["x", "y", "vcc", "vee"],
            "inputs": {"x": volts},
            "outputs": {"y": volts},
            "supplies": {"vcc": 15.0, "vee": -15.0},
        }
    )
    return netlist + ".ends dut\n", iface


@pytest.mark.spice
@pytest.mark.parametrize("name", ORDERABLE)
def test_unloaded_follower_has_the_datasheet_phase_margin(
    name: str, session: NgspiceSession
) -> None:
    family = opamp(name)
    netlist, iface = follower(name)
    broken = break_loop(netlist, "U1A", ac_model(family), ac_model(family, loop_break=True))
    job = loop_gain_job(broken, iface, {"x": 0.1}, "U1A", Fixture())
    (loop,) = loop_response([job], session)
    ac = family.ac
    assert ac is not None
    crossover = loop.crossover_hz()
    assert 0.5 * family.gbw_hz < crossover < family.gbw_hz
    # the output impedance into the inverting input's capacitance adds its own small lag
    tau_s = ac.output_ohm * (ac.input_cm_f + ac.input_diff_f)
    lag_deg = math.degrees(math.atan(2 * math.pi * crossover * tau_s))
    assert loop.phase_margin_deg() == pytest.approx(ac.phase_margin_deg - lag_deg, abs=0.7)


@pytest.mark.spice
def test_fully_coupled_tl074c_reproduces_the_review(
    coupled: Circuit, session: NgspiceSession
) -> None:
    """Issue 17: F_f1 and F_f3 near 20 deg, X2 near 38 deg, without feedback capacitors."""
    worst = {w.stage: w for w in stability(coupled, session).worst()}
    assert set(worst) == {s.name for s in coupled.stages}
    for name in ("F_f1", "F_f3"):
        assert worst[name].phase_margin_deg == pytest.approx(20.0, abs=3.0)
    assert worst["X2"].phase_margin_deg == pytest.approx(38.0, abs=3.0)
    assert worst["X2"].conducting in next(s for s in coupled.stages if s.name == "X2").diodes
    assert all(1e5 < w.crossover_hz < 3e6 for w in worst.values())


@pytest.mark.spice
def test_nodal_model_agrees_with_ngspice_on_the_output_summers(
    coupled: Circuit, session: NgspiceSession
) -> None:
    """The design model (``circuit.passes.loop_model``) against the measurement, summers only: a
    rectifier's figure there is pessimistic (every source branch taken as off)."""
    family = opamp(coupled.options.opamp)
    measured = {w.stage: w for w in stability(coupled, session).worst()}
    for stage in coupled.stages:
        (loop, *more) = stage_loops(coupled, stage, family, tuple(0.0 for _ in stage.feedback))
        margin = min(r.phase_margin_deg() for r in (loop, *more))
        if stage.name.startswith("F_"):
            assert margin == pytest.approx(measured[stage.name].phase_margin_deg, abs=2.5)
        else:
            assert margin <= measured[stage.name].phase_margin_deg + 2.0


@pytest.mark.spice
def test_input_buffers_are_measured_as_followers(session: NgspiceSession) -> None:
    spec = builtin("one-dof")
    options = replace(spec.circuit, opamp="opa2192", opamp_grade="OPA4192I", input_buffers=True)
    circuit = build(spec, options=options).circuit
    worst = {w.stage: w for w in stability(circuit, session).worst()}
    buffers = [s for s in circuit.stages if s.name.startswith("BUF_")]
    assert buffers and all(b.name in worst for b in buffers)
    family = opamp("opa2192")
    for stage in buffers:
        (model,) = stage_loops(circuit, stage, family, ())
        assert model.phase_margin_deg() == pytest.approx(
            worst[stage.name].phase_margin_deg, abs=2.0
        )
