"""One dispatch loop for every backend: one unit in flight per worker, retries, cancellation.

A backend supplies a :class:`Pool` of worker *slots*. Keeping a single unit in flight per slot
is what makes the guarantees exact: when a slot's worker dies, the unit it held is the one to
retry (no innocent neighbour is charged an attempt), and units not yet handed out are simply
never sent when the consumer stops.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator, Sequence
from enum import Enum
from typing import Any, Generic, Protocol, TypeVar

from .base import UnitFailure, UnitsFailed, WorkerInitError

S = TypeVar("S")  # a slot (a worker)
H = TypeVar("H")  # a handle on a unit in flight


class Outcome(Enum):
    """What happened to a unit in flight."""

    OK = "ok"
    RAISED = "raised"  # the unit's function raised (value = the exception)
    DIED = "died"  # its worker is gone (value = a description)
    INIT_FAILED = "init failed"  # the worker's init raised (value = the exception)


class Pool(Protocol, Generic[S, H]):
    """What a backend provides to :func:`dispatch`."""

    def start(self, n: int) -> list[S]:
        """Start ``n`` workers."""
        ...

    def submit(self, slot: S, unit: Any) -> H:
        """Hand ``unit`` to the (idle) worker ``slot``."""
        ...

    def wait(self, handles: Sequence[H]) -> list[H]:
        """Block until at least one handle is done; return the done ones."""
        ...

    def outcome(self, handle: H) -> tuple[Outcome, Any]:
        """The outcome of a done handle and its value (result, exception or description)."""
        ...

    def replace(self, slot: S) -> S:
        """A fresh worker in place of the dead ``slot``."""
        ...

    def close(self, *, abort: bool) -> None:
        """Stop every worker; ``abort``: at once, abandoning units in flight."""
        ...


def dispatch(
    pool: Pool[Any, Any], units: Sequence[Any], n_workers: int, *, max_attempts: int, fail_fast: bool
) -> Iterator[tuple[Any, Any]]:
    """Run ``units`` on ``pool``; yields ``(unit, result)`` as each finishes (see :mod:`pts.execution`)."""
    queue: deque[int] = deque(range(len(units)))
    attempts = [0] * len(units)
    failures: list[UnitFailure] = []
    inflight: dict[Any, tuple[Any, int]] = {}
    clean = False
    try:
        if not units:
            clean = True
            return
        free = pool.start(min(n_workers, len(units)))
        while queue or inflight:
            while free and queue:
                slot, i = free.pop(), queue.popleft()
                attempts[i] += 1
                inflight[pool.submit(slot, units[i])] = (slot, i)
            for h in pool.wait(list(inflight)):
                slot, i = inflight.pop(h)
                kind, value = pool.outcome(h)
                if kind is Outcome.DIED:
                    free.append(pool.replace(slot))
                    if attempts[i] < max_attempts:
                        queue.appendleft(i)  # retried next, on the fresh worker
                        continue
                    failures.append(UnitFailure(units[i], attempts[i], "worker died",
                                                f"its worker died on each of {attempts[i]} attempts ({value})"))
                else:
                    free.append(slot)
                if kind is Outcome.INIT_FAILED:
                    raise WorkerInitError(f"{value} (while starting {units[i]!r})") from value
                if kind is Outcome.RAISED:
                    failures.append(UnitFailure(units[i], attempts[i], "raised",
                                                f"raised {type(value).__name__}: {value}", value))
                if kind is Outcome.OK:
                    yield units[i], value
                elif fail_fast:
                    raise UnitsFailed(failures) from failures[0].error
        clean = True
        if failures:
            raise UnitsFailed(failures) from next((f.error for f in failures if f.error is not None), None)
    finally:
        # Reached on normal end, on an error, and when the consumer closes the generator
        # (Ctrl-C or break in its loop): queued units are dropped, running ones abandoned.
        pool.close(abort=not clean or bool(inflight))
