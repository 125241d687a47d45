"""``replay``: a recorded torque log through the circuit in ngspice, against the digital resolver.

The log's torques and bias become input volts (``Interface.input_volts``), linear between
samples; the log is cut into segments of ``SEGMENT_SAMPLES`` that run as separate transients,
two at a time (``spice.segments``: ``pwl`` inputs, so ngspice computes a point on every
sample), which keeps memory bounded and uses both cores. At every sample each ``f_<tendon>``
output is compared with the digital resolver's force for the same torques and bias, in % of
the output's full scale (``SignalPin.error_pct_fs``).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from resolver_circuits.circuit.ideal.behavioral import NetlistBundle
from resolver_circuits.circuit.interface import BIAS_PIN, Interface, SignalPin
from resolver_circuits.core.resolver import derive
from resolver_circuits.errors import InputError
from resolver_circuits.spec import Spec
from resolver_circuits.spice.segments import Segment, SegmentResult, run_segments
from resolver_circuits.spice.session import NgspiceSession
from resolver_circuits.validation.circuit_loop import check_pins
from resolver_circuits.validation.torque_log import TorqueLog

FloatArray = NDArray[np.float64]
SEGMENT_SAMPLES = 500
WORKERS = 2
WORST_MOMENTS = 5


@dataclass(frozen=True, slots=True)
class Moment:
    """One of the worst samples: where the circuit is furthest from the digital resolver."""

    t_s: float
    pin: str
    error_pct_fs: float
    circuit_N: float
    digital_N: float


@dataclass(frozen=True)
class Replay:
    """A replayed log: both outputs at every sample and their difference.

    Attributes:
        spec_name: the spec the circuit serves.
        label: which circuit (a model name or a netlist path).
        log: the replayed log.
        pins: the ``f_<tendon>`` output pins, in tendon order.
        circuit_n: the circuit's forces, (N, m).
        digital_n: the digital resolver's forces, (N, m).
        error_pct: circuit minus digital, % of each output's full scale, (N, m).
        spice_points: ngspice time points over all segments.
        segments: how many transients the log was cut into.
        runtime_s: wall time of the ngspice runs.
    """

    spec_name: str
    label: str
    log: TorqueLog
    pins: tuple[SignalPin, ...]
    circuit_n: FloatArray
    digital_n: FloatArray
    error_pct: FloatArray
    spice_points: int
    segments: int
    runtime_s: float

    @property
    def max_error_pct_fs(self) -> float:
        return float(np.max(np.abs(self.error_pct)))

    @property
    def rms_error_pct_fs(self) -> float:
        return float(np.sqrt(np.mean(self.error_pct**2)))

    def worst(self, count: int = WORST_MOMENTS) -> tuple[Moment, ...]:
        """The ``count`` worst moments: samples with the largest error (their worst output),
        each at least 1/50 of the log's duration from the others, so they are distinct."""
        per_sample = np.max(np.abs(self.error_pct), axis=1)
        t = self.log.t_s
        apart = (t[-1] - t[0]) / 50.0
        chosen: list[int] = []
        for k in np.argsort(-per_sample, kind="stable"):
            if all(abs(t[k] - t[c]) >= apart for c in chosen):
                chosen.append(int(k))
            if len(chosen) == count:
                break
        moments = []
        for k in chosen:
            i = int(np.argmax(np.abs(self.error_pct[k])))
            moments.append(
                Moment(
                    float(self.log.t_s[k]),
                    self.pins[i].name,
                    float(self.error_pct[k, i]),
                    float(self.circuit_n[k, i]),
                    float(self.digital_n[k, i]),
                )
            )
        return tuple(moments)


def check_full_scale(log: TorqueLog, interface: Interface) -> None:
    """Every torque and bias of the log within the circuit's input full scale.

    Raises:
        InputError: the first sample beyond it, named.
    """
    pins = interface.torque_pins
    for j, pin in enumerate(pins):
        beyond = np.flatnonzero(np.abs(log.tau_nm[:, j]) > pin.full_scale * (1 + 1e-12))
        if len(beyond):
            k = int(beyond[0])
            raise InputError(
                f"{log.source}: {log.columns[j]} = {float(log.tau_nm[k, j])!r} N*m at t = "
                f"{float(log.t_s[k])!r} s is beyond the circuit's full scale "
                f"{pin.full_scale:g} N*m (the spec's max_torque); scale the log or build for a "
                "larger max_torque"
            )
    bias = interface.input(BIAS_PIN)
    if float(np.max(log.bias_n)) > bias.full_scale * (1 + 1e-12):
        raise InputError(
            f"{log.source}: bias {float(np.max(log.bias_n))!r} N is beyond the circuit's bias "
            f"full scale {bias.full_scale:g} N; lower it or set circuit.max_bias_n in the spec"
        )


def _bounds(samples: int) -> list[tuple[int, int]]:
    starts = list(range(0, samples, SEGMENT_SAMPLES))
    bounds = [(a, min(a + SEGMENT_SAMPLES, samples)) for a in starts]
    if len(bounds) > 1 and bounds[-1][1] - bounds[-1][0] < 2:
        (a, _), (_, b) = bounds[-2], bounds.pop()
        bounds[-1] = (a, b)
    return bounds


def digital_forces(spec: Spec, log: TorqueLog) -> FloatArray:
    """The digital resolver's forces for the log's torques and per-sample bias, (N, m).

    The resolver adds ``bias x h`` linearly, so the bias column is read once and scaled.
    """
    resolver = derive(spec.structure)
    zero = np.zeros(spec.structure.n_joints)
    column = resolver.tensions(zero, 1.0) - resolver.tensions(zero, 0.0)
    forces: FloatArray = resolver.tensions(log.tau_nm, 0.0) + log.bias_n[:, None] * column
    return forces


def _simulate(
    bundle: NetlistBundle, log: TorqueLog, progress: Callable[[int], None] | None
) -> tuple[FloatArray, int, int]:
    """All output volts at the log's samples, (N, outputs); ngspice points; segments."""
    iface = bundle.interface
    volts = iface.input_volts(log.tau_nm, log.bias_n)
    inputs = np.column_stack([volts[p] for p in iface.input_names])
    outputs = np.zeros((len(log.t_s), len(iface.output_names)))
    bounds = _bounds(len(log.t_s))
    placed = {"segment": 0, "points": 0}

    def segments() -> Iterator[Segment]:
        for a, b in bounds:
            yield Segment(log.t_s[a:b] - log.t_s[a], inputs[a:b])

    def done(_: Segment, result: SegmentResult) -> None:
        a, b = bounds[placed["segment"]]
        outputs[a:b] = result.outputs_v
        placed["segment"] += 1
        placed["points"] += result.points
        if progress is not None:
            progress(b - a)

    with NgspiceSession(workers=WORKERS, timeout_s=600.0) as session:
        run_segments(bundle.netlist, iface, segments(), session, WORKERS, done)
    return outputs, placed["points"], len(bounds)


def replay(
    spec: Spec,
    circuit: tuple[str, NetlistBundle],
    log: TorqueLog,
    progress: Callable[[int], None] | None = None,
) -> Replay:
    """Drive the circuit with a torque log in ngspice and compare with the digital resolver.

    Args:
        spec: the spec the circuit was built from.
        circuit: (label, subcircuit honouring the pin contract).
        log: the torque log (its joints the spec's).
        progress: called with the number of samples each finished segment covered.

    Raises:
        InputError: torques or bias beyond the circuit's full scale.
        CircuitError: the circuit's pins do not fit the spec.
        SimulationError: ngspice failed.
    """
    label, bundle = circuit
    iface = bundle.interface
    check_pins(iface, spec.structure)
    check_full_scale(log, iface)
    digital = digital_forces(spec, log)
    start = time.perf_counter()
    outputs, points, segments = _simulate(bundle, log, progress)
    runtime = time.perf_counter() - start
    pins = iface.force_pins
    volts = [outputs[:, iface.output_names.index(p.name)] for p in pins]
    circuit_n = np.column_stack([v / p.volts_per_unit for v, p in zip(volts, pins, strict=True)])
    error = np.column_stack(
        [p.error_pct_fs(v, digital[:, i]) for i, (v, p) in enumerate(zip(volts, pins, strict=True))]
    )
    return Replay(spec.name, label, log, pins, circuit_n, digital, error, points, segments, runtime)
