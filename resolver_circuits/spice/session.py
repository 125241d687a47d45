"""Parent side of the ngspice workers, and the messages both sides exchange.

``NgspiceSession`` starts each worker as ``python -P -m resolver_circuits.spice.worker``, a
fresh interpreter that never imports the caller's ``__main__`` (multiprocessing's "spawn"
would, which breaks scripts without an ``if __name__ == "__main__":`` guard). A worker reads
pickled ``Job``s from its stdin and writes pickled ``JobResult``s to its stdout, framed by
``multiprocessing.connection.Connection`` (a length prefix, then the pickle); its stderr goes
to a temporary file whose last line explains a worker that died. The session waits with a
timeout, kills a worker that hangs, notices one that died, and replaces a worker after
``max_jobs_per_worker`` jobs so that ngspice's per-circuit leaks stay bounded.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from multiprocessing.connection import Connection, wait
from types import TracebackType
from typing import IO, Any

import numpy.typing as npt

from resolver_circuits.errors import NgspiceMissingError, SimulationError

__all__ = [
    "INSTALL_HINT",
    "PEAK",
    "Job",
    "JobResult",
    "NgspiceSession",
    "SweepBoards",
    "await_ready",
    "crash_error",
]

INSTALL_HINT = "sudo apt-get install ngspice libngspice0"
PEAK = "__peak__"
_START_TIMEOUT_S = 60.0
_WORKER_MODULE = "resolver_circuits.spice.worker"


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


@dataclass(frozen=True, slots=True)
class SweepBoards:
    """Many boards of one testbench (``spice.sweeps``): the first board's testbench is
    loaded once; board k runs its ``alters[k]`` (``alter`` commands, none for the first),
    then ``command``; each board answers with its own ``JobResult`` (``vectors`` and
    ``PEAK``), in order.
    """

    circuit: str
    alters: tuple[tuple[str, ...], ...]
    command: str
    vectors: tuple[str, ...]


def _child_env() -> dict[str, str]:
    """The caller's environment (``NGSPICE_LIBRARY_PATH`` included) and import path, so the
    worker imports the same modules (this package, PySpice, numpy) as the caller."""
    paths = (os.path.abspath(p) for p in sys.path if p)  # the worker runs in its own folder
    return {**os.environ, "PYTHONPATH": os.pathsep.join(paths)}


def _describe(code: int | None) -> str:
    if code is None:
        return "still running"
    if code < 0:
        with contextlib.suppress(ValueError):
            return f"killed by {signal.Signals(-code).name}"
    return f"exit code {code}"


@dataclass(slots=True)
class _Worker:
    """One worker process and the two pipe ends (and the stderr file) the parent holds."""

    process: subprocess.Popen[bytes]
    requests: Connection  # parent -> child's stdin
    replies: Connection  # child's stdout -> parent
    stderr: IO[bytes]
    folder: tempfile.TemporaryDirectory[str]
    jobs_done: int = 0

    @classmethod
    def start(cls) -> _Worker:
        """Start ``python -P -m resolver_circuits.spice.worker`` with pipes on stdin/stdout."""
        stderr = tempfile.TemporaryFile(prefix="rc_ngspice_")  # noqa: SIM115 (closed by kill)
        # an empty working folder: ngspice runs the commands of a .spiceinit in its working
        # folder, and the caller's may hold one from someone else (docs/security.md)
        folder = tempfile.TemporaryDirectory(prefix="rc_ngspice_")
        child_stdin, requests = os.pipe()
        replies, child_stdout = os.pipe()
        try:
            process = subprocess.Popen(
                [sys.executable, "-P", "-m", _WORKER_MODULE],
                stdin=child_stdin,
                stdout=child_stdout,
                stderr=stderr,
                env=_child_env(),
                cwd=folder.name,
            )
        except OSError as exc:
            os.close(requests)
            os.close(replies)
            stderr.close()
            folder.cleanup()
            raise SimulationError(f"cannot start an ngspice worker: {exc}") from exc
        finally:
            os.close(child_stdin)
            os.close(child_stdout)
        return cls(
            process,
            Connection(requests, readable=False),
            Connection(replies, writable=False),
            stderr,
            folder,
        )

    def last_words(self) -> str:
        """The last non-empty line the worker wrote to stderr, or "" if none."""
        self.stderr.seek(0, os.SEEK_END)
        self.stderr.seek(max(0, self.stderr.tell() - 4096))
        lines = self.stderr.read().decode("utf-8", "replace").splitlines()
        return next((line.strip() for line in reversed(lines) if line.strip()), "")

    def ended(self) -> str:
        """After its pipe closed: how the worker ended, e.g. "killed by SIGSEGV: <stderr>"."""
        with contextlib.suppress(subprocess.TimeoutExpired):
            self.process.wait(timeout=1.0)
        words = self.last_words()
        return _describe(self.process.returncode) + (f": {words}" if words else "")

    def stop(self) -> None:
        """Ask the worker to quit; kill it (we started it) if it does not within a second."""
        with contextlib.suppress(OSError, ValueError):
            self.requests.send(None)
        with contextlib.suppress(subprocess.TimeoutExpired):
            self.process.wait(timeout=1.0)
        self.kill()

    def kill(self) -> None:
        """Kill the worker if it still runs, reap it and close the parent's ends."""
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()
        self.requests.close()
        self.replies.close()
        self.stderr.close()
        self.folder.cleanup()


class NgspiceSession:
    """A small pool of ngspice worker processes; use it as a context manager.

    Args:
        workers: number of worker processes (jobs of one ``run`` call run in parallel).
        timeout_s: longest time one job may take before its worker is killed.
        max_jobs_per_worker: a worker is replaced after this many jobs.

    Raises:
        NgspiceMissingError: (from ``run``) the ngspice shared library cannot be loaded.
        SimulationError: (from ``run``) a worker could not start for another reason.
    """

    def __init__(
        self, workers: int = 1, timeout_s: float = 600.0, max_jobs_per_worker: int = 200
    ) -> None:
        if workers < 1 or timeout_s <= 0 or max_jobs_per_worker < 1:
            raise ValueError(
                f"need workers >= 1, timeout_s > 0, max_jobs_per_worker >= 1; got {workers}, "
                f"{timeout_s}, {max_jobs_per_worker}"
            )
        self._size = workers
        self._timeout_s = timeout_s
        self._max_jobs = max_jobs_per_worker
        self._workers: list[_Worker] = []
        self._launched: list[_Worker] = []  # started by ``launch``, not yet waited for

    @property
    def workers(self) -> int:
        """How many worker processes the session keeps."""
        return self._size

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
        while self._launched:
            self._launched.pop().kill()
        while self._workers:
            self._workers.pop().stop()

    def launch(self) -> None:
        """Start the missing workers now, without waiting for them to load ngspice (the
        first ``run`` waits): their start overlaps the caller's own work."""
        missing = self._size - len(self._workers) - len(self._launched)
        self._launched += [_Worker.start() for _ in range(max(0, missing))]

    def _start(self, count: int) -> None:
        """Start ``count`` workers in parallel and wait until each has loaded ngspice."""
        started: list[_Worker] = []
        try:
            started += [_Worker.start() for _ in range(count)]
            for worker in started:
                await_ready(worker)
        except BaseException:
            for worker in started:
                worker.kill()
            raise
        self._workers += started

    @contextlib.contextmanager
    def lanes(self) -> Iterator[list[NgspiceSession]]:
        """This session's workers (started now if need be) lent out as one-worker sessions,
        one per worker, for callers that run jobs from several threads: each lane is used by
        one thread at a time. The workers come back to this session at the end."""
        self._fill()
        lent = []
        for worker in self._workers:
            lane = NgspiceSession(1, self._timeout_s, self._max_jobs)
            lane._workers = [worker]
            lent.append(lane)
        self._workers = []
        try:
            yield lent
        finally:
            for lane in lent:
                self._workers += lane._workers
                lane._workers = []

    def _fill(self) -> None:
        launched, self._launched = self._launched, []
        try:
            for worker in launched:
                await_ready(worker)
        except BaseException:
            for worker in launched:
                worker.kill()
            raise
        self._workers += launched
        for worker in [w for w in self._workers if w.jobs_done >= self._max_jobs]:
            self._workers.remove(worker)
            worker.stop()
        if len(self._workers) < self._size:
            self._start(self._size - len(self._workers))

    def run(self, jobs: Sequence[Job]) -> list[JobResult]:
        """Run jobs on the workers, in parallel, and return their results in order.

        Raises:
            NgspiceMissingError: ngspice cannot be loaded.
            SimulationError: a worker could not start, crashed, or a job took longer than
                ``timeout_s``; the busy workers are killed and replaced on the next call.
        """
        return self._dispatch(jobs)

    def run_sweeps(self, sweeps: Sequence[SweepBoards]) -> list[list[JobResult]]:
        """Run board sweeps on the workers, in parallel (as ``run``): one list of board
        results per message, in order."""
        return self._dispatch(sweeps)

    def _dispatch(self, jobs: Sequence[Any]) -> list[Any]:
        results: dict[int, Any] = {}
        pending = list(range(len(jobs)))[::-1]
        busy: dict[int, tuple[int, float]] = {}  # id(worker) -> (job index, deadline)
        self._fill()
        try:
            while pending or busy:
                for worker in self._workers:
                    if id(worker) not in busy and pending:
                        index = pending.pop()
                        busy[id(worker)] = (index, time.monotonic() + self._timeout_s)
                        self._send(worker, jobs[index])
                self._collect(busy, results)
        except SimulationError:
            for worker in [w for w in self._workers if id(w) in busy]:
                self._workers.remove(worker)
                worker.kill()
            raise
        return [results[i] for i in range(len(jobs))]

    def _send(self, worker: _Worker, job: Job | SweepBoards) -> None:
        try:
            worker.requests.send(job)
        except OSError:  # the pipe broke: the worker died between jobs
            raise crash_error(worker) from None

    def _collect(self, busy: dict[int, tuple[int, float]], results: dict[int, Any]) -> None:
        """Wait for the next finished jobs, a crash or a timeout among the busy workers."""
        active = [w for w in self._workers if id(w) in busy]
        deadline = min(busy[id(w)][1] for w in active)
        ready = wait([w.replies for w in active], timeout=max(0.0, deadline - time.monotonic()))
        if not ready:
            raise SimulationError(
                f"ngspice did not finish a job within {self._timeout_s} s; its worker was "
                "killed (pass a larger timeout_s for long runs)"
            )
        crashed = []
        for worker in (w for w in active if w.replies in ready):
            try:
                results[busy[id(worker)][0]] = worker.replies.recv()
            except (EOFError, OSError):
                crashed.append(worker)
                continue
            del busy[id(worker)]
            worker.jobs_done += 1
        if crashed:
            raise crash_error(crashed[0])


def await_ready(worker: _Worker) -> None:
    """Wait for a started worker's first message: ngspice loaded, or why not.

    Raises:
        NgspiceMissingError: the shared library cannot be loaded.
        SimulationError: the worker did not start or died while starting.
    """
    if not wait([worker.replies], timeout=_START_TIMEOUT_S):
        raise SimulationError(f"ngspice worker did not start within {_START_TIMEOUT_S} s")
    try:
        status, detail = worker.replies.recv()
    except (EOFError, OSError):
        raise SimulationError(
            f"the ngspice worker exited while starting ({worker.ended()}); run "
            f"`{sys.executable} -m {_WORKER_MODULE} </dev/null` to see the whole error"
        ) from None
    if status != "ready":
        raise NgspiceMissingError(
            f"cannot load the ngspice shared library ({detail}); install it with "
            f"`{INSTALL_HINT}` or point NGSPICE_LIBRARY_PATH at libngspice.so.0"
        )


def crash_error(worker: _Worker) -> SimulationError:
    """The error for a worker whose pipe closed while it ran a job."""
    return SimulationError(
        f"ngspice crashed ({worker.ended()}) while running a job; check the netlist for "
        "unsupported devices such as 'external' sources"
    )
