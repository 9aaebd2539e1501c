"""A learning *run*: episodes until convergence or the episode limit (paper Sec. III-A1).

A run converges after ``n_consecutive`` (3) successful episodes in a row and fails when it
has used ``max_episodes`` (40) without converging. Its *speed* is the number of episodes it
used until convergence (including the successful ones).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from .episode import Episode, run_episode
from .qlearning import QConfig, QLearner
from .subgoals import SubGoal


@dataclass(frozen=True)
class RunConfig:
    """Run bookkeeping: ``n_consecutive`` successes in a row converge, ``max_episodes`` is the limit."""

    max_episodes: int = 40
    n_consecutive: int = 3

    def __post_init__(self) -> None:
        if self.n_consecutive < 1 or self.max_episodes < self.n_consecutive:
            raise ValueError(
                f"need 1 <= n_consecutive <= max_episodes, got {self.n_consecutive} and {self.max_episodes}"
            )


@dataclass
class RunResult:
    """The outcome of one run.

    Attributes:
        converged: reached ``n_consecutive`` successes in a row within the limit.
        speed: episodes used until convergence (None if not converged).
        returns: each episode's total reward, (episodes,).
        successes: each episode's success.
        actions: each episode's actions.
        states: each episode's states s_0 … s_T.
        rewards: each episode's per-transition rewards (eq. 5 or 6).
        q: the final Q table (n_states × n_actions).
        seconds: summed wall time per part ("env", "subgoal", "learn").
        kept: the episodes kept by ``keep`` (with recordings).
    """

    converged: bool
    speed: int | None
    returns: list[float]
    successes: list[bool]
    actions: list[list[int]]
    states: list[list[int]]
    rewards: list[list[float]]
    q: np.ndarray
    seconds: dict[str, float]
    kept: list[Episode] = field(default_factory=list)

    @property
    def episodes(self) -> int:
        """Number of episodes run."""
        return len(self.returns)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (no recordings)."""
        return {
            "converged": self.converged, "speed": self.speed, "episodes": self.episodes,
            "returns": [float(r) for r in self.returns], "successes": [bool(s) for s in self.successes],
            "actions": self.actions, "states": self.states, "rewards": self.rewards,
            "q": self.q.tolist(), "seconds": dict(self.seconds),
        }


def learn(
    env: gym.Env,
    *,
    subgoal: SubGoal | None = None,
    seed: int = 0,
    q_config: QConfig | None = None,
    run_config: RunConfig | None = None,
    start_state: int | None = None,
    keep: Callable[[int, Episode], bool] | None = None,
    online: bool = False,
    shaping: str = "paper",
) -> RunResult:
    """One run of Q-learning on ``env`` (Discrete observations and actions).

    Args:
        subgoal: g of eq. (8), or None for the plain reward of eq. (5).
        seed: seeds the agent's generator and every episode's ``reset`` (independent streams).
        keep: ``keep(episode_index, episode)`` selects episodes whose recordings are kept.
        online: reward and update after every step instead of at the end of the episode.
        shaping: ``"paper"`` (eq. 7) or ``"potential"`` (γΦ(s') − Φ(s), Φ = g; :mod:`pts.learn.rewards`).
    """
    discrete = gym.spaces.Discrete
    if not isinstance(env.observation_space, discrete) or not isinstance(env.action_space, discrete):
        raise TypeError("learn() needs Discrete observation and action spaces (tabular Q-learning)")
    rc = run_config or RunConfig()
    ss = np.random.SeedSequence(seed)
    agent_seq, env_seq = ss.spawn(2)
    agent = QLearner(int(env.observation_space.n), int(env.action_space.n), q_config, np.random.default_rng(agent_seq))
    seeds = [int(s) for s in env_seq.generate_state(rc.max_episodes)]
    returns: list[float] = []
    successes: list[bool] = []
    actions: list[list[int]] = []
    states: list[list[int]] = []
    rewards: list[list[float]] = []
    seconds = {"env": 0.0, "subgoal": 0.0, "learn": 0.0}
    kept: list[Episode] = []
    streak, speed = 0, None
    for i in range(rc.max_episodes):
        ep = run_episode(env, agent, subgoal=subgoal, seed=seeds[i], start_state=start_state,
                         keep_recording=keep is not None, online=online, shaping=shaping)
        returns.append(ep.total_reward)
        successes.append(ep.success)
        actions.append(ep.actions)
        states.append(ep.states)
        rewards.append([float(r) for r in ep.rewards])
        for k, v in ep.seconds.items():
            seconds[k] += v
        if keep is not None and keep(i, ep):
            kept.append(ep)
        streak = streak + 1 if ep.success else 0
        if streak >= rc.n_consecutive:
            speed = i + 1
            break
    return RunResult(speed is not None, speed, returns, successes, actions, states, rewards, agent.q.copy(),
                     seconds, kept)
