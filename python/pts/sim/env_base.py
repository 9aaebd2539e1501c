"""What the decision-interval environments share (``pts/SitUp-v0``, ``pts/Walk-v0``).

A task object runs the physics one decision at a time (``begin(rng) -> state``,
``act(action) -> state``, ``done``, ``success()``, ``recorder``); the environment adds the
Gymnasium contract on top: seeding, the end-of-trial reward of eq. (5) (+1 success, −1
failure, 0 before the end), the info dict, offscreen rendering.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np


def check_seed(seed: object) -> int | None:
    """``seed`` as an int >= 0 or None; TypeError / ValueError otherwise."""
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an int or None, got {type(seed).__name__} {seed!r}")
    if seed < 0:
        raise ValueError(f"seed must be >= 0, got {seed}")
    return int(seed)


class DecisionEnv(gym.Env[np.int64, np.int64]):
    """Base of the environments whose ``step`` runs one decision interval of ``self.task``.

    Subclasses set ``self.scene``, ``self.task``, the spaces, ``self._symbols`` and the render
    size in ``__init__`` (after :meth:`_init_render`), and implement :meth:`_check_action` and
    :meth:`_task_info` (the task's own info keys).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}
    scene: Any
    task: Any
    _symbols: dict[str, str]

    def _init_render(self, render_mode: str | None, width: int, height: int) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self._width, self._height = int(width), int(height)
        self._renderer: Any = None
        self._started = False

    def _check_action(self, action: Any) -> int:
        raise NotImplementedError

    def _task_info(self) -> dict[str, Any]:
        raise NotImplementedError

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Start an episode; returns ``(state index, info)``. ``seed`` makes it reproducible."""
        super().reset(seed=check_seed(seed))
        obs = self.task.begin(self.np_random)
        self._started = True
        return np.int64(obs), self._info()

    def step(self, action: Any):
        """Take ``action`` at the current decision time; returns the Gymnasium 5-tuple."""
        if not self._started or self.task.done:
            raise RuntimeError("the episode is over or has not started: call reset() first")
        obs = self.task.act(self._check_action(action))
        terminated = self.task.done
        reward = (1.0 if self.task.success() else -1.0) if terminated else 0.0
        return np.int64(obs), reward, terminated, False, self._info()

    def _info(self) -> dict[str, Any]:
        rec = self.task.recorder
        assert rec is not None
        return {
            "success": self.task.success(), "recording": rec.values, "channel_names": rec.names,
            "times": rec.times, "rate": 200.0, "symbols": dict(self._symbols),
            "t": float(self.scene.data.time), "actions": list(self.task.actions),
        } | self._task_info()

    def render(self) -> np.ndarray | None:
        """An RGB image (height, width, 3) uint8 of the scene, for ``render_mode="rgb_array"``."""
        if self.render_mode is None:
            return None
        from .render import Camera

        if self._renderer is None:
            self._renderer = Camera(self.scene, self._width, self._height)
        return self._renderer.frame()

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
