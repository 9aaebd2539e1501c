"""``pts/Walk-v0``: the self-sustained walk as a Gymnasium environment (paper Sec. III-A2).

* ``action_space = Discrete(3)``: a0, a1, a2 of Table II "walk actions";
* ``observation_space = Discrete(24)``: the grid cell of the head (Fig. 9,
  :mod:`pts.sim.walk_grid`; start 3, goal 21);
* one ``step`` = one decision interval (0.0-0.4, 0.4-0.8, 0.8-1.6 s), cut short when
  the trial ends: head in the goal cell (reward +1, ``info["success"]``), fallen or
  left the workspace (reward -1), 1.6 s without the goal (reward -1), diverged
  physics (reward -1); 0 otherwise. Never truncated;
* ``info``: as ``pts/SitUp-v0`` - ``success``, ``recording`` (float64, samples x
  channels, 200 Hz, from t = 0), ``channel_names``, ``times`` (s), ``rate``,
  ``symbols`` (Table I walk set), ``t`` (s), ``actions``, ``diverged``,
  ``goal_state`` - plus ``head_xyz`` (m), ``outcome``, ``fell``, ``left_area``.

``render_mode="rgb_array"`` renders the official meshes offscreen.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from .sensors import table_i_channels
from .situp import check_action
from .walk import WalkTask
from .walk_grid import GOAL_STATE, WALK_GRID
from .walk_scene import WalkConfig, WalkScene


class WalkEnv(gym.Env[np.int64, np.int64]):
    """The SS walk of the simulated iCub.

    Args:
        render_mode: None or ``"rgb_array"``.
        noise: sensor noise on (default) or off.
        action_noise_deg: std (deg) of seeded Gaussian noise on the commanded angles of the walk-action joints.
        config: scene parameters (default ``walk.toml``).
        width, height: rendered image size in pixels.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(
        self,
        render_mode: str | None = None,
        *,
        noise: bool = True,
        action_noise_deg: float = 0.0,
        config: WalkConfig | None = None,
        width: int = 320,
        height: int = 240,
    ):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self.scene = WalkScene(config, visual=render_mode is not None)
        self.task = WalkTask(self.scene, noise=noise, action_noise_deg=action_noise_deg)
        self.action_space = gym.spaces.Discrete(3)
        self.observation_space = gym.spaces.Discrete(WALK_GRID.n_cells)
        self._width, self._height = int(width), int(height)
        self._renderer: Any = None
        self._started = False
        self._symbols = table_i_channels("walk")

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Start a trial; returns ``(cell index, info)``. ``seed`` makes it reproducible."""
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
            raise RuntimeError("the trial is over or has not started: call reset() first")
        obs = self.task.act(check_action(action))
        terminated = self.task.done
        reward = 0.0
        if terminated:
            reward = 1.0 if self.task.success() else -1.0
        return np.int64(obs), reward, terminated, False, self._info()

    def _info(self) -> dict[str, Any]:
        rec = self.task.recorder
        assert rec is not None
        out = self.task.outcome
        return {
            "success": self.task.success(),
            "recording": rec.values,
            "channel_names": rec.names,
            "times": rec.times,
            "rate": 200.0,
            "symbols": dict(self._symbols),
            "t": float(self.scene.data.time),
            "actions": list(self.task.actions),
            "diverged": out == "diverged",
            "goal_state": GOAL_STATE,
            "head_xyz": self.scene.head_xyz(),
            "outcome": out,
            "fell": out == "fell",
            "left_area": out == "left_area",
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
