"""Choosing the tree: the circuit-cost optimisation the compiler performs.

Every full binary tree over a block's tendons gives the same tension function (docs/theory.md,
section 3); trees differ in circuit cost (``ir.Cost``, compared field by field). Blocks of
up to ``EXHAUSTIVE_TENDONS`` tendons are searched exhaustively ((2m-3)!! trees: 105 for m = 5).
Larger blocks are built greedily into a balanced tree: depth (rectifiers in series) is what
grows error and latency with n, so each merge first keeps the tree shallow, then picks, as the
paper does by hand, the pair whose joint equation uses the fewest structure rows, then the fewest
terms and the smallest gain spread. A term far below its junction's largest (``Cost.wide_terms``)
costs parts, never feasibility: it ranks first in both.
"""

from __future__ import annotations

from itertools import combinations

from resolver_circuits.core.ir import Cost
from resolver_circuits.core.reduction import Reducer, Resolved, cost_of
from resolver_circuits.core.structure import Block, Structure
from resolver_circuits.core.trees import Leaf, Split, Tree, all_trees

EXHAUSTIVE_TENDONS = 5


def best_tree(structure: Structure, block: Block) -> tuple[Tree, Cost, int]:
    """The cheapest tree for one block, its cost and how many trees were compared."""
    reducer = Reducer(structure, block)
    if len(block.tendons) <= EXHAUSTIVE_TENDONS:
        return _exhaustive(structure, block, reducer)
    return _greedy(structure, block, reducer)


def _exhaustive(structure: Structure, block: Block, reducer: Reducer) -> tuple[Tree, Cost, int]:
    scored = [
        (cost_of(structure, reducer.resolve(tree)), tree) for tree in all_trees(block.tendons)
    ]
    cost, tree = min(scored, key=lambda pair: pair[0].key())
    return tree, cost, len(scored)


def _greedy(structure: Structure, block: Block, reducer: Reducer) -> tuple[Tree, Cost, int]:
    forest: list[Tree] = [Leaf(j) for j in block.tendons]
    compared = 0
    while len(forest) > 1:
        options = []
        for a, b in combinations(forest, 2):
            merged = Split(a, b)
            options.append((_merge_rank(reducer.resolve(merged), reducer, a, b), merged, a, b))
        compared += len(options)
        _, merged, a, b = min(options, key=lambda o: o[0])
        forest = [t for t in forest if t not in (a, b)] + [merged]
    tree = forest[0]
    return tree, cost_of(structure, reducer.resolve(tree)), compared


def _merge_rank(resolved: Resolved, reducer: Reducer, a: Tree, b: Tree) -> tuple[float, ...]:
    parts = reducer.resolve(a).tally + reducer.resolve(b).tally
    own = resolved.tally
    return (
        own.wide - parts.wide,
        resolved.depth,
        own.torque_terms - parts.torque_terms,
        own.argument_terms - parts.argument_terms,
        round(own.spread, 9),
        own.row_order - parts.row_order,
    )
