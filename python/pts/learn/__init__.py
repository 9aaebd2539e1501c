"""Learning from demonstration: tabular Q-learning with sub-goal rewards (paper Sec. II-C).

The learner sees a task only through the Gymnasium API (Discrete observations and actions,
``info["success"]``, ``info["recording"]``, ``info["channel_names"]``), so it learns any task::

    from pts.learn import learn, PTSSubGoal
    result = learn(env, subgoal=PTSSubGoal(reference_codes, specs), seed=0)
    result.converged, result.speed

* :mod:`.qlearning` — eq. (4), ε-greedy;  :mod:`.rewards` — eqs. (5)–(7);
* :mod:`.subgoals` — g^E, g^T, g^P of eqs. (9)–(11);  :mod:`.calibration` — default c^E, c^T;
* :mod:`.mlcs_subgoal` — g^M, the demonstrations' shared sub-goals reached in order (beyond the paper);
* :mod:`.episode` — one episode, offline update;  :mod:`.run` — runs and convergence.
"""

from __future__ import annotations

from .calibration import calibrate_scales, ed_distance, scale_from_distances, tw_distance
from .episode import Episode, run_episode, samples_so_far
from .qlearning import QConfig, QLearner
from .mlcs_subgoal import MlcsSubGoal
from .rewards import SHAPINGS, episode_rewards, potential_shaping, shaping, task_reward, transition_reward
from .run import RunConfig, RunResult, learn
from .subgoals import EuclideanSubGoal, PTSSubGoal, SubGoal, TimeWarpSubGoal, select_channels

__all__ = [
    "SHAPINGS", "Episode", "EuclideanSubGoal", "MlcsSubGoal", "PTSSubGoal", "QConfig", "QLearner", "RunConfig", "RunResult",
    "SubGoal", "TimeWarpSubGoal", "calibrate_scales", "ed_distance", "episode_rewards",
    "learn", "run_episode", "samples_so_far", "scale_from_distances", "select_channels", "shaping", "potential_shaping",
    "task_reward", "transition_reward", "tw_distance",
]
