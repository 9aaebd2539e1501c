"""The self-sustained (SS) sit-up task (paper Sec. III-A1).

Actions ``a0``, ``a1`` (Table II postures) and ``a2`` ("keep": keep the last
commanded posture, a0 or a1), decided at 0.0 s and 0.6 s; the episode ends at
1.2 s. The state is the index of the nearest reference vector (eq. 12) to
s = (head Euler angles, shoulder and hip pitch encoders) in degrees, measured
by the (noisy) sensors; the references s_0, s_1, s_2 are recorded at 0.0, 0.6
and 1.2 s of a nominal (noise-free, unperturbed) {a1, a1} episode. Success:
state s_g = 2 at 1.2 s *and* the signed upright test (falling forward is not
sitting). Diverging physics ends the episode as a failure.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence

import mujoco
import numpy as np

from ... import sensors
from ...actions import DEFAULT_ACTIONS, KEEP, check_action
from ...recording import Recording
from ...scene import DivergedError, Scene

#: Action names of the paper's sit-up, by action index (a2 = keep, index :data:`KEEP`).
ACTIONS: tuple[str, ...] = DEFAULT_ACTIONS
#: Channels of the state vector s = (Phi, Theta) of eq. (12).
STATE_CHANNELS: tuple[str, ...] = (
    "head_imu_roll", "head_imu_pitch", "head_imu_yaw",
    "l_shoulder_pitch_enc", "r_shoulder_pitch_enc", "l_hip_pitch_enc", "r_hip_pitch_enc",
)
START_STATE, GOAL_STATE = 0, 2

_REFERENCES: dict[str, np.ndarray] = {}


class SitUpTask:
    """Runs SS sit-up episodes on a :class:`Scene`, one decision at a time.

    Args:
        scene: the physics (default: a new ``Scene()``).
        noise: add sensor noise to the recordings and the observed state.
    """

    def __init__(self, scene: Scene | None = None, *, noise: bool = True):
        self.scene = scene or Scene()
        self.noise = noise
        self._col = [sensors.channel_names(self.scene.robot).index(c) for c in STATE_CHANNELS]
        self.recorder: sensors.Recorder | None = None
        self.decision = 0
        self.done = True
        self.diverged = False
        self.actions: list[int] = []
        #: called with MjData after every 5 ms sample (e.g. to render frames)
        self.on_sample: Callable[[mujoco.MjData], None] | None = None
        #: action names by index (the configuration's action set)
        self.action_names: tuple[str, ...] = tuple(self.scene.config.actions)
        #: s_g: the last reference, reached at the end of the nominal sit-up
        self.goal_state = len(self.scene.config.decision_times)
        self.references = self._references()

    # -- references (eq. 12) ----------------------------------------------
    def _references(self) -> np.ndarray:
        cfg = self.scene.config
        key = json.dumps([cfg.postures, cfg.max_velocity_deg_s, cfg.min_duration_s, cfg.decision_times,
                          cfg.episode_s, cfg.scene, cfg.actuators], sort_keys=True)
        if key not in _REFERENCES:
            refs = [self._begin(None, noise=False)]
            for _ in cfg.decision_times:
                self._advance(1)
                refs.append(self.state_vector())
            if self.diverged or not self.scene.is_sitting():
                raise RuntimeError("the nominal {a1, a1} episode does not sit up: the configuration is broken")
            _REFERENCES[key] = np.array(refs)
        return _REFERENCES[key].copy()

    # -- episode ------------------------------------------------------------
    def _begin(self, rng: np.random.Generator | None, *, noise: bool) -> np.ndarray:
        self.scene.reset(rng)
        gen = rng if rng is not None else np.random.default_rng(0)
        self.recorder = sensors.Recorder(self.scene.robot, gen, capacity=256, noise=noise)
        self.recorder.sample(self.scene.data)  # t = 0
        self.decision, self.done, self.diverged, self.actions = 0, False, False, []
        return self.state_vector()

    def begin(self, rng: np.random.Generator | None) -> int:
        """Start an episode (``rng`` draws the perturbation and the noise); returns the state index."""
        self._begin(rng, noise=self.noise)
        return self.state()

    def act(self, action: int) -> int:
        """Take ``action`` at the current decision time and run to the next one; returns the state.

        Raises:
            TypeError, ValueError: for an action that is not an int index of :attr:`action_names`.
            RuntimeError: if the episode is over (call :meth:`begin`).
        """
        self._advance(check_action(action, self.action_names))
        return self.state()

    def _advance(self, action: int) -> None:
        if self.done or self.recorder is None:
            raise RuntimeError("the episode is over: call begin() (or env.reset()) first")
        cfg = self.scene.config
        times = (*cfg.decision_times, cfg.episode_s)
        if action != KEEP:
            self.scene.command(self.scene.postures[self.action_names[action]])
        self.actions.append(action)
        try:
            self.scene.run(times[self.decision + 1] - times[self.decision], self.recorder, on_sample=self.on_sample)
        except DivergedError:
            self.diverged = True
            self.done = True
        self.decision += 1
        if self.decision == len(cfg.decision_times):
            self.done = True

    # -- measurements -------------------------------------------------------
    def state_vector(self) -> np.ndarray:
        """s = (head roll, pitch, yaw, l/r shoulder pitch, l/r hip pitch) in deg from the last sample, (7,)."""
        if self.recorder is None or self.recorder.n == 0:
            raise RuntimeError("no sample yet: call begin() first")
        return self.recorder.last[self._col]

    def state(self) -> int:
        """Index of the nearest reference vector (eq. 12)."""
        d = np.linalg.norm(self.references - self.state_vector(), axis=1)
        return int(np.argmin(d))

    def success(self) -> bool:
        """Episode over, not diverged, in the goal state and sitting (signed upright test)."""
        return bool(self.done and not self.diverged and self.state() == self.goal_state and self.scene.is_sitting())

    def recording(self, **meta: object) -> Recording:
        """The episode's sensor recording so far (kind "ss")."""
        assert self.recorder is not None
        return Recording(
            data=self.recorder.values, channel_names=self.recorder.names, time=self.recorder.times,
            rate_hz=sensors.RATE_HZ, symbols=sensors.table_i_channels("situp"), kind="ss",
            success=self.success(),
            meta=dict(actions=list(self.actions), diverged=self.diverged, lean_deg=self.scene.torso_lean_deg(), **meta),
        )


def run_episode(task: SitUpTask, actions: Sequence[int], seed: int | np.random.Generator | None) -> Recording:
    """One SS episode with the given action sequence (one action per decision), from ``seed``.

    Raises:
        ValueError: if ``actions`` does not have one action per decision time.
    """
    n = len(task.scene.config.decision_times)
    actions = list(actions)
    if len(actions) != n:
        raise ValueError(f"actions must have {n} entries (one per decision time), got {len(actions)}")
    acts = [check_action(a, task.action_names) for a in actions]
    task.begin(np.random.default_rng(seed))
    states = [task.state()]
    for a in acts:
        if task.done:
            break
        states.append(task.act(a))
    return task.recording(seed=seed if isinstance(seed, int) else None, states=states)
