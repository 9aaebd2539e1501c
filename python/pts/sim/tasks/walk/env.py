"""``pts/Walk-v0``: the self-sustained walk as a Gymnasium environment (paper Sec. III-A2).

* ``action_space = Discrete(3)``: a0, a1, a2 of Table II "walk actions";
* ``observation_space = Discrete(24)``: the grid cell of the head (Fig. 9,
  :mod:`pts.sim.tasks.walk.grid`; start 3, goal 21);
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

from ...actions import check_action
from ...env_base import DecisionEnv
from ...sensors import table_i_channels
from .grid import GOAL_STATE, WALK_GRID
from .scene import WalkConfig, WalkScene
from .walk import WalkTask


class WalkEnv(DecisionEnv):
    """The SS walk of the simulated iCub.

    Args:
        render_mode: None or ``"rgb_array"``.
        noise: sensor noise on (default) or off.
        action_noise_deg: std (deg) of seeded Gaussian noise on the commanded angles of the walk-action joints.
        config: scene parameters (default ``walk.toml``).
        width, height: rendered image size in pixels.
    """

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
        self._init_render(render_mode, width, height)
        self.scene = WalkScene(config, visual=render_mode is not None)
        self.task = WalkTask(self.scene, noise=noise, action_noise_deg=action_noise_deg)
        self.action_space = gym.spaces.Discrete(3)
        self.observation_space = gym.spaces.Discrete(WALK_GRID.n_cells)
        self._symbols = table_i_channels("walk")

    def _check_action(self, action: Any) -> int:
        return check_action(action)

    def _task_info(self) -> dict[str, Any]:
        out = self.task.outcome
        return {
            "diverged": out == "diverged", "goal_state": GOAL_STATE, "head_xyz": self.scene.head_xyz(),
            "outcome": out, "fell": out == "fell", "left_area": out == "left_area",
        }
