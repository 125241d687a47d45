"""``resolver-circuits demo``: the main job of ``make demo``."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from resolver_circuits.resolver import derive
from resolver_circuits.spec import BUILTINS, builtin


def register(sub: Any) -> None:
    p = sub.add_parser("demo", help="the main job: the paper's four structures")
    p.add_argument("-o", "--output", default="out", help="output folder")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    for name in BUILTINS:
        resolver = derive(builtin(name).structure)
        sys.stdout.write(resolver.equations("text") + "\n")
    return 0
