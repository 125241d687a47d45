"""DC validation of a built circuit in ngspice (the edge: subprocesses), returning data only.

The points and their metrics are :mod:`resolver_circuits.validation.points`; errors are in %
of each output's full scale (``SignalPin.error_pct_fs``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from resolver_circuits.circuit.compile import Build
from resolver_circuits.circuit.interface import BIAS_PIN, Interface
from resolver_circuits.spice.models import dc_model
from resolver_circuits.spice.netlist import probe_nets, probed_interface, write_netlist
from resolver_circuits.spice.runner import NgspiceSession, bandwidths, operating_points, transient
from resolver_circuits.validation.points import DcMetrics, Points, dc_metrics, validation_points

SETTLE_FRACTION_FS = 1e-3
BANDWIDTH_POINTS = 4


@dataclass(frozen=True)
class Validation:
    """Waveform-free results of one validation: points, circuit and reference forces (N, m),
    the signed error at each point and output in % of full scale (N, m), and the metrics."""

    points: Points
    circuit_n: np.ndarray
    reference_n: np.ndarray
    errors_pct_fs: np.ndarray
    metrics: DcMetrics
    bandwidth_hz: dict[str, float]
    settling_s: dict[str, float]
    seconds: dict[str, float]


def validate(
    result: Build, count: int = 10_000, seed: int = 0, dynamics: bool = True
) -> Validation:
    """DC over the torque box (and, with ``dynamics``, bandwidth and step settling).

    The DC sweep runs the family's typical model in its DC form (``spice.models.dc_model``:
    the same operating points, fewer Newton steps); the bandwidth and settling transients run
    the shipped netlist's model, whose input stage limits the slew rate."""

    circuit = result.circuit
    netlist = write_netlist(circuit, probes=True)
    dc_netlist = write_netlist(circuit, probes=True, model=dc_model(circuit.family))
    iface = probed_interface(circuit)
    points = validation_points(
        result.resolver, result.request.max_torque_nm, circuit.max_bias_n, count, seed
    )
    started = time.perf_counter()
    with NgspiceSession(workers=2, timeout_s=600.0) as session:
        out = operating_points(
            dc_netlist, iface, iface.input_volts(points.tau, points.bias), session=session
        )
        dc_seconds = time.perf_counter() - started
        bandwidth, settling = ({}, {})
        if dynamics:
            bandwidth = _bandwidth(netlist, iface, session)
            settling = _settling(netlist, iface, session)
    forces = iface.force_pins
    measured = np.column_stack([out[p.name] / p.volts_per_unit for p in forces])
    reference = result.resolver.tensions(points.tau, points.bias)
    errors = {p.name: p.error_pct_fs(out[p.name], reference[:, k]) for k, p in enumerate(forces)}
    peak = max(
        float(np.max(np.abs(out[net]))) for net in (*probe_nets(circuit), *(p.name for p in forces))
    )
    metrics = dc_metrics(errors, measured, peak, circuit.supply_v - circuit.headroom_v)
    total = time.perf_counter() - started
    return Validation(
        points,
        measured,
        reference,
        np.column_stack(list(errors.values())),
        metrics,
        bandwidth,
        settling,
        {"dc": dc_seconds, "total": total},
    )


def _operating_levels(iface: Interface, fraction: np.ndarray) -> dict[str, float]:
    """Input pin volts at ``fraction`` of each torque's full scale and 20% of the bias's."""
    levels = {
        p.name: float(p.full_scale_v * f) for p, f in zip(iface.torque_pins, fraction, strict=True)
    }
    levels[BIAS_PIN] = 0.2 * iface.input(BIAS_PIN).full_scale_v
    return levels


def _bandwidth(netlist: str, iface: Interface, session: NgspiceSession) -> dict[str, float]:
    """Smallest -3 dB frequency of each tendon output over the torque inputs, at generic
    operating points (a few are tried: at one point an output may be held at zero)."""
    rng = np.random.default_rng(1)
    outputs = [p.name for p in iface.force_pins]
    torques = iface.torque_pins
    found: dict[str, float] = {}
    for _ in range(BANDWIDTH_POINTS):
        levels = _operating_levels(iface, rng.uniform(-0.8, 0.8, len(torques)))
        for pin in torques:
            corners = bandwidths(
                netlist, iface, levels, pin.name, f_start_hz=10.0, f_stop_hz=1e8, session=session
            )
            for out in outputs:
                if math.isfinite(corners[out]):
                    found[out] = min(found.get(out, math.inf), corners[out])
        if len(found) == len(outputs):
            break
    return found


def _settling(netlist: str, iface: Interface, session: NgspiceSession) -> dict[str, float]:
    """Time each output needs to stay within 0.1% of FS of its final value after a step."""
    rng = np.random.default_rng(2)
    n = len(iface.torque_pins)
    start = _operating_levels(iface, rng.uniform(-0.8, 0.8, n))
    stop = _operating_levels(iface, rng.uniform(-0.8, 0.8, n))
    t_step, t_stop = 5e-6, 200e-6
    times = np.array([0.0, t_step, t_step + 1e-9, t_stop])
    inputs = {pin: np.array([start[pin], start[pin], stop[pin], stop[pin]]) for pin in start}
    t, out = transient(netlist, iface, times, inputs, t_stop, 50e-9, session=session)
    settled: dict[str, float] = {}
    for pin in iface.force_pins:
        v = out[pin.name]
        band = SETTLE_FRACTION_FS * pin.full_scale_v
        outside = np.flatnonzero(np.abs(v - v[-1]) > band)
        settled[pin.name] = float(max(t[outside[-1]] - t_step, 0.0)) if len(outside) else 0.0
    return settled
