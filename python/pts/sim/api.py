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
from .tasks.situp.situp import SitUpTask, run_episode
from .tasks.situp.teacher import demonstrate_one

TASKS = ("situp", "walk")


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
    support: str = "good",
) -> list[Recording]:
    """``n`` teacher-supported demonstrations (paper: N_dm = 10), reproducible from ``seed``.

    Demonstration i uses the i-th child of ``SeedSequence(seed)``, so the first k of
    ``demonstrate(n=10)`` equal ``demonstrate(n=k)``. ``task="walk"``: the TS walk
    (:mod:`pts.sim.tasks.walk.teacher`), ``support`` "good" or "bad" (a foot sticks at the
    third step); ``scene``/``config`` are then a ``WalkScene``/``WalkConfig``.

    Returns:
        Recordings (kind "ts"); sit-up: from 0.1 s before the first pull to 0.1 s after
        letting go; walk: from 0.1 s before the first stimulus to 0.1 s after the last step.
    """
    _check_task(task)
    seed = _check_seed(seed)
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"n must be an int >= 1, got {n!r}")
    if task == "walk":
        from .tasks.walk.api import demonstrate_walks

        return demonstrate_walks(int(n), seed, support=support, noise=noise, scene=scene, config=config)  # type: ignore[arg-type]
    if support != "good":
        raise ValueError(f"support applies to the walk only, got support={support!r} for {task!r}")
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


def walk_episode(
    actions: Sequence[int],
    seed: int = 0,
    *,
    action_noise_deg: float = 0.0,
    noise: bool = True,
    task: object = None,
) -> Recording:
    """One self-sustained walk with ``actions`` (one per decision at 0.0, 0.4, 0.8 s, e.g. ``(0, 1, 2)``).

    ``action_noise_deg``: std (deg) of seeded Gaussian noise on the commanded angles of the walk-action joints (``walk.toml [task] noise_joints``)
    (paper Sec. III-B2: 10). Pass a ``pts.sim.tasks.walk.walk.WalkTask`` as ``task`` to reuse its scene
    (its own ``noise``/``action_noise_deg`` are then replaced by these). Equals
    ``gymnasium.make("pts/Walk-v0", ...)`` reset with ``seed`` and stepped with ``actions``.
    Without ``task`` one scene per process is built on first use and reused (~0.1 s per call after).
    """
    from .tasks.walk.api import walk_episode as _walk_episode

    return _walk_episode(actions, _check_seed(seed), action_noise_deg=action_noise_deg, noise=noise, task=task)  # type: ignore[arg-type]
