"""The compile chain: a spec's structure, torque box, motors and options -> a checked circuit.

Read top to bottom, this module is every step from a structure to a board's circuit (cvxpy's
``Chain`` of ``Reduction``s is the model):

1. ``core.resolver.derive``: the resolver (tree, nodes, outputs).
2. ``circuit.realisation.lower.design``: the polarity plan, the scaling and the spread techniques.
3. ``circuit.realisation.lower.lower``: the values (E-series, series pairs, T-networks), parts and
   packages.
4. ``PART_PASSES`` (``Pass``es ``Circuit -> Circuit`` that change parts): input buffers, then
   an isolation resistor inside every tendon output's loop, then loads within the parts'
   guarantees.
5. ``STABILITY_PASSES``: the feedback capacitors (and isolation resistors) that give every
   stage 60 deg of phase margin with its cable (``circuit.passes.compensation``; it may bring
   a junction down a decade, every ratio kept, where its capacitors would cost too much at
   1 kHz). They change nothing at DC, so they run once, on the values step 3 and 4 chose.
6. ``INTERFACE_PASSES``: each input's source-impedance limit on the interface.

Steps 3 and 4 repeat while E-series rounding alone exceeds the nominal budget
(``nominal_budget_pct_fs``), with the series-pair threshold halved each time; the attempt with
the smallest nominal error is kept. Writers (netlist, KiCad, drawings, BOM, documents) read the
resulting ``Build``; none of them runs a part of this chain again.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Protocol

import numpy as np

from resolver_circuits.circuit.budget import nominal_budget_pct_fs
from resolver_circuits.circuit.ideal.nominal import NominalError, nominal_error, tolerance_error
from resolver_circuits.circuit.model import Circuit
from resolver_circuits.circuit.options import CircuitOptions
from resolver_circuits.circuit.passes.buffers import add_input_buffers
from resolver_circuits.circuit.passes.compensation import compensate_in_chain
from resolver_circuits.circuit.passes.isolation import isolate_outputs
from resolver_circuits.circuit.passes.loads import OutputLoad, output_loads, relieve_loads
from resolver_circuits.circuit.passes.source_impedance import source_limits
from resolver_circuits.circuit.realisation.lower import Design, design, lower
from resolver_circuits.core.motors import Motors
from resolver_circuits.core.resolver import Resolver, derive
from resolver_circuits.core.structure import Structure

NOMINAL_POINTS = 4000
TIGHTENINGS = 6
TOLERANCE_POINTS = 400
TOLERANCE_DRAWS = 200


class Target(Protocol):
    """What the compiler reads of a spec (``spec.Spec`` is one)."""

    @property
    def structure(self) -> Structure: ...

    @property
    def max_torque_nm(self) -> tuple[float, ...]: ...

    @property
    def motors(self) -> Motors | None: ...

    @property
    def circuit(self) -> CircuitOptions: ...


@dataclass(frozen=True, slots=True)
class Request:
    """What one build was asked for: the structure, its torque box, motors and options."""

    structure: Structure
    max_torque_nm: tuple[float, ...]
    motors: Motors | None = None
    options: CircuitOptions = field(default_factory=CircuitOptions)

    @property
    def name(self) -> str:
        return self.structure.name


@dataclass(frozen=True, slots=True)
class Pass:
    """One named pass over a lowered circuit: ``apply`` when ``accepts`` (cvxpy's Reduction)."""

    name: str
    apply: Callable[[Circuit], Circuit]
    accepts: Callable[[Circuit], bool] = lambda _: True


def _relieve_loads(circuit: Circuit) -> Circuit:
    return relieve_loads(circuit, circuit.options.load_ohm)


def _with_source_limits(circuit: Circuit) -> Circuit:
    limits = source_limits(circuit, circuit.options.error_goal_pct_fs)
    return replace(circuit, interface=circuit.interface.with_source_limits(limits))


PART_PASSES = (
    Pass("input buffers", add_input_buffers, lambda c: c.options.input_buffers),
    Pass("output isolation", isolate_outputs),
    Pass("loads", _relieve_loads),
)
STABILITY_PASSES = (Pass("compensation", compensate_in_chain),)
INTERFACE_PASSES = (Pass("source limits", _with_source_limits),)
LOWERING_STEPS = ("design", "values")


def run_passes(passes: tuple[Pass, ...], circuit: Circuit) -> tuple[Circuit, tuple[str, ...]]:
    """Apply every pass that accepts the circuit, in order; the names of those that ran."""
    ran = []
    for p in passes:
        if p.accepts(circuit):
            circuit = p.apply(circuit)
            ran.append(p.name)
    return circuit, tuple(ran)


@dataclass(frozen=True)
class Build:
    """Everything the compile chain produces, as data; every output file is written from it.

    Attributes:
        request: what was asked for.
        resolver: the derived resolver.
        circuit: the circuit after every pass.
        nominal: the E-series design error over seeded torques (ideal parts).
        tolerance_p95_pct_fs: the 95th percentile of the max error with resistors drawn within
            their tolerance (ideal op-amps).
        passes: the steps and passes that ran, in order.
    """

    request: Request
    resolver: Resolver
    circuit: Circuit
    nominal: NominalError
    tolerance_p95_pct_fs: float
    passes: tuple[str, ...] = ()

    @property
    def name(self) -> str:
        return self.request.name

    @property
    def loads(self) -> tuple[OutputLoad, ...]:
        """Every op-amp output's load and guarantee, with the external load on the outputs."""
        return output_loads(self.circuit, self.circuit.options.load_ohm)

    @property
    def netlist_name(self) -> str:
        return self.circuit.interface.file


def build(
    target: Target | Request, tree: str | None = None, options: CircuitOptions | None = None
) -> Build:
    """Run the compile chain on a spec (or a ``Request``), with ``options`` replacing its own.

    Raises:
        StructureError: the structure cannot be served.
        CircuitError: no plan, scaling or value realisation fits; the message names the stage.
    """
    request = _request(target, options)
    resolver = derive(request.structure, tree=tree)
    designed = design(resolver, request.max_torque_nm, request.options)
    inputs = _nominal_inputs(request, resolver, designed.scaling.max_bias_n)
    circuit, nominal, part_passes = _realise(resolver, request, designed, inputs)
    circuit, stability_passes = run_passes(STABILITY_PASSES, circuit)
    circuit, final_passes = run_passes(INTERFACE_PASSES, circuit)
    forces, tau, bias = (x[:TOLERANCE_POINTS] for x in inputs)
    tolerance = circuit.options.resistor_tolerance_pct / 100.0
    spread = tolerance_error(circuit, forces, tau, bias, tolerance, trials=TOLERANCE_DRAWS)
    passes = (*LOWERING_STEPS, *part_passes, *stability_passes, *final_passes)
    return Build(request, resolver, circuit, nominal, spread, passes)


def _request(target: Target | Request, options: CircuitOptions | None) -> Request:
    if isinstance(target, Request):
        return target if options is None else replace(target, options=options)
    chosen = target.circuit if options is None else options
    return Request(target.structure, target.max_torque_nm, target.motors, chosen)


Inputs = tuple[np.ndarray, np.ndarray, np.ndarray]


def _realise(
    resolver: Resolver, request: Request, designed: Design, inputs: Inputs
) -> tuple[Circuit, NominalError, tuple[str, ...]]:
    """Values and part passes, tightened while the nominal error exceeds its budget."""
    options = request.options
    budget = nominal_budget_pct_fs(options.error_goal_pct_fs)
    found: list[tuple[float, int, Circuit, NominalError, tuple[str, ...]]] = []
    for attempt in range(TIGHTENINGS):
        lowered = lower(resolver, options, request.motors, designed)
        circuit, ran = run_passes(PART_PASSES, lowered)
        nominal = nominal_error(circuit, *inputs)
        found.append((nominal.max_pct_fs, attempt, circuit, nominal, ran))
        if nominal.max_pct_fs <= budget or not options.series_pairs:
            break
        options = replace(options, pair_threshold=options.pair_threshold / 2)
    _, _, chosen, nominal, ran = min(found, key=lambda f: f[:2])
    return chosen, nominal, ran


def _nominal_inputs(request: Request, resolver: Resolver, max_bias_n: float) -> Inputs:
    """Reference forces, torques and biases of the nominal-error points (seeded)."""
    rng = np.random.default_rng(0)
    box = np.array(request.max_torque_nm)
    tau = rng.uniform(-1.0, 1.0, (NOMINAL_POINTS, request.structure.n_joints)) * box
    bias = rng.uniform(0.0, max_bias_n, NOMINAL_POINTS)
    forces = resolver.tensions(tau, bias)
    return forces, tau, bias
