"""Op-amp and diode models: their text, and their datasheet figures measured in ngspice."""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from resolver_circuits.circuit.interface import Interface
from resolver_circuits.errors import SpecError
from resolver_circuits.parts.diodes import D1N4148
from resolver_circuits.parts.opamps import OPAMP_NAMES
from resolver_circuits.spice.models import OpAmpModel, diode_model_text, preset
from resolver_circuits.spice.runner import (
    NgspiceSession,
    bandwidths,
    operating_points,
    transient,
)

pytestmark = pytest.mark.spice


@pytest.fixture(scope="module")
def session() -> Iterator[NgspiceSession]:
    with NgspiceSession(workers=1) as shared:
        yield shared


def stage(model: OpAmpModel, wiring: str, vcc: float = 15.0, vee: float = -15.0) -> tuple[str, Any]:
    """A one-op-amp subckt ``dut x y vcc vee``; ``wiring`` is 'inp inn' of the op-amp."""
    netlist = (
        f"{model.subckt_text()}.subckt dut x y vcc vee\n"
        f"x1 {wiring} y vcc vee {model.name}\n.ends dut\n"
    )
    volts = {"units": "V", "volts_per_unit": 1.0, "full_scale": 1.0}
    iface = Interface.from_document(
        {
            "subckt": "dut",
            "pins": ["x", "y", "vcc", "vee"],
            "inputs": {"x": volts},
            "outputs": {"y": volts},
            "supplies": {"vcc": vcc, "vee": vee},
        }
    )
    return netlist, iface


def test_preset_lookup_and_error_lists_names() -> None:
    assert OPAMP_NAMES == ("ideal", "tl07x", "opa2277", "opa2140", "opa2192", "opa2197")
    assert preset(" TL07X ").gbw_hz == 3e6
    with pytest.raises(SpecError, match="ideal, tl07x, opa2277, opa2140, opa2192, opa2197"):
        preset("lm741")


@pytest.mark.parametrize(
    "changes",
    [
        {"name": "Bad-name"},
        {"open_loop_gain": 0.0},
        {"headroom_low_v": -1.0},
        {"offset_v": math.nan},
    ],
)
def test_model_rejects_bad_parameters(changes: dict[str, Any]) -> None:
    fields = {
        "name": "x",
        "open_loop_gain": 1e5,
        "gbw_hz": 1e6,
        "slew_rate_v_per_s": 1e6,
        "headroom_high_v": 1.0,
        "headroom_low_v": 1.0,
    }
    with pytest.raises(ValueError, match="op-amp"):
        OpAmpModel(**{**fields, **changes})


@pytest.mark.parametrize("name", OPAMP_NAMES)
def test_subckt_text_is_a_deterministic_clamped_subcircuit(name: str) -> None:
    text = preset(name).subckt_text()
    lines = text.splitlines()
    model = preset(name)
    assert lines[0].startswith(f".subckt {model.name} inp inn out vcc vee params: vos=")
    assert lines[-1] == f".ends {model.name}"
    assert "limit(" not in text
    assert ("v(vcc)" in text and "v(vee)" in text) or (
        "vch ch vcc" in text and "vcl cl vee" in text
    )
    assert text == preset(name).subckt_text()


def test_diode_model_card() -> None:
    card = diode_model_text()
    assert card.startswith(".model d1n4148 d(") and "bv=100" in card and "is=2.7e-09" in card
    with pytest.raises(ValueError, match="diode model name"):
        diode_model_text(replace(D1N4148, key="1n4148"))


@pytest.mark.parametrize("name", OPAMP_NAMES)
def test_open_loop_gain_and_offset(name: str, session: NgspiceSession) -> None:
    model = preset(name)
    netlist, iface = stage(model, "x 0")
    dx = 3.0 / model.open_loop_gain
    x = np.array([-dx, dx]) - model.offset_v
    y = operating_points(netlist, iface, {"x": x}, session=session)["y"]
    assert (y[1] - y[0]) / (2 * dx) == pytest.approx(model.open_loop_gain, rel=0.01)
    follower, iface = stage(model, "x y")
    y0 = operating_points(follower, iface, {"x": [0.0]}, session=session)["y"][0]
    assert y0 == pytest.approx(model.offset_v, rel=1e-3, abs=1e-6)


@pytest.mark.parametrize("name", ["tl07x", "opa2277"])
def test_follower_bandwidth_is_the_gbw(name: str, session: NgspiceSession) -> None:
    model = preset(name)
    netlist, iface = stage(model, "x y")
    corner = bandwidths(netlist, iface, {"x": 0.0}, "x", session=session)["y"]
    assert corner == pytest.approx(model.gbw_hz, rel=0.05)


@pytest.mark.parametrize("name", ["tl07x", "opa2277"])
def test_slew_rate(name: str, session: NgspiceSession) -> None:
    model = preset(name)
    netlist, iface = stage(model, "x y")
    t_stop = 4.0 * 5.0 / model.slew_rate_v_per_s  # a 5 V step takes a quarter of it
    time_s = np.array([0.0, 0.05 * t_stop, 0.05 * t_stop + 1e-9, t_stop])
    t, out = transient(
        netlist,
        iface,
        time_s,
        {"x": np.array([0.0, 0.0, 5.0, 5.0])},
        t_stop_s=t_stop,
        max_step_s=t_stop / 2000,
        session=session,
    )
    slope = np.diff(out["y"]) / np.diff(t)
    assert slope.max() == pytest.approx(model.slew_rate_v_per_s, rel=0.05)
    assert out["y"][-1] == pytest.approx(5.0, abs=0.01)


@pytest.mark.parametrize("name", OPAMP_NAMES)
def test_output_clamp_follows_the_supply_pins(name: str, session: NgspiceSession) -> None:
    model = preset(name)
    netlist, iface = stage(model, "x 0", vcc=12.0, vee=-5.0)
    y = operating_points(netlist, iface, {"x": [-1.0, 1.0]}, session=session)["y"]
    assert y[0] == pytest.approx(-5.0 + model.headroom_low_v, abs=0.02)
    assert y[1] == pytest.approx(12.0 - model.headroom_high_v, abs=0.02)
