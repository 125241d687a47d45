"""Rendering a resolver the way the paper writes it: text, Markdown, LaTeX and JSON.

Node arguments are shown in canonical form, a linear part in the torque inputs plus weighted
absolute values of earlier arguments (``O+(x) + O-(x) = |x|``, ``O+(x) - O-(x) = x``), which is
how the paper states eqs. (15), (19.a), (25) and (33). Tendon forces are sums of O+/O- terms and
the bias share, as in eqs. (12), (20), (27) and (34).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Protocol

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
)
from resolver_circuits.core.linalg import Scalar
from resolver_circuits.core.numbers import format_decimal, format_scalar, to_json_number
from resolver_circuits.core.structure import Structure
from resolver_circuits.jsontext import json_text


class Derived(Protocol):
    """What rendering reads of a derived resolver (``core.resolver.Resolver`` is one)."""

    @property
    def structure(self) -> Structure: ...

    @property
    def nodes(self) -> tuple[Node, ...]: ...

    @property
    def outputs(self) -> tuple[Output, ...]: ...

    @property
    def cost(self) -> Cost: ...

    @property
    def tree_text(self) -> str: ...


# Canonical atoms: ("t", joint) for tau_j/r_j, ("abs", node) for |x_node|.
Atom = tuple[str, int]
Canonical = dict[Atom, Scalar]


def canonical_arguments(resolver: Derived) -> list[Canonical]:
    """Each node argument as ``sum a_j t_j + sum g_k |x_k|`` (unique for a given function)."""
    forms: list[Canonical] = []
    for node in resolver.nodes:
        form: Canonical = {}
        for term in node.argument:
            _add_canonical(form, term, forms)
        forms.append(
            {k: v for k, v in sorted(form.items(), key=_atom_order) if abs(float(v)) > 1e-13}
        )
    return forms


def _atom_order(item: tuple[Atom, Scalar]) -> tuple[int, int]:
    (kind, index), _ = item
    return (0 if kind == "t" else 1, index)


def _add_canonical(form: Canonical, term: Term, forms: list[Canonical]) -> None:
    c, signal = term.coefficient, term.signal
    if isinstance(signal, TorqueInput):
        form[("t", signal.joint)] = form.get(("t", signal.joint), 0) + c
        return
    if not isinstance(signal, Rectified):
        raise ValueError("the bias never enters a node argument")
    half = c / 2
    form[("abs", signal.node)] = form.get(("abs", signal.node), 0) + half
    linear = half if signal.polarity is Polarity.PLUS else -half
    for atom, value in forms[signal.node].items():
        form[atom] = form.get(atom, 0) + linear * value


@dataclass(frozen=True, slots=True)
class Style:
    """How one output format spells the atoms."""

    torque: Callable[[str], str]
    bare_torque: Callable[[str], str]
    node: Callable[[int], str]
    absolute: Callable[[str], str]
    group: Callable[[str], str]
    rect: Callable[[Polarity, str], str]
    delta: str
    fraction: Callable[[int, int, str], str]
    times: str
    decimal: Callable[[str], str]


TEXT = Style(
    torque=lambda j: f"tau_{j}/r_{j}",
    bare_torque=lambda j: f"tau_{j}",
    node=lambda k: f"x{k + 1}",
    absolute=lambda x: f"|{x}|",
    group=lambda x: x if x.isidentifier() else f"({x})",
    rect=lambda p, x: f"O{p.value}({x})",
    delta="delta",
    fraction=lambda p, q, atom: (f"{p}*" if p != 1 else "") + atom + (f"/{q}" if q != 1 else ""),
    times="*",
    decimal=lambda text: text,
)
LATEX = Style(
    torque=lambda j: rf"\tau_{{{j}}}/r_{{{j}}}",
    bare_torque=lambda j: rf"\tau_{{{j}}}",
    node=lambda k: f"x_{{{k + 1}}}",
    absolute=lambda x: rf"\left|{x}\right|",
    group=lambda x: (
        x if x.startswith("x_{") and x.endswith("}") and " " not in x else rf"\left({x}\right)"
    ),
    rect=lambda p, x: rf"O^{{{p.value}}}\!\left({x}\right)",
    delta=r"\delta",
    fraction=lambda p, q, atom: (
        atom
        if q == 1 and p == 1
        else (rf"\tfrac{{{p}}}{{{q}}}\," + atom if q != 1 else f"{p}\\," + atom)
    ),
    times=r"\,",
    decimal=lambda text: _latex_decimal(text),
)


def _latex_decimal(text: str) -> str:
    """``1.2e-05`` as ``1.2\times10^{-5}``; plain decimals unchanged."""
    if "e" not in text:
        return text
    mantissa, exponent = text.split("e")
    return rf"{mantissa}\times10^{{{int(exponent)}}}"


def format_sum(items: Sequence[tuple[Scalar, str]], style: Style, decimal: bool = False) -> str:
    """``a - b/2 + 3*c/4`` from (coefficient, atom) pairs; ``0`` when empty. With ``decimal``
    (real-valued structures) coefficients print as decimals: ``a - 0.5*b + 0.75*c``."""
    parts: list[str] = []
    for coefficient, atom in items:
        negative = coefficient < 0
        magnitude = -coefficient if negative else coefficient
        if decimal:
            digits = format_decimal(magnitude)
            text = atom if digits == "1" else f"{style.decimal(digits)}{style.times}{atom}"
        elif isinstance(magnitude, Fraction):
            text = style.fraction(magnitude.numerator, magnitude.denominator, atom)
        else:
            text = (
                atom
                if abs(magnitude - 1.0) < 1e-12
                else f"{format_scalar(magnitude)}{style.times}{atom}"
            )
        sign = "-" if negative else "+"
        parts.append(f"{sign} {text}" if parts else ("-" + text if negative else text))
    return " ".join(parts) if parts else "0"


def _same(a: Scalar, b: Scalar) -> bool:
    """Equal for fractions; equal to round-off for floats."""
    if isinstance(a, Fraction) and isinstance(b, Fraction):
        return a == b
    return abs(float(a) - float(b)) <= 1e-9 * max(abs(float(a)), abs(float(b)))


def _argument_items(
    node: Node, resolver: Derived, style: Style, names: list[str]
) -> list[tuple[Scalar, str]]:
    """The node's argument as the circuit computes it, with O+/O- pairs folded into |x| or x."""
    joints = resolver.structure.joints
    torque = style.bare_torque if _unit_radii(resolver) else style.torque
    torques: list[tuple[Scalar, str]] = []
    items: list[tuple[Scalar, str]] = []
    pairs: dict[int, dict[Polarity, Scalar]] = {}
    for term in node.argument:
        if isinstance(term.signal, TorqueInput):
            torques.append((term.coefficient, torque(joints[term.signal.joint])))
        elif isinstance(term.signal, Rectified):
            pairs.setdefault(term.signal.node, {})[term.signal.polarity] = term.coefficient
    for k, pair in sorted(pairs.items()):
        plus, minus = pair.get(Polarity.PLUS, 0), pair.get(Polarity.MINUS, 0)
        if _same(plus, minus):
            items.append((plus, style.absolute(names[k])))
        elif _same(plus, -minus):
            items.append((plus, style.group(names[k])))
        else:
            items += [
                (c, style.rect(p, names[k]))
                for p, c in ((Polarity.PLUS, plus), (Polarity.MINUS, minus))
                if c
            ]
    # Positive terms first within each group, as the paper writes tau2/r2 - tau3/r3.
    return sorted(torques, key=lambda i: i[0] < 0) + sorted(items, key=lambda i: i[0] < 0)


def decimal_style(resolver: Derived) -> bool:
    """Whether the resolver's coefficients print as decimals (a real-valued structure)."""
    return not resolver.structure.paper_style


def _unit_radii(resolver: Derived) -> bool:
    """All radii 1 (the matrix holds moment arms in metres): t_j is tau_j itself."""
    return all(r == 1.0 for r in resolver.structure.radii)


def _node_names(resolver: Derived, style: Style, inline: bool) -> list[str]:
    """Each node's argument as it appears inside O+/O-/|.|: a name, or the expression itself."""
    names: list[str] = []
    for node in resolver.nodes:
        items = _argument_items(node, resolver, style, names)
        expression = format_sum(items, style, decimal_style(resolver))
        names.append(expression if inline else style.node(node.index))
    return names


def _output_items(
    resolver: Derived, terms: tuple[Term, ...], style: Style, names: list[str]
) -> list[tuple[Scalar, str]]:
    items = []
    for term in terms:
        if isinstance(term.signal, Rectified):
            items.append(
                (term.coefficient, style.rect(term.signal.polarity, names[term.signal.node]))
            )
        elif isinstance(term.signal, BiasInput):
            items.append((term.coefficient, style.delta))
    return items


def equation_lines(
    resolver: Derived, style: Style, inline: bool
) -> tuple[list[tuple[str, str]], list[tuple[str, str]]]:
    """(name, expression) pairs for node arguments (empty when inline) and tendon forces."""
    names = _node_names(resolver, style, inline)
    decimal = decimal_style(resolver)
    nodes = (
        []
        if inline
        else [
            (
                names[n.index],
                format_sum(_argument_items(n, resolver, style, names), style, decimal),
            )
            for n in resolver.nodes
        ]
    )
    tendons = resolver.structure.tendons
    outputs = [
        (
            tendons[o.tendon],
            format_sum(_output_items(resolver, o.terms, style, names), style, decimal),
        )
        for o in resolver.outputs
    ]
    return nodes, outputs


def render(resolver: Derived, fmt: str, inline: bool = False) -> str:
    """Render in ``text``, ``markdown``, ``latex`` or ``json``."""
    renderers: dict[str, Callable[[Derived, bool], str]] = {
        "text": _text,
        "markdown": _markdown,
        "latex": _latex,
        "json": lambda r, _: to_json(r),
    }
    if fmt not in renderers:
        raise ValueError(f"format {fmt!r} is unknown; use one of {', '.join(renderers)}")
    return renderers[fmt](resolver, inline)


def _header(resolver: Derived) -> str:
    s = resolver.structure
    joints = "joint" if s.n_joints == 1 else "joints"
    return f"{s.name}: {s.n_joints} {joints}, {s.n_tendons} tendons, tree {resolver.tree_text}"


def _text(resolver: Derived, inline: bool) -> str:
    nodes, outputs = equation_lines(resolver, TEXT, inline)
    lines = [_header(resolver)]
    lines += [f"  {name} = {expr}" for name, expr in nodes]
    lines += [f"  {name} = {expr}" for name, expr in outputs]
    return "\n".join(lines) + "\n"


def _markdown(resolver: Derived, inline: bool) -> str:
    nodes, outputs = equation_lines(resolver, LATEX, inline)
    s, c = resolver.structure, resolver.cost
    lines = [
        f"### {s.name}",
        "",
        f"Tree `{resolver.tree_text}`; pretension direction h = "
        f"[{', '.join(format_scalar(x, decimal_style(resolver)) for x in s.h)}].",
        "",
    ]
    lines += [f"- ${name} = {expr}$" for name, expr in nodes]
    lines += [f"- $f_{{{name}}} = {expr}$" for name, expr in outputs]
    lines += [
        "",
        f"Cost: {c.torque_terms} torque terms, tree depth {c.depth}, {c.resistors} weighted terms, "
        f"gain spread {format_scalar(c.gain_spread)}"
        + (f", {c.wide_terms} terms beyond {MAX_GAIN_SPREAD:.0f}:1." if c.wide_terms else "."),
    ]
    return "\n".join(lines) + "\n"


def _latex(resolver: Derived, inline: bool) -> str:
    nodes, outputs = equation_lines(resolver, LATEX, inline)
    rows = [f"{name} &= {expr}" for name, expr in nodes]
    rows += [f"f_{{{name}}} &= {expr}" for name, expr in outputs]
    return "\\begin{align}\n" + " \\\\\n".join(rows) + "\n\\end{align}\n"


def _term_json(term: Term, resolver: Derived) -> dict[str, Any]:
    signal = term.signal
    if isinstance(signal, TorqueInput):
        source: dict[str, Any] = {"torque": resolver.structure.joints[signal.joint]}
    elif isinstance(signal, Rectified):
        source = {"rectifier": signal.polarity.value, "node": signal.node + 1}
    else:
        source = {"bias": "delta"}
    return {"coefficient": to_json_number(term.coefficient, decimal_style(resolver)), **source}


def to_json(resolver: Derived) -> str:
    """The tree, node equations and outputs as deterministic JSON."""
    s = resolver.structure
    nodes = []
    expressions = equation_lines(resolver, TEXT, False)[0]
    decimal = decimal_style(resolver)

    def number(x: Scalar) -> int | float | str:
        return to_json_number(x, decimal)

    for node in resolver.nodes:
        nodes.append(
            {
                "node": node.index + 1,
                "low": [s.tendons[j] for j in node.low],
                "high": [s.tendons[j] for j in node.high],
                "equation": {
                    "weights": {
                        s.tendons[j]: number(w) for j, w in enumerate(node.weights) if w != 0
                    },
                    "rows": {s.joints[i]: number(c) for i, c in enumerate(node.rows) if c != 0},
                },
                "gain": number(node.gain),
                "argument": [_term_json(t, resolver) for t in node.argument],
                "expression": expressions[node.index][1],
            }
        )
    document = {
        "name": s.name,
        "joints": list(s.joints),
        "tendons": list(s.tendons),
        "h": [number(x) for x in s.h],
        "tree": resolver.tree_text,
        "cost": {
            "torque_terms": resolver.cost.torque_terms,
            "depth": resolver.cost.depth,
            "resistors": resolver.cost.resistors,
            "gain_spread": float(f"{resolver.cost.gain_spread:.12g}"),
            "wide_terms": resolver.cost.wide_terms,
        },
        "nodes": nodes,
        "outputs": {
            s.tendons[o.tendon]: [_term_json(t, resolver) for t in o.terms]
            for o in resolver.outputs
        },
    }
    return json_text(document)
