"""The self-sustained (SS) walk (paper Sec. III-A2).

Actions a0, a1, a2 (Table II "walk actions") from the "init" posture, decided at
0.0, 0.4 and 0.8 s; no teacher. The state is the grid cell of the head
(:mod:`pts.sim.tasks.walk.grid`). Checked every 5 ms sample, in this order, each ending the
trial at once: fallen (chest tilt > ``fall_deg``), left the workspace, head in the goal
cell (success); otherwise the trial ends at 1.6 s without the goal. Diverging
physics ends it as a failure.

``action_noise_deg`` > 0 adds seeded N(0, sigma) degrees to the joint angles the walk actions
set (``walk.toml [task] noise_joints``: torso roll, hip pitch and roll) of every commanded
posture (paper Sec. III-B2 makes successful and failed walks that way).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import mujoco
import numpy as np

from ... import sensors
from ...actions import check_action
from ...recording import Recording
from ...scene import DivergedError
from .grid import GOAL_STATE, START_STATE, WALK_GRID
from .scene import WalkScene

#: Action names, by action index.
WALK_ACTIONS: tuple[str, ...] = ("a0", "a1", "a2")
#: Outcomes that end a trial before its time is up, and the two at the end.
OUTCOMES: tuple[str, ...] = ("goal", "fell", "left_area", "diverged", "timeout")


class _Stop(Exception):
    """Raised from the per-sample check to end the trial at once."""


def check_noise(action_noise_deg: object) -> float:
    """``action_noise_deg`` as a float >= 0 (deg); TypeError / ValueError otherwise."""
    if isinstance(action_noise_deg, bool) or not isinstance(action_noise_deg, (int, float, np.integer, np.floating)):
        raise TypeError(f"action_noise_deg must be a number (deg), got {type(action_noise_deg).__name__} {action_noise_deg!r}")
    if not (np.isfinite(action_noise_deg) and action_noise_deg >= 0):
        raise ValueError(f"action_noise_deg must be finite and >= 0 (deg), got {action_noise_deg}")
    return float(action_noise_deg)


class WalkTask:
    """Runs SS walk trials on a :class:`WalkScene`, one decision at a time.

    Args:
        scene: the physics (default: a new ``WalkScene()`` standing in "init").
        noise: sensor noise on the recordings.
        action_noise_deg: std (deg) of the Gaussian noise added to the commanded angles of ``noise_joints``.
    """

    def __init__(self, scene: WalkScene | None = None, *, noise: bool = True, action_noise_deg: float = 0.0):
        self.scene = scene or WalkScene()
        self.noise = noise
        self.action_noise_deg = check_noise(action_noise_deg)
        self.recorder: sensors.Recorder | None = None
        self.decision = 0
        self.done = True
        self.outcome: str | None = None
        self.actions: list[int] = []
        self.states: list[int] = []
        self.head: list[np.ndarray] = []  # head position (m) at every sample
        #: called with MjData after every 5 ms sample (e.g. to render frames)
        self.on_sample: Callable[[mujoco.MjData], None] | None = None
        self._act_rng = np.random.default_rng(0)
        self._noise_mask = np.zeros(self.scene.robot.n_joints)
        self._noise_mask[[self.scene.robot.joint_index(j) for j in self.scene.config.noise_joints]] = 1.0

    # -- trial --------------------------------------------------------------
    def begin(self, rng: np.random.Generator | None) -> int:
        """Start a trial (``rng`` draws the action noise, the start perturbation and the sensor noise)."""
        gen = rng if rng is not None else np.random.default_rng(0)
        # the action noise has a stream of its own, so that it does not shift the rest
        self._act_rng = np.random.default_rng(int(gen.integers(0, 2**63)))
        self.scene.reset(rng)
        self.recorder = sensors.Recorder(self.scene.robot, gen, capacity=336, noise=self.noise)
        self.recorder.sample(self.scene.data)  # t = 0
        self.decision, self.done, self.outcome, self.actions = 0, False, None, []
        self.head = [self.scene.head_xyz()]
        self.states = [self.state()]
        return self.states[0]

    def act(self, action: int) -> int:
        """Command ``action`` and run to the next decision (or the end of the trial); returns the state.

        Raises:
            TypeError, ValueError: for an action that is not an int in {0, 1, 2}.
            RuntimeError: if the trial is over (call :meth:`begin`).
        """
        a = check_action(action)
        if self.done or self.recorder is None:
            raise RuntimeError("the trial is over: call begin() (or env.reset()) first")
        cfg = self.scene.config
        target = self.scene.postures[WALK_ACTIONS[a]].copy()
        if self.action_noise_deg > 0:
            draw = self._act_rng.standard_normal(len(target))  # one draw per joint keeps the stream fixed
            target += np.deg2rad(self.action_noise_deg) * draw * self._noise_mask
        self.scene.command(target)
        self.actions.append(a)
        times = (*cfg.decision_times, cfg.episode_s)
        try:
            self.scene.run(times[self.decision + 1] - times[self.decision], self.recorder, on_sample=self._check)
        except _Stop:
            pass
        except DivergedError:
            self.outcome = "diverged"
        self.decision += 1
        if self.outcome is None and self.decision == len(cfg.decision_times):
            self.outcome = "timeout"
        self.done = self.outcome is not None
        self.states.append(self.state())
        return self.states[-1]

    def _check(self, data: mujoco.MjData) -> None:
        head = self.scene.head_xyz()
        self.head.append(head)
        cell = WALK_GRID.locate(float(head[0]), float(head[1]), float(head[2]))
        if self.scene.fallen():
            self.outcome = "fell"
        elif cell < 0:
            self.outcome = "left_area"
        elif cell == GOAL_STATE:
            self.outcome = "goal"
        if self.on_sample is not None:
            self.on_sample(data)
        if self.outcome is not None:
            raise _Stop

    # -- measurements -------------------------------------------------------
    def state(self) -> int:
        """Grid cell of the head now (clamped to the nearest cell outside the workspace)."""
        return WALK_GRID.cell(self.scene.head_xyz())

    def success(self) -> bool:
        """The head reached the goal cell, standing."""
        return self.outcome == "goal"

    def recording(self, **meta: object) -> Recording:
        """The trial's sensor recording so far (kind "ss")."""
        assert self.recorder is not None
        return Recording(
            data=self.recorder.values, channel_names=self.recorder.names, time=self.recorder.times,
            rate_hz=sensors.RATE_HZ, symbols=sensors.table_i_channels("walk"), kind="ss",
            success=self.success(),
            meta=dict(
                actions=list(self.actions), states=list(self.states), outcome=self.outcome,
                diverged=self.outcome == "diverged", fell=self.outcome == "fell",
                left_area=self.outcome == "left_area", head_xyz=np.array(self.head),
                head_over_feet_m=self.scene.head_over_feet_m(),
                action_noise_deg=self.action_noise_deg, start_state=START_STATE, goal_state=GOAL_STATE, **meta,
            ),
        )


def check_actions(actions: Sequence[int], n: int) -> list[int]:
    """``actions`` as a list of ``n`` action ints; TypeError / ValueError otherwise."""
    if isinstance(actions, (str, bytes)) or not isinstance(actions, Sequence) and not isinstance(actions, np.ndarray):
        raise TypeError(f"actions must be a sequence of {n} ints in {{0, 1, 2}}, got {type(actions).__name__} {actions!r}")
    acts = list(actions)
    if len(acts) != n:
        raise ValueError(f"actions must have {n} entries (one per decision time), got {len(acts)}")
    return [check_action(a) for a in acts]


def run_walk(task: WalkTask, actions: Sequence[int], seed: int | np.random.Generator | None) -> Recording:
    """One SS walk with the given actions (one per decision; those after the end are not taken)."""
    acts = check_actions(actions, len(task.scene.config.decision_times))
    task.begin(np.random.default_rng(seed))
    for a in acts:
        if task.done:
            break
        task.act(a)
    return task.recording(seed=seed if isinstance(seed, int) else None)
