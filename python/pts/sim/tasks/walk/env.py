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
  ``goal_state``, ``n_samples`` (samples recorded so far) - plus ``head_xyz`` (m),
  ``outcome``, ``fell``, ``left_area``;
* ``record=``: ``"array"`` (default, the above), ``"recording"`` (``info["recording"]`` is the
  trial so far as a read-only :class:`pts.sim.Recording`, no ``times`` key) or ``"none"``
  (no ``recording``/``times``, only ``n_samples``), as ``pts/SitUp-v0``. Vector environments
  (``gym.make_vec``) need ``"recording"`` or ``"none"``: the sub-envs' trials end at
  different samples, and Gymnasium cannot stack recordings of different lengths.

``render_mode="rgb_array"`` renders the official meshes offscreen, one frame per
``render()`` call (``metadata["render_fps"]`` = 3 decisions / 1.6 s);
``render_mode="rgb_array_list"``: frames every ``200 / render_fps`` samples (default 50 /s)
during the steps, handed over by ``render()``, as ``pts/SitUp-v0``.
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
        record: what ``info`` holds of the recording, ``"array"``, ``"recording"`` or ``"none"``.
        render_fps: frames per second rendered during the steps for ``"rgb_array_list"`` (a divisor of 200).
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
        record: str = "array",
        render_fps: int | None = None,
    ):
        self._init_render(render_mode, width, height, record, render_fps)
        self.scene = WalkScene(config, visual=render_mode is not None)
        self.task = WalkTask(self.scene, noise=noise, action_noise_deg=action_noise_deg)
        self.action_space = gym.spaces.Discrete(3)
        self.observation_space = gym.spaces.Discrete(WALK_GRID.n_cells)
        self._symbols = table_i_channels("walk")
        self._init_metadata()

    def _check_action(self, action: Any) -> int:
        return check_action(action)

    def _task_info(self) -> dict[str, Any]:
        out = self.task.outcome
        return {
            "diverged": out == "diverged", "goal_state": GOAL_STATE, "head_xyz": self.scene.head_xyz(),
            "outcome": out, "fell": out == "fell", "left_area": out == "left_area",
        }

    def _step_rate(self) -> float:
        cfg = self.scene.config
        return len(cfg.decision_times) / (cfg.episode_s - cfg.decision_times[0])
