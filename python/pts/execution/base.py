"""The backend contract and its errors."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import Any, Protocol, TypeVar, runtime_checkable

U = TypeVar("U")
R = TypeVar("R")

#: Attempts per unit when its worker dies (the first run included).
DEFAULT_MAX_ATTEMPTS = 3

#: What a user is told where the ray backend is asked for without Ray installed.
RAY_MISSING = ('the ray backend needs Ray, an optional dependency: pip install "pts[ray]" '
               '(from a source checkout: pip install ".[ray]")')


class WorkerInitError(RuntimeError):
    """A worker's ``init`` raised: no unit can run, so the whole map stops (the cause is chained)."""


@dataclass(frozen=True)
class UnitFailure:
    """Why one unit has no result.

    Attributes:
        unit: the unit as submitted.
        attempts: how many times it was started.
        reason: ``"raised"`` (the unit's function raised ``error``) or ``"worker died"``.
        message: one line for people.
        error: the exception the unit raised (None when its worker died).
    """

    unit: Any
    attempts: int
    reason: str
    message: str
    error: BaseException | None = None


class UnitsFailed(RuntimeError):
    """Some units have no result; ``failures`` says which and why (the other units were yielded).

    The first failure's exception, if any, is chained as ``__cause__``.
    """

    def __init__(self, failures: list[UnitFailure]) -> None:
        self.failures = list(failures)
        lines = [f"{len(failures)} unit(s) failed:"] + [f"  {f.unit!r}: {f.message}" for f in failures[:10]]
        if len(failures) > 10:
            lines.append(f"  ... and {len(failures) - 10} more")
        super().__init__("\n".join(lines))


@runtime_checkable
class Backend(Protocol):
    """Runs independent units; see :mod:`pts.execution`.

    Attributes:
        name: ``"local"`` or ``"ray"``.
    """

    name: str

    def map_unordered(
        self,
        fn: Callable[[U], R],
        units: Iterable[U],
        *,
        init: Callable[[], None] | None = None,
        fail_fast: bool = False,
    ) -> Iterator[tuple[U, R]]:
        """Yield ``(unit, fn(unit))`` for every unit as it finishes (any order).

        ``fn`` and ``init`` must be picklable (module-level functions, or ``functools.partial``
        of them) when the backend runs them elsewhere. ``init()`` runs once in each worker before
        its first unit; it prepares module-level state that ``fn`` reads.

        Raises:
            UnitsFailed: after the last result, if any unit failed (at the first with ``fail_fast``).
            WorkerInitError: at once, if ``init`` raised.
        """
        ...

    def close(self) -> None:
        """Release what the backend started (a local Ray instance); idempotent."""
        ...

    def __enter__(self) -> Backend: ...

    def __exit__(self, *exc: object) -> None: ...


def check_common(fn: Any, init: Any, max_attempts: int | None = None) -> None:
    """The argument checks every backend makes (clear errors before anything starts)."""
    if not callable(fn):
        raise TypeError(f"fn must be callable, got {type(fn).__name__}")
    if init is not None and not callable(init):
        raise TypeError(f"init must be callable or None, got {type(init).__name__}")
    if max_attempts is not None and (not isinstance(max_attempts, int) or max_attempts < 1):
        raise ValueError(f"max_attempts must be an int >= 1, got {max_attempts!r}")


def check_workers(workers: Any, *, allow_none: bool) -> None:
    """``workers`` is a positive int (or None where the backend can choose)."""
    if workers is None and allow_none:
        return
    if not isinstance(workers, int) or isinstance(workers, bool) or workers < 1:
        raise ValueError(f"workers must be an int >= 1{' or None' if allow_none else ''}, got {workers!r}")
