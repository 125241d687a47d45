"""CLI subcommands: each module has ``register(subparsers)`` and a ``run(args) -> int``.

A subcommand parses, calls the public API, prints, and returns an exit status; failures the user
can fix are raised as ``ResolverCircuitsError`` and printed by ``cli.main`` as one line.
"""

SPEC_HELP = (
    "spec file (TOML) or built-in name (one-dof, pseudo-triangular, stanford-jpl, fully-coupled)"
)
