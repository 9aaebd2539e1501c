"""The sit-up scene at run time: one model + data, settling, ankle ties, servo
references, 200 Hz recording, the signed torso-upright test.

This is the physics layer shared by the self-sustained episodes
(:mod:`pts.sim.tasks.situp.situp`) and the teacher-supported demonstrations
(:mod:`pts.sim.tasks.situp.teacher`). Times in s, angles in deg at the interface.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from . import control, model as model_mod, presets, sensors

#: MuJoCo's flag that skips the sensors on a step no one records.
_NO_SENSORS = int(mujoco.mjtDisableBit.mjDSBL_SENSOR)

#: Physics steps per 200 Hz sample.
STEPS_PER_SAMPLE = int(round(1.0 / (sensors.RATE_HZ * model_mod.TIMESTEP)))


class DivergedError(RuntimeError):
    """MuJoCo reported bad accelerations (mjWARN_BADQACC): the physics diverged."""


def _end_sample(d: mujoco.MjData, warn: Any, recorder: sensors.Recorder | None,
                on_sample: Callable[[mujoco.MjData], None] | None) -> None:
    """What ends every 5 ms block of :meth:`Scene.run`: the divergence check, the sample, the hook."""
    if warn.number > 0:
        raise DivergedError(f"physics diverged at t = {d.time:.3f} s (mjWARN_BADQACC)")
    if recorder is not None:
        recorder.sample(d)
    if on_sample is not None:
        on_sample(d)


def task_config_fields(cfg: dict[str, Any]) -> dict[str, Any]:
    """The fields every task config (sit-up, walk) reads alike from its TOML tables."""
    t, task = cfg["trajectory"], cfg["task"]
    return dict(
        postures=cfg["postures"],
        max_velocity_deg_s=float(t["max_velocity_deg_s"]),
        min_duration_s=float(t["min_duration_s"]),
        decision_times=tuple(float(x) for x in task["decision_times"]),
        episode_s=float(task["episode_s"]),
        scene=cfg["scene"],
        teacher=cfg["teacher"],
        actuators=cfg["actuators"],
    )


@dataclass(frozen=True)
class SitUpConfig:
    """Parameters of the sit-up scene (defaults: ``situp.toml``)."""

    postures: dict[str, dict[str, float]]  # deg, per joint; missing joints 0
    max_velocity_deg_s: float
    min_duration_s: float
    decision_times: tuple[float, ...]
    episode_s: float
    upright_min_deg: float
    upright_max_deg: float
    scene: dict[str, Any]
    teacher: dict[str, Any] = field(repr=False)
    actuators: dict[str, Any] = field(repr=False)
    #: the actions by index: posture names, and "a2" = keep the last commanded posture
    actions: tuple[str, ...] = ("a0", "a1", "a2")

    @classmethod
    def from_toml(cls, overrides: dict[str, Any] | None = None) -> "SitUpConfig":
        """Read ``situp.toml``; ``overrides`` replaces top-level tables/keys (for experiments)."""
        cfg = presets.load_with_overrides("situp.toml", overrides)
        return cls(
            **task_config_fields(cfg),
            upright_min_deg=float(cfg["task"]["upright_min_deg"]),
            upright_max_deg=float(cfg["task"]["upright_max_deg"]),
        )


class Scene:
    """The simulated iCub lying on the bed, ready for one episode at a time.

    Args:
        config: scene parameters (default: ``situp.toml``).
        visual: load the official meshes for rendering.
    """

    def __init__(self, config: SitUpConfig | None = None, *, visual: bool = False):
        self.config = config or SitUpConfig.from_toml()
        self.model = model_mod.build_model(visual=visual, actuators=self.config.actuators, scene=self.config.scene)
        self.data = mujoco.MjData(self.model)
        self.robot = model_mod.robot(self.model)
        self._kp0, self._kv0 = control.servo_gains(self.model)
        self._bed = self.model.geom("bed").id
        self._friction0 = float(self.model.geom_friction[self._bed, 0])
        self.postures = {k: self.posture(k) for k in self.config.postures}
        self._settle()
        self.traj: control.MinJerk | None = None
        self.traj_t0 = 0.0
        self.ref = self.postures["a0"].copy()
        self.target = self.ref.copy()

    # -- postures -----------------------------------------------------------
    def posture(self, name: str) -> np.ndarray:
        """Joint angles (rad) of the named posture in actuator order, shape (n_joints,)."""
        try:
            table = self.config.postures[name]
        except KeyError:
            raise ValueError(f"unknown posture {name!r}; known: {sorted(self.config.postures)}") from None
        q = np.zeros(self.robot.n_joints)
        for joint, deg in table.items():
            q[self.robot.joint_index(joint)] = np.deg2rad(deg)
        return q

    # -- setup --------------------------------------------------------------
    def _supine_pose(self) -> tuple[np.ndarray, np.ndarray]:
        # Robot frame: x backward, y right, z up. Lying on the back with the head
        # towards +x: x -> -z (back down), y -> +y, z -> +x.
        rot = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, rot.flatten())
        bed_top = 2.0 * self.config.scene["bed_size"][2]
        # root_link origin 0.2 m towards the head from the bed centre, 0.12 m above the bed
        # (+ the roll-and-rise step's height, if the scene has one)
        step = self.config.scene.get("step")
        lift = 2.0 * step["size"][2] if step is not None else 0.0
        return np.array([0.2, 0.0, bed_top + 0.12 + lift]), quat

    def _settle(self) -> None:
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        pos, quat = self._supine_pose()
        d.qpos[0:3], d.qpos[3:7] = pos, quat
        a0 = self.postures["a0"]
        d.qpos[self.robot.qadr] = a0
        d.ctrl[:] = a0
        d.eq_active[:] = 0
        for _ in range(int(round(self.config.scene["settle_s"] / m.opt.timestep))):
            mujoco.mj_step(m, d)
        if self.diverged():
            raise DivergedError("the robot did not settle on the bed (bad accelerations)")
        self._state_spec = mujoco.mjtState.mjSTATE_INTEGRATION
        self._settled = np.empty(mujoco.mj_stateSize(m, self._state_spec))
        mujoco.mj_getState(m, d, self._settled, self._state_spec)

    def reset(self, rng: np.random.Generator | None) -> None:
        """Restore the settled robot, perturb it (if ``rng``), tie the ankles, set time 0.

        With ``rng``: per-joint initial-posture perturbation N(0, posture_jitter_deg) held
        by the servos, and bed friction scaled by U(1 - friction_jitter, 1 + friction_jitter).
        ``rng=None`` gives the nominal, fully deterministic start.
        """
        m, d, sc = self.model, self.data, self.config.scene
        mujoco.mj_setState(m, d, self._settled, self._state_spec)
        control.set_servo(m, slice(None), self._kp0, self._kv0)
        d.eq_active[:] = 0
        d.xfrc_applied[:] = 0.0
        d.qfrc_applied[:] = 0.0
        a0 = self.postures["a0"].copy()
        friction = self._friction0
        if rng is not None:
            a0 += np.deg2rad(sc["posture_jitter_deg"]) * rng.standard_normal(len(a0))
            friction *= 1.0 + sc["friction_jitter"] * rng.uniform(-1.0, 1.0)
        m.geom_friction[self._bed, 0] = friction
        d.ctrl[:] = a0
        self._rest(150)  # let the perturbed posture come to rest on the bed
        for side, link in model_mod.TIE_LINKS.items():
            if not sc.get("tie_feet", True):  # roll-and-rise: the legs swing, the feet stay free
                break
            b = self.robot.body[link]
            d.mocap_pos[self.robot.mocap_tie[side]] = d.xpos[b]
            d.mocap_quat[self.robot.mocap_tie[side]] = d.xquat[b]
            d.eq_active[self.robot.eq_tie[side]] = 1
        d.time = 0.0
        for w in range(len(d.warning)):  # the settling phase is not part of the episode
            d.warning[w].number = 0
            d.warning[w].lastinfo = 0
        mujoco.mj_forward(m, d)
        self.ref = a0
        self.target = a0.copy()
        self.traj = None
        self._ref_v = np.zeros_like(a0)
        self._ref_a = np.zeros_like(a0)

    def _rest(self, steps: int) -> None:
        """``steps`` physics steps at the current controls without MuJoCo's sensors: a reset's
        rest phase, which nothing records (the reset's ``mj_forward`` computes them after it)."""
        m, d = self.model, self.data
        flags = m.opt.disableflags
        m.opt.disableflags = flags | _NO_SENSORS
        try:
            mujoco.mj_step(m, d, steps)
        finally:
            m.opt.disableflags = flags

    # -- control ------------------------------------------------------------
    def command(self, target: np.ndarray) -> None:
        """Start a minimum-jerk move from the current reference to ``target`` (rad, (n_joints,))."""
        v = self._ref_v if self.traj is not None else np.zeros_like(self.ref)
        a = self._ref_a if self.traj is not None else np.zeros_like(self.ref)
        vmax = np.deg2rad(self.config.max_velocity_deg_s)
        T = control.move_duration(target - self.ref, vmax, self.config.min_duration_s)
        self.traj = control.MinJerk(self.ref, v, a, target, T)
        self.traj_t0 = self.data.time
        self.target = np.asarray(target, dtype=float).copy()

    def free_servos(self, joints: list[str], kp: float = 0.0, kv: float = 0.0) -> None:
        """Set the servo gains of ``joints`` (default 0: the joint is free, torque 0)."""
        idx = np.array([self.robot.joint_index(j) for j in joints])
        control.set_servo(self.model, idx, kp, kv)

    def run(
        self,
        duration: float,
        recorder: sensors.Recorder | None = None,
        before_step: Callable[[mujoco.MjData], None] | None = None,
        on_sample: Callable[[mujoco.MjData], None] | None = None,
    ) -> None:
        """Advance ``duration`` s (a multiple of 5 ms); sample ``recorder`` every 5 ms.

        ``before_step(data)`` runs before every physics step (external forces),
        ``on_sample(data)`` after every 5 ms sample (e.g. rendering).

        Raises:
            DivergedError: as soon as MuJoCo reports bad accelerations.
        """
        m, d = self.model, self.data
        n_samples = int(round(duration * sensors.RATE_HZ))
        warn = d.warning[mujoco.mjtWarning.mjWARN_BADQACC]
        n_steps = n_samples * STEPS_PER_SAMPLE
        traj = None
        if self.traj is not None:  # all servo references of this call in one evaluation
            traj = self.traj.sample(d.time - self.traj_t0 + np.arange(n_steps) * m.opt.timestep)
        if before_step is None:
            self._run_open_loop(n_samples, traj, warn, recorder, on_sample)
            return
        k = 0
        for _ in range(n_samples):
            for _ in range(STEPS_PER_SAMPLE):
                if traj is not None:
                    self.ref, self._ref_v, self._ref_a = traj[0][k], traj[1][k], traj[2][k]
                d.ctrl[:] = self.ref
                before_step(d)
                mujoco.mj_step(m, d)
                k += 1
            _end_sample(d, warn, recorder, on_sample)

    def _run_open_loop(self, n_samples: int, traj: tuple[np.ndarray, np.ndarray, np.ndarray] | None, warn: Any,
                       recorder: sensors.Recorder | None, on_sample: Callable[[mujoco.MjData], None] | None) -> None:
        """:meth:`run` without a per-step callback: the same steps, bit for bit, with less Python per step.

        Nothing reads the sensors between two samples, so MuJoCo computes them only on the step that
        ends a sample (they do not feed back into the dynamics); a constant reference runs the
        sample's first steps in one ``mj_step(m, d, nstep)`` call. ``traj``: the references,
        velocities and accelerations of every step, (n_steps, n_joints) each, or None.
        """
        m, d = self.model, self.data
        refs = traj[0] if traj is not None else None
        step, ctrl, opt = mujoco.mj_step, d.ctrl, m.opt
        flags = opt.disableflags
        quiet = flags | _NO_SENSORS
        inner = STEPS_PER_SAMPLE - 1
        k = 0
        try:
            for _ in range(n_samples):
                opt.disableflags = quiet
                if refs is None:
                    ctrl[:] = self.ref
                    if inner:
                        step(m, d, inner)
                    opt.disableflags = flags
                    step(m, d)
                else:
                    for r in refs[k : k + inner]:
                        ctrl[:] = r
                        step(m, d)
                    k += inner
                    opt.disableflags = flags
                    ctrl[:] = refs[k]
                    step(m, d)
                    k += 1
                _end_sample(d, warn, recorder, on_sample)
        finally:
            opt.disableflags = flags
            if traj is not None and k:  # the reference of the last step taken, as in run()
                self.ref, self._ref_v, self._ref_a = traj[0][k - 1], traj[1][k - 1], traj[2][k - 1]

    # -- measurements -------------------------------------------------------
    def diverged(self) -> bool:
        """True if MuJoCo has reported bad accelerations since the last reset."""
        return bool(self.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > 0)

    def torso_lean_deg(self) -> float:
        """Signed lean of the chest from vertical (deg): 0 upright, -90 supine, > 0 forward."""
        r = self.data.xmat[self.robot.body["chest"]].reshape(3, 3)
        up = r[:, 1]  # chest's long axis (points to the head)
        return float(np.rad2deg(np.arctan2(-up[0], up[2])))

    def is_sitting(self) -> bool:
        """The signed upright test: lean within [upright_min_deg, upright_max_deg]."""
        lean = self.torso_lean_deg()
        return self.config.upright_min_deg <= lean <= self.config.upright_max_deg
