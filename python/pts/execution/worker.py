"""The worker side: run the caller's ``init`` once per worker, then units.

A worker is a process of a local pool, a Ray actor, or the caller's own process (one local
worker). ``init`` runs lazily before the first unit so that its failure reaches the driver as
a :class:`WorkerInitError` instead of a dead worker (which would be retried in vain).
"""

from __future__ import annotations

import builtins
import pickle
import signal
from collections.abc import Callable
from typing import Any

from .base import WorkerInitError

_state: dict[str, Any] = {"init": None, "ready": True}


def install(init: Callable[[], None] | None) -> None:
    """Remember ``init``; it runs before the next unit."""
    _state["init"], _state["ready"] = init, init is None


def install_in_child(init: Callable[[], None] | None) -> None:
    """:func:`install` in a pool process that leaves Ctrl-C to its parent (which stops
    submitting, keeps what finished and stops the pool)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    install(init)


def run(fn: Callable[[Any], Any], unit: Any) -> Any:
    """``fn(unit)``, after this worker's ``init`` if it has not run yet."""
    if not _state["ready"]:
        try:
            _state["init"]()
        except Exception as e:
            raise WorkerInitError(f"worker initialisation failed: {type(e).__name__}: {e}") from e
        _state["ready"] = True
    try:
        return fn(unit)
    except Exception as e:
        raise portable(e) from None


def portable(e: Exception) -> Exception:
    """``e`` if it survives pickling (it must reach the driver), else its nearest built-in base
    class with the same message (an exception whose ``__init__`` takes other arguments than
    its ``args`` cannot be rebuilt on the other side)."""
    try:
        pickle.loads(pickle.dumps(e))
        return e
    except Exception:
        base = next(c for c in type(e).__mro__ if getattr(builtins, c.__name__, None) is c)
        return base(str(e))
