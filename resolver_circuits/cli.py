"""The command line: thin subcommands over the public API.

Every failure the user can fix prints one line on stderr and exits with status 2.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence

from resolver_circuits.errors import ResolverCircuitsError
from resolver_circuits.resolver import derive
from resolver_circuits.spec import BUILTINS, builtin, resolve_spec

EXIT_USAGE = 2


def _derive(args: argparse.Namespace) -> int:
    spec = resolve_spec(args.spec)
    resolver = derive(spec.structure, tree=args.tree)
    sys.stdout.write(resolver.equations(args.format, inline=args.inline))
    return 0


def _check(args: argparse.Namespace) -> int:
    from resolver_circuits.diagnose import report

    spec = resolve_spec(args.spec)
    sys.stdout.write("\n".join(report(spec).lines) + "\n")
    return 0


def _demo(args: argparse.Namespace) -> int:
    for name in BUILTINS:
        resolver = derive(builtin(name).structure)
        sys.stdout.write(resolver.equations("text") + "\n")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="resolver-circuits",
        description="Derive Lee & Tsai torque resolvers and compile them into op-amp circuits.",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    spec_help = f"spec file (TOML) or built-in name ({', '.join(BUILTINS)})"

    p = sub.add_parser("derive", help="derive the resolver and print its equations")
    p.add_argument("spec", help=spec_help)
    p.add_argument("--format", choices=("text", "markdown", "latex", "json"), default="text")
    p.add_argument("--inline", action="store_true", help="substitute node arguments (paper style)")
    p.add_argument("--tree", help="force the tree, e.g. '((1,2),(3,4))' (1-based tendons or names)")
    p.set_defaults(run=_derive)

    p = sub.add_parser("check", help="controllability report: rank, h, what fails and why")
    p.add_argument("spec", help=spec_help)
    p.set_defaults(run=_check)

    p = sub.add_parser("demo", help="the main job: the paper's four structures")
    p.add_argument("-o", "--output", default="out", help="output folder")
    p.set_defaults(run=_demo)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    run: Callable[[argparse.Namespace], int] = args.run
    try:
        return run(args)
    except ResolverCircuitsError as error:
        print(f"resolver-circuits: error: {error}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("resolver-circuits: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
