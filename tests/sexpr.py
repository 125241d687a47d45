"""A generic reader of KiCad's S-expression file syntax (no dependency beyond the standard
library, so KiCad's own Python can use it too: ``scripts/kicad_import_check.py``)."""

from __future__ import annotations

import re
from typing import TypeAlias

_TOKEN = re.compile(r'\(|\)|"(?:[^"\\]|\\.)*"|[^\s()"]+')
SExpr: TypeAlias = str | list["SExpr"]


def sexpr(text: str) -> SExpr:
    """The first S-expression of ``text`` as nested lists of atoms (quoted strings unquoted):
    nothing in it knows a netlist."""
    stack: list[list[SExpr]] = [[]]
    for token in _TOKEN.findall(text):
        if token == "(":
            stack.append([])
        elif token == ")":
            done = stack.pop()
            stack[-1].append(done)
        else:
            atom = token[1:-1].replace('\\"', '"') if token.startswith('"') else token
            stack[-1].append(atom)
    return stack[0][0]


def children(node: SExpr, head: str) -> list[list[SExpr]]:
    """The lists directly inside ``node`` that start with ``head``."""
    return [c for c in node if isinstance(c, list) and c and c[0] == head]
