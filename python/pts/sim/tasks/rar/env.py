"""``pts/RollAndRise-v0``: the roll-and-rise trial (paper Sec. IV-3) as a Gymnasium environment.

* ``action_space = Discrete(7)``: the Table II RAR postures a0 ... a6, one per switch;
* ``observation_space = Discrete(7)``: the posture commanded last (0 = a0 after ``reset``);
* ``reset`` lies still in a0 until the first switch time; each ``step`` commands a posture
  at the current switch time (``situp.toml [rar.task]``, jittered per seeded episode) and
  runs to the next one; ``terminated`` after the last switch (six steps by default) or on
  divergence; never truncated;
* reward: +1 if the robot ends sitting (the sit-up's signed upright test), −1 otherwise,
  0 before the end;
* ``info``: ``success``, ``recording`` (samples × 50 channels, 200 Hz, the trial so far),
  ``channel_names``, ``times``, ``rate``, ``symbols`` (Table I), ``lean_deg``, ``t``,
  ``actions``, ``switch_times``, ``diverged``, ``n_samples`` (samples recorded so far);
* ``record=``: ``"array"`` (default, the above), ``"recording"`` (``info["recording"]`` is the
  trial so far as a read-only :class:`pts.sim.Recording`, kind ``"rar"``, no ``times`` key) or
  ``"none"`` (no ``recording``/``times``, only ``n_samples``), as ``pts/SitUp-v0``. Vector
  environments (``gym.make_vec``) need ``"recording"`` or ``"none"``: the jittered switch
  times give every sub-env a recording of its own length, which Gymnasium cannot stack.

``render_mode="rgb_array"`` renders the official meshes offscreen, one frame per ``render()``
(``metadata["render_fps"]``: one frame per step, 6 steps from the first switch to the end);
``render_mode="rgb_array_list"``: frames every ``200 / render_fps`` samples (default 50 /s) from
t = 0, through the lying-still start that ``reset`` runs, handed over by ``render()``.

The scripted trial (a1, ..., a6 in order) is :func:`pts.sim.roll_and_rise`.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from ...env_base import DecisionEnv, check_seed
from ...scene import Scene, SitUpConfig
from ...sensors import table_i_channels
from .rar import RAR_ACTIONS, RarRun, RarSchedule, rar_config


class RollAndRiseEnv(DecisionEnv):
    """Roll-and-rise of the simulated iCub, one posture switch per step.

    Args:
        render_mode: None, ``"rgb_array"`` or ``"rgb_array_list"``.
        noise: sensor noise on (default) or off.
        config: scene parameters (default :func:`pts.sim.tasks.rar.rar.rar_config`).
        schedule: switch times (default ``situp.toml [rar.task]``).
        width, height: rendered image size in pixels.
        record: what ``info`` holds of the recording, ``"array"``, ``"recording"`` or ``"none"``.
        render_fps: frames per second rendered during the steps for ``"rgb_array_list"`` (a divisor of 200).
    """

    def __init__(self, render_mode: str | None = None, *, noise: bool = True, config: SitUpConfig | None = None,
                 schedule: RarSchedule | None = None, width: int = 320, height: int = 240, record: str = "array",
                 render_fps: int | None = None):
        self._init_render(render_mode, width, height, record, render_fps)
        self.scene = Scene(config or rar_config(), visual=render_mode is not None)
        self.run = RarRun(self.scene, schedule, noise=noise)
        self.task = self.run
        self.action_space = gym.spaces.Discrete(len(RAR_ACTIONS))
        self.observation_space = gym.spaces.Discrete(len(RAR_ACTIONS))
        self._symbols = table_i_channels("situp")
        self._last = 0
        self._init_metadata()

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Start a trial; returns ``(0, info)``. ``seed`` makes it reproducible."""
        seed = check_seed(seed)  # TypeError / ValueError, as the other pts envs
        gym.Env.reset(self, seed=seed)
        return self._reset()

    def _begin(self) -> int:
        self.run.begin(self.np_random)
        self._last = 0
        return 0

    def _check_action(self, action: Any) -> int:
        if isinstance(action, (bool, np.bool_)) or not self.action_space.contains(np.int64(action)) \
                or int(action) != action:
            raise ValueError(f"action must be an int in 0 ... 6 (a0 ... a6), got {action!r}")
        return int(action)

    def _act(self, action: Any) -> int:
        """Command posture ``action`` (0 ... 6) now and run to the next switch."""
        self._last = self._check_action(action)
        self.run.act(RAR_ACTIONS[self._last])
        return self._last

    def _task_info(self) -> dict[str, Any]:
        return {"lean_deg": self.scene.torso_lean_deg(), "switch_times": self.run.times.tolist(),
                "diverged": self.run.diverged}

    def _step_rate(self) -> float:
        sch = self.run.schedule
        return len(sch.switch_times) / (sch.end_s - sch.switch_times[0])
