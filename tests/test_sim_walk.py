"""The walking task's grid, the SS walk and pts/Walk-v0 (contract of issue 6)."""

import conftest_sim  # noqa: F401
import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import pts.sim
from pts.sim.tasks.walk import grid
from pts.sim.tasks.walk.walk import WalkTask

WALK_SYMBOLS = {
    "0": "torso_roll_enc", "1": "r_hip_pitch_enc", "2": "l_hip_pitch_enc", "3": "r_hip_roll_enc",
    "4": "l_hip_roll_enc", "5": "r_leg_ft_force_z", "6": "l_leg_ft_force_z",
}


# -- grid (no MuJoCo) ----------------------------------------------------------
def test_grid_bijection_round_trip():
    g = pts.sim.WALK_GRID
    seen = set()
    for gx in range(4):
        for gy in range(3):
            for gz in range(2):
                i = g.index(gx, gy, gz)
                assert i == gx * 6 + gy * 2 + gz and g.coords(i) == (gx, gy, gz)
                assert g.cell(g.centre(i)) == i  # the centre of a cell lies in it
                seen.add(i)
    assert seen == set(range(24))


def test_start_and_goal_cells():
    assert pts.sim.START_STATE == 3 and pts.sim.cell_coords(3) == (0, 1, 1)  # back, centre, top
    assert pts.sim.GOAL_STATE == 21 and pts.sim.cell_coords(21) == (3, 1, 1)  # front, centre, top
    assert pts.sim.cell_index([-0.09, 0.0, 0.9]) == 3 and pts.sim.cell_index([0.49, 0.0, 0.9]) == 21
    assert pts.sim.cell_index([0.49, -0.2, 0.6]) == 18  # front, right (y < 0), bottom


def test_grid_clamps_and_inside():
    g = pts.sim.WALK_GRID
    assert not g.inside([0.6, 0.0, 0.9]) and g.cell([0.6, 0.0, 0.9]) == 21
    assert g.inside([0.5, 0.25, 1.0]) and not g.inside([0.0, 0.0, 0.4])


def test_grid_bad_input():
    g = pts.sim.WALK_GRID
    with pytest.raises(ValueError, match=r"g_y must be in \[0, 3\)"):
        g.index(0, 3, 0)
    with pytest.raises(TypeError, match="g_x must be an int"):
        g.index(0.5, 0, 0)
    with pytest.raises(ValueError, match=r"cell index must be in \[0, 24\)"):
        g.coords(24)
    with pytest.raises(TypeError, match="cell index must be an int"):
        g.coords(True)
    with pytest.raises(ValueError, match=r"shape \(3,\)"):
        g.cell([0.0, 0.0])
    with pytest.raises(ValueError, match="finite"):
        g.cell([np.nan, 0.0, 0.9])


# -- SS walk -------------------------------------------------------------------
@pytest.fixture(scope="module")
def task():
    return WalkTask()


def test_start_cell_and_frame(task):
    assert task.begin(np.random.default_rng(0)) == grid.START_STATE
    head = task.scene.head_xyz()
    x0 = task.scene.config.scene["head_start_xy"][0]
    # the head starts where walk.toml puts it, inside the start cell (x < 0.05 m, its front edge)
    assert head[0] == pytest.approx(x0, abs=0.004) and head[0] < 0.05
    assert abs(head[1]) < 0.05 and 0.75 < head[2] < 1.0
    for side in ("l", "r"):  # standing: both feet on the floor, below the head
        assert abs(task.scene.foot_xy(side)[0] - head[0]) < 0.1
    assert task.scene.tilt_deg() < 12.0


def test_walk_episode_recording(task):
    rec = pts.sim.walk_episode((2, 2, 2), seed=0, task=task)
    assert rec.kind == "ss" and rec.symbols == WALK_SYMBOLS == pts.sim.table_i_channels("walk")
    assert rec.data.dtype == np.float64 and rec.data.shape[1] == len(rec.channel_names) == 50
    assert rec.rate == 200.0 and rec.times[0] == 0.0 and rec.times[-1] <= 1.6 + 1e-9
    m = rec.meta
    assert m["states"][0] == 3 and m["actions"] == list(m["actions"]) and 1 <= len(m["actions"]) <= 3
    assert m["head_xyz"].shape == (len(rec.times), 3)
    assert set(m) >= {"actions", "states", "diverged", "fell", "left_area", "head_xyz", "outcome", "seed"}
    assert rec.success == (m["outcome"] == "goal")
    x, syms = rec.table_i()
    assert x.shape == (len(rec.times), 7) and syms == tuple("0123456")


def test_a_failing_sequence_fails(task):
    # a2 twice: the right leg swings 28 deg forward twice without the left stepping: it falls
    for seed in range(3):
        rec = pts.sim.walk_episode((2, 2, 2), seed=seed, task=task)
        assert not rec.success and rec.meta["outcome"] in ("fell", "left_area", "timeout")


def test_a_walking_sequence_reaches_the_goal(task):
    # a2 (right leg, big step), a1 (left leg), a1: the sequence that walks (docs/sim.md)
    for seed in range(3):
        rec = pts.sim.walk_episode((2, 1, 1), seed=seed, task=task)
        assert rec.success and rec.meta["outcome"] == "goal" and rec.meta["states"][-1] == 21
        head = rec.meta["head_xyz"]
        assert head[-1, 0] >= 0.35 and head[-1, 2] >= 0.75 and rec.times[-1] < 1.6  # ended at once
        assert rec.meta["head_over_feet_m"] < 0.3  # it stepped: the feet came along


def test_env_goal_reward():
    e = gym.make("pts/Walk-v0")
    obs, _ = e.reset(seed=1)
    for a in (2, 1, 1):
        obs, r, term, trunc, info = e.step(a)
        if term:
            break
    assert term and not trunc and (obs, r) == (21, 1.0) and info["success"] and info["outcome"] == "goal"
    assert info["t"] < 1.6 and info["recording"].shape[0] == len(info["times"])
    e.close()


def test_seed_reproducible_and_action_noise(task):
    a = pts.sim.walk_episode((0, 1, 2), seed=4, task=task)
    b = pts.sim.walk_episode((0, 1, 2), seed=4, task=task)
    np.testing.assert_array_equal(a.data, b.data)
    n1 = pts.sim.walk_episode((0, 1, 2), seed=4, task=task, action_noise_deg=10.0)
    n2 = pts.sim.walk_episode((0, 1, 2), seed=4, task=task, action_noise_deg=10.0)
    np.testing.assert_array_equal(n1.data, n2.data)
    assert n1.meta["action_noise_deg"] == 10.0
    k = min(len(a.times), len(n1.times))
    assert not np.allclose(a.data[:k], n1.data[:k])  # the noise changes the motion
    n3 = pts.sim.walk_episode((0, 1, 2), seed=5, task=task, action_noise_deg=10.0)
    k = min(len(n3.times), len(n1.times))
    assert not np.allclose(n3.data[:k], n1.data[:k])


def test_walk_episode_bad_input(task):
    with pytest.raises(ValueError, match="3 entries"):
        pts.sim.walk_episode((0, 1), seed=0, task=task)
    with pytest.raises(ValueError, match=r"must be in \{0, 1, 2\}"):
        pts.sim.walk_episode((0, 1, 3), seed=0, task=task)
    with pytest.raises(TypeError, match="action must be an int"):
        pts.sim.walk_episode((0, 1, "a2"), seed=0, task=task)
    with pytest.raises(TypeError, match="sequence of 3 ints"):
        pts.sim.walk_episode("012", seed=0, task=task)
    with pytest.raises(ValueError, match="action_noise_deg must be finite and >= 0"):
        pts.sim.walk_episode((0, 1, 2), seed=0, task=task, action_noise_deg=-1.0)
    with pytest.raises(TypeError, match="action_noise_deg must be a number"):
        pts.sim.walk_episode((0, 1, 2), seed=0, task=task, action_noise_deg="10")
    with pytest.raises(TypeError, match="seed must be an int"):
        pts.sim.walk_episode((0, 1, 2), seed=1.5, task=task)
    with pytest.raises(ValueError, match="seed must be >= 0"):
        pts.sim.walk_episode((0, 1, 2), seed=-1, task=task)


# -- pts/Walk-v0 -----------------------------------------------------------------
@pytest.fixture(scope="module")
def env():
    e = gym.make("pts/Walk-v0")
    yield e
    e.close()


def test_registered_without_mujoco_entry():
    assert pts.sim.WALK_ID == "pts/Walk-v0" and pts.sim.WALK_ID in gym.registry
    assert gym.registry["pts/Walk-v0"].entry_point == pts.sim.WALK_ENTRY_POINT == "pts.sim.tasks.walk.env:WalkEnv"
    pts.sim.register_envs()  # idempotent


def test_env_spaces_and_info(env):
    assert env.action_space == gym.spaces.Discrete(3) and env.observation_space == gym.spaces.Discrete(24)
    obs, info = env.reset(seed=0)
    assert obs == 3 and info["t"] == 0.0 and info["recording"].shape == (1, 50)
    keys = {"success", "recording", "channel_names", "times", "rate", "symbols", "t", "actions", "diverged", "goal_state"}
    assert keys <= set(info) and info["goal_state"] == 21 and info["symbols"] == WALK_SYMBOLS
    obs, r, term, trunc, info = env.step(0)
    if not term:
        assert r == 0.0 and info["t"] == pytest.approx(0.4) and info["recording"].shape == (81, 50)
    assert not trunc and info["actions"] == [0]


def test_env_matches_walk_episode_and_terminates(env):
    seq = (2, 2, 2)
    env.reset(seed=3)
    for a in seq:
        obs, r, term, trunc, info = env.step(a)
        if term:
            break
    assert term and r == -1.0 and not info["success"] and info["t"] <= 1.6 + 1e-9
    rec = pts.sim.walk_episode(seq, seed=3)
    np.testing.assert_array_equal(info["recording"], rec.data)
    assert obs == rec.meta["states"][-1]
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(0)


def test_env_bad_input(env):
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"must be in \{0, 1, 2\}"):
        env.step(3)
    with pytest.raises(TypeError, match="seed must be an int"):
        env.reset(seed="0")
    with pytest.raises(ValueError, match="render_mode"):
        pts.sim.WalkEnv(render_mode="human")


def test_check_env(env):
    check_env(env.unwrapped, skip_render_check=True)


def test_env_action_noise_kwarg():
    e = gym.make("pts/Walk-v0", noise=False, action_noise_deg=10.0)
    assert e.unwrapped.task.action_noise_deg == 10.0 and not e.unwrapped.task.noise
    e.close()


def test_locate_matches_cell_and_inside():
    g = pts.sim.WALK_GRID
    rng = np.random.default_rng(0)
    for p in rng.uniform([-0.2, -0.35, 0.4], [0.6, 0.35, 1.1], size=(500, 3)):
        assert g.locate(*p) == (g.cell(p) if g.inside(p) else -1)


def test_render_rgb_array():
    e = gym.make("pts/Walk-v0", render_mode="rgb_array", width=64, height=48)
    e.reset(seed=0)
    img = e.render()
    assert img.shape == (48, 64, 3) and img.dtype == np.uint8 and img.std() > 0
    e.close()


@pytest.mark.slow
def test_action_noise_gives_successes_and_failures(task):
    # Sec. III-B2 needs both; with sigma = 10 deg on the walk-action joints ~10 % of {a2, a1, a1}
    # walks reach the goal (docs/sim.md). Seed 54 is one of them (pins the current physics).
    outcomes = [pts.sim.walk_episode((2, 1, 1), seed=s, task=task, action_noise_deg=10.0).success for s in (53, 54)]
    assert outcomes == [False, True]


def test_walk_episode_reuses_one_scene_and_is_reproducible():
    import time

    a = pts.sim.walk_episode((1, 0, 1), seed=2, action_noise_deg=3.0)
    t0 = time.perf_counter()
    b = pts.sim.walk_episode((1, 0, 1), seed=2, action_noise_deg=3.0)
    c = pts.sim.walk_episode((1, 0, 1), seed=2, noise=False)
    assert time.perf_counter() - t0 < 0.6  # no new scene per call (a build takes ~0.8 s)
    np.testing.assert_array_equal(a.data, b.data)
    fresh = pts.sim.walk_episode((1, 0, 1), seed=2, noise=False, task=WalkTask())  # a new scene: the same trial
    np.testing.assert_array_equal(c.data, fresh.data)
