"""Teacher-supported demonstrations and the physical TS/SS contrast."""

import copy

import conftest_sim  # noqa: F401
import numpy as np
import pytest

import pts.sim
from pts.sim.replay import replay
from pts.sim.scene import Scene, SitUpConfig
from pts.sim.tasks.situp.situp import SitUpTask, run_episode
from pts.sim.tasks.situp.teacher import demonstrate_one, set_ts_mode


@pytest.fixture(scope="module")
def scene():
    return Scene()


@pytest.fixture(scope="module")
def demos(scene):
    return pts.sim.demonstrate("situp", n=10, seed=0, scene=scene)


def test_all_ten_demonstrations_sit_up(demos):
    assert len(demos) == 10
    assert all(d.success for d in demos), [d.meta["lean_deg"][-1] for d in demos]
    assert all(d.kind == "ts" and not d.meta["diverged"] for d in demos)


def test_demonstrations_vary_like_a_person(demos):
    durations = np.array([d.times[-1] for d in demos])
    assert durations.std() > 0.1  # s: timing differs between demonstrations
    peaks = np.array([np.abs(d.channel("l_arm_ft_force_x")).max() for d in demos])
    assert peaks.std() > 0.5  # N: so do amplitudes
    p = demos[0].meta["pulls"][0]
    assert p.start[0] != p.start[1] or p.peak[0] != p.peak[1]  # left/right not synchronous


def test_recording_window(demos):
    for d in demos:
        lead, released = d.meta["interaction"]
        assert lead == pytest.approx(0.1)  # starts 0.1 s before the first pull
        assert d.times[-1] == pytest.approx(released + 0.1, abs=0.006)  # ends 0.1 s after letting go
        np.testing.assert_allclose(np.diff(d.times), 0.005, atol=1e-9)


def test_demonstrations_reproducible(scene, demos):
    again = pts.sim.demonstrate("situp", n=2, seed=0, scene=scene)
    for a, b in zip(again, demos[:2]):
        np.testing.assert_array_equal(a.values, b.values)
    other = pts.sim.demonstrate("situp", n=1, seed=1, scene=scene)[0]
    assert other.values.shape != demos[0].values.shape or not np.array_equal(other.values, demos[0].values)


def test_ts_slower_than_ss(scene, demos):
    ss = run_episode(SitUpTask(scene), (1, 1), 0)
    assert all(d.times[-1] > ss.times[-1] + 0.5 for d in demos)  # TS takes longer than the 1.2 s SS episode


def test_free_joints_without_teacher_stay_down(scene):
    """The TS control (freed shoulders/hips) without the teacher does not sit up."""
    scene.reset(np.random.default_rng(0))
    set_ts_mode(scene)
    scene.run(2.0)
    assert not scene.is_sitting() and scene.torso_lean_deg() < -70


def test_replayed_demonstration_does_not_sit_up(scene, demos):
    """TS joint trajectories replayed at the person's pace without the teacher: the weak hips
    stall where the chest leaves the bed; not sitting at t_e = 1.2 s, nor at the replay's end."""
    for k, d in enumerate(demos[:3]):
        rp = replay(scene, d, k)
        assert rp.meta["lean_at_1_2_s"] < scene.config.upright_min_deg
        assert not rp.success and rp.meta["lean_deg"] < scene.config.upright_min_deg, rp.meta


def test_weak_hips_are_the_limit():
    """With hips below the gravity moment even a1 fails; the teacher still sits the robot up."""
    base = SitUpConfig.from_toml()
    act = copy.deepcopy(base.actuators)
    hips = next(g for g in act["group"] if "l_hip_pitch" in g["joints"])
    hips["limit"] = 14.0
    weak = Scene(SitUpConfig.from_toml({"actuators": act}))
    weak.reset(None)
    weak.command(weak.postures["a1"])
    weak.run(1.2)
    assert not weak.is_sitting()
    assert demonstrate_one(weak, 0).success  # hips are freed in TS anyway


def test_bad_demonstrate_arguments(scene):
    with pytest.raises(ValueError, match="task must be one of"):
        pts.sim.demonstrate("run", n=1, scene=scene)
    with pytest.raises(ValueError, match="not a walking scene"):  # a sit-up scene cannot walk
        pts.sim.demonstrate("walk", n=1, scene=scene)
    with pytest.raises(ValueError, match="n must be an int >= 1"):
        pts.sim.demonstrate("situp", n=0, scene=scene)
    with pytest.raises(TypeError, match="seed must be an int"):
        pts.sim.demonstrate("situp", n=1, seed=1.5, scene=scene)


def test_a_weak_teacher_fails_within_the_time_limit():
    weak = Scene(SitUpConfig.from_toml({"teacher": {"max_n": 20.0, "pull_peak_n": [1.0, 2.0], "max_s": 1.5}}))
    d = demonstrate_one(weak, 0)
    assert not d.success and d.times[-1] == pytest.approx(1.5)


def test_replay_arguments(scene, demos):
    with pytest.raises(ValueError, match="duration_s must be > 0"):
        replay(scene, demos[0], 0, duration_s=0.0)
    squeezed = replay(scene, demos[0], 0, duration_s=1.0, settle_s=0.2)
    assert squeezed.times[-1] == pytest.approx(1.2) and squeezed.kind == "replay"


def test_bad_config_table():
    with pytest.raises(ValueError, match="unknown config table 'teachr'"):
        SitUpConfig.from_toml({"teachr": {}})
