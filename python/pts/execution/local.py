"""The ``local`` backend: this machine, as pts always ran.

One worker runs the units in the caller's process (no start-up cost, nothing to pickle). More
workers are spawned processes (MuJoCo and EGL are not fork-safe), one single-process executor
each, so that a dead process names exactly the unit it was running.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from multiprocessing import get_context
from typing import Any

from . import worker
from .base import DEFAULT_MAX_ATTEMPTS, U, R, WorkerInitError, check_common, check_workers
from .dispatch import Outcome, dispatch


class LocalBackend:
    """Units on this machine: in this process (``workers=1``) or in ``workers`` spawned processes.

    Args:
        workers: worker processes (>= 1). With one worker, or a single unit, everything runs in the
            caller's process (a unit that crashes the process then crashes the caller).
        max_attempts: starts per unit when its worker process dies (>= 1).
    """

    name = "local"

    def __init__(self, workers: int = 1, *, max_attempts: int = DEFAULT_MAX_ATTEMPTS) -> None:
        check_workers(workers, allow_none=False)
        check_common(len, None, max_attempts)
        self.workers, self.max_attempts = workers, max_attempts

    def __repr__(self) -> str:
        return f"LocalBackend(workers={self.workers})"

    def map_unordered(
        self, fn: Callable[[U], R], units: Iterable[U], *, init: Callable[[], None] | None = None,
        fail_fast: bool = False,
    ) -> Iterator[tuple[U, R]]:
        """See :meth:`pts.execution.Backend.map_unordered`."""
        check_common(fn, init)
        todo = list(units)
        pool: _InProcess | _Processes
        if self.workers == 1 or len(todo) <= 1:
            pool = _InProcess(fn, init)
        else:
            pool = _Processes(fn, init)
        return dispatch(pool, todo, self.workers, max_attempts=self.max_attempts, fail_fast=fail_fast)

    def close(self) -> None:
        """Nothing to release (each map stops its processes)."""

    def __enter__(self) -> LocalBackend:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class _Done:
    """A unit run in process: its outcome (hashable by identity, as dispatch needs)."""

    __slots__ = ("kind", "value")

    def __init__(self, kind: Outcome, value: Any) -> None:
        self.kind, self.value = kind, value


class _InProcess:
    """The caller's process as the only worker; ``submit`` runs the unit there and then."""

    def __init__(self, fn: Callable[[Any], Any], init: Callable[[], None] | None) -> None:
        self.fn = fn
        worker.install(init)

    def start(self, n: int) -> list[int]:
        return [0]

    def submit(self, slot: int, unit: Any) -> _Done:
        try:
            return _Done(Outcome.OK, worker.run(self.fn, unit))
        except WorkerInitError as e:
            return _Done(Outcome.INIT_FAILED, e)
        except Exception as e:  # KeyboardInterrupt and SystemExit go through to the caller
            return _Done(Outcome.RAISED, e)

    def wait(self, handles: Sequence[_Done]) -> list[_Done]:
        return list(handles)

    def outcome(self, handle: _Done) -> tuple[Outcome, Any]:
        return handle.kind, handle.value

    def replace(self, slot: int) -> int:  # pragma: no cover - the caller's process cannot die and go on
        return slot

    def close(self, *, abort: bool) -> None:
        worker.install(None)


class _Processes:
    """One single-process executor per worker."""

    def __init__(self, fn: Callable[[Any], Any], init: Callable[[], None] | None) -> None:
        self.fn, self.init = fn, init
        self.live: list[ProcessPoolExecutor] = []

    def _new(self) -> ProcessPoolExecutor:
        ex = ProcessPoolExecutor(max_workers=1, mp_context=get_context("spawn"),
                                 initializer=worker.install_in_child, initargs=(self.init,))
        self.live.append(ex)
        return ex

    def start(self, n: int) -> list[ProcessPoolExecutor]:
        return [self._new() for _ in range(n)]

    def submit(self, slot: ProcessPoolExecutor, unit: Any) -> Future[Any]:
        with worker.starting_children():  # an executor starts its process on its first submit
            return slot.submit(worker.run, self.fn, unit)

    def wait(self, handles: Sequence[Future[Any]]) -> list[Future[Any]]:
        done, _ = wait(handles, return_when=FIRST_COMPLETED)
        return list(done)

    def outcome(self, handle: Future[Any]) -> tuple[Outcome, Any]:
        e = handle.exception()
        if e is None:
            return Outcome.OK, handle.result()
        if isinstance(e, BrokenProcessPool):
            return Outcome.DIED, "the worker process exited abruptly"
        if isinstance(e, WorkerInitError):
            return Outcome.INIT_FAILED, e
        return Outcome.RAISED, e

    def replace(self, slot: ProcessPoolExecutor) -> ProcessPoolExecutor:
        self.live.remove(slot)
        slot.shutdown(wait=True)
        return self._new()

    def close(self, *, abort: bool) -> None:
        for ex in self.live:
            if abort:
                # Units in flight would be thrown away anyway: stop their processes now rather
                # than make Ctrl-C wait for them. (The executor keeps them in ``_processes``.)
                for p in list((getattr(ex, "_processes", None) or {}).values()):
                    p.terminate()
            ex.shutdown(wait=True, cancel_futures=True)
        self.live.clear()
