"""One learning episode through the Gymnasium API, with the paper's offline update.

The agent acts ε-greedily; the environment's own reward is ignored (the rewards are
eqs. 5–8, built from ``info["success"]`` and ``info["recording"]``). Offline (the paper's
choice): at the end of the episode the sub-goal values are computed from the final
recording's prefixes, the rewards assembled, and eq. (4) applied to the transitions in the
order they happened. Online: after each step, g of the new state from the recording so
far, that transition's reward, and its update, before the next action.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from .qlearning import QLearner
from .rewards import check_shaping, episode_rewards, transition_reward
from .subgoals import SubGoal


@dataclass
class Episode:
    """What one episode did.

    Attributes:
        states: s_0 … s_T, the observations (T + 1,).
        actions: a_0 … a_{T-1}.
        ends: samples recorded when each state was reached (T + 1,); ends[0] is after reset.
        g: sub-goal value of each state (T + 1,), NaN where not computed; None without sub-goal.
        rewards: eq. (5)/(6) reward of each transition (T,).
        success: ``info["success"]`` at the end.
        recording: the final ``info["recording"]`` (samples × channels) if kept, else None.
        channel_names: ``info["channel_names"]`` if given.
        seconds: wall time in the environment ("env"), the sub-goal ("subgoal"), the updates ("learn").
    """

    states: list[int]
    actions: list[int]
    ends: list[int]
    g: np.ndarray | None
    rewards: np.ndarray
    success: bool
    recording: np.ndarray | None = None
    channel_names: tuple[str, ...] | None = None
    seconds: dict[str, float] = field(default_factory=dict)

    @property
    def total_reward(self) -> float:
        """Σ_k r_k, the episode's return (undiscounted)."""
        return float(self.rewards.sum())


def samples_so_far(info: dict[str, Any]) -> int:
    """Number of recorded samples at this step: ``len(info["recording"])``, else ``info["n_samples"]``.

    Raises:
        KeyError: if the environment reports neither (the sub-goals need the time of each state).
    """
    if "recording" in info:
        return int(np.asarray(info["recording"]).shape[0])
    if "n_samples" in info:
        return int(info["n_samples"])
    raise KeyError("the environment's info has neither 'recording' nor 'n_samples'; sub-goal rewards need one")


def recording_of(info: dict[str, Any]) -> Any:
    """``info["recording"]`` (samples × channels: an array, or a Recording such as ``pts.sim``'s).

    Raises:
        KeyError: if the environment's info has none (the sub-goals measure it), saying how the
            ``pts.sim`` environments are asked for it.
    """
    if "recording" not in info:
        raise KeyError("sub-goal rewards need info['recording'] (the episode's samples × channels), and the "
                       "environment's info has none; the pts.sim environments give it with record='array' "
                       "(the default) or record='recording', not with record='none'")
    return info["recording"]


def run_episode(
    env: gym.Env,
    agent: QLearner,
    *,
    subgoal: SubGoal | None = None,
    seed: int | None = None,
    start_state: int | None = None,
    learn: bool = True,
    keep_recording: bool = False,
    online: bool = False,
    max_steps: int = 10_000,
    shaping: str = "paper",
) -> Episode:
    """Run one episode of ``env`` with ``agent``; update the agent at the end (offline) if ``learn``.

    Args:
        env: a Gymnasium env with Discrete observation and action spaces whose final ``info``
            has ``"success"`` and, for a sub-goal, ``"recording"`` (samples × channels) and
            optionally ``"channel_names"``.
        subgoal: g of eq. (8), or None for eq. (5).
        seed: passed to ``env.reset``.
        start_state: s_s of eq. (7); default the observation ``reset`` returns.
        keep_recording: keep the final recording in the result (memory: samples × channels floats).
        online: update after every step (rewards equal the offline ones; the table changes within the episode).
        shaping: how g becomes a reward, ``"paper"`` (eq. 7) or ``"potential"``
            (:mod:`pts.learn.rewards`; γ is the agent's discount).
    """
    check_shaping(shaping)
    if online and learn:
        return _online_episode(env, agent, subgoal, seed, start_state, keep_recording, max_steps, shaping)
    t0 = time.perf_counter()
    obs, info = env.reset(seed=seed)
    states: list[int] = [int(obs)]
    actions: list[int] = []
    ends = [samples_so_far(info) if subgoal is not None else 0]
    t_env = time.perf_counter() - t0
    done = False
    while not done:
        if len(actions) >= max_steps:
            raise RuntimeError(f"the episode did not end within {max_steps} steps")
        a = agent.act(states[-1])
        t0 = time.perf_counter()
        obs, _, terminated, truncated, info = env.step(a)
        t_env += time.perf_counter() - t0
        actions.append(a)
        states.append(int(obs))
        ends.append(samples_so_far(info) if subgoal is not None else 0)
        done = bool(terminated or truncated)
    if "success" not in info:
        raise KeyError("the environment's final info has no 'success'")
    success = bool(info["success"])
    names = tuple(info["channel_names"]) if "channel_names" in info else None
    t0 = time.perf_counter()
    g = None
    if subgoal is not None:
        s_s = states[0] if start_state is None else int(start_state)
        g = np.full(len(states), np.nan)
        need = list(range(1, len(states)))  # g(s_0) of the start state is never read
        g[need] = subgoal.values(recording_of(info), [ends[k] for k in need], names)
        rewards = episode_rewards(states, success, g=g, start_state=s_s, shaping_kind=shaping,
                                  discount=agent.config.discount)
    else:
        rewards = episode_rewards(states, success)
    t_sub = time.perf_counter() - t0
    t0 = time.perf_counter()
    if learn:
        last = len(actions) - 1
        for k, a in enumerate(actions):
            agent.update(states[k], a, rewards[k], states[k + 1], terminal=k == last)
    t_learn = time.perf_counter() - t0
    rec = np.array(info["recording"], dtype=np.float64) if keep_recording and "recording" in info else None
    return Episode(states, actions, ends, g, rewards, success, rec, names,
                   {"env": t_env, "subgoal": t_sub, "learn": t_learn})


def _online_episode(
    env: gym.Env, agent: QLearner, subgoal: SubGoal | None, seed: int | None, start_state: int | None,
    keep_recording: bool, max_steps: int, shaping: str,
) -> Episode:
    """:func:`run_episode` with ``online=True``: each transition is rewarded and learnt as it happens."""
    t0 = time.perf_counter()
    obs, info = env.reset(seed=seed)
    states: list[int] = [int(obs)]
    actions: list[int] = []
    ends = [samples_so_far(info) if subgoal is not None else 0]
    s_s = states[0] if start_state is None else int(start_state)
    g = [np.nan]
    rewards: list[float] = []
    sec = {"env": time.perf_counter() - t0, "subgoal": 0.0, "learn": 0.0}
    done = False
    while not done:
        if len(actions) >= max_steps:
            raise RuntimeError(f"the episode did not end within {max_steps} steps")
        a = agent.act(states[-1])
        t0 = time.perf_counter()
        obs, _, terminated, truncated, info = env.step(a)
        sec["env"] += time.perf_counter() - t0
        done = bool(terminated or truncated)
        if done and "success" not in info:
            raise KeyError("the environment's final info has no 'success'")
        success = bool(info.get("success", False))
        actions.append(a)
        states.append(int(obs))
        t0 = time.perf_counter()
        if subgoal is not None:
            ends.append(samples_so_far(info))
            names = tuple(info["channel_names"]) if "channel_names" in info else None
            g.append(float(subgoal.values(recording_of(info), [ends[-1]], names)[0]))
            r = transition_reward(states[-2], states[-1], g[-2], g[-1], start_state=s_s, terminal=done, success=success,
                                  shaping_kind=shaping, discount=agent.config.discount, first=len(actions) == 1)
        else:
            ends.append(0)
            g.append(np.nan)
            r = (1.0 if success else -1.0) if done else 0.0
        sec["subgoal"] += time.perf_counter() - t0
        t0 = time.perf_counter()
        agent.update(states[-2], a, r, states[-1], terminal=done)
        sec["learn"] += time.perf_counter() - t0
        rewards.append(r)
    names = tuple(info["channel_names"]) if "channel_names" in info else None
    rec = np.array(info["recording"], dtype=np.float64) if keep_recording and "recording" in info else None
    return Episode(states, actions, ends, np.array(g) if subgoal is not None else None, np.array(rewards),
                   bool(info["success"]), rec, names, sec)
