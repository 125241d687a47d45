"""A DC netlist read back into numbers: the subset of SPICE the netlist writer emits, flattened.

``flatten`` reads the text ``spice.netlist.write_netlist`` writes (a ``.subckt`` of the board,
the op-amp macro-model's ``.subckt`` with ``params:``, ``.model`` cards) and instantiates the
board's subcircuit at the top level: every element becomes one ``Element`` with global net
names (``XU1A.g``), its value with the instance's parameters substituted. At DC capacitors are
open and are left out. An element outside the subset (a behavioural source, a controlled source
other than G/E, a ``.include``) raises ``UnsupportedNetlist``: the caller then keeps ngspice.

It is what ``spice.mna`` solves, so the numbers are those ngspice reads, not a second
description of the circuit.
"""

from __future__ import annotations

import enum
import re
from collections.abc import Mapping
from dataclasses import dataclass

__all__ = ["DiodeModel", "Element", "ElementKind", "Flat", "UnsupportedNetlist", "flatten"]

GROUND = "0"
_SUFFIX = {"t": 1e12, "g": 1e9, "meg": 1e6, "k": 1e3, "m": 1e-3, "u": 1e-6, "n": 1e-9}
_SUFFIX |= {"p": 1e-12, "f": 1e-15}
_NUMBER = re.compile(r"([-+]?(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?)(meg|[tgkmunpf])?[a-z]*")


class UnsupportedNetlist(ValueError):
    """The netlist uses an element the DC solver does not model."""


class ElementKind(enum.Enum):
    """The element kinds the DC solver stamps."""

    RESISTOR = "r"
    CURRENT = "i"
    VOLTAGE = "v"
    VCCS = "g"
    VCVS = "e"
    DIODE = "d"


@dataclass(frozen=True, slots=True)
class DiodeModel:
    """A junction diode's DC figures: saturation current (A), emission, series ohms."""

    is_a: float
    n: float
    rs_ohm: float


@dataclass(frozen=True, slots=True)
class Element:
    """One flattened element: nets (two, or four for G/E), value (ohms, amperes, volts, gain),
    the diode model for a diode."""

    kind: ElementKind
    name: str
    nets: tuple[str, ...]
    value: float
    diode: DiodeModel | None = None


@dataclass(frozen=True)
class Flat:
    """The flattened board: its elements and the nets of its pins, in pin order."""

    elements: tuple[Element, ...]
    pins: tuple[str, ...]


def number(text: str) -> float:
    """A SPICE number (``1e-9``, ``10k``, ``2.2meg``)."""
    match = _NUMBER.fullmatch(text.lower())
    if match is None:
        raise UnsupportedNetlist(f"not a number: {text!r}")
    return float(match.group(1)) * _SUFFIX.get(match.group(2) or "", 1.0)


@dataclass(frozen=True)
class _Subckt:
    pins: tuple[str, ...]
    defaults: Mapping[str, str]
    lines: tuple[tuple[str, ...], ...]


def _blocks(text: str) -> tuple[dict[str, _Subckt], dict[str, dict[str, str]]]:
    """The ``.subckt`` definitions and ``.model`` cards of a netlist (lower case)."""
    subckts: dict[str, _Subckt] = {}
    models: dict[str, dict[str, str]] = {}
    current: tuple[str, list[str], dict[str, str], list[tuple[str, ...]]] | None = None
    for raw in text.lower().splitlines():
        line = raw.strip()
        if not line or line.startswith("*"):
            continue
        words = tuple(line.replace("(", " ").replace(")", " ").split())
        if words[0] == ".subckt":
            head, _, params = line.partition(" params:")
            name, *pins = head.split()[1:]
            current = (name, pins, dict(_pairs(params.split())), [])
        elif words[0] == ".ends" and current is not None:
            name, pins, defaults, body = current
            subckts[name] = _Subckt(tuple(pins), defaults, tuple(body))
            current = None
        elif words[0] == ".model":
            models[words[1]] = dict(_pairs(words[3:]))
        elif words[0].startswith("."):
            raise UnsupportedNetlist(f"unsupported control line {words[0]!r}")
        elif current is not None:
            current[3].append(words)
    return subckts, models


def _pairs(words: list[str] | tuple[str, ...]) -> list[tuple[str, str]]:
    return [(k, v) for k, _, v in (w.partition("=") for w in words)]


def _value(word: str, params: Mapping[str, str]) -> float:
    if word.startswith("{") and word.endswith("}"):
        return number(params[word[1:-1]])
    return number(word)


def _diode(card: Mapping[str, str]) -> DiodeModel:
    return DiodeModel(
        number(card.get("is", "1e-14")), number(card.get("n", "1")), number(card.get("rs", "0"))
    )


def _element(words: tuple[str, ...], net: dict[str, str], prefix: str, ctx: _Context) -> Element:
    """One element line of a subcircuit body, its nets mapped to global names."""
    name, kind = prefix + words[0], words[0][0]

    def nets(count: int) -> tuple[str, ...]:
        return tuple(
            net.get(w, prefix + w) if w != GROUND else GROUND for w in words[1 : 1 + count]
        )

    if kind == "r":
        return Element(ElementKind.RESISTOR, name, nets(2), _value(words[3], ctx.params))
    if kind in "iv":
        rest = [w for w in words[3:] if w != "dc"]
        return Element(ElementKind(kind), name, nets(2), _value(rest[0], ctx.params))
    if kind in "ge":
        return Element(ElementKind(kind), name, nets(4), _value(words[5], ctx.params))
    if kind == "d":
        return Element(ElementKind.DIODE, name, nets(2), 0.0, _diode(ctx.models[words[3]]))
    raise UnsupportedNetlist(f"element {words[0]!r} is outside the DC subset")


@dataclass(frozen=True)
class _Context:
    subckts: Mapping[str, _Subckt]
    models: Mapping[str, Mapping[str, str]]
    params: Mapping[str, str]


def _expand(sub: _Subckt, net: dict[str, str], prefix: str, ctx: _Context) -> list[Element]:
    found: list[Element] = []
    for words in sub.lines:
        kind = words[0][0]
        if kind == "c":
            continue  # open at DC
        if kind != "x":
            found.append(_element(words, net, prefix, ctx))
            continue
        nets = [w for w in words[1:] if "=" not in w]
        child = ctx.subckts.get(nets[-1])
        if child is None or len(nets) - 1 != len(child.pins):
            raise UnsupportedNetlist(f"instance {words[0]!r} of an unknown subcircuit")
        inner = {
            p: net.get(n, prefix + n) if n != GROUND else GROUND
            for p, n in zip(child.pins, nets, strict=False)
        }
        params = {**child.defaults, **dict(_pairs([w for w in words if "=" in w]))}
        found += _expand(
            child, inner, f"{prefix}{words[0]}.", _Context(ctx.subckts, ctx.models, params)
        )
    return found


def flatten(text: str, subckt: str) -> Flat:
    """The elements of subcircuit ``subckt`` of ``text``, flattened (pins keep their names).

    Raises:
        UnsupportedNetlist: an element or control line outside the DC subset.
    """
    subckts, models = _blocks(text)
    top = subckts.get(subckt.lower())
    if top is None:
        raise UnsupportedNetlist(f"no .subckt {subckt!r} in the netlist")
    net = {p: p for p in top.pins}
    elements = _expand(top, net, "", _Context(subckts, models, top.defaults))
    return Flat(tuple(elements), top.pins)
