"""Episodes through the Gymnasium API (offline update, sub-goal timing) and run bookkeeping."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from test_learn_envs import ChainEnv, FixedOutcomeEnv

from pts.learn import EuclideanSubGoal, QConfig, QLearner, RunConfig, learn, run_episode, samples_so_far


class PositionGoal:
    """g(s) = the position in the recording's last sample / 10: a transparent sub-goal."""

    name = "pos"

    def __init__(self) -> None:
        self.calls: list[list[int]] = []

    def values(self, recording: Any, ends: Any, channel_names: Any = None) -> np.ndarray:
        self.calls.append(list(ends))
        x = np.asarray(recording)
        return np.array([x[e - 1, 0] / 10.0 for e in ends])


def test_episode_ends_are_the_sample_counts_when_each_state_was_reached() -> None:
    env = ChainEnv(n=5, horizon=3, samples_per_step=4)
    ag = QLearner(5, 3, QConfig(epsilon=0.0), rng=0)
    ag.q[:, 1] = 1.0  # always right
    sg = PositionGoal()
    ep = run_episode(env, ag, subgoal=sg, seed=0)
    assert ep.states == [0, 1, 2, 3] and ep.actions == [1, 1, 1]
    assert ep.ends == [1, 5, 9, 13]
    assert sg.calls == [[5, 9, 13]]  # one offline call, at the end; g(s_0) is not computed
    assert ep.g is not None
    np.testing.assert_allclose(ep.g[1:], [0.1, 0.2, 0.3])
    assert not ep.success
    # f from the start = 0, then g(s2) − g(s1) = 0.1, and the failure is −1 (eq. 6).
    np.testing.assert_allclose(ep.rewards, [0.0, 0.1, -1.0])


def test_shaped_success_gets_one_plus_f_and_the_update_is_offline() -> None:
    env = ChainEnv(n=4, horizon=3, samples_per_step=2)
    ag = QLearner(4, 3, QConfig(epsilon=0.0, alpha=1.0, discount=0.5), rng=0)
    ag.q[:, 1] = 1e-9  # right is greedy
    ep = run_episode(env, ag, subgoal=PositionGoal(), seed=0)
    assert ep.success
    np.testing.assert_allclose(ep.rewards, [0.0, 0.1, 1.1])
    # α = 1: Q(s, a) = r + λ max Q(s', ·), applied at the end in the order the transitions
    # happened, so each target reads the successor's value from before this episode.
    np.testing.assert_allclose(ag.q[:3, 1], [0.5e-9, 0.1 + 0.5e-9, 1.1])
    run_episode(env, ag, subgoal=PositionGoal(), seed=1)
    np.testing.assert_allclose(ag.q[:3, 1], [0.5 * (0.1 + 0.5e-9), 0.1 + 0.5 * 1.1, 1.1])


def test_learn_false_leaves_the_table_alone() -> None:
    env = ChainEnv()
    ag = QLearner(4, 3, rng=0)
    run_episode(env, ag, seed=0, learn=False)
    assert np.all(ag.q == 0.0)


def test_samples_so_far_needs_recording_or_count() -> None:
    assert samples_so_far({"recording": np.zeros((7, 2))}) == 7
    assert samples_so_far({"n_samples": 3}) == 3
    with pytest.raises(KeyError, match="recording"):
        samples_so_far({})


def test_a_missing_success_flag_is_an_error() -> None:
    class NoSuccess(FixedOutcomeEnv):
        def step(self, action: int) -> tuple[int, float, bool, bool, dict[str, Any]]:
            return 1, 0.0, True, False, {}

    with pytest.raises(KeyError, match="success"):
        run_episode(NoSuccess([True]), QLearner(2, 2, rng=0))


def test_run_converges_after_three_consecutive_successes() -> None:
    env = FixedOutcomeEnv([True, False, True, True, False, True, True, True, True])
    res = learn(env, seed=0)
    assert res.converged and res.speed == 8 and res.episodes == 8
    assert res.successes == [True, False, True, True, False, True, True, True]


def test_run_fails_after_forty_episodes() -> None:
    res = learn(FixedOutcomeEnv([True, True, False]), seed=0)
    assert not res.converged and res.speed is None and res.episodes == 40
    assert res.returns == [1.0, 1.0, -1.0] * 13 + [1.0]


def test_run_config_is_configurable_and_validated() -> None:
    res = learn(FixedOutcomeEnv([True]), seed=0, run_config=RunConfig(max_episodes=5, n_consecutive=2))
    assert res.speed == 2
    with pytest.raises(ValueError, match="n_consecutive"):
        RunConfig(max_episodes=2, n_consecutive=3)


def test_same_seed_same_run_and_timing_is_recorded() -> None:
    env = ChainEnv(n=4, horizon=3, slip=0.2)
    ref = np.linspace(0, 3, 16)[:, None]
    a = learn(env, seed=5, subgoal=EuclideanSubGoal(ref, 0.1, ["pos"]))
    b = learn(env, seed=5, subgoal=EuclideanSubGoal(ref, 0.1, ["pos"]))
    assert a.returns == b.returns and a.actions == b.actions and np.array_equal(a.q, b.q)
    c = learn(env, seed=6, subgoal=EuclideanSubGoal(ref, 0.1, ["pos"]))
    assert (c.actions, c.returns) != (a.actions, a.returns)
    assert set(a.seconds) == {"env", "subgoal", "learn"} and a.seconds["subgoal"] > 0


def test_keep_selects_episodes_with_their_recordings() -> None:
    res = learn(ChainEnv(), seed=0, keep=lambda i, ep: ep.success)
    assert len(res.kept) == sum(res.successes)
    assert all(ep.recording is not None and ep.recording.shape[1] == 2 for ep in res.kept)


def test_learn_needs_discrete_spaces() -> None:
    class Box(FixedOutcomeEnv):
        observation_space = gym.spaces.Box(0, 1, (1,))  # type: ignore[assignment]

        def __init__(self) -> None:
            super().__init__([True])
            self.observation_space = gym.spaces.Box(0, 1, (1,))

    with pytest.raises(TypeError, match="Discrete"):
        learn(Box())


def test_run_records_states_and_rewards_per_episode() -> None:
    res = learn(ChainEnv(n=4, horizon=3), seed=1)
    assert len(res.states) == len(res.rewards) == res.episodes
    assert all(len(s) == 4 and len(r) == 3 for s, r in zip(res.states, res.rewards))
    assert [sum(r) for r in res.rewards] == res.returns
    d = res.to_dict()
    assert d["states"] == res.states and d["rewards"] == res.rewards


def test_online_episode_has_the_offline_rewards_and_updates_within_the_episode() -> None:
    env = ChainEnv(n=4, horizon=3, samples_per_step=2)
    off = QLearner(4, 3, QConfig(epsilon=0.0, alpha=1.0, discount=0.5), rng=0)
    on = QLearner(4, 3, QConfig(epsilon=0.0, alpha=1.0, discount=0.5), rng=0)
    for ag in (off, on):
        ag.q[:, 1] = 1e-9
    e_off = run_episode(env, off, subgoal=PositionGoal(), seed=0)
    sg = PositionGoal()
    e_on = run_episode(env, on, subgoal=sg, seed=0, online=True)
    np.testing.assert_allclose(e_on.rewards, e_off.rewards)
    assert e_on.ends == e_off.ends and e_on.states == e_off.states
    assert sg.calls == [[3], [5], [7]]  # one prefix per step, as it is reached
    # Same order of updates, so with one pass the tables agree too.
    np.testing.assert_allclose(on.q, off.q)


def test_online_updates_change_the_next_choice_within_the_episode() -> None:
    def agent() -> QLearner:
        ag = QLearner(3, 3, QConfig(epsilon=0.0, alpha=1.0, discount=0.9), rng=0)
        ag.q[0, :] = [0.48, 0.0, 0.5]  # "stay" greedy at position 0, "left" (also stays) close behind
        return ag

    # Online: after step 1, Q(0, stay) = 0 + 0.9 · 0.5 = 0.45 < 0.48, so step 2 takes "left".
    assert run_episode(ChainEnv(n=3, horizon=2), agent(), seed=0, online=True).actions == [2, 0]
    # Offline: the table is unchanged until the end, so "stay" twice.
    assert run_episode(ChainEnv(n=3, horizon=2), agent(), seed=0).actions == [2, 2]
    res = learn(ChainEnv(), seed=0, online=True, subgoal=PositionGoal())
    assert res.episodes >= 3 and len(res.rewards) == res.episodes


def test_sub_goal_shaping_speeds_learning_where_there_are_intermediate_states() -> None:
    # The control for the sit-up finding: on a 5-state chain the transitions between intermediate
    # states carry f, and a sub-goal that grows towards the goal shortens the runs.
    def mean_speed(subgoal: PositionGoal | None) -> float:
        rc = RunConfig(max_episodes=300)
        speeds = [learn(ChainEnv(n=5, horizon=4), subgoal=subgoal, seed=s, q_config=QConfig(epsilon=0.1),
                        run_config=rc).speed or 300 for s in range(20)]
        return float(np.mean(speeds))

    plain, shaped = mean_speed(None), mean_speed(PositionGoal())
    assert shaped < 0.85 * plain, (shaped, plain)
