"""``pts/RollAndRise-v0``: registered, the scripted sequence succeeds, same seed same trial."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import conftest_sim  # noqa: F401  (loads pts.sim even without the Rust core)
import pts.sim
from pts.sim.tasks.rar.rar import rar_scene, run_trial


@pytest.fixture(scope="module")
def env():
    e = gym.make(pts.sim.RAR_ID)
    yield e
    e.close()


def test_registered() -> None:
    assert gym.registry[pts.sim.RAR_ID].entry_point == pts.sim.RAR_ENTRY_POINT == "pts.sim.tasks.rar.env:RollAndRiseEnv"
    pts.sim.register_envs()  # idempotent


def test_scripted_sequence_succeeds_and_matches_the_generator(env) -> None:
    obs, info = env.reset(seed=5)
    assert obs == 0 and env.action_space.n == 7 and info["t"] == pytest.approx(info["switch_times"][0])
    rewards, term = [], False
    for a in range(1, 7):
        assert not term
        obs, r, term, trunc, info = env.step(a)
        rewards.append(r)
        assert obs == a and not trunc
    assert term and rewards == [0.0] * 5 + [1.0] and info["success"]
    assert info["recording"].shape == (1501, 50) and info["actions"] == ["a1", "a2", "a3", "a4", "a5", "a6"]
    with pytest.raises(RuntimeError):
        env.step(1)
    first = info["recording"]
    env.reset(seed=5)
    for a in range(1, 7):
        *_, info = env.step(a)
    assert np.array_equal(first, info["recording"])


def test_invalid_action(env) -> None:
    env.reset(seed=0)
    with pytest.raises(ValueError, match="0 ... 6"):
        env.step(7)


def test_nominal_trial_sits() -> None:
    rec = run_trial(rar_scene(), None)
    assert rec.success and rec.meta["switch_times"] == [0.5, 1.5, 2.5, 3.5, 4.5, 5.5]


@pytest.mark.parametrize(("seed", "err"), [(-1, ValueError), ("3", TypeError), (1.5, TypeError), (True, TypeError)])
def test_bad_seed_errors_match_the_other_envs(seed, err):
    import gymnasium as gym

    import pts.sim

    pts.sim.register_envs()
    env = gym.make("pts/RollAndRise-v0").unwrapped
    with pytest.raises(err, match="seed"):
        env.reset(seed=seed)
