"""The Gymnasium environment pts/SitUp-v0."""

import conftest_sim  # noqa: F401
import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import pts.sim
from pts.sim.tasks.situp.env import SitUpEnv


@pytest.fixture(scope="module")
def env():
    e = gym.make(pts.sim.SITUP_ID)
    yield e
    e.close()


def test_registered():
    assert pts.sim.SITUP_ID in gym.registry
    assert gym.registry[pts.sim.SITUP_ID].entry_point == pts.sim.SITUP_ENTRY_POINT == "pts.sim.tasks.situp.env:SitUpEnv"
    pts.sim.register_envs()  # idempotent, no "overriding" warning (warnings are errors here)


def test_spaces_and_episode(env):
    assert env.action_space == gym.spaces.Discrete(3)
    assert env.observation_space == gym.spaces.Discrete(3)
    obs, info = env.reset(seed=0)
    assert obs == 0 and info["recording"].shape == (1, 50) and info["t"] == 0.0
    obs, r, term, trunc, info = env.step(1)
    assert (obs, r, term, trunc) == (1, 0.0, False, False)
    assert info["recording"].shape == (121, 50) and info["t"] == pytest.approx(0.6)
    obs, r, term, trunc, info = env.step(1)
    assert (obs, r, term, trunc) == (2, 1.0, True, False) and info["success"]
    rec = info["recording"]
    assert rec.dtype == np.float64 and rec.shape == (241, len(info["channel_names"]))
    assert info["symbols"]["b"] == "head_gyro_y" and info["rate"] == 200.0
    np.testing.assert_allclose(info["times"][[0, -1]], [0.0, 1.2])
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(1)


def test_failure_reward(env):
    env.reset(seed=1)
    env.step(0)
    obs, r, term, _, info = env.step(1)
    assert term and r == -1.0 and not info["success"]


def test_reset_reproducible(env):
    env.reset(seed=5)
    a = env.step(1)[4]["recording"]
    env.reset(seed=5)
    b = env.step(1)[4]["recording"]
    np.testing.assert_array_equal(a, b)


def test_check_env(env):
    check_env(env.unwrapped, skip_render_check=True)


@pytest.mark.parametrize("bad", [3, -1, 0.5, "a2", None])
def test_invalid_action(env, bad):
    env.reset(seed=0)
    with pytest.raises((TypeError, ValueError), match="action must be"):
        env.step(bad)


@pytest.mark.parametrize("seed, err", [("1", TypeError), (1.0, TypeError), (-3, ValueError)])
def test_bad_seed(env, seed, err):
    with pytest.raises(err, match="seed must be"):
        env.reset(seed=seed)


def test_bad_render_mode():
    with pytest.raises(ValueError, match="render_mode must be"):
        SitUpEnv(render_mode="human")


def test_rgb_array():
    try:
        e = gym.make(pts.sim.SITUP_ID, render_mode="rgb_array", width=160, height=120)
        e.reset(seed=0)
        img = e.render()
    except Exception as exc:  # no OpenGL backend on this machine
        pytest.skip(f"offscreen rendering unavailable: {exc}")
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8 and img.std() > 5
    e.close()
