"""Both ends of the ngspice worker pipe: an ngspice crash, hang or leak never reaches the caller.

Child side: ``serve`` runs in its own process ("spawn" context) and owns one ngspice
shared-library instance, loaded through PySpice; it answers ``Job``s with ``JobResult``s and
never raises to the parent. PySpice is imported there only, after ``NGSPICE_LIBRARY_PATH`` is
set, because PySpice reads that variable at import time.

Parent side: ``NgspiceSession`` owns the worker processes, hands out jobs, waits with a
timeout, kills a worker that hangs, notices one that died, and replaces a worker after
``max_jobs_per_worker`` jobs so that ngspice's per-circuit leaks stay bounded.
"""

from __future__ import annotations

import contextlib
import ctypes.util
import logging
import multiprocessing
import os
import re
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from multiprocessing.connection import Connection, wait
from multiprocessing.process import BaseProcess
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np
import numpy.typing as npt

from resolver_circuits.errors import NgspiceMissingError, SimulationError

__all__ = ["INSTALL_HINT", "PEAK", "Job", "JobResult", "NgspiceSession", "find_library", "serve"]

INSTALL_HINT = "sudo apt-get install ngspice libngspice0"
_START_TIMEOUT_S = 60.0
PEAK = "__peak__"
_NOT_NETS = frozenset({"v-sweep", "idx", "time", "frequency"})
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
        peak: also return ``PEAK``, the largest |voltage| of any net at each point (nets
            named in ``vectors`` that are testbench inputs are included; ``idx`` is not).
    """

    circuit: str
    commands: tuple[str, ...]
    vectors: tuple[str, ...]
    files: tuple[tuple[str, str], ...] = ()
    peak: bool = False


@dataclass(frozen=True, slots=True)
class JobResult:
    """What came back: vectors (possibly shorter than asked when an analysis stopped early).

    Attributes:
        vectors: name -> real (or complex, for ``ac``) array; missing names are absent.
        failure: the first line ngspice printed that reports a failure, or None.
        loaded: False when the failure came while loading the netlist (a netlist error).
        log: every line ngspice printed, for diagnostics.
    """

    vectors: dict[str, npt.NDArray[Any]] = field(default_factory=dict)
    failure: str | None = None
    loaded: bool = True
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
            loaded = failure is None
            if loaded:
                for command in job.commands:
                    self.exec_command(command)
                failure = _first_failure(self.lines)
            vectors = self._fetch(job.vectors, job.peak) if loaded else {}
            log = tuple(self.lines)
            self.exec_command("destroy all")
            self.exec_command("remcirc")
            return JobResult(vectors, failure, loaded, log)

        def _fetch(self, names: tuple[str, ...], peak: bool) -> dict[str, npt.NDArray[Any]]:
            if not names or self.last_plot == "const":
                return {}
            plot = self.plot(None, self.last_plot)
            found = {key.lower(): np.array(vec.to_waveform()) for key, vec in plot.items()}
            vectors = {name: found[name.lower()] for name in names if name.lower() in found}
            if peak:
                nets = [v for k, v in found.items() if "#" not in k and k not in _NOT_NETS]
                vectors[PEAK] = np.max(np.abs(np.vstack(nets)), axis=0)
            return vectors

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
            result = JobResult(failure=f"{type(exc).__name__}: {exc}".splitlines()[0], loaded=False)
        conn.send(result)


@dataclass(slots=True)
class _Worker:
    process: BaseProcess
    conn: Connection
    jobs_done: int = 0

    def stop(self) -> None:
        """Ask the worker to quit; kill it (we started it) if it does not within a second."""
        with contextlib.suppress(OSError, ValueError):
            self.conn.send(None)
        self.process.join(timeout=1.0)
        if self.process.is_alive():
            self.process.kill()
            self.process.join(timeout=1.0)
        self.conn.close()


def _missing(library: str, reason: str) -> NgspiceMissingError:
    where = library or "no libngspice found on the loader path"
    return NgspiceMissingError(
        f"cannot load the ngspice shared library ({where}: {reason}); install it with "
        f"`{INSTALL_HINT}` or point NGSPICE_LIBRARY_PATH at libngspice.so.0"
    )


class NgspiceSession:
    """A small pool of ngspice worker processes; use it as a context manager.

    Args:
        workers: number of worker processes (jobs of one ``run`` call run in parallel).
        timeout_s: longest time one job may take before its worker is killed.
        max_jobs_per_worker: a worker is replaced after this many jobs.

    Raises:
        NgspiceMissingError: (from ``run``) the ngspice shared library cannot be loaded.
    """

    def __init__(
        self, workers: int = 1, timeout_s: float = 120.0, max_jobs_per_worker: int = 200
    ) -> None:
        if workers < 1 or timeout_s <= 0 or max_jobs_per_worker < 1:
            raise ValueError(
                f"need workers >= 1, timeout_s > 0, max_jobs_per_worker >= 1; got {workers}, "
                f"{timeout_s}, {max_jobs_per_worker}"
            )
        self._size = workers
        self._timeout_s = timeout_s
        self._max_jobs = max_jobs_per_worker
        self._library = find_library()
        self._workers: list[_Worker] = []

    def __enter__(self) -> NgspiceSession:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def close(self) -> None:
        """Stop every worker process."""
        while self._workers:
            self._workers.pop().stop()

    def _start(self, count: int) -> None:
        """Start ``count`` workers in parallel and wait until each has loaded ngspice."""
        if not self._library:
            raise _missing("", "not found")
        ctx = multiprocessing.get_context("spawn")
        started = []
        for _ in range(count):
            parent, child = ctx.Pipe(duplex=True)
            process = ctx.Process(target=serve, args=(child, self._library), daemon=True)
            process.start()
            child.close()
            started.append(_Worker(process, parent))
        for worker in started:
            self._await_ready(worker)
            self._workers.append(worker)

    def _await_ready(self, worker: _Worker) -> None:
        if not worker.conn.poll(_START_TIMEOUT_S):
            worker.stop()
            raise SimulationError(f"ngspice worker did not start within {_START_TIMEOUT_S} s")
        try:
            status, detail = worker.conn.recv()
        except EOFError as exc:
            worker.stop()
            code = worker.process.exitcode
            raise _missing(self._library, f"worker died while loading, exit code {code}") from exc
        if status != "ready":
            worker.stop()
            raise _missing(self._library, detail)

    def _fill(self) -> None:
        for worker in [w for w in self._workers if w.jobs_done >= self._max_jobs]:
            self._workers.remove(worker)
            worker.stop()
        if len(self._workers) < self._size:
            self._start(self._size - len(self._workers))

    def run(self, jobs: Sequence[Job]) -> list[JobResult]:
        """Run jobs on the workers, in parallel, and return their results in order.

        Raises:
            NgspiceMissingError: ngspice cannot be loaded.
            SimulationError: a worker crashed or a job took longer than ``timeout_s``; the
                busy workers are killed and replaced on the next call.
        """
        results: dict[int, JobResult] = {}
        pending = list(range(len(jobs)))[::-1]
        busy: dict[int, tuple[int, float]] = {}  # id(worker) -> (job index, deadline)
        self._fill()
        try:
            while pending or busy:
                for worker in self._workers:
                    if id(worker) not in busy and pending:
                        index = pending.pop()
                        worker.conn.send(jobs[index])
                        busy[id(worker)] = (index, time.monotonic() + self._timeout_s)
                self._collect(busy, results)
        except SimulationError:
            self._discard([w for w in self._workers if id(w) in busy])
            raise
        return [results[i] for i in range(len(jobs))]

    def _collect(self, busy: dict[int, tuple[int, float]], results: dict[int, JobResult]) -> None:
        """Wait for the next finished job, a crash or a timeout among the busy workers."""
        active = [w for w in self._workers if id(w) in busy]
        deadline = min(busy[id(w)][1] for w in active)
        ready = wait(
            [w.conn for w in active] + [w.process.sentinel for w in active],
            timeout=max(0.0, deadline - time.monotonic()),
        )
        if not ready:
            raise SimulationError(
                f"ngspice did not finish a job within {self._timeout_s} s; its worker was "
                "killed (pass a larger timeout_s for long runs)"
            )
        for worker in active:
            if worker.conn in ready:
                try:
                    results[busy[id(worker)][0]] = worker.conn.recv()
                except EOFError:
                    continue
                del busy[id(worker)]
                worker.jobs_done += 1
        for worker in active:
            if id(worker) in busy and not worker.process.is_alive():
                worker.process.join(timeout=1.0)
                raise SimulationError(
                    f"ngspice crashed (worker exit code {worker.process.exitcode}) while "
                    "running a job; check the netlist for unsupported devices such as "
                    "'external' sources"
                )

    def _discard(self, workers: list[_Worker]) -> None:
        for worker in workers:
            self._workers.remove(worker)
            worker.process.kill()
            worker.process.join(timeout=1.0)
            worker.conn.close()
