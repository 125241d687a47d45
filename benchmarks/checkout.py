"""Another checkout's code in a fresh process: how the benchmarks measure a baseline in the
same run (``--baseline PATH``, for example ``git worktree add ../base <commit>``).

``run_in`` runs ``python ARGV`` with ``PYTHONPATH`` set to the checkout, so that process (and
every worker it starts, ngspice's included) imports that checkout's package; it returns the
standard output, and ``children_cpu_s`` reads the CPU its finished children used.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path


def checkout_env(checkout: Path) -> dict[str, str]:
    """This process's environment with ``checkout``'s package first on the path."""
    return {**os.environ, "PYTHONPATH": str(checkout)}


def run_in(checkout: Path, argv: Sequence[str], cwd: Path | None = None) -> str:
    """The standard output of ``python ARGV`` run with ``checkout``'s package.

    Raises:
        subprocess.CalledProcessError: the process failed (its stderr is on the exception).
    """
    done = subprocess.run(
        [sys.executable, *argv],
        env=checkout_env(checkout),
        cwd=cwd,
        capture_output=True,
        text=True,
        check=True,
    )
    return done.stdout


def children_cpu_s() -> float:
    """User + system CPU seconds of this process's finished children (and theirs)."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime
