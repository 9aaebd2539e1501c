"""The worker side: run the caller's ``init`` once per worker, then units.

A worker is a process of a local pool, a Ray actor, or the caller's own process (one local
worker). ``init`` runs lazily before the first unit so that its failure reaches the driver as
a :class:`WorkerInitError` instead of a dead worker (which would be retried in vain).
"""

from __future__ import annotations

import builtins
import pickle
import signal
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

from .base import WorkerInitError

_state: dict[str, Any] = {"init": None, "ready": True}


def install(init: Callable[[], None] | None) -> None:
    """Remember ``init``; it runs before the next unit."""
    _state["init"], _state["ready"] = init, init is None


def install_in_child(init: Callable[[], None] | None) -> None:
    """:func:`install` in a pool process that leaves Ctrl-C to its parent (which stops
    submitting, keeps what finished and stops the pool), and that exits when its parent is gone
    (killed with -9 or by the OOM killer: nobody will read its results).

    The parent starts it with SIGINT blocked (:func:`starting_children`), so that a Ctrl-C at
    the terminal while it starts (the whole process group gets it) is ignored here instead of
    a traceback from the start-up; SIGINT is unblocked once ignored."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if hasattr(signal, "pthread_sigmask"):
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    _exit_with_parent()
    install(init)


def _exit_with_parent() -> None:
    import multiprocessing
    import os

    parent = multiprocessing.parent_process()
    if parent is None:  # pragma: no cover - a pool process always has one
        return

    def watch() -> None:
        parent.join()  # returns when the parent's end of the start-up pipe closes: it exited
        os._exit(1)

    threading.Thread(target=watch, name="pts-parent-watch", daemon=True).start()


@contextmanager
def starting_children() -> Iterator[None]:
    """Hold Ctrl-C back while worker processes start: the processes started in the block
    inherit SIGINT blocked (see :func:`install_in_child`), and a SIGINT that arrives meanwhile
    is raised as KeyboardInterrupt when the block ends, not in the middle of handing a process
    its start-up data (which it would report with a traceback). Only the main thread, with
    Python's own SIGINT handler, defers; elsewhere the block changes nothing but the mask."""
    masked = hasattr(signal, "pthread_sigmask")
    defer = (threading.current_thread() is threading.main_thread()
             and signal.getsignal(signal.SIGINT) is signal.default_int_handler)
    got: list[int] = []
    if defer:
        signal.signal(signal.SIGINT, lambda signum, frame: got.append(signum))
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT}) if masked else None
    try:
        yield
    finally:
        if old is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)
        if defer:
            signal.signal(signal.SIGINT, signal.default_int_handler)
            if got:
                raise KeyboardInterrupt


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
