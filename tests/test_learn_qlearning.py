"""Q-learning core: eq. (4) by hand, ε-greedy, ties, validation, convergence on a chain."""

from __future__ import annotations

import numpy as np
import pytest
from test_learn_envs import ChainEnv

from pts.learn import QConfig, QLearner, learn, run_episode


def test_update_is_eq_4_by_hand() -> None:
    ag = QLearner(3, 2, QConfig(alpha=0.25, discount=0.9), rng=0)
    ag.q[:] = [[0.5, -1.0], [2.0, 3.0], [0.0, 0.0]]
    new = ag.update(0, 0, 1.0, 1, terminal=False)
    # (1 − α) Q + α (r + λ max Q(s', ·)) = 0.75·0.5 + 0.25·(1 + 0.9·3)
    assert new == pytest.approx(0.75 * 0.5 + 0.25 * (1.0 + 0.9 * 3.0))
    assert ag.q[0, 0] == pytest.approx(new) and ag.q[0, 1] == -1.0


def test_terminal_transition_does_not_bootstrap_unless_asked() -> None:
    ag = QLearner(2, 1, QConfig(alpha=0.5, discount=0.9), rng=0)
    ag.q[1, 0] = 10.0
    assert ag.update(0, 0, 1.0, 1, terminal=True) == pytest.approx(0.5)
    lit = QLearner(2, 1, QConfig(alpha=0.5, discount=0.9, bootstrap_terminal=True), rng=0)
    lit.q[1, 0] = 10.0
    assert lit.update(0, 0, 1.0, 1, terminal=True) == pytest.approx(0.5 * (1.0 + 9.0))


def test_defaults_are_the_papers_constants() -> None:
    c = QConfig()
    assert (c.alpha, c.discount, c.epsilon) == (0.25, 0.9, 0.5)


def test_greedy_breaks_ties_at_random_and_otherwise_takes_the_max() -> None:
    ag = QLearner(1, 3, QConfig(epsilon=0.0), rng=1)
    picks = {ag.act(0) for _ in range(200)}
    assert picks == {0, 1, 2}
    ag.q[0, 2] = 0.1
    assert {ag.act(0) for _ in range(50)} == {2}


def test_epsilon_explores_at_the_configured_rate() -> None:
    ag = QLearner(1, 3, QConfig(epsilon=0.5), rng=2)
    ag.q[0] = [1.0, 0.0, 0.0]
    a = np.array([ag.act(0) for _ in range(6000)])
    # P(non-greedy) = ε (n − 1)/n = 1/3
    assert np.mean(a != 0) == pytest.approx(1 / 3, abs=0.025)
    full = QLearner(1, 3, QConfig(epsilon=1.0), rng=3)
    full.q[0] = [1.0, 0.0, 0.0]
    b = np.array([full.act(0) for _ in range(6000)])
    assert np.mean(b != 0) == pytest.approx(2 / 3, abs=0.025)


def test_same_seed_same_choices() -> None:
    a = [QLearner(2, 3, rng=7).act(0) for _ in range(1)] + [QLearner(2, 3, rng=7).act(1)]
    b = [QLearner(2, 3, rng=7).act(0) for _ in range(1)] + [QLearner(2, 3, rng=7).act(1)]
    assert a == b
    x, y = QLearner(2, 3, rng=7), QLearner(2, 3, rng=7)
    assert [x.act(0) for _ in range(30)] == [y.act(0) for _ in range(30)]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"alpha": 1.5}, "alpha"), ({"discount": -0.1}, "discount"), ({"epsilon": 2}, "epsilon"), ({"q_init": float("nan")}, "q_init")],
)
def test_config_rejects_out_of_range_constants(kwargs: dict[str, float], match: str) -> None:
    with pytest.raises(ValueError, match=match):
        QConfig(**kwargs)  # type: ignore[arg-type]


def test_learner_rejects_bad_states_and_actions() -> None:
    ag = QLearner(2, 2, rng=0)
    with pytest.raises(ValueError, match="state"):
        ag.act(2)
    with pytest.raises(ValueError, match="action"):
        ag.update(0, 5, 0.0, 1, terminal=False)
    with pytest.raises(ValueError, match=">= 1"):
        QLearner(0, 2)


def test_q_learning_converges_on_a_chain() -> None:
    env = ChainEnv(n=4, horizon=3)
    res = learn(env, seed=0, q_config=QConfig(epsilon=0.1))
    assert res.converged and res.speed is not None and res.speed <= 40
    assert res.successes[-3:] == [True, True, True] and res.episodes == res.speed
    assert not all(res.successes[: res.speed - 3][-1:])  # it stopped at the first streak of 3


def test_long_training_reaches_the_optimal_values_on_a_chain() -> None:
    env = ChainEnv(n=4, horizon=3, timed=True)  # state = 4 t + position
    ag = QLearner(16, 3, QConfig(), rng=0)
    for i in range(600):
        run_episode(env, ag, seed=i)
    on_path = [0, 4 + 1, 8 + 2]  # (t, position) = (0, 0), (1, 1), (2, 2)
    assert [int(np.argmax(ag.q[s])) for s in on_path] == [1, 1, 1]
    # Deterministic env, constant α: Q = λ^(steps left − 1) · 1 along the optimal path.
    np.testing.assert_allclose(ag.q[on_path, 1], [0.81, 0.9, 1.0], atol=1e-3)


def test_learning_rate_zero_learns_nothing() -> None:
    env = ChainEnv(n=4, horizon=3)
    res = learn(env, seed=0, q_config=QConfig(alpha=0.0))
    assert np.all(res.q == 0.0)
