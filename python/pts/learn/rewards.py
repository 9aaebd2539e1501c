"""Rewards of paper eqs. (5)–(7): the task reward and its sub-goal shaping.

An episode visits states s_0 (the start state s_s), s_1, ..., s_T; transition k goes
from s_k to s_{k+1}. ``g[k]`` is the sub-goal value of s_k (eqs. 9–11), measured on the
recording up to the time the agent reached s_k.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def task_reward(terminal: bool, success: bool) -> float:
    """Eq. (5): +1 for the last transition of a successful episode, −1 for that of a failed one
    (the task's *fail*), 0 before the end."""
    if not terminal:
        return 0.0
    return 1.0 if success else -1.0


def shaping(states: Sequence[int], g: Sequence[float] | np.ndarray, start_state: int) -> np.ndarray:
    """Eq. (7): f(s_k, s_{k+1}) = g(s_{k+1}) − g(s_k), and 0 where s_k is the start state.

    Args:
        states: s_0 … s_T, the episode's states (length T + 1).
        g: sub-goal values of those states, float (T + 1,). Values of states that are
            only ever the start state of a transition out of ``start_state`` are not read.
        start_state: s_s.

    Returns:
        float64 (T,), one shaping term per transition.
    """
    s = np.asarray(states, dtype=np.int64)
    gv = np.asarray(g, dtype=np.float64)
    if s.ndim != 1 or gv.shape != s.shape:
        raise ValueError(f"states and g must be 1-D of equal length, got {s.shape} and {gv.shape}")
    # g(s_s) is never read and may be NaN (nothing recorded yet): mask, do not subtract.
    f = np.where(s[:-1] == start_state, 0.0, np.diff(gv))
    if np.isnan(f).any():
        raise ValueError("g is NaN at a state that is not the start state")
    return f


def episode_rewards(
    states: Sequence[int],
    success: bool,
    *,
    g: Sequence[float] | np.ndarray | None = None,
    start_state: int | None = None,
) -> np.ndarray:
    """Rewards of one episode's transitions: eq. (5) without ``g``, eq. (6) with it.

    Eq. (6): 1 + f on the last transition of a success, −1 on that of a failure (no f), f elsewhere.

    Args:
        states: s_0 … s_T (T >= 1 transitions).
        success: whether the episode achieved the task.
        g: sub-goal values per state, (T + 1,), or None for no sub-goal reward.
        start_state: s_s (default ``states[0]``).

    Returns:
        float64 (T,).
    """
    n = len(states) - 1
    if n < 1:
        raise ValueError(f"an episode needs at least one transition, got {len(states)} state(s)")
    r = np.array([task_reward(k == n - 1, success) for k in range(n)])
    if g is None:
        return r
    f = shaping(states, g, int(states[0]) if start_state is None else int(start_state))
    if not success:
        f[-1] = 0.0  # eq. (6): a failure is −1, whatever the shaping
    return r + f


def transition_reward(
    state: int, next_state: int, g_state: float, g_next: float, *, start_state: int, terminal: bool, success: bool
) -> float:
    """The eq. (6) reward of one transition s → s' (the online form of :func:`episode_rewards`).

    ``g_state`` is not read when ``state`` is the start state; ``success`` only when ``terminal``.
    """
    if terminal and not success:
        return -1.0
    f = 0.0 if int(state) == int(start_state) else float(g_next) - float(g_state)
    if np.isnan(f):
        raise ValueError("g is NaN at a state that is not the start state")
    return task_reward(terminal, success) + f
