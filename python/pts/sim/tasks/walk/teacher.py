"""The teacher of the teacher-supported (TS) walk (paper Sec. III, Fig. 6, Fig. 10).

The robot stands in "home" (arms forward). A simulated person holds both wrists
(spring-dampers from the grasp sites to their hands, force capped per hand), walks
forward at their own pace but waits for the robot (the hands stay at most
``lead_max_m`` ahead of where they started relative to the robot's feet), and raises one of the robot's arms at a time
(a sin^2 lift of the hand, alternating sides). The robot detects the stimulus with
its arm F/T sensors - the change of the force norm since t = 0, larger on that arm
than on the other by ``detect_n`` - and reacts with the Table II reaction posture:
stimulus on the left arm -> "right" (right leg steps forward, torso rolls), on the
right arm -> "left". A new reaction needs a stimulus on the other arm.

With ``support="bad"`` the stepping foot sticks to the ground at step ``stuck_step``
(Fig. 10c): a stiff horizontal spring holds it where it was for a drawn time.
Timing, lift height, pace and hold stiffness are drawn per demonstration, like a
person's. Lengths m, forces N, times s.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from ... import sensors
from ...recording import Recording
from ...scene import STEPS_PER_SAMPLE, DivergedError
from .scene import WalkScene

SIDES = ("l", "r")
SUPPORTS = ("good", "bad")
#: Reaction posture to a stimulus on each arm: the opposite leg steps.
REACTION = {"l": "right", "r": "left"}
STEP_LEG = {"l": "r", "r": "l"}


@dataclass(frozen=True)
class Stimulus:
    """One raise of one arm by the person: side ("l"/"r"), start (s), duration (s), lift (m)."""

    side: str
    start: float
    duration: float
    lift: float


@dataclass
class Step:
    """One reaction of the robot: the stimulus side, when it started and ended (s), foot advance (m)."""

    side: str
    start: float
    end: float
    foot_start: np.ndarray
    advance: float = 0.0


class WalkTeacher:
    """Plans the stimuli and applies the person's hands (and a stuck foot) to the robot.

    Args:
        scene: a ``WalkScene(start="home")``, already reset.
        rng: randomness of this demonstration.
        support: ``"good"`` or ``"bad"`` (the foot sticks at step ``stuck_step``).
    """

    def __init__(self, scene: WalkScene, rng: np.random.Generator, support: str = "good"):
        if support not in SUPPORTS:
            raise ValueError(f"support must be one of {SUPPORTS}, got {support!r}")
        self.scene, self.support = scene, support
        c = self.cfg = scene.config.teacher
        self.n_steps = int(c["steps"])
        self.pace = float(rng.uniform(*c["pace_m_s"]))
        self.stiffness = float(rng.uniform(*c["stiffness_n_m"]))
        self.rng = rng
        self.stimuli: list[Stimulus] = []
        self._add_stimulus(str(c["first_side"]), float(c["lead_s"]), 1.0)
        self.stuck_s = float(rng.uniform(*c["stuck_s"]))
        d = scene.data
        self._site = [scene.robot.site[f"{s}_grasp"] for s in SIDES]
        self._body = [int(scene.model.site_bodyid[i]) for i in self._site]
        self._hand0 = np.array([d.site_xpos[i] for i in self._site])  # (2, 3) the person's hands at t = 0
        self._hand_x = self._hand0[:, 0].copy()
        self._vel = np.zeros(6)
        self._foot = {s: scene.robot.body[f"{s}_foot"] for s in SIDES}
        self._feet_x0 = self._feet_x()
        self.steps: list[Step] = []
        self.stuck: tuple[str, np.ndarray, float] | None = None  # (foot side, pinned xy, until)
        self._ft0: np.ndarray | None = None
        self.last_side: str | None = None

    # -- the person -----------------------------------------------------------
    def _add_stimulus(self, side: str, start: float, scale: float) -> None:
        c, r = self.cfg, self.rng
        self.stimuli.append(Stimulus(side, start, float(r.uniform(*c["stimulus_s"])), scale * float(r.uniform(*c["lift_m"]))))

    def _plan(self, t: float) -> None:
        """After a stimulus ends, the person plans the next: the other arm once the robot has
        stepped, the same arm raised higher (x ``repeat_gain``) when it has not reacted."""
        c, last = self.cfg, self.stimuli[-1]
        if t < last.start + last.duration or len(self.steps) >= self.n_steps:
            return
        reacted = bool(self.steps) and self.steps[-1].start >= last.start
        repeats = 0
        for s in reversed(self.stimuli[:-1]):
            if s.side != last.side:
                break
            repeats += 1
        if reacted:
            side, scale = ("r" if last.side == "l" else "l"), 1.0
        else:
            side, scale = last.side, float(c["repeat_gain"]) ** (repeats + 1)
        self._add_stimulus(side, last.start + last.duration + float(self.rng.uniform(*c["gap_s"])), scale)

    def _lead(self, leg: str) -> float:
        """How far (m, along x) the ``leg`` foot is ahead of the other one."""
        other = "l" if leg == "r" else "r"
        return float(self.scene.foot_xy(leg)[0] - self.scene.foot_xy(other)[0])

    def _feet_x(self) -> float:
        return float(np.mean([self.scene.foot_xy(s)[0] for s in SIDES]))

    def hands(self, t: float) -> np.ndarray:
        """Where the person's hands are at ``t`` (m), (2, 3) for (l, r)."""
        out = self._hand0.copy()
        out[:, 0] = self._hand_x
        for s in self.stimuli:
            if s.start <= t <= s.start + s.duration:
                k = SIDES.index(s.side)
                out[k, 2] += s.lift * np.sin(np.pi * (t - s.start) / s.duration) ** 2
        return out

    def update(self, t: float, row: np.ndarray, names: tuple[str, ...]) -> None:
        """Advance the person and the robot's stimulus detector at ``t`` (s), once per 5 ms sample.

        ``row`` is the robot's latest (noisy) sensor sample, with channel ``names``.
        """
        c = self.cfg
        dt = 1.0 / sensors.RATE_HZ
        if t >= c["lead_s"]:  # the person walks on, but waits for the robot's feet to follow
            base = self._feet_x() - self._feet_x0
            self._hand_x = np.minimum(self._hand_x + self.pace * dt, self._hand0[:, 0] + base + c["lead_max_m"])
        # the robot: arm F/T change since t = 0 (force norm), left vs right
        ft = np.array([[row[names.index(f"{s}_arm_ft_force_{a}")] for a in "xyz"] for s in SIDES])
        busy = bool(self.steps) and t < self.steps[-1].end + c["refractory_s"]
        if self._ft0 is None or busy:  # the detector re-zeroes while the robot itself moves ...
            self._ft0 = ft
        change = np.linalg.norm(ft - self._ft0, axis=1)
        # ... and follows slow drifts (the person's pull as they walk on): a high-pass filter
        self._ft0 = self._ft0 + (dt / c["baseline_tau_s"]) * (ft - self._ft0)
        for k, side in enumerate(SIDES):
            if side != self.last_side and change[k] - change[1 - k] > c["detect_n"] and len(self.steps) < self.n_steps:
                if self.stimuli[-1].side == side:  # the arm the person raised (not a side effect)
                    self._react(side, t)
                break
        self._plan(t)
        for st in self.steps:  # a step's advance: how far its foot got ahead of the other one
            if t <= st.end:
                st.advance = float(self._lead(STEP_LEG[st.side]) - st.foot_start[0])
        if self.stuck is not None and t >= self.stuck[2]:
            self.stuck = None

    def _react(self, side: str, t: float) -> None:
        sc = self.scene
        sc.command_at(sc.postures[REACTION[side]], self.cfg["reaction_velocity_deg_s"])
        leg = STEP_LEG[side]
        self.steps.append(Step(side, t, t + sc.traj.duration, np.array([self._lead(leg), 0.0])))  # type: ignore[union-attr]
        self.last_side = side
        if self.support == "bad" and len(self.steps) == int(self.cfg["stuck_step"]):
            self.stuck = (leg, sc.foot_xy(leg), t + self.stuck_s)

    def apply(self, data: mujoco.MjData) -> None:
        """Write this step's forces (hands, stuck foot) into ``data.xfrc_applied`` (before ``mj_step``).

        Body wrenches, not joint torques: the F/T sensors (cfrc_int) see them as the
        real sensors see a person's grip.
        """
        m, c = self.scene.model, self.cfg
        data.xfrc_applied[:] = 0.0
        hands = self.hands(data.time)
        for k in range(2):
            p = data.site_xpos[self._site[k]]
            mujoco.mj_objectVelocity(m, data, mujoco.mjtObj.mjOBJ_SITE, self._site[k], self._vel, 0)
            f = self.stiffness * (hands[k] - p) - c["damping_n_s_m"] * self._vel[3:]
            n = np.linalg.norm(f)
            if n > c["max_force_n"]:
                f *= c["max_force_n"] / n
            _wrench(data, self._body[k], p, f)
        if self.stuck is not None:
            side, pin, _ = self.stuck
            b = self._foot[side]
            mujoco.mj_objectVelocity(m, data, mujoco.mjtObj.mjOBJ_BODY, b, self._vel, 0)
            f = np.zeros(3)
            f[:2] = c["stuck_stiffness_n_m"] * (pin - data.xpos[b, :2]) - c["stuck_damping_n_s_m"] * self._vel[3:5]
            _wrench(data, b, data.xpos[b], f)

    @property
    def end(self) -> float:
        """When the last required step ends (s); inf until it has started."""
        return self.steps[-1].end if len(self.steps) == self.n_steps else np.inf


def _wrench(data: mujoco.MjData, body: int, point: np.ndarray, force: np.ndarray) -> None:
    """Add ``force`` (N, world) acting at ``point`` (m) to ``body``'s wrench (at its centre of mass)."""
    data.xfrc_applied[body, :3] += force
    data.xfrc_applied[body, 3:] += np.cross(point - data.xipos[body], force)


def demonstrate_walk(
    scene: WalkScene,
    seed: int | np.random.SeedSequence | np.random.Generator | None,
    *,
    support: str = "good",
    noise: bool = True,
    on_sample: Callable[[mujoco.MjData], None] | None = None,
) -> Recording:
    """One teacher-supported walk, reproducible from ``seed``.

    Returns:
        A ``Recording`` (kind "ts"), from t = 0 (``lead_s`` before the first stimulus) to
        ``tail_s`` after the last step; ``success`` = every required step taken (its foot
        advanced >= ``min_step_m``), not fallen, not diverged; ``meta`` with the stimuli,
        the steps, the support and the head trace (m, per sample).
    """
    if support not in SUPPORTS:
        raise ValueError(f"support must be one of {SUPPORTS}, got {support!r}")
    rng = np.random.default_rng(seed)
    scene.reset(rng)
    teacher = WalkTeacher(scene, rng, support)
    rec = sensors.Recorder(scene.robot, rng, capacity=1024, noise=noise)
    rec.sample(scene.data)
    c = scene.config.teacher
    max_s = float(c["max_s"])  # a demonstration that has not taken its steps by then fails
    head = [scene.head_xyz()]
    diverged = fell = False
    try:
        while True:
            t = scene.data.time
            teacher.update(t, rec.last, rec.names)
            scene.run(STEPS_PER_SAMPLE * scene.model.opt.timestep, rec, before_step=teacher.apply, on_sample=on_sample)
            head.append(scene.head_xyz())
            if scene.fallen():
                fell = True
                break
            if scene.data.time >= min(teacher.end + c["tail_s"], max_s) - 1e-9:
                break
    except DivergedError:
        diverged = True
    scene.data.xfrc_applied[:] = 0.0
    steps_ok = len(teacher.steps) == teacher.n_steps and all(s.advance >= c["min_step_m"] for s in teacher.steps)
    return Recording(
        data=rec.values, channel_names=rec.names, time=rec.times, rate_hz=sensors.RATE_HZ,
        symbols=sensors.table_i_channels("walk"), kind="ts", success=bool(steps_ok and not fell and not diverged),
        meta=dict(
            seed=seed if isinstance(seed, int) else None, support=support, steps=teacher.steps,
            stimuli=teacher.stimuli, n_steps=teacher.n_steps, fell=fell, diverged=diverged,
            head_xyz=np.array(head), pace_m_s=teacher.pace, stiffness_n_m=teacher.stiffness,
            stuck_s=teacher.stuck_s if support == "bad" else 0.0,
            interaction=(c["lead_s"], teacher.end),
        ),
    )
