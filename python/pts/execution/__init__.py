"""Where independent units of work run: this machine (``local``) or a Ray cluster (``ray``).

The experiments (a unit = one learning run) and batch encoding (a unit = a chunk of files)
hand their units to a :class:`Backend`; the backend yields each ``(unit, result)`` as it
finishes, in any order. Every backend keeps the same guarantees:

* each worker runs the caller's ``init`` once before its first unit (the experiments build a
  MuJoCo env there), so a unit's result depends on the unit and ``init`` only: same result
  whatever the backend or the number of workers;
* a unit whose worker died (killed, crashed, node lost) is retried on a fresh worker, up to
  ``max_attempts`` times, then reported by :class:`UnitsFailed` naming it: never silently lost;
* a unit that raises is reported with its id and the exception (not retried: code that raises
  once raises again), after the other units finished (or at once with ``fail_fast=True``);
* when the consumer stops (Ctrl-C, ``break``, an error), units not yet started are never run
  and the workers are stopped; what was yielded before is the caller's to keep.

    with get_backend("ray", address="auto") as backend:
        for unit, result in backend.map_unordered(work, units, init=setup):
            save(unit, result)
"""

from __future__ import annotations

from .base import Backend, UnitFailure, UnitsFailed, WorkerInitError
from .local import LocalBackend
from .registry import BACKENDS, get_backend, ray_available

__all__ = [
    "BACKENDS", "Backend", "LocalBackend", "RayBackend", "UnitFailure", "UnitsFailed", "WorkerInitError",
    "get_backend", "ray_available",
]


def __getattr__(name: str) -> object:
    # RayBackend imports nothing of Ray until used, but keep the module off the import path too.
    if name == "RayBackend":
        from .ray_backend import RayBackend

        return RayBackend
    raise AttributeError(f"module 'pts.execution' has no attribute {name!r}")
