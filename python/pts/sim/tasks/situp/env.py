"""``pts/SitUp-v0``: the self-sustained sit-up as a Gymnasium environment.

* ``action_space = Discrete(3)``: a0, a1, a2 ("keep"), paper Table II;
* ``observation_space = Discrete(3)``: the state index of eq. (12);
* one ``step`` = one decision interval (0.0-0.6 s, 0.6-1.2 s); ``terminated``
  after the second (or when the physics diverged); never truncated;
* ``decisions=K`` makes it the fine sit-up (:mod:`pts.sim.tasks.situp.fine`, beyond the
  paper): K decisions at k·1.2/K s, ``Discrete(4)`` actions (a3: half-way posture),
  ``Discrete(K + 1)`` states;
* reward, paper eq. (5): +1 on success at t_e, -1 on failure at t_e (or
  divergence), 0 otherwise - learning code may recompute its own from ``info``;
* ``info``: ``success``, ``recording`` (float64, samples x channels, 200 Hz, the
  episode so far from t = 0), ``channel_names``, ``times`` (s), ``rate``,
  ``symbols`` (Table I: symbol -> channel), ``state_vector`` (deg),
  ``lean_deg`` (signed torso lean), ``t`` (s), ``actions``, ``diverged``,
  ``goal_state``, ``n_samples`` (samples recorded so far);
* ``record=`` chooses what ``info`` holds of the recording: ``"array"`` (default, the
  above), ``"recording"`` (``info["recording"]`` is the episode so far as a read-only
  :class:`pts.sim.Recording` — data, times, rate, channel names, symbols, kind, success,
  meta — and there is no ``times`` key), ``"none"`` (neither ``recording`` nor ``times``:
  only ``n_samples``; the cheapest). Vector environments (``gym.make_vec``) need
  ``"recording"`` or ``"none"``: Gymnasium stacks ndarray info values of the sub-envs into
  one array, which fails as soon as their recordings differ in length.

``render_mode="rgb_array"`` renders the official meshes offscreen (set
``MUJOCO_GL=egl`` on a headless machine; :mod:`pts.sim` does so if no display), one frame
per ``render()`` call (``metadata["render_fps"]``: one frame per decision, decisions / 1.2 s);
``render_mode="rgb_array_list"`` renders a frame every ``200 / render_fps`` samples
(default 50 frames/s, ``metadata["render_fps"]``) and ``render()`` returns the frames since
the last call or ``reset`` — a real-time video with :func:`gymnasium.utils.save_video.save_video`.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym

from ...actions import check_action
from ...env_base import DecisionEnv
from ...scene import Scene, SitUpConfig
from ...sensors import table_i_channels
from .fine import fine_config
from .situp import SitUpTask


class SitUpEnv(DecisionEnv):
    """The SS sit-up of the simulated iCub (paper Sec. III-A1).

    Args:
        render_mode: None or ``"rgb_array"``.
        noise: sensor noise on (default) or off.
        config: scene parameters (default ``situp.toml``); see :class:`pts.sim.scene.SitUpConfig`.
        decisions: None for the paper's task; K (2 … 24) for the fine sit-up with K decisions.
        width, height: rendered image size in pixels.
        record: what ``info`` holds of the recording, ``"array"``, ``"recording"`` or ``"none"``.
        render_fps: frames per second rendered during the steps for ``"rgb_array_list"`` (a divisor of 200).
    """

    def __init__(
        self,
        render_mode: str | None = None,
        *,
        noise: bool = True,
        config: SitUpConfig | None = None,
        decisions: int | None = None,
        width: int = 320,
        height: int = 240,
        record: str = "array",
        render_fps: int | None = None,
    ):
        self._init_render(render_mode, width, height, record, render_fps)
        if decisions is not None:
            config = fine_config(decisions, config)
        self.scene = Scene(config, visual=render_mode is not None)
        self.task = SitUpTask(self.scene, noise=noise)
        self.action_space = gym.spaces.Discrete(len(self.task.action_names))
        self.observation_space = gym.spaces.Discrete(self.task.goal_state + 1)
        self._symbols = table_i_channels("situp")
        self._init_metadata()

    def _check_action(self, action: Any) -> int:
        return check_action(action, self.task.action_names)

    def _task_info(self) -> dict[str, Any]:
        return {
            "state_vector": self.task.state_vector(), "lean_deg": self.scene.torso_lean_deg(),
            "diverged": self.task.diverged, "goal_state": self.task.goal_state,
        }

    def _step_rate(self) -> float:
        cfg = self.scene.config
        return len(cfg.decision_times) / (cfg.episode_s - cfg.decision_times[0])
