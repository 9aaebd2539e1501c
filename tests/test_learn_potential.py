"""Potential-based shaping (F = γΦ(s') − Φ(s), Φ = g; Ng, Harada & Russell 1999)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_learn_envs import ChainEnv
from test_learn_run import PositionGoal

from pts.learn import QConfig, QLearner, RunConfig, episode_rewards, learn, potential_shaping, run_episode, transition_reward


def test_potential_shaping_by_hand() -> None:
    # Φ(s_0) = 0 (nothing recorded), Φ(s_T) = 0 (the episode is over).
    f = potential_shaping([np.nan, 0.2, 0.5, 0.9], discount=0.5)
    np.testing.assert_allclose(f, [0.5 * 0.2 - 0.0, 0.5 * 0.5 - 0.2, 0.0 - 0.5])


def test_potential_rewards_keep_f_on_a_failure() -> None:
    r = episode_rewards([0, 1, 2], False, g=[np.nan, 0.4, 0.8], shaping_kind="potential", discount=0.9)
    np.testing.assert_allclose(r, [0.9 * 0.4, -0.4 - 1.0])
    # eq. (6) drops f on a failure; the two kinds differ there.
    np.testing.assert_allclose(episode_rewards([0, 1, 2], False, g=[np.nan, 0.4, 0.8]), [0.0, -1.0])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=3, max_size=10), st.booleans())
def test_undiscounted_potential_shaping_leaves_the_return_unchanged(gs: list[float], success: bool) -> None:
    states = list(range(len(gs)))
    g = [np.nan] + gs[1:]
    shaped = episode_rewards(states, success, g=g, shaping_kind="potential", discount=1.0)
    plain = episode_rewards(states, success)
    assert shaped.sum() == pytest.approx(plain.sum(), abs=1e-12)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(0, 3), min_size=2, max_size=8), st.lists(st.floats(0.0, 1.0), min_size=8, max_size=8),
       st.booleans(), st.floats(0.0, 1.0))
def test_online_potential_rewards_equal_the_offline_ones(states: list[int], gs: list[float], success: bool,
                                                          gamma: float) -> None:
    g = [np.nan] + gs[1: len(states)]
    whole = episode_rewards(states, success, g=g, shaping_kind="potential", discount=gamma)
    n = len(states) - 1
    each = [transition_reward(states[k], states[k + 1], g[k], g[k + 1], start_state=states[0], terminal=k == n - 1,
                              success=success, shaping_kind="potential", discount=gamma, first=k == 0)
            for k in range(n)]
    np.testing.assert_allclose(each, whole, atol=1e-12)


def test_unknown_shaping_is_rejected() -> None:
    with pytest.raises(ValueError, match="shaping must be one of paper, potential"):
        episode_rewards([0, 1], True, g=[np.nan, 0.5], shaping_kind="ng")
    with pytest.raises(ValueError, match="shaping"):
        learn(ChainEnv(), seed=0, shaping="Potential")


def test_potential_episode_through_the_runner() -> None:
    env = ChainEnv(n=4, horizon=3, samples_per_step=2)
    ag = QLearner(4, 3, QConfig(epsilon=0.0, discount=0.5), rng=0)
    ag.q[:, 1] = 1e-9  # right is greedy
    ep = run_episode(env, ag, subgoal=PositionGoal(), seed=0, shaping="potential", learn=False)
    assert ep.success and ep.states == [0, 1, 2, 3]
    # Φ = 0.1, 0.2 at s_1, s_2; F = 0.5·0.1 − 0, 0.5·0.2 − 0.1, 0 − 0.2; +1 at the end.
    np.testing.assert_allclose(ep.rewards, [0.05, 0.0, 0.8])
    online_agent = QLearner(4, 3, QConfig(epsilon=0.0, discount=0.5), rng=0)
    online_agent.q[:, 1] = 1.0  # right stays greedy while the table is updated
    online = run_episode(env, online_agent, subgoal=PositionGoal(), seed=0, shaping="potential", online=True)
    np.testing.assert_allclose(online.rewards, ep.rewards)


def test_potential_shaping_speeds_learning_on_the_chain() -> None:
    # The control of test_learn_run, with potential-based shaping: on a 5-state chain a potential
    # that grows towards the goal shortens the runs as eq. (7) does.
    def mean_speed(subgoal: PositionGoal | None, kind: str) -> float:
        rc = RunConfig(max_episodes=300)
        speeds = [learn(ChainEnv(n=5, horizon=4), subgoal=subgoal, seed=s, q_config=QConfig(epsilon=0.1),
                        run_config=rc, shaping=kind).speed or 300 for s in range(20)]
        return float(np.mean(speeds))

    plain, shaped = mean_speed(None, "paper"), mean_speed(PositionGoal(), "potential")
    assert shaped < 0.85 * plain, (shaped, plain)
