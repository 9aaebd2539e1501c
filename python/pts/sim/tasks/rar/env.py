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
  ``actions``, ``switch_times``, ``diverged``.

The scripted trial (a1, ..., a6 in order) is :func:`pts.sim.roll_and_rise`.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from ...scene import Scene, SitUpConfig
from ...sensors import table_i_channels
from .rar import RAR_ACTIONS, RarRun, RarSchedule, rar_config


class RollAndRiseEnv(gym.Env[np.int64, np.int64]):
    """Roll-and-rise of the simulated iCub, one posture switch per step.

    Args:
        noise: sensor noise on (default) or off.
        config: scene parameters (default :func:`pts.sim.tasks.rar.rar.rar_config`).
        schedule: switch times (default ``situp.toml [rar.task]``).
    """

    metadata = {"render_modes": []}

    def __init__(self, *, noise: bool = True, config: SitUpConfig | None = None,
                 schedule: RarSchedule | None = None):
        self.scene = Scene(config or rar_config())
        self.run = RarRun(self.scene, schedule, noise=noise)
        self.action_space = gym.spaces.Discrete(len(RAR_ACTIONS))
        self.observation_space = gym.spaces.Discrete(len(RAR_ACTIONS))
        self._symbols = table_i_channels("situp")
        self._last = 0
        self._started = False

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Start a trial; returns ``(0, info)``. ``seed`` makes it reproducible."""
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0):
            raise ValueError(f"seed must be an int >= 0 or None, got {seed!r}")
        super().reset(seed=None if seed is None else int(seed))
        self.run.begin(self.np_random)
        self._last, self._started = 0, True
        return np.int64(0), self._info()

    def step(self, action: Any):
        """Command posture ``action`` (0 ... 6) now; returns the Gymnasium 5-tuple."""
        if not self._started or self.run.done:
            raise RuntimeError("the trial is over or has not started: call reset() first")
        if isinstance(action, (bool, np.bool_)) or not self.action_space.contains(np.int64(action)) \
                or int(action) != action:
            raise ValueError(f"action must be an int in 0 ... 6 (a0 ... a6), got {action!r}")
        self._last = int(action)
        self.run.act(RAR_ACTIONS[self._last])
        terminated = self.run.done
        reward = (1.0 if self.run.success() else -1.0) if terminated else 0.0
        return np.int64(self._last), reward, terminated, False, self._info()

    def _info(self) -> dict[str, Any]:
        rec = self.run.recorder
        assert rec is not None
        return {
            "success": self.run.success(), "recording": rec.values, "channel_names": rec.names,
            "times": rec.times, "rate": 200.0, "symbols": dict(self._symbols),
            "lean_deg": self.scene.torso_lean_deg(), "t": float(self.scene.data.time),
            "actions": list(self.run.actions), "switch_times": self.run.times.tolist(),
            "diverged": self.run.diverged,
        }
