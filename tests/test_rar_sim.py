"""Roll-and-rise on the simulated iCub: Table II postures, the step, scripted trials."""

from __future__ import annotations

import numpy as np
import pytest

import conftest_sim  # noqa: F401  (loads pts.sim even without the Rust core)
from pts.sim import presets
from pts.sim.tasks.rar.rar import RAR_ACTIONS, RarSchedule, rar_config, rar_scene, roll_and_rise, run_trial, success_rate


@pytest.fixture(scope="module")
def scene():
    return rar_scene()


def test_postures_load_with_table_ii_values() -> None:
    cfg = rar_config()
    assert set(RAR_ACTIONS) <= set(cfg.postures)
    p = {a: cfg.postures[a] for a in RAR_ACTIONS}
    assert all(v["neck_pitch"] == -24.0 for v in p.values())  # "head pitch is -24"
    assert [p[a]["torso_pitch"] for a in RAR_ACTIONS] == [0, 48, 0, 54, 48, 24, 24]
    assert [p[a]["l_hip_pitch"] for a in RAR_ACTIONS] == [0, 88, 56, 85, 85, 85, 85]
    assert [p[a]["r_shoulder_pitch"] for a in RAR_ACTIONS] == [0, -88, -88, -40, -40, -80, -88]
    assert p["a2"]["l_knee"] == 120 and p["a3"]["r_ankle_pitch"] == -20 and p["a2"]["l_shoulder_roll"] == 45
    assert [p[a]["l_elbow"] for a in ("a0", "a2", "a4", "a6")] == [45, 15.5, 40, 15.5]
    for a in RAR_ACTIONS:  # left and right alike
        for j, v in p[a].items():
            if j.startswith("l_"):
                assert p[a]["r_" + j[2:]] == v


def test_situp_config_is_untouched() -> None:
    raw = presets.load("situp.toml")
    assert set(raw["postures"]) == {"a0", "a1"}
    assert "step" not in raw["scene"]
    assert raw["trajectory"]["max_velocity_deg_s"] == 160.0


def test_step_is_in_the_rar_scene_only(scene) -> None:
    import mujoco

    m = scene.model
    g = m.geom("step").id
    bed = m.geom("bed").id
    step_top = m.geom_pos[g][2] + m.geom_size[g][2]
    assert step_top == pytest.approx(m.geom_pos[bed][2] + m.geom_size[bed][2] + 0.06)
    # the upper back and pelvis rest on it after settling
    touching = {m.geom(c.geom1).name for c in scene.data.contact[: scene.data.ncon] if c.geom2 == g} | {
        m.geom(c.geom2).name for c in scene.data.contact[: scene.data.ncon] if c.geom1 == g}
    assert touching, "nothing rests on the step"
    from pts.sim.scene import Scene

    plain = Scene()
    with pytest.raises(KeyError):
        plain.model.geom("step")
    assert mujoco.mj_name2id(plain.model, mujoco.mjtObj.mjOBJ_GEOM, "step") == -1


def test_default_trial_succeeds_and_is_reproducible(scene) -> None:
    a = roll_and_rise(2, seed=0, scene=scene)
    b = roll_and_rise(1, seed=0, scene=scene)
    assert success_rate(a) == 1.0
    r = a[0]
    assert r.kind == "rar" and r.rate == 200.0 and r.values.shape == (1501, 50)
    assert np.array_equal(r.values, b[0].values)  # first of n == n = 1
    assert r.meta["switch_times"] == b[0].meta["switch_times"]
    assert not np.array_equal(a[0].values, a[1].values)
    assert -20.0 <= r.meta["lean_deg"] <= 30.0 and not r.meta["diverged"]
    assert r.channel("l_hip_pitch_enc")[-1] > 60.0  # it sits: hips bent
    assert r.channel("neck_pitch_enc")[-1] == pytest.approx(-24.0, abs=2.0)
    assert r.table_i()[0].shape == (1501, 11)


def test_switch_times_are_jittered_per_seed_and_ordered() -> None:
    sch = RarSchedule.default()
    t0 = sch.drawn(np.random.default_rng(0))
    assert np.array_equal(t0, sch.drawn(np.random.default_rng(0)))
    assert not np.array_equal(t0, sch.drawn(np.random.default_rng(1)))
    assert np.all(np.diff(t0) > 0) and np.allclose(t0 * 200, np.round(t0 * 200))
    assert np.array_equal(sch.drawn(None), np.asarray(sch.switch_times))
    assert np.max(np.abs(t0 - np.asarray(sch.switch_times))) < 0.3


def test_schedule_and_generator_validate() -> None:
    with pytest.raises(ValueError, match="one switch time per action"):
        RarSchedule.default(actions=("a1", "a2"))
    with pytest.raises(ValueError, match="increasing"):
        RarSchedule.default(switch_times=(0.5, 0.4, 2.5, 3.5, 4.5, 5.5))
    with pytest.raises(ValueError, match="unknown RAR action"):
        RarSchedule.default(actions=("a1", "a2", "a3", "a4", "a5", "a9"))
    with pytest.raises(ValueError, match="n must be"):
        roll_and_rise(0)
    with pytest.raises(ValueError, match="seed must be"):
        roll_and_rise(1, seed=-1)


def test_trial_needs_the_step_scene() -> None:
    from pts.sim.scene import Scene

    with pytest.raises(ValueError, match="no step"):
        run_trial(Scene(), 0)


@pytest.mark.slow
def test_rar_succeeds_over_seeds_and_other_switch_times(scene) -> None:
    recs = roll_and_rise(12, seed=3, scene=scene)
    assert success_rate(recs) == 1.0
    slow = RarSchedule.default(switch_times=(0.5, 2.0, 3.5, 5.0, 6.5, 8.0), end_s=9.5)
    assert success_rate(roll_and_rise(3, seed=0, scene=scene, schedule=slow)) == 1.0
