"""Tabular Q-learning with ε-greedy action selection (paper eq. 4).

    Q(s, a) <- (1 - α) Q(s, a) + α (r + λ max_a' Q(s', a'))

The paper's λ is the discount factor (not an eligibility trace); α = 0.25,
λ = 0.9, ε = 0.5 are its constants and the defaults here.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class QConfig:
    """Q-learning constants.

    Attributes:
        alpha: learning rate α in [0, 1].
        discount: the paper's λ in [0, 1], the weight of max Q(s', ·).
        epsilon: probability of a uniformly random action in [0, 1] (constant, no decay, as in the paper).
        q_init: initial value of every Q(s, a).
        bootstrap_terminal: also add λ max Q(s', ·) when s' ends the episode. The paper's eq. (4)
            does not special-case the end; the default (False) is the usual episodic reading
            (nothing follows the last state), which keeps a terminal state's table row, updated from
            other decision times of the same state index, out of the episode's last target.
    """

    alpha: float = 0.25
    discount: float = 0.9
    epsilon: float = 0.5
    q_init: float = 0.0
    bootstrap_terminal: bool = False

    def __post_init__(self) -> None:
        for name in ("alpha", "discount", "epsilon"):
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not 0.0 <= float(v) <= 1.0:
                raise ValueError(f"{name} must be a number in [0, 1], got {v!r}")
        if not np.isfinite(self.q_init):
            raise ValueError(f"q_init must be finite, got {self.q_init!r}")

    def to_dict(self) -> dict[str, Any]:
        """The constants as a JSON-ready mapping."""
        return asdict(self)


class QLearner:
    """A Q table over ``n_states`` × ``n_actions`` and the ε-greedy policy on it.

    Args:
        n_states, n_actions: sizes of the discrete state and action spaces (>= 1).
        config: the learning constants.
        rng: the generator (or seed) for exploration and for breaking ties between equal Q values.
    """

    def __init__(
        self,
        n_states: int,
        n_actions: int,
        config: QConfig | None = None,
        rng: np.random.Generator | int | None = None,
    ) -> None:
        if int(n_states) < 1 or int(n_actions) < 1:
            raise ValueError(f"n_states and n_actions must be >= 1, got {n_states}, {n_actions}")
        self.config = config or QConfig()
        self.rng = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
        self.q = np.full((int(n_states), int(n_actions)), float(self.config.q_init))

    @property
    def n_actions(self) -> int:
        """Number of actions."""
        return int(self.q.shape[1])

    def _check_state(self, state: int) -> int:
        s = int(state)
        if not 0 <= s < self.q.shape[0]:
            raise ValueError(f"state must be in [0, {self.q.shape[0]}), got {state}")
        return s

    def greedy(self, state: int) -> int:
        """argmax_a Q(state, a); ties broken uniformly at random (an untrained table has no favourite)."""
        row = self.q[self._check_state(state)]
        best = np.flatnonzero(row == row.max())
        return int(best[0] if best.size == 1 else self.rng.choice(best))

    def act(self, state: int) -> int:
        """ε-greedy: a uniformly random action with probability ε, else :meth:`greedy`."""
        if self.rng.random() < self.config.epsilon:
            return int(self.rng.integers(self.n_actions))
        return self.greedy(state)

    def update(self, state: int, action: int, reward: float, next_state: int, terminal: bool) -> float:
        """Apply eq. (4) to Q(state, action); returns the new value."""
        s, s2 = self._check_state(state), self._check_state(next_state)
        a = int(action)
        if not 0 <= a < self.n_actions:
            raise ValueError(f"action must be in [0, {self.n_actions}), got {action}")
        c = self.config
        future = 0.0 if terminal and not c.bootstrap_terminal else float(self.q[s2].max())
        self.q[s, a] = (1.0 - c.alpha) * self.q[s, a] + c.alpha * (float(reward) + c.discount * future)
        return float(self.q[s, a])
