"""Rewards of paper eqs. (5)–(7): the task reward and its sub-goal shaping.

An episode visits states s_0 (the start state s_s), s_1, ..., s_T; transition k goes
from s_k to s_{k+1}. ``g[k]`` is the sub-goal value of s_k (eqs. 9–11), measured on the
recording up to the time the agent reached s_k.

Two ways to turn g into a shaping term (``shaping=``):

* ``"paper"`` (default), eq. (7): f = g(s_{k+1}) − g(s_k), 0 out of the start state, and no f
  on the last transition of a failure (eq. 6);
* ``"potential"`` (beyond the paper): potential-based shaping, F = γ·Φ(s_{k+1}) − Φ(s_k) with
  Φ = g (Ng, Harada & Russell 1999), Φ(s_0) = 0 (nothing recorded yet) and Φ(s_T) = 0 (the
  episode is over: the usual episodic convention, under which the shaped returns differ from
  the unshaped ones by −Φ(s_0) = 0 and the optimal policy is unchanged). F is added to every
  transition, failures included. Here Φ is measured on the recording so far, so it is a
  potential of the state *and its history*, not of the state index alone.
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


#: The ways of turning g into a shaping term (see the module docstring).
SHAPINGS: tuple[str, ...] = ("paper", "potential")


def check_shaping(kind: object) -> str:
    """``kind`` if it is one of :data:`SHAPINGS`; ValueError otherwise."""
    if kind not in SHAPINGS:
        raise ValueError(f"shaping must be one of {', '.join(SHAPINGS)}; got {kind!r}")
    return str(kind)


def potential_shaping(g: Sequence[float] | np.ndarray, discount: float) -> np.ndarray:
    """F_k = γ·Φ(s_{k+1}) − Φ(s_k) with Φ = g, Φ(s_0) = 0 and Φ(s_T) = 0.

    Args:
        g: sub-goal values of s_0 … s_T, (T + 1,); g[0] and g[T] are not read.
        discount: γ, the discount factor of the Q-learning (the paper's λ).

    Returns:
        float64 (T,).
    """
    phi = np.asarray(g, dtype=np.float64).copy()
    if phi.ndim != 1 or phi.size < 2:
        raise ValueError(f"g must be 1-D with at least two states, got shape {phi.shape}")
    phi[0] = phi[-1] = 0.0
    if np.isnan(phi).any():
        raise ValueError("g is NaN at an intermediate state")
    return float(discount) * phi[1:] - phi[:-1]


def episode_rewards(
    states: Sequence[int],
    success: bool,
    *,
    g: Sequence[float] | np.ndarray | None = None,
    start_state: int | None = None,
    shaping_kind: str = "paper",
    discount: float = 0.9,
) -> np.ndarray:
    """Rewards of one episode's transitions: eq. (5) without ``g``, eq. (6) with it.

    Eq. (6): 1 + f on the last transition of a success, −1 on that of a failure (no f), f elsewhere.
    With ``shaping_kind="potential"``: eq. (5) + F on every transition (module docstring).

    Args:
        states: s_0 … s_T (T >= 1 transitions).
        success: whether the episode achieved the task.
        g: sub-goal values per state, (T + 1,), or None for no sub-goal reward.
        start_state: s_s (default ``states[0]``).
        shaping_kind: ``"paper"`` (eq. 7) or ``"potential"``.
        discount: γ of potential-based shaping (not read by eq. 7).

    Returns:
        float64 (T,).
    """
    n = len(states) - 1
    if n < 1:
        raise ValueError(f"an episode needs at least one transition, got {len(states)} state(s)")
    r = np.array([task_reward(k == n - 1, success) for k in range(n)])
    if g is None:
        return r
    if check_shaping(shaping_kind) == "potential":
        if len(g) != len(states):
            raise ValueError(f"states and g must be of equal length, got {len(states)} and {len(g)}")
        return r + potential_shaping(g, discount)
    f = shaping(states, g, int(states[0]) if start_state is None else int(start_state))
    if not success:
        f[-1] = 0.0  # eq. (6): a failure is −1, whatever the shaping
    return r + f


def transition_reward(
    state: int, next_state: int, g_state: float, g_next: float, *, start_state: int, terminal: bool, success: bool,
    shaping_kind: str = "paper", discount: float = 0.9, first: bool = False,
) -> float:
    """The eq. (6) reward of one transition s → s' (the online form of :func:`episode_rewards`).

    ``g_state`` is not read when ``state`` is the start state; ``success`` only when ``terminal``.
    With ``shaping_kind="potential"``: eq. (5) + γ·Φ(s') − Φ(s), Φ(s) = 0 on the ``first``
    transition and Φ(s') = 0 on the ``terminal`` one.
    """
    if check_shaping(shaping_kind) == "potential":
        phi = 0.0 if first else float(g_state)
        phi_next = 0.0 if terminal else float(g_next)
        if np.isnan(phi) or np.isnan(phi_next):
            raise ValueError("g is NaN at an intermediate state")
        return task_reward(terminal, success) + float(discount) * phi_next - phi
    if terminal and not success:
        return -1.0
    f = 0.0 if int(state) == int(start_state) else float(g_next) - float(g_state)
    if np.isnan(f):
        raise ValueError("g is NaN at a state that is not the start state")
    return task_reward(terminal, success) + f
