"""What a learning worker process holds between its units (one per process, set by the backend's init).

The experiments and sweeps hand their learning runs to :mod:`pts.execution` backends; each
worker process builds the environment once and keeps it, with the demonstrations and the
learning settings, in one :class:`LearningWorker`. :func:`install` sets it (from the backend's
``init``), :func:`current` reads it (from a unit).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..learn import QConfig, RunConfig
from .demonstration import DemoPhase


@dataclass
class LearningWorker:
    """A worker's environment, demonstrations and learning settings.

    Attributes:
        env: the unwrapped Gymnasium env (built once per worker).
        demo: the demonstration phase the sub-goals come from.
        q, run: the Q-learning constants and run limits (experiments; a sweep resolves them per unit).
        online: reward and update after every step.
        shaping: ``"paper"`` or ``"potential"``.
        task: the sweep's shared settings (:class:`~pts.experiments.sweep.units.SweepTask`), else None.
        phases: demonstration phases re-encoded with other RSST windows, by their overrides (sweeps).
    """

    env: Any
    demo: DemoPhase
    q: QConfig = field(default_factory=QConfig)
    run: RunConfig = field(default_factory=RunConfig)
    online: bool = False
    shaping: str = "paper"
    task: Any = None
    phases: dict[Any, DemoPhase] = field(default_factory=dict)


_current: LearningWorker | None = None


def make_env(env_id: str, env_kwargs: dict[str, Any] | None = None) -> Any:
    """``gym.make(env_id, **env_kwargs).unwrapped``, the pts environments registered first."""
    import gymnasium as gym

    from .. import sim

    sim.register_envs()
    return gym.make(env_id, **(env_kwargs or {})).unwrapped


def install(worker: LearningWorker) -> None:
    """Make ``worker`` this process's learning worker (called by a backend's ``init``)."""
    global _current
    _current = worker


def current() -> LearningWorker:
    """This process's learning worker.

    Raises:
        RuntimeError: if none was installed (the backend's ``init`` did not run here).
    """
    if _current is None:
        raise RuntimeError("no learning worker in this process: the backend's init did not run")
    return _current
