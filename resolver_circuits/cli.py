"""The command line: thin subcommands (``resolver_circuits.commands``) over the public API.

Every failure the user can fix prints one line on stderr and exits with status 2.
"""

from __future__ import annotations

import argparse
import functools
import sys
from collections.abc import Callable, Sequence

from resolver_circuits.commands import (
    arguments,
    build,
    check,
    codegen,
    compare,
    demo,
    derive,
    importer,
    replay,
    simulate,
    validate,
)
from resolver_circuits.errors import ResolverCircuitsError

EXIT_USAGE = 2
SUBCOMMANDS = (derive, check, build, validate, demo, simulate, importer, replay, codegen, compare)


@functools.cache
def build_parser() -> argparse.ArgumentParser:
    """The whole command line's parser, built once per process (about 150 options: 30 ms,
    which the in-process callers, tests and ``demo``, would otherwise pay on every call).
    Parsing leaves it unchanged: no option has a mutable default."""
    parser = arguments.ArgumentParser(
        prog="resolver-circuits",
        description="Derive Lee & Tsai torque resolvers and compile them into op-amp circuits.",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    for command in SUBCOMMANDS:
        command.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit status."""
    try:
        args = build_parser().parse_args(argv)
        run: Callable[[argparse.Namespace], int] = args.run
        return run(args)
    except ResolverCircuitsError as error:
        print(f"resolver-circuits: error: {error}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("resolver-circuits: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
