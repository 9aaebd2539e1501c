"""g^M: the demonstrations' shared sub-goals, reached in order, as a sub-goal value."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pts import SensorSpec, encode, encode_prefixes
from pts.learn import MlcsSubGoal
from pts.learn.mlcs_subgoal import reached


def _reference_reached(goals: list[int], codes: list[int]) -> int:
    """The largest m such that goals[:m] is a subsequence of codes (by brute force)."""
    def is_subsequence(a: list[int], b: list[int]) -> bool:
        it = iter(b)
        return all(any(x == y for y in it) for x in a)

    return max(m for m in range(len(goals) + 1) if is_subsequence(goals[:m], codes))


def test_reached_by_hand() -> None:
    assert reached([3, 1, 2], [0, 3, 3, 1, 0]) == 2
    assert reached([3, 1, 2], [1, 2, 3]) == 1
    assert reached([3, 1, 2], []) == 0
    assert reached([3, 1, 2], [3, 1, 2, 2]) == 3


@settings(max_examples=100, deadline=None)
@given(st.lists(st.integers(0, 3), min_size=1, max_size=6), st.lists(st.integers(0, 3), max_size=12))
def test_reached_is_the_longest_prefix_that_is_a_subsequence(goals: list[int], codes: list[int]) -> None:
    assert reached(goals, codes) == _reference_reached(goals, codes)


def _signal() -> tuple[np.ndarray, list[SensorSpec]]:
    t = np.arange(400) / 100.0
    x = np.column_stack([np.where(t > 1.0, 1.0, 0.0) + np.where(t > 3.0, -1.0, 0.0),
                         np.where(t > 2.0, 1.0, 0.0)]) + 0.01 * np.random.default_rng(0).standard_normal((400, 2))
    return x, [SensorSpec("a", channel=0, n_r=10, n_c=10), SensorSpec("b", channel=1, n_r=10, n_c=10)]


def test_values_are_the_fraction_of_sub_goals_reached_by_each_prefix() -> None:
    x, specs = _signal()
    whole = encode(x, specs).codes
    goal = MlcsSubGoal(whole, specs)
    ends = [0, 150, 250, 400]
    g = goal.values(x, ends)
    assert np.isnan(g[0])
    prefixes = encode_prefixes(x, specs, ends)
    expect = [reached(whole, c) / whole.size for c in prefixes[1:]]
    np.testing.assert_allclose(g[1:], expect)
    assert g[-1] == 1.0 and np.all(np.diff(g[1:]) >= 0)


def test_empty_sub_goals_are_rejected() -> None:
    with pytest.raises(ValueError, match="non-empty"):
        MlcsSubGoal([], [SensorSpec("a", 10, 10, channel=0)])
