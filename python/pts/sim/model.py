"""Build the simulated iCub of the sit-up scene as an ``MjModel``.

Official URDF (:mod:`pts.sim.urdf`) + fitted collision primitives
(:mod:`pts.sim.collision`) + what MuJoCo needs on top, all added with MjSpec:

* a bed (box on a floor plane; none when ``scene['bed_size']`` is false, as in the walking
  scene, whose ``floor_friction`` then sets the floor's); robot geoms collide with the bed/floor only
  (``contype=2, conaffinity=1`` vs ``1, 2``), never with themselves;
* one position servo per revolute joint (gains/limits from ``situp.toml``);
* sites and sensors: the four limb F/T sensors (``force`` at a site in the link
  *below* each F/T joint, so it measures what the real sensor measures), the
  head IMU (``framequat`` + ``gyro`` at ``head_imu_0``), and teacher grasp
  sites on the lower arms;
* two mocap "ties" and inactive welds that tie the feet to the bed once the
  robot has settled (:mod:`pts.sim.tasks.situp.situp`).

Units: metres, kilograms, seconds, radians inside MuJoCo.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from . import collision, presets, urdf

TIMESTEP = 0.001  # s; 1 kHz servo loop, 200 Hz sensors = every 5th step

#: F/T sensors: name -> link *below* the F/T joint (whose force on its parent is measured).
FT_SENSORS: dict[str, str] = {
    "l_arm_ft": "l_upper_arm",
    "r_arm_ft": "r_upper_arm",
    "l_leg_ft": "l_hip_3",
    "r_leg_ft": "r_hip_3",
}
IMU_LINK = "head_imu_0"
#: Links the teacher holds (lower arms); the grasp point is at the wrist.
GRASP: dict[str, tuple[str, str]] = {"l": ("l_forearm", "l_wrist_1"), "r": ("r_forearm", "r_wrist_1")}
TIE_LINKS: dict[str, str] = {"l": "l_foot", "r": "r_foot"}

ROBOT_CONTYPE, ROBOT_CONAFFINITY = 2, 1
ENV_CONTYPE, ENV_CONAFFINITY = 1, 2


def _revolute_joints(spec: mujoco.MjSpec) -> list[str]:
    return [j.name for j in spec.joints if j.type == mujoco.mjtJoint.mjJNT_HINGE]


def build_spec(
    *,
    visual: bool = False,
    actuators: dict[str, Any] | None = None,
    scene: dict[str, Any] | None = None,
) -> mujoco.MjSpec:
    """The full sit-up scene as an (uncompiled) ``MjSpec``.

    Args:
        visual: keep the official meshes as visual geoms (for rendering; slower to compile).
        actuators: an ``[actuators]`` table overriding ``situp.toml``'s.
        scene: a ``[scene]`` table overriding ``situp.toml``'s.
    """
    cfg = presets.load("situp.toml")
    scene = scene if scene is not None else cfg["scene"]
    spec = urdf.load_spec(visual=visual)
    spec.modelname = "icub_situp"
    spec.option.timestep = TIMESTEP
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    # Soft contacts let a body creep under a sustained tangential load; the real robot's
    # static friction does not. The noslip pass removes that creep (~10 % slower steps).
    spec.option.noslip_iterations = 2
    spec.compiler.fusestatic = True
    spec.visual.global_.offwidth = 640
    spec.visual.global_.offheight = 480

    collision.add_collision_geoms(spec, ROBOT_CONTYPE, ROBOT_CONAFFINITY)

    # Scene: floor and bed.
    wb = spec.worldbody
    floor = wb.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[3, 3, 0.1],
        contype=ENV_CONTYPE, conaffinity=ENV_CONAFFINITY, rgba=[0.3, 0.35, 0.4, 1],
    )
    if scene.get("floor_friction") is not None:  # walking: the floor's friction decides the contact's
        floor.friction = [scene["floor_friction"], 0.005, 0.0001]
        floor.priority = 1
    if scene.get("bed_size"):  # the walking scene (walk.toml: bed_size = false) has no bed
        bx, by, bz = scene["bed_size"]
        wb.add_geom(
            name="bed", type=mujoco.mjtGeom.mjGEOM_BOX, size=[bx, by, bz], pos=[0.0, 0.0, bz],
            contype=ENV_CONTYPE, conaffinity=ENV_CONAFFINITY, friction=[scene["bed_friction"], 0.005, 0.0001],
            rgba=[0.75, 0.7, 0.6, 1],
        )
    step = scene.get("step")
    if step is not None:  # roll-and-rise only (situp.toml [rar.scene]): a box under the upper body
        sx, sy, sz = step["size"]
        wb.add_geom(
            name="step", type=mujoco.mjtGeom.mjGEOM_BOX, size=[sx, sy, sz],
            pos=[step["x"], 0.0, 2.0 * bz + sz], contype=ENV_CONTYPE, conaffinity=ENV_CONAFFINITY,
            friction=[scene["bed_friction"], 0.005, 0.0001], rgba=[0.6, 0.55, 0.5, 1],
        )
    wb.add_light(name="sun", pos=[0, -1, 3], dir=[0, 0.3, -1], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL, castshadow=False)
    wb.add_camera(name="side", pos=[0.1, -1.5, 0.75], xyaxes=[1, 0, 0, 0, 0.25, 1])

    # Sensors.
    for name, link in FT_SENSORS.items():
        spec.body(link).add_site(name=name, size=[0.01, 0, 0])
        spec.add_sensor(name=f"{name}_force", type=mujoco.mjtSensor.mjSENS_FORCE,
                        objtype=mujoco.mjtObj.mjOBJ_SITE, objname=name)
    spec.body(IMU_LINK).add_site(name="head_imu", size=[0.01, 0, 0])
    spec.add_sensor(name="head_imu_quat", type=mujoco.mjtSensor.mjSENS_FRAMEQUAT,
                    objtype=mujoco.mjtObj.mjOBJ_SITE, objname="head_imu")
    spec.add_sensor(name="head_gyro", type=mujoco.mjtSensor.mjSENS_GYRO,
                    objtype=mujoco.mjtObj.mjOBJ_SITE, objname="head_imu")

    # Teacher grasp sites at the wrists (end of the lower arm).
    for side, (forearm, wrist) in GRASP.items():
        spec.body(forearm).add_site(name=f"{side}_grasp", pos=spec.body(wrist).pos, size=[0.015, 0, 0])

    # Ankle ties: mocap bodies + welds, inactive until the robot has settled.
    for side, link in TIE_LINKS.items():
        spec.worldbody.add_body(name=f"{side}_tie", mocap=True)
        eq = spec.add_equality(
            name=f"{side}_ankle_tie", type=mujoco.mjtEq.mjEQ_WELD, objtype=mujoco.mjtObj.mjOBJ_BODY,
            name1=link, name2=f"{side}_tie",
        )
        eq.data = np.array([0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0], dtype=float)  # identity relpose
        eq.active = False

    # Position servos on every revolute joint.
    joints = _revolute_joints(spec)
    gains = presets.servo_gains(joints, actuators)
    for jn in joints:
        g = gains[jn]
        joint = spec.joint(jn)
        joint.armature = g.armature
        joint.damping = np.array([g.damping, 0.0, 0.0])  # passive: acts also when the servo is freed
        joint.actfrclimited = True
        joint.actfrcrange = [-g.limit, g.limit]
        act = spec.add_actuator(name=jn, target=jn, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=g.kp, kv=g.kv)
        act.forcelimited = True
        act.forcerange = [-g.limit, g.limit]
    return spec


@dataclass(frozen=True)
class Robot:
    """Index maps of a compiled sit-up model (actuator order = :attr:`joints`)."""

    model: mujoco.MjModel
    joints: tuple[str, ...]
    qadr: np.ndarray  # (n_joints,) qpos address of each joint
    dadr: np.ndarray  # (n_joints,) dof address of each joint
    body: dict[str, int]
    site: dict[str, int]
    sensor_adr: dict[str, int]
    eq_tie: dict[str, int]
    mocap_tie: dict[str, int]

    @property
    def n_joints(self) -> int:
        return len(self.joints)

    def joint_index(self, name: str) -> int:
        """Index of joint ``name`` in :attr:`joints` (= actuator index)."""
        try:
            return self.joints.index(name)
        except ValueError:
            raise ValueError(f"unknown joint {name!r}; known: {list(self.joints)}") from None


def robot(model: mujoco.MjModel) -> Robot:
    """Index maps for a model made by :func:`build_spec`."""
    joints = tuple(model.actuator(i).name for i in range(model.nactuator))
    jid = [model.joint(j).id for j in joints]
    bodies = ["root_link", "chest", "head", *[g[0] for g in GRASP.values()], *TIE_LINKS.values()]
    sites = [*FT_SENSORS, "head_imu", *[f"{s}_grasp" for s in GRASP]]
    sensors = [*(f"{n}_force" for n in FT_SENSORS), "head_imu_quat", "head_gyro"]
    return Robot(
        model=model,
        joints=joints,
        qadr=np.array([model.jnt_qposadr[j] for j in jid]),
        dadr=np.array([model.jnt_dofadr[j] for j in jid]),
        body={b: model.body(b).id for b in bodies},
        site={s: model.site(s).id for s in sites},
        sensor_adr={s: int(model.sensor_adr[model.sensor(s).id]) for s in sensors},
        eq_tie={s: model.equality(f"{s}_ankle_tie").id for s in TIE_LINKS},
        mocap_tie={s: int(model.body_mocapid[model.body(f"{s}_tie").id]) for s in TIE_LINKS},
    )


def build_model(
    *,
    visual: bool = False,
    actuators: dict[str, Any] | None = None,
    scene: dict[str, Any] | None = None,
) -> mujoco.MjModel:
    """Compile the sit-up scene (each call returns a new, independent ``MjModel``)."""
    return build_spec(visual=visual, actuators=actuators, scene=scene).compile()
