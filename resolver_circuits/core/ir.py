"""The resolver IR: a small immutable DAG of weighted sums and O+/O- rectifiers.

Node k computes its argument x_k as a weighted sum of torque inputs t_j = tau_j / r_j and of the
rectified arguments of earlier nodes; it yields O+(x_k) and O-(x_k). Each tendon force is a
weighted sum of rectifier outputs plus its share of the bias delta. The circuit lowering reads
exactly this; nothing downstream re-derives the math.
"""

from __future__ import annotations

import enum
from collections.abc import Iterable
from dataclasses import dataclass
from fractions import Fraction

from resolver_circuits.core.linalg import Scalar, Vector


class Polarity(enum.Enum):
    """Which half of x a rectifier passes: O+(x) = max(x, 0) or O-(x) = max(-x, 0)."""

    PLUS = "+"
    MINUS = "-"


@dataclass(frozen=True, slots=True)
class TorqueInput:
    """t_j = tau_j / r_j: joint torque over pulley radius, in newtons."""

    joint: int


@dataclass(frozen=True, slots=True)
class BiasInput:
    """The pretension bias delta (the paper's delta_3), in newtons."""


@dataclass(frozen=True, slots=True)
class Rectified:
    """O+(x_node) or O-(x_node)."""

    node: int
    polarity: Polarity


Signal = TorqueInput | BiasInput | Rectified
SIGNAL_TYPES: tuple[type, ...] = (TorqueInput, BiasInput, Rectified)


def signal_key(signal: Signal) -> tuple[int, int, int]:
    """Deterministic order: torques by joint, rectifiers by node (+ before -), bias last."""
    if isinstance(signal, TorqueInput):
        return (0, signal.joint, 0)
    if isinstance(signal, Rectified):
        return (1, signal.node, 0 if signal.polarity is Polarity.PLUS else 1)
    return (2, 0, 0)


@dataclass(frozen=True, slots=True)
class Term:
    coefficient: Scalar
    signal: Signal


def combine(terms: Iterable[Term]) -> tuple[Term, ...]:
    """Merge terms on the same signal, drop zeros, sort deterministically."""
    totals: dict[Signal, Scalar] = {}
    for term in terms:
        totals[term.signal] = totals.get(term.signal, Fraction(0)) + term.coefficient
    merged = [Term(c, s) for s, c in totals.items() if not _negligible(c)]
    return tuple(sorted(merged, key=lambda t: signal_key(t.signal)))


def _negligible(x: Scalar) -> bool:
    return x == 0 if isinstance(x, Fraction) else abs(x) < 1e-13


@dataclass(frozen=True, slots=True)
class Node:
    """One tree node: the equation ``weights . F = rows . t`` resolved with O+/O-.

    Attributes:
        index: position in evaluation order.
        low: tendons that receive ``gain * h_i * O-(x)``.
        high: tendons that receive ``gain * h_i * O+(x)``.
        children: indices of the child nodes (leaves are tendons, not nodes).
        argument: x as a weighted sum of torque inputs and earlier rectifier outputs.
        weights: w over all tendons (zero outside this node's tendons).
        rows: c over joint rows, the combination of the structure's rows with ``A^T c = w``.
        gain: scale from O+/O- of x to pretension shares.
    """

    index: int
    low: tuple[int, ...]
    high: tuple[int, ...]
    children: tuple[int, ...]
    argument: tuple[Term, ...]
    weights: Vector
    rows: Vector
    gain: Scalar

    def __post_init__(self) -> None:
        if not self.low or not self.high or set(self.low) & set(self.high):
            raise ValueError(f"node {self.index}: low and high tendon groups must be disjoint")
        for term in self.argument:
            signal = term.signal
            if isinstance(signal, BiasInput):
                raise ValueError(f"node {self.index}: the bias does not enter a node argument")
            if isinstance(signal, Rectified) and signal.node >= self.index:
                raise ValueError(f"node {self.index}: argument uses later node {signal.node}")

    @property
    def tendons(self) -> tuple[int, ...]:
        return tuple(sorted(self.low + self.high))


@dataclass(frozen=True, slots=True)
class Output:
    """A tendon force: weighted rectifier outputs plus ``h_i * delta``."""

    tendon: int
    terms: tuple[Term, ...]


#: Coefficient ratio one summing junction spans with plain resistors (about 1 kOhm to 1 MOhm).
#: A term further below its junction's largest is still buildable (the lowering drops it when
#: negligible, scales signals or uses a T-network), but costs parts: the tree search counts it.
MAX_GAIN_SPREAD = 1000.0


@dataclass(frozen=True, slots=True)
class Cost:
    """What a resolver will cost as a circuit; compared by ``key()``: wide terms first, then
    the other fields in order.

    Attributes:
        wide_terms: terms more than ``MAX_GAIN_SPREAD`` below the largest term of their
            summing junction: each needs a T-network, a scaled signal or a dropped term.
        torque_terms: torque inputs summed into nodes (fan-out of the input signals; the paper
            builds each node from as few rows of the structure as it can).
        depth: rectifier stages in series, leaf to root (latency, error build-up).
        resistors: weighted terms in all node arguments and outputs (one input resistor each).
        gain_spread: largest over smallest |coefficient| at any one summing junction (a node
            argument or a tendon output): the resistor ratio range one op-amp needs.
        row_order: sum of the structure rows used, lower = earlier rows (final tie-break).
    """

    torque_terms: int
    depth: int
    resistors: int
    gain_spread: float
    row_order: int
    wide_terms: int = 0

    def key(self) -> tuple[int, int, int, int, float, int]:
        spread = round(self.gain_spread, 9)
        return (
            self.wide_terms,
            self.torque_terms,
            self.depth,
            self.resistors,
            spread,
            self.row_order,
        )
