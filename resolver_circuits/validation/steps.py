"""Small-signal steps on each input of a board, in ngspice: the outputs' overshoot.

The circuit runs the AC macro-model of its family (``spice.ac_model``: second pole, input
capacitance, output impedance) with ``CABLE_F`` and the external load on every tendon output.
From the operating point of ``step_point`` (every rectifier conducting clearly, so no stage
sits in its dead zone), one input at a time steps by
``STEP_V`` (small enough for the input stage to stay linear at the slew rates listed) and
each tendon output whose level moves by more than ``MIN_CHANGE_V`` reports its overshoot:
the largest excursion past its final value, in % of its change.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from resolver_circuits.circuit.ideal.nominal import evaluate_circuit
from resolver_circuits.circuit.model import Circuit, Role
from resolver_circuits.circuit.passes.loop_model import CABLE_F
from resolver_circuits.parts.opamps import opamp
from resolver_circuits.spice.ac_model import ac_model
from resolver_circuits.spice.netlist import write_netlist
from resolver_circuits.spice.runner import NgspiceSession, transient
from resolver_circuits.spice.testbench import Fixture
from resolver_circuits.validation.stability import candidate_points, operating_points

STEP_V = 0.05
MIN_CHANGE_V = 2e-3
STEP_AT_S = 2e-6
T_STOP_S = 30e-6
MAX_STEP_S = 5e-9
OVERSHOOT_GOAL_PCT = 10.0


@dataclass(frozen=True, slots=True)
class StepOvershoot:
    """One output's response to a step on one input."""

    input_pin: str
    output_pin: str
    change_v: float
    overshoot_pct: float
    excursion_pct_fs: float = 0.0
    """The same excursion past the final value in % of the output's full scale: where paths
    of opposite sign meet at an output, a small net change can show a large overshoot that
    is only their different delays."""


def step_overshoots(circuit: Circuit, session: NgspiceSession) -> tuple[StepOvershoot, ...]:
    """Step every input in turn and measure every tendon output's overshoot.

    Raises:
        ValueError: the circuit's op-amp has no AC figures (the ideal model).
        SimulationError: an ngspice run failed.
    """
    netlist = write_netlist(circuit, model=ac_model(opamp(circuit.options.opamp)))
    iface = circuit.interface
    outputs = tuple(p.name for p in iface.force_pins)
    fixture = Fixture(load_ohm=circuit.options.load_ohm, load_f=CABLE_F, loaded=outputs)
    levels = step_point(circuit)
    times = np.array([0.0, STEP_AT_S, STEP_AT_S + 1e-9, T_STOP_S])
    found = []
    for pin in iface.input_names:
        inputs = {p: np.full(4, v) for p, v in levels.items()}
        inputs[pin] = inputs[pin] + np.array([0.0, 0.0, STEP_V, STEP_V])
        t, out = transient(
            netlist, iface, times, inputs, T_STOP_S, MAX_STEP_S, session=session, fixture=fixture
        )
        for output in iface.force_pins:
            found += _overshoot(pin, output.name, (t, out[output.name]), output.full_scale_v)
    return tuple(found)


def step_point(circuit: Circuit) -> dict[str, float]:
    """The seeded candidate point (``validation.stability.candidate_points``) at which every
    rectifier conducts most clearly: the largest smallest |branch| over the rectifiers, so no
    stage sits in its dead zone (both diodes off, its op-amp open-loop) under the small step.
    A circuit without rectifiers gets the first stability point."""
    nodes = circuit.stages_of(Role.NODE)
    if not nodes:
        return next(iter(operating_points(circuit).values()))
    pins = candidate_points(circuit)
    volts = evaluate_circuit(circuit, pins)
    clearest = np.min(
        [np.maximum(np.abs(volts[s.outputs[1]]), np.abs(volts[s.outputs[2]])) for s in nodes],
        axis=0,
    )
    k = int(np.argmax(clearest))
    return {p: float(v[k]) for p, v in pins.items()}


def _overshoot(
    pin: str,
    name: str,
    response: tuple[np.ndarray, np.ndarray],
    full_scale_v: float,
) -> list[StepOvershoot]:
    t, v = response
    before = float(np.mean(v[t < STEP_AT_S * 0.9]))
    final = float(np.mean(v[t > 0.8 * T_STOP_S]))
    change = final - before
    if abs(change) < MIN_CHANGE_V:
        return []
    after = v[t > STEP_AT_S]
    excursion = max(float(np.max((after - final) * np.sign(change))), 0.0)
    overshoot = 100.0 * excursion / abs(change)
    return [StepOvershoot(pin, name, change, overshoot, 100.0 * excursion / full_scale_v)]
