"""The ``ray`` backend: units on a Ray cluster, or on a Ray instance started on this machine.

One Ray actor per worker (1 CPU each). An actor is a long-lived process that keeps what
``init`` built (a MuJoCo env, the demonstrations), exactly like a local pool process, so a
unit costs one method call; and because each actor holds one unit at a time, a dead actor
names the unit to retry, and units not yet handed out are never sent when the driver stops.
(Plain tasks with a per-process cache would re-run ``init`` wherever Ray starts a new worker
process and would need ``ray.cancel`` for the queued ones.)
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Any

from . import ray_safety, worker
from .base import DEFAULT_MAX_ATTEMPTS, RAY_MISSING, U, R, WorkerInitError, check_common, check_workers
from .dispatch import Outcome, dispatch


def _ray() -> Any:
    try:
        import ray
    except ImportError as e:
        raise ImportError(RAY_MISSING) from e
    return ray


class _Actor:
    """The body of a worker actor (made remote in :meth:`RayBackend._actor_class`)."""

    def __init__(self, init: Callable[[], None] | None) -> None:
        worker.install(init)

    def run(self, fn: Callable[[Any], Any], unit: Any) -> Any:
        return worker.run(fn, unit)


class RayBackend:
    """Units on Ray: ``ray.init(address=...)`` joins a cluster; no address starts Ray here.

    Args:
        address: ``"auto"`` (the cluster this machine is part of), ``"host:6379"``, or
            ``"ray://host:10001"`` (Ray Client, needs ``pip install "ray[client]"``). None:
            ``$RAY_ADDRESS`` if set, else a local Ray instance.
        num_cpus: CPUs of a local instance (default: all); not allowed with an address.
        workers: at most this many actors (default: one per CPU Ray reports).
        max_attempts: starts per unit when its actor dies (>= 1).
        init_options: more keywords for ``ray.init`` (e.g. ``runtime_env``).
        connect_timeout_s: how long a TCP connect to the address may take before
            :class:`~pts.execution.ray_safety.RayStartError` (Ray itself would retry for minutes).

    Ray is started on first use (not here) and, if this backend started it, stopped by
    :meth:`close`; an already initialised Ray (``ray.is_initialized()``) is used as it is.
    A local instance is for this machine only (every Ray server on 127.0.0.1, no dashboard;
    see :mod:`pts.execution.ray_safety`).
    """

    name = "ray"

    def __init__(
        self, address: str | None = None, *, num_cpus: int | None = None, workers: int | None = None,
        max_attempts: int = DEFAULT_MAX_ATTEMPTS, init_options: dict[str, Any] | None = None,
        connect_timeout_s: float = ray_safety.CONNECT_TIMEOUT_S,
    ) -> None:
        if address is not None and (not isinstance(address, str) or not address.strip()):
            raise ValueError(f"address must be a non-empty string or None, got {address!r}")
        if num_cpus is not None:
            check_workers(num_cpus, allow_none=False)
            if address is not None:
                raise ValueError("num_cpus sizes a local Ray instance; a cluster at an address has its own CPUs")
        check_workers(workers, allow_none=True)
        check_common(len, None, max_attempts)
        _ray()  # fail now, with the install hint, rather than at the first map
        self.address, self.num_cpus, self.workers = address, num_cpus, workers
        self.max_attempts = max_attempts
        self.init_options = dict(init_options or {})
        if not connect_timeout_s > 0:
            raise ValueError(f"connect_timeout_s must be > 0, got {connect_timeout_s!r}")
        self.connect_timeout_s = float(connect_timeout_s)
        self._started = False
        self._actor_cls: Any = None

    def __repr__(self) -> str:
        return f"RayBackend(address={self.address!r}, num_cpus={self.num_cpus}, workers={self.workers})"

    def start(self) -> float:
        """Connect to (or start) Ray now; returns the CPUs it reports. Idempotent.

        Raises:
            RayStartError: the address cannot be reached within ``connect_timeout_s``
                (:mod:`.ray_safety`).
        """
        ray = _ray()
        if not ray.is_initialized():
            address = self.address or os.environ.get("RAY_ADDRESS") or None
            if address is not None:
                ray_safety.check_reachable(address, self.connect_timeout_s)
                opts = dict(self.init_options)
                if self.address is not None:
                    opts["address"] = self.address
                self._started = True
                ray_safety.init_within(lambda: ray.init(**opts), address)
            else:
                self._start_local(ray)
        return float(ray.cluster_resources().get("CPU", 1.0))

    def _start_local(self, ray: Any) -> None:
        """A Ray instance for this machine only; Ctrl-C meanwhile shuts it down again."""
        opts = ray_safety.local_options(self.init_options)
        if self.num_cpus is not None:
            opts["num_cpus"] = self.num_cpus
        self._started = True  # before ray.init: whatever it started is ours to stop
        try:
            with ray_safety.held_interrupts() as interrupted, ray_safety.loopback_kept():
                ray.init(**opts)
            if interrupted():
                raise KeyboardInterrupt
        except BaseException:
            self.close()
            raise

    def n_workers(self) -> int:
        """The number of actors a map starts (at most, when there are fewer units)."""
        cpus = max(1, int(self.start()))
        return cpus if self.workers is None else self.workers

    def map_unordered(
        self, fn: Callable[[U], R], units: Iterable[U], *, init: Callable[[], None] | None = None,
        fail_fast: bool = False,
    ) -> Iterator[tuple[U, R]]:
        """See :meth:`pts.execution.Backend.map_unordered`."""
        check_common(fn, init)
        todo = list(units)

        def run() -> Iterator[tuple[U, R]]:
            n = self.n_workers() if todo else 1
            yield from dispatch(_Actors(self._actor(), fn, init), todo, n,
                                max_attempts=self.max_attempts, fail_fast=fail_fast)

        return run()

    def _actor(self) -> Any:
        if self._actor_cls is None:
            self._actor_cls = _ray().remote(num_cpus=1, max_restarts=0)(_Actor)
        return self._actor_cls

    def close(self) -> None:
        """Shut Ray down if this backend started it."""
        if self._started:
            self._started = False
            _ray().shutdown()

    def __enter__(self) -> RayBackend:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class _Actors:
    """Ray actors as dispatch slots; a handle is the ObjectRef of one ``run`` call."""

    def __init__(self, cls: Any, fn: Callable[[Any], Any], init: Callable[[], None] | None) -> None:
        self.ray = _ray()
        self.cls, self.fn = cls, fn
        # Shipped to the object store once; every actor reads the same copy.
        self.init_ref = self.ray.put(init)
        self.fn_ref = self.ray.put(fn)
        self.live: list[Any] = []

    def _new(self) -> Any:
        a = self.cls.remote(self.init_ref)
        self.live.append(a)
        return a

    def start(self, n: int) -> list[Any]:
        return [self._new() for _ in range(n)]

    def submit(self, slot: Any, unit: Any) -> Any:
        return slot.run.remote(self.fn_ref, unit)

    def wait(self, handles: Sequence[Any]) -> list[Any]:
        done, _ = self.ray.wait(list(handles), num_returns=1)
        return list(done)

    def outcome(self, handle: Any) -> tuple[Outcome, Any]:
        exc = self.ray.exceptions
        try:
            return Outcome.OK, self.ray.get(handle)
        except exc.RayTaskError as e:  # the unit (or init) raised inside the actor
            cause = getattr(e, "cause", None) or e
            if isinstance(cause, WorkerInitError):
                return Outcome.INIT_FAILED, cause
            return Outcome.RAISED, cause
        except exc.RayError as e:  # actor died, node lost, object lost
            first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
            return Outcome.DIED, f"{type(e).__name__}: {first}"

    def replace(self, slot: Any) -> Any:
        self._kill(slot)
        return self._new()

    def _kill(self, a: Any) -> None:
        if a in self.live:
            self.live.remove(a)
        try:
            self.ray.kill(a, no_restart=True)
        except Exception:  # already gone
            pass

    def close(self, *, abort: bool) -> None:
        for a in list(self.live):
            self._kill(a)
