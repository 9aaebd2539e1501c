"""The robot model: official iCub URDF in MuJoCo, collision primitives, servos, sensors."""

import time

import conftest_sim  # noqa: F401
import mujoco
import numpy as np
import pytest

from pts.sim import collision, model, presets, urdf


@pytest.fixture(scope="module")
def m():
    return model.build_model()


def test_urdf_edits():
    text = urdf.urdf_text(visual=True)
    assert "<gazebo" not in text
    assert "package://" not in text
    assert 'name="floating_base"' in text and "<collision" not in text
    assert "<visual" not in urdf.urdf_text(visual=False)


def test_model_is_the_official_icub(m):
    r = model.robot(m)
    assert r.n_joints == 32  # all revolute joints of iCubGazeboV2_5, each with a servo
    assert m.nactuator == 32
    assert m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE  # floating base
    robot_mass = m.body_subtreemass[m.body("root_link").id]
    assert robot_mass == pytest.approx(33.06, abs=0.05)
    for name in ("l_hip_pitch", "r_shoulder_pitch", "torso_pitch", "neck_pitch", "l_ankle_roll"):
        assert name in r.joints


def test_collides_with_primitives_only(m):
    mesh = m.geom_type == mujoco.mjtGeom.mjGEOM_MESH
    assert not mesh.any()  # the fast model carries no meshes at all
    robot_geoms = [g for g in range(m.ngeom) if m.geom_bodyid[g] != 0]
    assert len(robot_geoms) == len(collision.COLLISION_LINKS)
    # robot geoms never collide with each other, only with bed/floor
    for g in robot_geoms:
        assert (m.geom_contype[g], m.geom_conaffinity[g]) == (model.ROBOT_CONTYPE, model.ROBOT_CONAFFINITY)
        assert not (m.geom_contype[g] & m.geom_conaffinity[g])


def test_visual_model_has_meshes_without_collisions():
    mv = model.build_model(visual=True)
    mesh = np.flatnonzero(mv.geom_type == mujoco.mjtGeom.mjGEOM_MESH)
    assert len(mesh) > 30
    assert not mv.geom_contype[mesh].any() and not mv.geom_conaffinity[mesh].any()
    assert mv.nv == model.build_model().nv


def test_servo_limits_from_presets(m):
    gains = presets.servo_gains(list(model.robot(m).joints))
    for j in ("l_hip_pitch", "r_hip_pitch"):
        a = m.actuator(j).id
        assert m.actuator_forcerange[a, 1] == gains[j].limit == pytest.approx(17.0)
        assert m.actuator_gainprm[a, 0] == gains[j].kp
        assert m.actuator_biasprm[a, 2] == -gains[j].kv


def test_bad_actuator_table():
    table = presets.load("situp.toml")["actuators"]
    table["group"][0]["joints"] = ["no_such_joint"]
    with pytest.raises(ValueError, match="unknown joint 'no_such_joint'"):
        model.build_model(actuators=table)


def test_fit_rejects_bad_input():
    with pytest.raises(ValueError, match="kind must be one of"):
        collision.fit(np.zeros((10, 3)), "cone")
    with pytest.raises(ValueError, match="points must be"):
        collision.fit(np.zeros((3, 3)), "box")


def test_steps_fast(m):
    d = mujoco.MjData(m)
    d.qpos[2] = 1.0
    mujoco.mj_forward(m, d)
    n = 2000
    t = time.perf_counter()
    for _ in range(n):
        mujoco.mj_step(m, d)
    rate = n / (time.perf_counter() - t)
    assert rate > 2000  # measured ~10k/s on one core (docs/sim.md); loose for shared CI machines
    assert not d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number
