"""Entry points of the walking task (called by :mod:`pts.sim.api`): TS demonstrations, SS walks."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ...recording import Recording
from .scene import WalkConfig, WalkScene
from .teacher import SUPPORTS, demonstrate_walk
from .walk import WalkTask, check_noise, run_walk


def demonstrate_walks(
    n: int,
    seed: int,
    *,
    support: str = "good",
    noise: bool = True,
    scene: WalkScene | None = None,
    config: WalkConfig | None = None,
) -> list[Recording]:
    """``n`` TS walks; demonstration i uses child i of ``SeedSequence(seed)``; meta seed, steps, support."""
    if support not in SUPPORTS:
        raise ValueError(f"support must be one of {SUPPORTS}, got {support!r}")
    if scene is not None and not isinstance(scene, WalkScene):  # e.g. the sit-up's Scene
        raise ValueError(
            f"scene is a {type(scene).__name__}, not a walking scene: task must be one of "
            "('situp', 'walk') with its own scene (walk: WalkScene(start='home'))"
        )
    if scene is None:
        scene = WalkScene(config, start="home")
    elif scene.start != "home":
        raise ValueError("the TS walk starts in 'home': pass WalkScene(start='home')")
    out = []
    for i, child in enumerate(np.random.SeedSequence(seed).spawn(n)):
        rec = demonstrate_walk(scene, child, support=support, noise=noise)
        rec.meta["seed"] = (seed, i)
        out.append(rec)
    return out


def walk_episode(
    actions: Sequence[int], seed: int, *, action_noise_deg: float = 0.0, noise: bool = True, task: WalkTask | None = None
) -> Recording:
    """One SS walk (see :func:`pts.sim.api.walk_episode`)."""
    global _DEFAULT_TASK
    sigma = check_noise(action_noise_deg)
    if task is None:  # one scene per process (building one takes ~0.8 s; every trial resets it fully)
        if _DEFAULT_TASK is None:
            _DEFAULT_TASK = WalkTask()
        task = _DEFAULT_TASK
    elif not isinstance(task, WalkTask):
        raise TypeError(f"task must be a WalkTask, got {type(task).__name__}")
    task.noise, task.action_noise_deg = noise, sigma
    return run_walk(task, actions, seed)


_DEFAULT_TASK: WalkTask | None = None
