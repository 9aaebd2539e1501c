"""The teacher of the teacher-supported (TS) sit-up demonstration (paper Sec. III-A1).

The robot's shoulder and hip pitch joints are freed, the torso pitch is
compliant (a weak impedance, the paper's "torque-based control"), the other
joints hold the home posture a0. A simulated person pulls both lower arms at
the wrists towards their hands (standing at the foot end) with impulsive pulls
(sin^2 bumps) on top of a sustained pull; the bumps' timing, duration and
amplitude are drawn per pull, left and right not quite synchronous; they hold it
briefly (spring-damper on the wrists) once it sits, and let go. The recording
runs from ``lead_s`` before the first pull to ``tail_s`` after letting go.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from ... import sensors
from ...recording import Recording
from ...scene import STEPS_PER_SAMPLE, DivergedError, Scene

SIDES = ("l", "r")


@dataclass(frozen=True)
class Pull:
    """One pull of both arms: starts (s), durations (s) and peak forces (N), per side (l, r)."""

    start: tuple[float, float]
    duration: tuple[float, float]
    peak: tuple[float, float]


class Teacher:
    """Generates the pulls and applies the teacher's forces to the wrists.

    Args:
        scene: the scene (already reset and switched to TS mode).
        rng: randomness of this demonstration (pull timing and amplitude, hold time).
    """

    def __init__(self, scene: Scene, rng: np.random.Generator):
        self.scene = scene
        self.cfg = scene.config.teacher
        self.rng = rng
        self.pulls: list[Pull] = []
        self.phase = "pull"  # pull -> hold -> done
        self.hold_until = np.inf
        self.released_at = np.inf
        m = scene.model
        self._site = [scene.robot.site[f"{s}_grasp"] for s in SIDES]
        self._body = [int(m.site_bodyid[i]) for i in self._site]
        el = np.deg2rad(self.cfg["pull_elevation_deg"])
        self._dir = np.array([-np.cos(el), 0.0, np.sin(el)])  # feet are at -x
        self._hold_pos = np.zeros((2, 3))
        self._vel = np.zeros(6)
        self._next_start = float(self.cfg["lead_s"])
        # A person lifts at a comfortable pace: the sustained pull is regulated on the
        # torso's rate of rise (pull harder if it is not coming up, ease off if too fast).
        self.rate_goal = float(rng.uniform(*self.cfg["lift_rate_deg_s"]))
        self._lean_prev: float | None = None
        self._effort = 0.0
        self._rate = 0.0
        self._sustain = 0.0
        self._add_pull()

    def _add_pull(self) -> None:
        c, r = self.cfg, self.rng
        start = self._next_start
        delay = r.normal(0.0, c["lr_delay_std_s"])
        dur = r.uniform(*c["pull_duration_s"])
        peak = r.uniform(*c["pull_peak_n"])
        ratio = 1.0 + r.normal(0.0, c["lr_ratio_std"])
        starts = (start + max(delay, 0.0), start + max(-delay, 0.0))
        durs = (dur * (1.0 + 0.1 * r.normal()), dur * (1.0 + 0.1 * r.normal()))
        self.pulls.append(Pull(starts, durs, (peak * ratio, peak / ratio)))
        self._next_start = max(s + d for s, d in zip(starts, durs)) + r.uniform(*c["pull_gap_s"])

    def _envelope(self, t: float, side: int) -> float:
        c = self.cfg
        ramp = float(np.clip((t - c["lead_s"]) / c["ramp_s"], 0.0, 1.0))
        e = ramp * self._sustain
        for p in self.pulls[-2:]:
            s, d = p.start[side], p.duration[side]
            if s <= t <= s + d:
                e += p.peak[side] * np.sin(np.pi * (t - s) / d) ** 2
        return e

    def update(self, t: float) -> None:
        """Advance the teacher's plan at time ``t`` (s); call once per 5 ms sample."""
        c = self.cfg
        lean = self.scene.torso_lean_deg()
        if self._lean_prev is not None:  # low-passed rate of rise, deg/s
            self._rate += 0.3 * ((lean - self._lean_prev) * sensors.RATE_HZ - self._rate)
        self._lean_prev = lean
        # a person pulls harder and harder while the robot does not come up, and relaxes
        # that extra effort again once it rises at (half) the intended pace
        dt = 1.0 / sensors.RATE_HZ
        if t >= c["lead_s"] + c["ramp_s"] and self._rate < 0.5 * self.rate_goal:
            self._effort += c["effort_rise_n_s"] * dt
        else:
            self._effort -= c["effort_relax_per_s"] * self._effort * dt
        pull = c["base_n"] + c["rate_gain"] * (self.rate_goal - self._rate) + self._effort
        self._sustain = float(np.clip(pull, 0.0, c["max_n"]))
        if self.phase == "pull":
            if lean >= c["sit_deg"]:
                self.phase = "hold"
                self.hold_until = t + self.rng.uniform(*c["hold_s"])
                d = self.scene.data
                self._hold_pos = np.array([d.site_xpos[i] for i in self._site])
            elif t >= self._next_start:
                self._add_pull()
        elif self.phase == "hold" and t >= self.hold_until:
            self.phase = "done"
            self.released_at = t

    def apply(self, data: mujoco.MjData) -> None:
        """Write this step's teacher forces into ``data.qfrc_applied`` (before ``mj_step``)."""
        m, c = self.scene.model, self.cfg
        data.qfrc_applied[:] = 0.0
        if self.phase == "done":
            return
        torque = np.zeros(3)
        for k in range(2):
            p = data.site_xpos[self._site[k]]
            if self.phase == "pull":
                f = self._envelope(data.time, k) * self._dir
            else:
                mujoco.mj_objectVelocity(m, data, mujoco.mjtObj.mjOBJ_SITE, self._site[k], self._vel, 0)
                f = c["hold_stiffness"] * (self._hold_pos[k] - p) - c["hold_damping"] * self._vel[3:]
            mujoco.mj_applyFT(m, data, f, torque, p, self._body[k], data.qfrc_applied)


def set_ts_mode(scene: Scene) -> None:
    """Free the shoulder/hip pitch servos and make the torso pitch compliant (TS control)."""
    c = scene.config.teacher
    scene.free_servos(list(c["freed_joints"]))
    scene.free_servos([c["torso_joint"]], kp=c["torso_kp"], kv=c["torso_kv"])


def demonstrate_one(
    scene: Scene,
    seed: int | np.random.SeedSequence | np.random.Generator | None,
    *,
    noise: bool = True,
    on_sample: Callable[[mujoco.MjData], None] | None = None,
) -> Recording:
    """One teacher-supported sit-up demonstration, reproducible from ``seed``.

    Returns:
        A ``Recording`` with ``kind="ts"``, ``success`` (sitting when the recording ends),
        and ``meta`` with the pulls, the release time and the torso lean trace (deg, per sample).
    """
    rng = np.random.default_rng(seed)
    scene.reset(rng)
    set_ts_mode(scene)
    teacher = Teacher(scene, rng)
    rec = sensors.Recorder(scene.robot, rng, capacity=512, noise=noise)
    rec.sample(scene.data)  # t = 0
    lean: list[float] = [scene.torso_lean_deg()]
    c = scene.config.teacher
    diverged = False
    try:
        while True:
            t = scene.data.time
            teacher.update(t)
            scene.run(STEPS_PER_SAMPLE * scene.model.opt.timestep, rec, before_step=teacher.apply, on_sample=on_sample)
            lean.append(scene.torso_lean_deg())
            if scene.data.time >= min(teacher.released_at + c["tail_s"], c["max_s"]) - 1e-9:
                break
    except DivergedError:
        diverged = True
    scene.data.qfrc_applied[:] = 0.0
    success = (not diverged) and teacher.phase == "done" and scene.is_sitting()
    return Recording(
        data=rec.values, channel_names=rec.names, time=rec.times, rate_hz=sensors.RATE_HZ,
        symbols=sensors.table_i_channels("situp"), kind="ts", success=bool(success),
        meta=dict(
            seed=seed if isinstance(seed, int) else None, pulls=teacher.pulls, released_at=teacher.released_at,
            lean_deg=np.array(lean), diverged=diverged, interaction=(c["lead_s"], teacher.released_at),
        ),
    )
