"""Rewards of eqs. (5)–(8) by hand, and the telescoping of the shaping f."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pts.learn import episode_rewards, shaping, task_reward


def test_task_reward_is_eq_5() -> None:
    assert task_reward(terminal=True, success=True) == 1.0
    assert task_reward(terminal=True, success=False) == -1.0
    assert task_reward(terminal=False, success=True) == 0.0
    assert task_reward(terminal=False, success=False) == 0.0


def test_plain_rewards_of_a_sit_up_like_episode() -> None:
    np.testing.assert_array_equal(episode_rewards([0, 1, 2], True), [0.0, 1.0])
    np.testing.assert_array_equal(episode_rewards([0, 0, 1], False), [0.0, -1.0])


def test_shaped_rewards_are_eq_6_and_7_by_hand() -> None:
    g = [np.nan, 0.3, 0.8]
    # s_0 = s_s: f = 0; then f = g(s_2) − g(s_1) = 0.5; success adds 1.
    np.testing.assert_allclose(episode_rewards([0, 1, 2], True, g=g), [0.0, 1.5])
    # Failure: −1, the shaping is dropped (eq. 6).
    np.testing.assert_allclose(episode_rewards([0, 1, 1], False, g=g), [0.0, -1.0])
    # A longer episode: f in the middle, 1 + f at the end.
    g4 = [np.nan, 0.2, 0.5, 0.4]
    np.testing.assert_allclose(episode_rewards([0, 1, 2, 3], True, g=g4), [0.0, 0.3, 1.0 - 0.1])


def test_every_transition_out_of_the_start_state_has_no_shaping() -> None:
    # Back in s_s = 0 at the second step: f(0, ·) = 0 again (eq. 7 tests the state, not the step).
    f = shaping([0, 1, 0, 2], [np.nan, 0.4, 0.1, 0.9], start_state=0)
    np.testing.assert_allclose(f, [0.0, 0.1 - 0.4, 0.0])


def test_start_state_can_be_given() -> None:
    f = shaping([3, 1, 2], [0.5, 0.4, 0.9], start_state=1)
    np.testing.assert_allclose(f, [0.4 - 0.5, 0.0])


def test_nan_g_outside_the_start_state_is_an_error() -> None:
    with pytest.raises(ValueError, match="NaN"):
        shaping([0, 1, 2], [np.nan, np.nan, 0.5], start_state=0)


def test_bad_shapes_are_rejected() -> None:
    with pytest.raises(ValueError, match="equal length"):
        shaping([0, 1], [0.1], start_state=0)
    with pytest.raises(ValueError, match="transition"):
        episode_rewards([0], True)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=2, max_size=12))
def test_shaping_telescopes_when_the_start_is_left_for_good(gs: list[float]) -> None:
    # s_0 = 0 is the start, later states are never 0: Σ f = g(s_T) − g(s_1).
    states = [0] + list(range(1, len(gs)))
    g = [np.nan] + gs[1:]
    f = shaping(states, g, start_state=0)
    assert f.sum() == pytest.approx(gs[-1] - gs[1], abs=1e-12)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.integers(0, 3), min_size=2, max_size=8),
    st.lists(st.floats(0.0, 1.0), min_size=8, max_size=8),
    st.booleans(),
)
def test_transition_rewards_add_up_to_the_episode_rewards(states: list[int], gs: list[float], success: bool) -> None:
    from pts.learn import transition_reward

    g = gs[: len(states)]
    whole = episode_rewards(states, success, g=g, start_state=states[0])
    n = len(states) - 1
    each = [transition_reward(states[k], states[k + 1], g[k], g[k + 1], start_state=states[0],
                              terminal=k == n - 1, success=success) for k in range(n)]
    np.testing.assert_allclose(each, whole)
