"""The error the compensation capacitors add at a frequency, once the common delay is aligned.

A capacitor ``C_f`` across a feedback resistor ``R_f`` makes that path ``1 / (1 + j w R_f
C_f)``: a delay of about ``R_f C_f``. A delay common to every path into an output is a pure
delay, which a motor driver does not see as error; their mismatch is. The bound propagates,
stage by stage from the input pins, three figures per net:

- ``slope``: a bound of ``|ds/dt| / w`` of the net's signal ``s`` for input sines of
  frequency ``f`` within their full scale (``sum |g_i| slope_i`` over a stage's inputs of gain
  ``g_i``; a rectifier passes at most its argument's slope; the pretension pin is a constant,
  slope 0);
- ``delay``: the reference delay the net is aligned to (the slope-weighted median of its
  inputs' delays plus the stage's own ``R_f C_f``, which minimises the bound below);
- ``deviation``: a bound of ``|s(t) - s_ideal(t - delay)|``: ``sum |g_i| (deviation_i + w
  slope_i |delay_i + R_f C_f - delay|)`` (a rectifier is 1-Lipschitz, so it passes its
  argument's deviation unchanged).

A tendon output's figure is its deviation in % of its full scale. Pure arithmetic on the
circuit model; ``circuit.passes.compensation`` checks it against the error goal.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from resolver_circuits.circuit.interface import BIAS_PIN
from resolver_circuits.circuit.model import Circuit, Role, Stage


@dataclass(frozen=True, slots=True)
class NetTiming:
    """One net's slope bound (V), reference delay (s) and deviation bound per unit of ``w``
    (V s)."""

    slope_v: float
    delay_s: float
    deviation_v: float


def _median(terms: list[tuple[float, float]]) -> float:
    """The weighted median of (weight, delay) terms (0 without weight)."""
    total = sum(w for w, _ in terms)
    if total <= 0:
        return 0.0
    running = 0.0
    for weight, delay in sorted(terms, key=lambda t: t[1]):
        running += weight
        if running >= total / 2:
            return delay
    return terms[-1][1]


def _branch(
    circuit: Circuit, stage: Stage, r_f: float, tau_s: float, nets: Mapping[str, NetTiming]
) -> NetTiming:
    terms, deviation = [], 0.0
    for source, group in zip(stage.sources, stage.inputs, strict=True):
        gain = r_f / circuit.input_ohm(group)
        held = nets[source]
        terms.append((gain * held.slope_v, held.delay_s + tau_s))
        deviation += gain * held.deviation_v
    delay = _median(terms)
    deviation += sum(w * abs(d - delay) for w, d in terms)
    return NetTiming(sum(w for w, _ in terms), delay, deviation)


def net_timings(circuit: Circuit, farads: Mapping[str, float]) -> dict[str, NetTiming]:
    """Every signal net's timing with ``farads`` (per stage, across each feedback group);
    deviations in volts per radian per second of the frequency (multiply by ``w``)."""
    iface = circuit.interface
    nets = {
        pin.name: NetTiming(0.0 if pin.name == BIAS_PIN else pin.full_scale_v, 0.0, 0.0)
        for pin in iface.inputs
    }
    for stage in circuit.stages:
        if stage.role is Role.BUFFER:
            nets[stage.outputs[0]] = nets[circuit.followed(stage)]
            continue
        farad = farads.get(stage.name, 0.0)
        for net, group in zip(stage.signal_outputs, stage.feedback, strict=True):
            r_f = sum(circuit.part(d).ohm for d in group)
            nets[net] = _branch(circuit, stage, r_f, r_f * farad, nets)
    return nets


def delay_error_pct_fs(
    circuit: Circuit, farads: Mapping[str, float], frequency_hz: float
) -> dict[str, float]:
    """Per tendon output, the bound of the error at ``frequency_hz`` (% of its full scale)."""
    nets = net_timings(circuit, farads)
    omega = 2.0 * math.pi * frequency_hz
    return {
        pin.name: 100.0 * omega * nets[pin.name].deviation_v / pin.full_scale_v
        for pin in circuit.interface.force_pins
        if pin.name in nets
    }
