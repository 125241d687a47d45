"""Polarity planning of the default (folded) lowering: one rectifier op-amp per tree node.

A node may compute ``u = +x`` or ``u = -x``; its branches then supply ``-O+(u)`` and
``+O-(u)``, together ``-u``, a linear signal, so a node hands ``-x`` to later stages without
an inverter (``O+(x) - O-(x) = x``), and ``|x| = O+(x) + O-(x)`` is formed inside the
summing junction of each node that needs it. Nodes are planned in evaluation order; a node
that cannot be fed yet waits for the others. Only when nothing else helps is an inverter
added, of a torque input or of a rectifier branch (``+O+(u)``, ``-O-(u)``): each waiting
junction is offered every candidate at a heavy penalty and takes only what it cannot do
without; the smallest such set is added. Output summers compute ``-sum(inputs)``, so they
need ``-delta``: the bias always costs one inverter. Then each node's sign is flipped in turn
and kept when the whole plan gets cheaper (fewer op-amps, then fewer resistors), and
``circuit.planning.cancellation`` adds the inverters that accuracy needs. Every inverter carries its
reason (``Plan.reasons``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from resolver_circuits.circuit.model import Role
from resolver_circuits.circuit.planning.bounds import Bounds
from resolver_circuits.circuit.planning.cancellation import accuracy_inverters, unused_inverters
from resolver_circuits.circuit.planning.plan import (
    Junction,
    Plan,
    Weighted,
    pins_of,
    solve_junction,
)
from resolver_circuits.circuit.planning.signals import Basis
from resolver_circuits.circuit.planning.sources import Source, SourceKind, source_net
from resolver_circuits.core.resolver import Resolver
from resolver_circuits.errors import CircuitError

FLIP_PASSES = 1


@dataclass
class _Solutions:
    """``solve_junction`` for one ``plan``: the trial plans ask many of the same questions
    (same target, same sources), each is solved once."""

    basis: Basis
    bounds: Bounds
    memo: dict[tuple[bytes, tuple[Source, ...], frozenset[Source]], Weighted | None] = field(
        default_factory=dict
    )

    def solve(
        self, target: np.ndarray, sources: list[Source], penalised: frozenset[Source] = frozenset()
    ) -> Weighted | None:
        key = (np.asarray(target, dtype=float).tobytes(), tuple(sources), penalised)
        if key not in self.memo:
            self.memo[key] = solve_junction(self.basis, target, sources, self.bounds, penalised)
        return self.memo[key]


@dataclass
class _State:
    """A plan under construction (local to one planning run)."""

    resolver: Resolver
    basis: Basis
    bounds: Bounds
    forced: dict[int, int]
    solutions: _Solutions
    sources: list[Source] = field(default_factory=list)
    junctions: list[Junction] = field(default_factory=list)
    inverters: list[Junction] = field(default_factory=list)
    reasons: dict[str, str] = field(default_factory=dict)

    def add_inverter(self, inverted: Source, reason: str) -> None:
        name = f"INV_{source_net(self.resolver.structure, inverted.plain())}"
        self.reasons[name] = reason
        junction = Junction(
            Role.INVERTER, name, len(self.inverters), -1, ((inverted.plain(), 1.0),), (inverted,)
        )
        if inverted.plain().kind.is_pin:
            self.inverters.append(junction)
        else:
            self.junctions.append(junction)
        self.sources.append(inverted)

    def plan(self) -> Plan:
        return Plan(tuple(self.inverters + self.junctions), tuple(self.reasons.items()))


def plan(resolver: Resolver, basis: Basis, bounds: Bounds) -> Plan:
    """Plan every junction of the default lowering (see the module docstring).

    Raises:
        CircuitError: a junction cannot be fed even with inverted inputs and branches.
    """
    solutions = _Solutions(basis, bounds)
    best = _plan_with(resolver, solutions, {})
    forced = {j.index: j.sigma for j in best.junctions if j.role is Role.NODE}
    for _ in range(FLIP_PASSES if len(best.inverters) > 1 else 0):
        improved = False
        for node in sorted(forced):
            trial_forced = {**forced, node: -forced[node]}
            try:
                trial = _plan_with(resolver, solutions, trial_forced)
            except CircuitError:
                continue
            if (trial.opamps, trial.resistors) < (best.opamps, best.resistors):
                best, forced, improved = trial, trial_forced, True
        if not improved:
            break
    best, reasons = accuracy_inverters(resolver, basis, bounds, best)
    best = unused_inverters(Plan(best.junctions, best.reasons + reasons))
    return best


def _plan_with(resolver: Resolver, solutions: _Solutions, forced: dict[int, int]) -> Plan:
    basis = solutions.basis
    state = _State(
        resolver, basis, solutions.bounds, forced, solutions, pins_of(resolver.structure.n_joints)
    )
    pending = [node.index for node in resolver.nodes]
    while pending:
        if _plan_ready_nodes(state, pending):
            continue
        wanted = [(k, s) for k in pending for s in _signs(state, k)]
        added, chosen = _best_inverters(state, [basis.arguments[k] * s for k, s in wanted])
        if not added:
            raise CircuitError(
                f"no polarity plan feeds node x{pending[0] + 1}, even with inverted inputs and "
                "rectifier branches"
            )
        node = wanted[chosen][0]
        for inverted in added:
            state.add_inverter(inverted, f"needed: no plan feeds node x{node + 1} without it")
    _plan_outputs(state)
    return state.plan()


def _signs(state: _State, node: int) -> tuple[int, ...]:
    return (state.forced[node],) if node in state.forced else (1, -1)


def _plan_ready_nodes(state: _State, pending: list[int]) -> bool:
    """Plan every pending node that can be fed now; True if any was."""
    progress = False
    for node in list(pending):
        best: tuple[int, int, Weighted] | None = None
        for sigma in _signs(state, node):
            target = sigma * state.basis.arguments[node]
            inputs = state.solutions.solve(target, state.sources)
            if inputs is not None and (best is None or len(inputs) < best[0]):
                best = (len(inputs), sigma, inputs)
        if best is None:
            continue
        _, sigma, inputs = best
        branches = (
            Source(SourceKind.RECT_NEG, node, sigma),
            Source(SourceKind.RECT_POS, node, sigma),
        )
        state.junctions.append(Junction(Role.NODE, f"X{node + 1}", node, sigma, inputs, branches))
        state.sources.extend(branches)
        pending.remove(node)
        progress = True
    return progress


def _candidates(state: _State) -> list[Source]:
    """Inverters that could be added: of each torque input, and of each built branch."""
    options = [Source(SourceKind.TORQUE, j).inverted() for j in range(state.basis.n_joints)]
    options += [
        s.inverted() for s in state.sources if s.kind in (SourceKind.RECT_NEG, SourceKind.RECT_POS)
    ]
    return [s for s in options if s not in state.sources]


def _best_inverters(state: _State, targets: list[np.ndarray]) -> tuple[list[Source], int]:
    """The inverters to add, and the target they are for. Every candidate is offered at a
    heavy penalty, so each target takes only the inverters it cannot do without; the smallest
    such set wins (ties: the one the other targets need most). Else the fewest torque
    inverters that give one target every torque term it has. ([], -1): none helps."""
    candidates = _candidates(state)
    pool, penalised = [*state.sources, *candidates], frozenset(candidates)
    needs: list[tuple[tuple[Source, ...], int]] = []
    for position, target in enumerate(targets):
        inputs = state.solutions.solve(target, pool, penalised)
        used = tuple(s for s, _ in inputs or () if s in penalised)
        if used:
            needs.append((used, position))
    if needs:
        demand = {c: sum(c in used for used, _ in needs) for c in candidates}

        def rank(need: tuple[tuple[Source, ...], int]) -> tuple[int, int]:
            return (len(need[0]), -sum(demand[c] for c in need[0]))

        chosen, position = min(needs, key=rank)
        return list(chosen), position
    n = state.basis.n_joints
    options: list[tuple[list[Source], int]] = []
    for position, target in enumerate(targets):
        # Branches bring linear by-products of either sign: every torque term of the target.
        needed = [Source(SourceKind.INVERTED_TORQUE, j) for j in range(n) if abs(target[j]) > 1e-12]
        needed = [s for s in needed if s not in state.sources]
        if needed:
            options.append((needed, position))
    return min(options, key=lambda o: len(o[0])) if options else ([], -1)


def _plan_outputs(state: _State) -> None:
    bias = Source(SourceKind.BIAS, 0).inverted()
    if bias not in state.sources:
        state.add_inverter(bias, "needed: the outputs sum -delta")
    resolver, basis = state.resolver, state.basis
    targets = {o.tendon: -basis.of_terms(o.terms) for o in resolver.outputs}
    solved: dict[int, Weighted] = {}
    while True:
        for tendon, target in targets.items():
            if tendon not in solved:
                inputs = state.solutions.solve(target, state.sources)
                if inputs is not None:
                    solved[tendon] = inputs
        missing = [targets[t] for t in targets if t not in solved]
        if not missing:
            break
        added, _ = _best_inverters(state, missing)
        if not added:
            name = resolver.structure.tendons[next(t for t in targets if t not in solved)]
            raise CircuitError(
                f"no polarity plan feeds the output of tendon {name}, even with inverted "
                "inputs and rectifier branches"
            )
        for inverted in added:
            state.add_inverter(inverted, "needed: no plan feeds the outputs without it")
    for output in resolver.outputs:
        label = resolver.structure.tendons[output.tendon]
        force = Source(SourceKind.FORCE, output.tendon)
        state.junctions.append(
            Junction(Role.OUTPUT, f"F_{label}", output.tendon, 1, solved[output.tendon], (force,))
        )
