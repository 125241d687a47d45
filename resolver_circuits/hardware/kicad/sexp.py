"""KiCad's S-expressions: a reader and a writer (pure).

A node is an ``Atom`` (a bare token: keyword, number, ``yes``), a ``str`` (a quoted string)
or a list of nodes. The reader keeps every token's text, so a library symbol read from
KiCad's files is written back exactly as KiCad wrote it; the writer quotes strings the way
KiCad does and indents like KiCad 6 (short lists on one line).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

from resolver_circuits.errors import ResolverCircuitsError


@dataclass(frozen=True, slots=True)
class Atom:
    """A bare token: ``symbol``, ``1.27``, ``yes``."""

    text: str


Node = Atom | str | list["Node"]
_TOKEN = re.compile(r'\s*(?:(\()|(\))|"((?:[^"\\]|\\.)*)"|([^\s()"]+))', re.DOTALL)
_LINE = 120


class SexpError(ResolverCircuitsError, ValueError):
    """Text that is not one well-formed S-expression."""


def _unescape(match: re.Match[str]) -> str:
    """``\\n`` is a newline (as ``_quote`` writes it); ``\\x`` is ``x``."""
    return "\n" if match.group(1) == "n" else match.group(1)


def parse(text: str) -> list[Node]:
    """The first S-expression of ``text``.

    Raises:
        SexpError: unbalanced parentheses or no expression at all.
    """
    stack: list[list[Node]] = [[]]
    for match in _TOKEN.finditer(text):
        opened, closed, quoted, bare = match.groups()
        if opened:
            stack.append([])
        elif closed:
            if len(stack) == 1:
                raise SexpError("unbalanced ')' in S-expression")
            done = stack.pop()
            stack[-1].append(done)
            if len(stack) == 1:
                break
        elif quoted is not None:
            stack[-1].append(re.sub(r"\\(.)", _unescape, quoted, flags=re.DOTALL))
        elif bare is not None:
            stack[-1].append(Atom(bare))
    if len(stack) != 1 or not stack[0] or not isinstance(stack[0][0], list):
        raise SexpError("no complete S-expression in the text")
    return stack[0][0]


def head(node: Node) -> str:
    """The keyword of a list node (``""`` for anything else)."""
    if isinstance(node, list) and node and isinstance(node[0], Atom):
        return node[0].text
    return ""


def children(node: Node, keyword: str) -> list[list[Node]]:
    """The child lists of ``node`` whose keyword is ``keyword``."""
    if not isinstance(node, list):
        return []
    return [c for c in node if isinstance(c, list) and head(c) == keyword]


def child(node: Node, keyword: str) -> list[Node] | None:
    """The first child list with that keyword, or None."""
    found = children(node, keyword)
    return found[0] if found else None


def text_of(node: Node | None) -> str:
    """A token's text: the string itself, or an atom's text."""
    if isinstance(node, Atom):
        return node.text
    if isinstance(node, str):
        return node
    return ""


def mm(value: float) -> Atom:
    """A length in mm as KiCad writes it: up to 4 decimals, no trailing zeros."""
    text = f"{value:.4f}".rstrip("0").rstrip(".")
    return Atom("0" if text in ("-0", "") else text)


def node(keyword: str, *items: Node | float | int) -> list[Node]:
    """``(keyword items...)``; ints become atoms, floats lengths in mm."""
    out: list[Node] = [Atom(keyword)]
    for item in items:
        if isinstance(item, Atom | str | list):  # the common case first
            out.append(item)
        elif isinstance(item, bool):
            raise TypeError("use Atom('yes') or Atom('no') for KiCad booleans")
        elif isinstance(item, int):
            out.append(Atom(str(item)))
        elif isinstance(item, float):
            out.append(mm(item))
        else:
            out.append(item)
    return out


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _flat(n: Node) -> str:
    if isinstance(n, Atom):
        return n.text
    if isinstance(n, str):
        return _quote(n)
    return "(" + " ".join(_flat(x) for x in n) + ")"


def _flat_once(n: Node, memo: dict[int, str]) -> str:
    """``_flat(n)``, each list written once per ``dump`` (``memo`` by the list's id)."""
    if not isinstance(n, list):
        return _flat(n)
    text = memo.get(id(n))
    if text is None:
        words = [
            x.text if type(x) is Atom else _quote(x) if type(x) is str else _flat_once(x, memo)
            for x in n
        ]  # leaves inline: most items are atoms and strings
        text = "(" + " ".join(words) + ")"
        memo[id(n)] = text
    return text


def dump(n: Node, indent: int = 0, keep: int = 0) -> str:
    """The text of a node: a list on one line when short, else its leading atoms and strings
    (and its first ``keep`` child lists) on the first line and each further child list on its
    own line, indented by two spaces."""
    return _dump(n, indent, keep, {})


def _dump(n: Node, indent: int, keep: int, memo: dict[int, str]) -> str:
    flat = _flat_once(n, memo)
    if not isinstance(n, list) or len(flat) + 2 * indent <= _LINE:
        return flat
    lead = 0
    while lead < len(n) and not isinstance(n[lead], list):
        lead += 1
    lead = min(lead + keep, len(n))
    if lead == len(n):
        return flat
    first = " ".join(_flat_once(x, memo) for x in n[:lead])
    pad = "  " * (indent + 1)
    body = "".join(f"\n{pad}{_dump(x, indent + 1, 0, memo)}" for x in n[lead:])
    return f"({first}{body}\n{'  ' * indent})"


def dump_all(nodes: Sequence[Node]) -> str:
    """Several top-level nodes, one per line (used for library files)."""
    return "\n".join(dump(n) for n in nodes) + "\n"
