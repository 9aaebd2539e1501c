"""Entry points for experiments: TS demonstrations, SS episodes, TS replays.

All are reproducible from an integer seed; each call builds its scene once
(~0.3 s) unless one is passed in.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .recording import Recording
from .replay import replay
from .scene import Scene, SitUpConfig
from .situp import SitUpTask, run_episode
from .teacher import demonstrate_one

TASKS = ("situp",)


def _check_task(task: str) -> None:
    if task not in TASKS:
        raise ValueError(f"task must be one of {TASKS}, got {task!r}")


def _check_seed(seed: object) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an int, got {type(seed).__name__} {seed!r}")
    if seed < 0:
        raise ValueError(f"seed must be >= 0, got {seed}")
    return int(seed)


def demonstrate(
    task: str = "situp",
    n: int = 10,
    seed: int = 0,
    *,
    noise: bool = True,
    scene: Scene | None = None,
    config: SitUpConfig | None = None,
) -> list[Recording]:
    """``n`` teacher-supported demonstrations (paper: N_dm = 10), reproducible from ``seed``.

    Demonstration i uses the i-th child of ``SeedSequence(seed)``, so the first k of
    ``demonstrate(n=10)`` equal ``demonstrate(n=k)``.

    Returns:
        Recordings (kind "ts"), from 0.1 s before the first pull to 0.1 s after letting go.
    """
    _check_task(task)
    seed = _check_seed(seed)
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"n must be an int >= 1, got {n!r}")
    scene = scene or Scene(config)
    out = []
    for i, child in enumerate(np.random.SeedSequence(seed).spawn(int(n))):
        rec = demonstrate_one(scene, child, noise=noise)
        rec.meta["seed"] = (seed, i)
        out.append(rec)
    return out


def episode(
    actions: Sequence[int],
    seed: int = 0,
    *,
    task: SitUpTask | None = None,
    noise: bool = True,
) -> Recording:
    """One self-sustained sit-up episode with ``actions`` (one per decision, e.g. ``(1, 1)``)."""
    seed = _check_seed(seed)
    task = task or SitUpTask(noise=noise)
    return run_episode(task, actions, seed)


def replay_demonstration(demo: Recording, seed: int = 0, *, scene: Scene | None = None, **kw: object) -> Recording:
    """Replay a demonstration's joint trajectories without the teacher (see :func:`pts.sim.replay.replay`)."""
    seed = _check_seed(seed)
    return replay(scene or Scene(), demo, seed, **kw)  # type: ignore[arg-type]
