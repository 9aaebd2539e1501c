"""The walking scene at run time: the simulated iCub standing on the floor.

Reuses the sit-up physics layer: :func:`pts.sim.model.build_spec` (no bed, the floor's
friction from ``walk.toml``), and :class:`pts.sim.scene.Scene`'s servo references
(:meth:`~pts.sim.scene.Scene.command`), stepping with divergence check and 200 Hz
recording (:meth:`~pts.sim.scene.Scene.run`). Only the standing start, the reset and
the walking measurements (head position, chest tilt) are new here.

World frame = the grid frame of :mod:`pts.sim.tasks.walk.grid`: floor z = 0, the robot faces
+x, y to its left. Times in s, angles in deg at the interface, lengths in m.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from ... import control, model as model_mod, presets
from ...scene import DivergedError, Scene, task_config_fields

#: Robot frame (x backward, y right, z up) -> world (x forward, y left, z up): yaw 180 deg.
_FACING_X = np.array([0.0, 0.0, 0.0, 1.0])


@dataclass(frozen=True)
class WalkConfig:
    """Parameters of the walking scene and task (defaults: ``walk.toml``)."""

    postures: dict[str, dict[str, float]]  # deg, per joint; missing joints 0
    max_velocity_deg_s: float
    min_duration_s: float
    decision_times: tuple[float, ...]
    episode_s: float
    fall_deg: float
    noise_joints: tuple[str, ...]  # the joints ``action_noise_deg`` perturbs (Table II's walk-action joints)
    scene: dict[str, Any]
    teacher: dict[str, Any] = field(repr=False)
    actuators: dict[str, Any] = field(repr=False)

    @classmethod
    def from_toml(cls, overrides: dict[str, Any] | None = None) -> "WalkConfig":
        """Read ``walk.toml``; ``overrides`` updates top-level tables (dicts) or replaces keys."""
        cfg = presets.load_with_overrides("walk.toml", overrides)
        return cls(
            **task_config_fields(cfg),
            fall_deg=float(cfg["task"]["fall_deg"]),
            noise_joints=tuple(str(j) for j in cfg["task"]["noise_joints"]),
        )


class WalkScene(Scene):
    """The simulated iCub standing on the floor in ``start`` posture, one episode at a time.

    Args:
        config: parameters (default ``walk.toml``).
        visual: load the official meshes for rendering.
        start: the standing posture, ``"init"`` (self-sustained walk) or ``"home"`` (TS walk).
    """

    def __init__(self, config: WalkConfig | None = None, *, visual: bool = False, start: str = "init"):
        # Scene.__init__ builds the supine sit-up start; the standing one is built here and
        # everything else (command, run, free_servos, diverged) is Scene's.
        self.config = config or WalkConfig.from_toml()  # type: ignore[assignment]
        spec = model_mod.build_spec(visual=visual, actuators=self.config.actuators, scene=self.config.scene)
        spec.camera("side").pos = self.config.scene["camera_pos"]  # a standing robot is taller than a sitting one
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.robot = model_mod.robot(self.model)
        self._kp0, self._kv0 = control.servo_gains(self.model)
        self._floor = self.model.geom("floor").id
        self._friction0 = float(self.model.geom_friction[self._floor, 0])
        self._head = self.robot.body["head"]
        self._chest = self.robot.body["chest"]
        self.postures = {k: self.posture(k) for k in self.config.postures}
        if start not in ("init", "home"):
            raise ValueError(f"start must be 'init' or 'home', got {start!r}")
        self.start = start
        self._settle()
        self.traj: control.MinJerk | None = None
        self.traj_t0 = 0.0
        self.ref = self.postures[start].copy()
        self.target = self.ref.copy()

    # -- setup --------------------------------------------------------------
    def _settle(self) -> None:
        m, d, sc = self.model, self.data, self.config.scene
        mujoco.mj_resetData(m, d)
        q = self.postures[self.start]
        d.qpos[0:3] = [0.0, 0.0, sc["root_height"]]
        d.qpos[3:7] = _FACING_X
        d.qpos[self.robot.qadr] = q
        d.ctrl[:] = q
        for _ in range(int(round(sc["settle_s"] / m.opt.timestep))):
            mujoco.mj_step(m, d)
        if self.diverged():
            raise DivergedError("the robot did not settle standing (bad accelerations)")
        # The floor is flat: shift the standing robot so that its head is at head_start_xy.
        d.qpos[0:2] += np.asarray(sc["head_start_xy"], dtype=float) - d.xpos[self._head, :2]
        mujoco.mj_forward(m, d)
        self._state_spec = mujoco.mjtState.mjSTATE_INTEGRATION
        self._settled = np.empty(mujoco.mj_stateSize(m, self._state_spec))
        mujoco.mj_getState(m, d, self._settled, self._state_spec)

    def reset(self, rng: np.random.Generator | None) -> None:
        """Restore the settled robot, perturb it (if ``rng``), let it rest ``rest_s``, set time 0.

        With ``rng``: per-joint posture perturbation N(0, posture_jitter_deg) held by the
        servos, floor friction scaled by U(1 - friction_jitter, 1 + friction_jitter).
        ``rng=None`` gives the nominal, deterministic start.
        """
        m, d, sc = self.model, self.data, self.config.scene
        mujoco.mj_setState(m, d, self._settled, self._state_spec)
        control.set_servo(m, slice(None), self._kp0, self._kv0)
        d.eq_active[:] = 0
        d.xfrc_applied[:] = 0.0
        d.qfrc_applied[:] = 0.0
        q = self.postures[self.start].copy()
        friction = self._friction0
        if rng is not None:
            q += np.deg2rad(sc["posture_jitter_deg"]) * rng.standard_normal(len(q))
            friction *= 1.0 + sc["friction_jitter"] * rng.uniform(-1.0, 1.0)
        m.geom_friction[self._floor, 0] = friction
        d.ctrl[:] = q
        self._rest(int(round(sc["rest_s"] / m.opt.timestep)))
        d.time = 0.0
        for w in range(len(d.warning)):  # the rest phase is not part of the episode
            d.warning[w].number = 0
            d.warning[w].lastinfo = 0
        mujoco.mj_forward(m, d)
        self.ref = q
        self.target = q.copy()
        self.traj = None
        self._ref_v = np.zeros_like(q)
        self._ref_a = np.zeros_like(q)

    def command_at(self, target: np.ndarray, max_velocity_deg_s: float) -> None:
        """:meth:`~pts.sim.scene.Scene.command` with peak velocity ``max_velocity_deg_s`` (TS reactions)."""
        moving = self.traj is not None
        v = self._ref_v if moving else np.zeros_like(self.ref)
        a = self._ref_a if moving else np.zeros_like(self.ref)
        T = control.move_duration(target - self.ref, np.deg2rad(max_velocity_deg_s), self.config.min_duration_s)
        self.traj = control.MinJerk(self.ref, v, a, target, T)
        self.traj_t0 = self.data.time
        self.target = np.asarray(target, dtype=float).copy()

    # -- measurements -------------------------------------------------------
    def head_xyz(self) -> np.ndarray:
        """Position of the head (body ``head`` origin) in the grid frame (m), (3,)."""
        return self.data.xpos[self._head].copy()

    def tilt_deg(self) -> float:
        """Angle of the chest's long axis from vertical (deg, >= 0; any direction)."""
        up_z = float(self.data.xmat[self._chest, 7])  # z component of the chest's y axis
        return float(np.degrees(np.arccos(max(-1.0, min(1.0, up_z)))))

    def fallen(self) -> bool:
        """The chest is tilted more than ``fall_deg`` from vertical."""
        return self.tilt_deg() > self.config.fall_deg  # type: ignore[attr-defined]

    def foot_xy(self, side: str) -> np.ndarray:
        """Position (m) of the ``side`` ("l"/"r") foot on the floor plane, (2,)."""
        return self.data.xpos[self.robot.body[model_mod.TIE_LINKS[side]], :2].copy()

    def head_over_feet_m(self) -> float:
        """Horizontal distance (m) of the head from the midpoint of the feet: ~0 standing; the
        walking {a2, a1, a1} reaches the goal at 0.25-0.30, a forward bow or topple at > 0.3."""
        mid = 0.5 * (self.foot_xy("l") + self.foot_xy("r"))
        return float(np.hypot(*(self.data.xpos[self._head, :2] - mid)))
