"""The fine sit-up (beyond the paper): K decisions, the half-way posture a3, K + 1 states."""

import conftest_sim  # noqa: F401
import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import pts.sim
from pts.sim.tasks.situp.fine import FINE_ACTIONS, check_decisions, decision_times, fine_config
from pts.sim.scene import Scene
from pts.sim.tasks.situp.situp import SitUpTask, run_episode


@pytest.fixture(scope="module")
def task():
    return SitUpTask(Scene(fine_config(4)))


def test_decision_times_and_actions(task):
    cfg = task.scene.config
    assert cfg.decision_times == (0.0, 0.3, 0.6, 0.9) and cfg.episode_s == 1.2
    assert cfg.actions == FINE_ACTIONS and task.goal_state == 4
    assert decision_times(3, 1.2) == (0.0, 0.4, 0.8)


def test_half_way_posture_is_the_mean_of_a0_and_a1(task):
    s = task.scene
    np.testing.assert_allclose(s.posture("a3"), 0.5 * (s.posture("a0") + s.posture("a1")), atol=1e-12)


def test_references_are_the_a1_only_path_at_each_decision(task):
    ref = task.references
    assert ref.shape == (5, 7)
    head_pitch, hip = ref[:, 1], ref[:, 5]
    assert np.all(np.diff(head_pitch) < 0) and np.all(np.diff(hip) > 0)  # monotone progress
    # At 0, 0.6 and 1.2 s close to the paper's references: a1 is commanded at every decision (as
    # the paper's {a1, a1}), and re-commanding it at 0.3 and 0.9 s restarts its trajectory (< 3 deg).
    np.testing.assert_allclose(ref[[0, 2, 4]], SitUpTask().references, atol=3.0)


@pytest.mark.parametrize(("actions", "success"), [
    ((1, 2, 2, 2), True),   # a1 at once, then keep: the nominal sit-up
    ((3, 1, 2, 2), True),   # half-way first, then a1: partial progress completed
    ((1, 0, 2, 2), False),  # a0 at 0.3 s undoes the started sit-up
    ((0, 0, 0, 0), False),
    ((0, 2, 2, 1), False),  # a1 at 0.9 s is too late
])
def test_outcomes(task, actions, success):
    rec = run_episode(task, actions, 3)
    assert rec.success == success, rec.meta
    if actions == (1, 2, 2, 2):
        assert rec.meta["states"] == [0, 1, 2, 3, 4]


def test_env_spaces_and_the_paper_default():
    pts.sim.register_envs()
    fine = gym.make("pts/SitUp-v0", decisions=4).unwrapped
    assert fine.action_space.n == 4 and fine.observation_space.n == 5
    check_env(fine, skip_render_check=True)
    paper = gym.make("pts/SitUp-v0").unwrapped
    assert paper.action_space.n == 3 and paper.observation_space.n == 3
    assert paper.scene.config.decision_times == (0.0, 0.6)
    with pytest.raises(ValueError, match=r"action must be in \{0, 1, 2\}"):
        paper.reset(seed=0)
        paper.step(3)
    fine.reset(seed=0)
    with pytest.raises(ValueError, match=r"\{0, 1, 2, 3\}"):
        fine.step(4)


@pytest.mark.parametrize(("k", "err"), [(1, ValueError), (25, ValueError), (2.0, TypeError), (True, TypeError)])
def test_bad_decisions(k, err):
    with pytest.raises(err, match="decisions"):
        check_decisions(k)
    with pytest.raises(err, match="decisions"):
        fine_config(k)
