"""Resolving a tree: node equations, node arguments and tendon shares (docs/theory.md, section 2).

For a node over S = L u R with equation ``w.F = c.t`` and the children's shares P (from the
subtrees), ``F_L = P_L + d_L h_L`` and ``F_R = P_R + d_R h_R`` give
``(w_R.h_R) d_R + (w_L.h_L) d_L = c.t - w.P``. Orienting the node so that ``w_R.h_R = s > 0``
(then ``w_L.h_L = -s``), ``d_R - d_L = x / s`` with ``x = c.t - w.P``: the high group R gets
``O+(x) h_R / s`` and the low group L gets ``O-(x) h_L / s``.
"""

from __future__ import annotations

from dataclasses import dataclass

from resolver_circuits.core.equations import Equation, EquationFinder
from resolver_circuits.core.ir import (
    MAX_GAIN_SPREAD,
    BiasInput,
    Cost,
    Node,
    Output,
    Polarity,
    Rectified,
    Term,
    TorqueInput,
    combine,
)
from resolver_circuits.core.linalg import Scalar
from resolver_circuits.core.structure import Block, Structure
from resolver_circuits.core.trees import Leaf, Split, Tree

Shares = dict[int, tuple[Term, ...]]


@dataclass(frozen=True, slots=True)
class Tally:
    """Additive cost parts of a subtree (see ``Cost``)."""

    torque_terms: int = 0
    argument_terms: int = 0
    row_order: int = 0
    spread: float = 1.0
    wide: int = 0

    def __add__(self, other: Tally) -> Tally:
        return Tally(
            self.torque_terms + other.torque_terms,
            self.argument_terms + other.argument_terms,
            self.row_order + other.row_order,
            max(self.spread, other.spread),
            self.wide + other.wide,
        )


def tally_of(terms: tuple[Term, ...], scales: dict[int, float]) -> Tally:
    """The gain spread of one summing junction (largest over smallest |coefficient|) and its
    terms more than ``MAX_GAIN_SPREAD`` below the largest.

    Each rectifier term is measured with its node's argument scaled to unit torque coefficients
    (``scales``: max |c| per node), since the circuit is free to choose each argument's scale.
    """
    sizes = [
        abs(float(t.coefficient))
        * (scales[t.signal.node] if isinstance(t.signal, Rectified) else 1.0)
        for t in terms
    ]
    if not sizes:
        return Tally()
    largest = max(sizes)
    wide = sum(1 for x in sizes if x * MAX_GAIN_SPREAD < largest)
    return Tally(spread=largest / min(sizes), wide=wide)


@dataclass(frozen=True, slots=True)
class Resolved:
    """A resolved subtree: its nodes (evaluation order), tendon shares and cost tally."""

    nodes: tuple[Node, ...]
    shares: Shares
    tally: Tally
    depth: int


class Reducer:
    """Resolves subtrees of one structure, memoising each subtree (for the tree search)."""

    def __init__(self, structure: Structure, block: Block, first_index: int = 0) -> None:
        self.structure = structure
        self.block = block
        self._memo: dict[Tree, Resolved] = {}
        self._finder = EquationFinder(structure, block)
        self._equations: dict[tuple[frozenset[int], frozenset[int]], list[Equation]] = {}
        self._next_index = first_index
        self.scales: dict[int, float] = {}  # max |c| per node index, for gain spreads

    def resolve(self, tree: Tree) -> Resolved:
        """Resolve a subtree, children first; node indices follow creation order."""
        done = self._memo.get(tree)
        if done is not None:
            return done
        if isinstance(tree, Leaf):
            result = Resolved((), {tree.tendon: ()}, Tally(), 0)
        else:
            result = self._resolve_split(tree)
        self._memo[tree] = result
        return result

    def _resolve_split(self, tree: Split) -> Resolved:
        first, second = self.resolve(tree.first), self.resolve(tree.second)
        shares = {**first.shares, **second.shares}
        key = (tree.first.tendons, tree.second.tendons)
        if key not in self._equations:
            self._equations[key] = self._finder.candidates(*key)
        options = [self._node_for(tree, e, shares, first, second) for e in self._equations[key]]
        node, equation = min(options, key=lambda o: _node_rank(o[0], o[1]))
        self._next_index += 1
        gain = node.gain
        for polarity, group in ((Polarity.MINUS, node.low), (Polarity.PLUS, node.high)):
            for i in group:
                added = Term(gain * self.structure.h[i], Rectified(node.index, polarity))
                shares[i] = combine((*shares[i], added))
        own = Tally(len(equation.used_rows), len(node.argument), sum(equation.used_rows))
        self.scales[node.index] = max(abs(float(c)) for c in node.rows)
        tally = first.tally + second.tally + own + tally_of(node.argument, self.scales)
        nodes = (*first.nodes, *second.nodes, node)
        return Resolved(nodes, shares, tally, tree.depth)

    def _node_for(
        self, tree: Split, equation: Equation, shares: Shares, first: Resolved, second: Resolved
    ) -> tuple[Node, Equation]:
        s_first = self._finder.share(equation, tree.first.tendons)
        low, high = (tree.first, tree.second) if s_first < 0 else (tree.second, tree.first)
        s: Scalar = -s_first if s_first < 0 else s_first
        terms = [Term(c, TorqueInput(j)) for j, c in enumerate(equation.rows) if c != 0]
        for i, weight in enumerate(equation.weights):
            if weight != 0 and i in shares:
                terms.extend(Term(-weight * t.coefficient, t.signal) for t in shares[i])
        children = tuple(n.nodes[-1].index for n in (first, second) if n.nodes)
        node = Node(
            index=self._next_index,
            low=tuple(sorted(low.tendons)),
            high=tuple(sorted(high.tendons)),
            children=children,
            argument=combine(terms),
            weights=equation.weights,
            rows=equation.rows,
            gain=1 / s,
        )
        return node, equation


def _node_rank(node: Node, equation: Equation) -> tuple[int, float, tuple[int, ...]]:
    sizes = [abs(float(t.coefficient)) for t in node.argument]
    return (len(node.argument), max(sizes) / min(sizes), equation.used_rows)


def outputs_of(structure: Structure, resolved: Resolved) -> tuple[Output, ...]:
    """Tendon forces of a resolved block: shares plus ``h_i * delta``."""
    return tuple(
        Output(i, combine((*resolved.shares[i], Term(structure.h[i], BiasInput()))))
        for i in sorted(resolved.shares)
    )


def cost_of(structure: Structure, resolved: Resolved) -> Cost:
    """The circuit cost of one resolved block (see ``Cost``)."""
    outputs = outputs_of(structure, resolved)
    scales = {node.index: max(abs(float(c)) for c in node.rows) for node in resolved.nodes}
    tally = resolved.tally
    for output in outputs:
        tally = tally + tally_of(output.terms, scales)
    resistors = tally.argument_terms + sum(len(o.terms) for o in outputs)
    return Cost(
        tally.torque_terms, resolved.depth, resistors, tally.spread, tally.row_order, tally.wide
    )
