"""The public entry: ``derive(structure) -> Resolver`` and the Resolver itself."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from resolver_circuits.core.evaluate import Program, compile_program, evaluate
from resolver_circuits.core.ir import Cost, Node, Output
from resolver_circuits.core.reduction import Reducer, cost_of, outputs_of
from resolver_circuits.core.render import render
from resolver_circuits.core.search import best_tree
from resolver_circuits.core.structure import Block, Structure
from resolver_circuits.core.trees import Tree, format_tree, parse_tree
from resolver_circuits.errors import SpecError

TreeChoice = str | Tree | Sequence[str | Tree] | None


@dataclass(frozen=True)
class Resolver:
    """A torque resolver: one tree per block, its node equations, outputs and circuit cost.

    Attributes:
        structure: the structure it resolves.
        trees: one tree per block of the structure.
        nodes: node equations in evaluation order (children first).
        outputs: one weighted sum per tendon.
        cost: the circuit cost the tree search minimised (``ir.Cost``).
        trees_compared: how many trees (or merges) the search scored; 0 when the tree was forced.
    """

    structure: Structure
    trees: tuple[Tree, ...]
    nodes: tuple[Node, ...]
    outputs: tuple[Output, ...]
    cost: Cost
    trees_compared: int = 0
    program: Program = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        program = compile_program(self.structure.radii, self.nodes, self.outputs)
        object.__setattr__(self, "program", program)

    def tensions(self, tau: Any, bias: Any = 0.0) -> np.ndarray:
        """Minimum tendon forces (N) for joint torques (N*m), plus ``bias * h``.

        Args:
            tau: joint torques, shape (n,) or (N, n), in the structure's joint order.
            bias: pretension delta in newtons (the paper's delta_3), >= 0: one value, or one
                per sample (shape (N,)) for (N, n) torques.

        Returns:
            Tendon forces of shape (n+1,) or (N, n+1) (one column per tendon).

        Raises:
            InputError: wrong shape, non-finite torques or negative bias.
        """
        return evaluate(self.program, tau, bias)

    @property
    def tree_text(self) -> str:
        """The trees with tendon names, blocks separated by ``;``."""
        return "; ".join(format_tree(t, self.structure.tendons) for t in self.trees)

    def equations(self, fmt: str = "text", inline: bool = False) -> str:
        """The resolver written the way the paper writes it.

        Args:
            fmt: ``text``, ``markdown``, ``latex`` or ``json``.
            inline: substitute node arguments into the tendon equations (the paper's style for
                small trees) instead of naming them x1, x2, ...
        """
        return render(self, fmt, inline)


#: Resolvers kept by ``derive`` (a pure function of structure and tree): a build, the part
#: choice's candidates and a test module all derive the same structure's resolver once.
DERIVED_KEPT = 64


def derive(structure: Structure, tree: TreeChoice = None) -> Resolver:
    """Derive the torque resolver of a structure (kept for repeated calls).

    Args:
        structure: a validated structure.
        tree: force the tree instead of searching: ``"((1,2),(3,4))"`` (1-based tendon numbers or
            names), a ``Tree``, or one of those per block (a string may separate blocks by ``;``).

    Returns:
        The resolver of least circuit cost (or of the forced tree).

    Raises:
        SpecError: the forced tree does not cover the structure's blocks.
    """
    if tree is None or isinstance(tree, str):
        return _derive_kept(structure, tree)
    return _derive(structure, tree)


@lru_cache(maxsize=DERIVED_KEPT)
def _derive_kept(structure: Structure, tree: str | None) -> Resolver:
    return _derive(structure, tree)


def _derive(structure: Structure, tree: TreeChoice) -> Resolver:
    chosen = _forced_trees(structure, tree) if tree is not None else None
    trees: list[Tree] = []
    nodes: list[Node] = []
    outputs: list[Output] = []
    costs: list[Cost] = []
    compared = 0
    offset = 0
    for k, block in enumerate(structure.blocks):
        if chosen is None:
            block_tree, _, count = best_tree(structure, block)
            compared += count
        else:
            block_tree = chosen[k]
        reducer = Reducer(structure, block, first_index=offset)
        resolved = reducer.resolve(block_tree)
        offset += len(resolved.nodes)
        trees.append(block_tree)
        nodes.extend(resolved.nodes)
        outputs.extend(outputs_of(structure, resolved))
        costs.append(cost_of(structure, resolved))
    outputs.sort(key=lambda o: o.tendon)
    return Resolver(structure, tuple(trees), tuple(nodes), tuple(outputs), _total(costs), compared)


def _forced_trees(structure: Structure, tree: TreeChoice) -> list[Tree]:
    if isinstance(tree, str):
        items: Sequence[str | Tree] = [t for t in tree.split(";") if t.strip()]
        if not items:
            raise SpecError("tree is empty; write nested pairs like ((1,2),(3,4))")
    elif isinstance(tree, Sequence):
        items = tree
    else:
        items = [tree]  # type: ignore[list-item]
    parsed = [parse_tree(t, structure.tendons) if isinstance(t, str) else t for t in items]
    by_block = []
    for block in structure.blocks:
        match = [t for t in parsed if t.tendons == frozenset(block.tendons)]
        if len(match) != 1:
            raise SpecError(f"tree must cover tendons {_names(structure, block)} exactly once")
        by_block.append(match[0])
    if len(parsed) != len(structure.blocks):
        raise SpecError(
            f"got {len(parsed)} trees for {len(structure.blocks)} blocks of the structure"
        )
    return by_block


def _names(structure: Structure, block: Block) -> str:
    return ", ".join(structure.tendons[j] for j in block.tendons)


def _total(costs: list[Cost]) -> Cost:
    return Cost(
        torque_terms=sum(c.torque_terms for c in costs),
        depth=max(c.depth for c in costs),
        resistors=sum(c.resistors for c in costs),
        gain_spread=max(c.gain_spread for c in costs),
        row_order=sum(c.row_order for c in costs),
        wide_terms=sum(c.wide_terms for c in costs),
    )
