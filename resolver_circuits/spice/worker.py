"""The ngspice worker: runs in its own process and owns one ngspice shared-library instance.

The parent (``runner.py``) sends ``Job`` objects through a pipe and gets ``JobResult`` objects
back; the worker never raises to the parent. PySpice is imported here only, after
``NGSPICE_LIBRARY_PATH`` is set, because PySpice reads that variable at import time.
"""

from __future__ import annotations

import ctypes.util
import logging
import os
import re
from dataclasses import dataclass, field
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

__all__ = ["INSTALL_HINT", "Job", "JobResult", "find_library", "serve"]

INSTALL_HINT = "sudo apt-get install ngspice libngspice0"
_KNOWN_PATHS = (
    "/usr/lib/x86_64-linux-gnu/libngspice.so.0",
    "/usr/lib/aarch64-linux-gnu/libngspice.so.0",
    "/usr/lib/libngspice.so.0",
    "/usr/local/lib/libngspice.so.0",
    "/usr/lib/x86_64-linux-gnu/libngspice.so",
    "/usr/local/lib/libngspice.so",
)
# Lines that mean something went wrong; "Note:"/"Warning:" lines and gmin/source-stepping
# chatter are never failures by themselves (the analysis result decides).
_FAILURE = re.compile(
    r"error|too small|no convergence|not converge|singular|abort|not parsed|unknown|"
    r"could not|cannot|can't|failed|no such|not found|undefined",
    re.IGNORECASE,
)
_BENIGN = re.compile(r"^\s*(note:|warning:|trying (gmin|source)|supplies reduced)", re.IGNORECASE)

FloatArray = npt.NDArray[np.float64]


def find_library() -> str:
    """Return the path (or soname) of the ngspice shared library to load.

    ``NGSPICE_LIBRARY_PATH`` wins when set (even if it points nowhere, so a wrong setting is
    reported rather than silently bypassed); otherwise the loader's search
    (``ctypes.util.find_library``), then the known Debian/Ubuntu paths.

    Returns:
        A path or soname; "" when nothing was found.
    """
    configured = os.environ.get("NGSPICE_LIBRARY_PATH")
    if configured is not None:
        return configured
    for path in _KNOWN_PATHS:
        if Path(path).is_file():
            return path
    return ctypes.util.find_library("ngspice") or ""


@dataclass(frozen=True, slots=True)
class Job:
    """One run: a netlist, the commands that analyse it, the vectors to return.

    Attributes:
        circuit: complete netlist text (title line first, ``.end`` last).
        commands: ngspice commands run in order after loading, e.g. ``("op",)``.
        vectors: names of the vectors to return from the last plot, e.g. ``("v(out)",)``.
        files: files the worker writes (atomically) before loading, path -> text.
    """

    circuit: str
    commands: tuple[str, ...]
    vectors: tuple[str, ...]
    files: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True, slots=True)
class JobResult:
    """What came back: vectors (possibly shorter than asked when an analysis stopped early).

    Attributes:
        vectors: name -> real (or complex, for ``ac``) array; missing names are absent.
        failure: the first line ngspice printed that reports a failure, or None.
        log: every line ngspice printed, for diagnostics.
    """

    vectors: dict[str, npt.NDArray[Any]] = field(default_factory=dict)
    failure: str | None = None
    log: tuple[str, ...] = ()


def _write_atomically(path: str, text: str) -> None:
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w", encoding="ascii") as handle:
        handle.write(text)
    os.replace(tmp, path)


def _make_engine() -> Any:
    """Load ngspice through PySpice; subclass so its notes are not mistaken for errors."""
    logging.getLogger("PySpice").setLevel(logging.CRITICAL)
    from PySpice.Spice.NgSpice.Shared import NgSpiceShared, ffi_string_utf8

    class _Engine(NgSpiceShared):  # type: ignore[misc]
        """NgSpiceShared that records every line and leaves judging failures to us."""

        def __init__(self) -> None:
            self.lines: list[str] = []
            super().__init__(ngspice_id=0, send_data=False)

        @staticmethod
        def _send_char(message_c: Any, ngspice_id: int, user_data: Any) -> int:
            from PySpice.Spice.NgSpice.Shared import ffi

            engine = ffi.from_handle(user_data)
            _, _, content = ffi_string_utf8(message_c).partition(" ")
            engine.lines.append(content)
            return 0

        def run_job(self, job: Job) -> JobResult:
            self.lines = []
            for path, text in job.files:
                _write_atomically(path, text)
            self.load_circuit(job.circuit)
            failure = _first_failure(self.lines)
            if failure is None:
                for command in job.commands:
                    self.exec_command(command)
                failure = _first_failure(self.lines)
            vectors = self._fetch(job.vectors)
            log = tuple(self.lines)
            self.exec_command("destroy all")
            self.exec_command("remcirc")
            return JobResult(vectors=vectors, failure=failure, log=log)

        def _fetch(self, names: tuple[str, ...]) -> dict[str, npt.NDArray[Any]]:
            if not names or self.last_plot == "const":
                return {}
            plot = self.plot(None, self.last_plot)
            found = {key.lower(): vec for key, vec in plot.items()}
            return {
                name: np.array(found[name.lower()].to_waveform(), copy=True)
                for name in names
                if name.lower() in found
            }

    return _Engine()


def _first_failure(lines: list[str]) -> str | None:
    for line in lines:
        text = line.strip()
        if text and not _BENIGN.match(text) and _FAILURE.search(text):
            return text
    return None


def serve(conn: Connection, library_path: str) -> None:
    """Worker-process entry point: load ngspice, then answer jobs until ``None`` arrives.

    The first message sent is ``("ready", version)`` or ``("missing", reason)``.

    Args:
        conn: the worker's end of a duplex pipe.
        library_path: what ``find_library()`` returned in the parent.
    """
    os.environ["NGSPICE_LIBRARY_PATH"] = library_path
    try:
        engine = _make_engine()
    except (OSError, ImportError, NameError) as exc:
        conn.send(("missing", f"{type(exc).__name__}: {exc}".splitlines()[0]))
        return
    conn.send(("ready", str(engine.ngspice_version)))
    while True:
        job = conn.recv()
        if job is None:
            return
        try:
            result = engine.run_job(job)
        except (NameError, ValueError, OSError, KeyError) as exc:
            result = JobResult(failure=f"{type(exc).__name__}: {exc}".splitlines()[0])
        conn.send(result)
