"""``pts/SitUp-v0``: the self-sustained sit-up as a Gymnasium environment.

* ``action_space = Discrete(3)``: a0, a1, a2 ("keep"), paper Table II;
* ``observation_space = Discrete(3)``: the state index of eq. (12);
* one ``step`` = one decision interval (0.0-0.6 s, 0.6-1.2 s); ``terminated``
  after the second (or when the physics diverged); never truncated;
* reward, paper eq. (5): +1 on success at t_e, -1 on failure at t_e (or
  divergence), 0 otherwise - learning code may recompute its own from ``info``;
* ``info``: ``success``, ``recording`` (float64, samples x channels, 200 Hz, the
  episode so far from t = 0), ``channel_names``, ``times`` (s), ``rate``,
  ``symbols`` (Table I: symbol -> channel), ``state_vector`` (deg),
  ``lean_deg`` (signed torso lean), ``t`` (s), ``actions``, ``diverged``.

``render_mode="rgb_array"`` renders the official meshes offscreen (set
``MUJOCO_GL=egl`` on a headless machine; :mod:`pts.sim` does so if no display).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from .scene import Scene, SitUpConfig
from .sensors import table_i_channels
from .situp import GOAL_STATE, SitUpTask, check_action


class SitUpEnv(gym.Env[np.int64, np.int64]):
    """The SS sit-up of the simulated iCub (paper Sec. III-A1).

    Args:
        render_mode: None or ``"rgb_array"``.
        noise: sensor noise on (default) or off.
        config: scene parameters (default ``situp.toml``); see :class:`pts.sim.scene.SitUpConfig`.
        width, height: rendered image size in pixels.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(
        self,
        render_mode: str | None = None,
        *,
        noise: bool = True,
        config: SitUpConfig | None = None,
        width: int = 320,
        height: int = 240,
    ):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self.scene = Scene(config, visual=render_mode is not None)
        self.task = SitUpTask(self.scene, noise=noise)
        self.action_space = gym.spaces.Discrete(3)
        self.observation_space = gym.spaces.Discrete(3)
        self._width, self._height = int(width), int(height)
        self._renderer: Any = None
        self._started = False
        self._symbols = table_i_channels("situp")

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Start an episode; returns ``(state index, info)``. ``seed`` makes it reproducible."""
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer))):
            raise TypeError(f"seed must be an int or None, got {type(seed).__name__} {seed!r}")
        if seed is not None and seed < 0:
            raise ValueError(f"seed must be >= 0, got {seed}")
        super().reset(seed=None if seed is None else int(seed))
        obs = self.task.begin(self.np_random)
        self._started = True
        return np.int64(obs), self._info()

    def step(self, action: Any):
        """Take ``action`` (0, 1, 2) at the current decision time; returns the Gymnasium 5-tuple."""
        if not self._started or self.task.done:
            raise RuntimeError("the episode is over or has not started: call reset() first")
        a = check_action(action)
        obs = self.task.act(a)
        terminated = self.task.done
        reward = 0.0
        if terminated:
            reward = 1.0 if self.task.success() else -1.0
        return np.int64(obs), reward, terminated, False, self._info()

    def _info(self) -> dict[str, Any]:
        rec = self.task.recorder
        assert rec is not None
        return {
            "success": self.task.success(),
            "recording": rec.values,
            "channel_names": rec.names,
            "times": rec.times,
            "rate": 200.0,
            "symbols": dict(self._symbols),
            "state_vector": self.task.state_vector(),
            "lean_deg": self.scene.torso_lean_deg(),
            "t": float(self.scene.data.time),
            "actions": list(self.task.actions),
            "diverged": self.task.diverged,
            "goal_state": GOAL_STATE,
        }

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
