"""Tiny Gymnasium environments for the learning tests (real ``gym.Env`` classes, no mocks)."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np


class ChainEnv(gym.Env[Any, Any]):
    """A walk on states 0 … n−1 for ``horizon`` steps: action 0 left, 1 right, 2 stay.

    Success: being on the last state when the episode ends. ``info["recording"]`` is the
    position so far (samples × 2 channels: position and a constant), ``samples_per_step``
    samples per step, so that sub-goals can measure prefixes. With ``timed`` the observation is
    ``t * n + position`` (a Markov state); without, the position alone (aliased in time, like the
    sit-up's state index).
    """

    metadata: dict[str, Any] = {"render_modes": []}

    def __init__(self, n: int = 4, horizon: int = 3, samples_per_step: int = 5, slip: float = 0.0,
                 timed: bool = False) -> None:
        self.n, self.horizon, self.sps, self.slip, self.timed = n, horizon, samples_per_step, slip, timed
        self.observation_space = gym.spaces.Discrete(n * (horizon + 1) if timed else n)
        self.action_space = gym.spaces.Discrete(3)
        self._pos, self._t, self._rec = 0, 0, [np.zeros(2)]

    def _info(self) -> dict[str, Any]:
        return {"recording": np.array(self._rec), "channel_names": ("pos", "one"), "success": self._pos == self.n - 1}

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[int, dict[str, Any]]:
        super().reset(seed=seed)
        self._pos, self._t, self._rec = 0, 0, [np.array([0.0, 1.0])]
        return 0, self._info()

    def step(self, action: int) -> tuple[int, float, bool, bool, dict[str, Any]]:
        assert self.action_space.contains(action)
        move = (-1, 1, 0)[int(action)]
        if self.slip and self.np_random.random() < self.slip:
            move = 0
        start = self._pos
        self._pos = int(np.clip(self._pos + move, 0, self.n - 1))
        for k in range(1, self.sps + 1):
            self._rec.append(np.array([start + (self._pos - start) * k / self.sps, 1.0]))
        self._t += 1
        done = self._t >= self.horizon
        return self._obs(), 0.0, done, False, self._info()

    def _obs(self) -> int:
        return self._t * self.n + self._pos if self.timed else self._pos


class FixedOutcomeEnv(gym.Env[Any, Any]):
    """One-step episodes whose success is fixed by a list (cycled): for run bookkeeping tests."""

    def __init__(self, outcomes: list[bool]) -> None:
        self.outcomes = outcomes
        self.observation_space = gym.spaces.Discrete(2)
        self.action_space = gym.spaces.Discrete(2)
        self.count = 0

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[int, dict[str, Any]]:
        super().reset(seed=seed)
        return 0, {}

    def step(self, action: int) -> tuple[int, float, bool, bool, dict[str, Any]]:
        ok = self.outcomes[self.count % len(self.outcomes)]
        self.count += 1
        return 1, 0.0, True, False, {"success": ok}


def test_chain_env_passes_the_gymnasium_checker() -> None:
    import warnings

    from gymnasium.utils.env_checker import check_env

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # "no spec": the env is not registered
        check_env(ChainEnv(), skip_render_check=True)


def test_chain_env_records_samples_per_step_and_reports_success() -> None:
    env = ChainEnv(n=3, horizon=2, samples_per_step=4)
    _, info = env.reset(seed=0)
    assert info["recording"].shape == (1, 2)
    _, _, done, _, info = env.step(1)
    assert info["recording"].shape == (5, 2) and not done and not info["success"]
    _, _, done, _, info = env.step(1)
    assert done and info["success"] and info["recording"][-1, 0] == 2.0
