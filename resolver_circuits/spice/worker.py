"""Child side of the ngspice workers: ``python -P -m resolver_circuits.spice.worker``.

``main`` runs in a fresh interpreter started by ``NgspiceSession`` and owns one ngspice
shared-library instance, loaded through PySpice; it answers the ``Job``s read from stdin with
``JobResult``s written to stdout and never raises to the parent. PySpice is imported here
only, with ``NGSPICE_LIBRARY_PATH`` already set, because PySpice reads that variable at
import time. File descriptors 0 and 1 are moved away from the pipes at start-up, so nothing
ngspice (or any library) prints can corrupt the messages.
"""

from __future__ import annotations

import ctypes.util
import logging
import os
import re
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from resolver_circuits.spice.lockstep import LockstepClose, LockstepOpen
from resolver_circuits.spice.lockstep_worker import serve_lockstep
from resolver_circuits.spice.session import PEAK, Job, JobResult, SweepBoards
from resolver_circuits.spice.sweep_worker import serve_sweeps

__all__ = ["find_library", "main", "serve"]

_KNOWN_PATHS = (
    "/usr/lib/x86_64-linux-gnu/libngspice.so.0",
    "/usr/lib/aarch64-linux-gnu/libngspice.so.0",
    "/usr/lib/libngspice.so.0",
    "/usr/local/lib/libngspice.so.0",
    "/usr/lib/x86_64-linux-gnu/libngspice.so",
    "/usr/local/lib/libngspice.so",
)
_NOT_NETS = frozenset({"v-sweep", "idx", "time", "frequency"})
# Lines that mean something went wrong; "Note:"/"Warning:" lines and gmin/source-stepping
# chatter are never failures by themselves (the analysis result decides).
_FAILURE = re.compile(
    r"error|too small|no convergence|not converge|singular|abort|not parsed|unknown|"
    r"could not|cannot|can't|failed|no such|not found|undefined",
    re.IGNORECASE,
)
_BENIGN = re.compile(r"^\s*(note:|warning:|trying (gmin|source)|supplies reduced)", re.IGNORECASE)


def find_library() -> str:
    """Return the path (or soname) of the ngspice shared library to load.

    ``NGSPICE_LIBRARY_PATH`` wins when set (even if it points nowhere, so a wrong setting is
    reported rather than silently bypassed); otherwise the known Debian/Ubuntu paths, then
    the loader's search (``ctypes.util.find_library``).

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

    return _Engine()


def _first_failure(lines: list[str]) -> str | None:
    for line in lines:
        text = line.strip()
        if text and not _BENIGN.match(text) and _FAILURE.search(text):
            return text
    return None


def _run_job(engine: Any, job: Job) -> JobResult:
    """Write the job's files, load its netlist, run its commands, fetch, clean up."""
    engine.lines = []
    for path, text in job.files:
        _write_atomically(path, text)
    engine.load_circuit(job.circuit)
    failure = _first_failure(engine.lines)
    loaded = failure is None
    if loaded:
        for command in job.commands:
            engine.exec_command(command)
        failure = _first_failure(engine.lines)
    vectors = _fetch(engine, job.vectors, job.peak) if loaded else {}
    log = tuple(engine.lines)
    engine.exec_command("destroy all")
    engine.exec_command("remcirc")
    return JobResult(vectors, failure, loaded, log)


def _fetch(engine: Any, names: tuple[str, ...], peak: bool) -> dict[str, npt.NDArray[Any]]:
    """The named vectors of the last plot (and ``PEAK`` if asked); absent names are left out."""
    if not names or engine.last_plot == "const":
        return {}
    plot = engine.plot(None, engine.last_plot)
    found = {key.lower(): np.array(vec.to_waveform()) for key, vec in plot.items()}
    vectors = {name: found[name.lower()] for name in names if name.lower() in found}
    if peak:
        nets = [v for k, v in found.items() if "#" not in k and k not in _NOT_NETS]
        vectors[PEAK] = np.max(np.abs(np.vstack(nets)), axis=0)
    return vectors


def _fetch_real(engine: Any, names: tuple[str, ...], peak: bool) -> dict[str, npt.NDArray[Any]]:
    """``_fetch`` for a plot of real vectors (``.dc``, ``op``), read straight from ngspice's
    buffers (``ngGet_Vec_Info``) without PySpice's waveform objects: the same numbers, five
    times faster on a board of 136 vectors; branch currents are not read."""
    from PySpice.Spice.NgSpice.Shared import ffi

    if not names or engine.last_plot == "const":
        return {}
    shared, plot = engine._ngspice_shared, engine.last_plot
    listed, found, k = shared.ngSpice_AllVecs(plot.encode("ascii")), {}, 0
    while listed[k] != ffi.NULL:
        name = ffi.string(listed[k]).decode("utf-8", "replace")
        k += 1
        info = shared.ngGet_Vec_Info(f"{plot}.{name}".encode())
        if "#" in name or info == ffi.NULL or info.v_realdata == ffi.NULL:
            continue
        data = ffi.buffer(info.v_realdata, int(info.v_length) * 8)
        found[name.lower()] = np.frombuffer(data, dtype=np.float64).copy()
    vectors = {name: found[name.lower()] for name in names if name.lower() in found}
    if peak:
        nets = [v for key, v in found.items() if key not in _NOT_NETS]
        vectors[PEAK] = np.max(np.abs(np.vstack(nets)), axis=0)
    return vectors


def _sweeps(engine: Any, job: SweepBoards) -> list[JobResult]:
    try:
        return serve_sweeps(engine, job, _first_failure, _fetch_real)
    except (NameError, ValueError, OSError, KeyError) as exc:
        return [JobResult(failure=_one_line(exc), loaded=False) for _ in job.alters]


def _one_line(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}".splitlines()[0]


def serve(requests: Connection, replies: Connection) -> None:
    """Load ngspice, then answer jobs until ``None`` arrives or the parent goes away.

    A ``LockstepOpen`` turns the worker into a lockstep transient (``spice.lockstep_worker``)
    until its ``LockstepClose``.

    The first message sent is ``("ready", version)`` or ``("missing", "<library>: <reason>")``.

    Args:
        requests: where ``Job``s (and the final ``None``) arrive.
        replies: where ``JobResult``s go.
    """
    library = find_library()
    if not library:
        replies.send(("missing", "no libngspice found on the loader path"))
        return
    os.environ["NGSPICE_LIBRARY_PATH"] = library  # PySpice reads it when imported
    try:
        engine = _make_engine()
    except (OSError, ImportError, NameError) as exc:
        replies.send(("missing", f"{library}: {_one_line(exc)}"))
        return
    replies.send(("ready", str(engine.ngspice_version)))
    while True:
        try:
            job = requests.recv()
        except EOFError:  # the parent has gone
            return
        if job is None:
            return
        if isinstance(job, LockstepClose):  # a close for a session that failed to open
            continue
        if isinstance(job, LockstepOpen):
            serve_lockstep(engine, job, requests, replies, _first_failure)
            continue
        if isinstance(job, SweepBoards):
            replies.send(_sweeps(engine, job))
            continue
        try:
            result = _run_job(engine, job)
        except (NameError, ValueError, OSError, KeyError) as exc:
            result = JobResult(failure=_one_line(exc), loaded=False)
        replies.send(result)


def main() -> None:
    """Serve the parent over stdin/stdout after moving fds 0 and 1 away from the pipes."""
    requests = Connection(os.dup(0), writable=False)
    replies = Connection(os.dup(1), readable=False)
    devnull = os.open(os.devnull, os.O_RDONLY)
    os.dup2(devnull, 0)
    os.close(devnull)
    os.dup2(2, 1)  # stray prints land in the stderr file the parent reads on a crash
    serve(requests, replies)


if __name__ == "__main__":
    main()
