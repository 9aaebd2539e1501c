"""Table I sensor channels, 200 Hz recordings, seeded noise."""

import conftest_sim  # noqa: F401
import numpy as np
import pytest

import pts.sim
from pts.sim import sensors
from pts.sim.recording import Recording
from pts.sim.tasks.situp.situp import SitUpTask, run_episode


@pytest.fixture(scope="module")
def task():
    return SitUpTask()


TABLE_I_SITUP = {
    "0": "l_arm_ft_force_x", "1": "r_arm_ft_force_x", "2": "l_leg_ft_force_x", "3": "r_leg_ft_force_x",
    "4": "l_hip_pitch_enc", "5": "r_hip_pitch_enc", "6": "l_shoulder_pitch_enc", "7": "r_shoulder_pitch_enc",
    "8": "torso_pitch_enc", "a": "head_imu_pitch", "b": "head_gyro_y",
}
TABLE_I_WALK = {
    "0": "torso_roll_enc", "1": "r_hip_pitch_enc", "2": "l_hip_pitch_enc", "3": "r_hip_roll_enc",
    "4": "l_hip_roll_enc", "5": "r_leg_ft_force_z", "6": "l_leg_ft_force_z",
}


def test_table_i_maps_to_channels(task):
    assert pts.sim.table_i_channels("situp") == TABLE_I_SITUP
    assert pts.sim.table_i_channels("walk") == TABLE_I_WALK
    names = sensors.channel_names(task.scene.robot)
    assert len(names) == len(set(names)) == 50
    for ch in [*TABLE_I_SITUP.values(), *TABLE_I_WALK.values()]:
        assert ch in names
    rows = pts.sim.presets.table_i("situp")
    assert (rows[3].n_r, rows[3].n_c, rows[3].n_c_real) == (8, 6, 8)  # right leg force x
    with pytest.raises(ValueError, match="task must be"):
        pts.sim.table_i_channels("dance")


def test_recording_shape_and_rate(task):
    rec = run_episode(task, (1, 1), 0)
    assert isinstance(rec, Recording) and rec.kind == "ss"
    assert rec.values.dtype == np.float64 and rec.values.shape == (241, 50)  # t = 0 .. 1.2 s
    assert rec.rate == 200.0
    np.testing.assert_allclose(np.diff(rec.times), 0.005, atol=1e-9)
    assert rec.times[0] == 0.0 and rec.times[-1] == pytest.approx(1.2)
    sub, syms = rec.table_i()
    assert sub.shape == (241, 11) and "".join(syms) == "012345678ab"
    np.testing.assert_array_equal(np.asarray(rec), rec.values)
    with pytest.raises(ValueError, match="no channel 'nope'"):
        rec.channel("nope")


def test_sensors_see_the_sit_up(task):
    rec = run_episode(task, (1, 1), 0)
    hip = rec.channel("l_hip_pitch_enc")
    assert hip[0] == pytest.approx(0.0, abs=3) and hip[-1] > 70  # deg
    sh = rec.channel("r_shoulder_pitch_enc")
    assert sh[-1] < -70
    pitch = rec.channel("head_imu_pitch")
    assert pitch[0] > 70 and abs(pitch[-1]) < 30  # supine ~ +80, sitting ~ 0
    gy = rec.channel("head_gyro_y")
    assert gy.min() < -30  # the head pitches up during the sit-up (deg/s)
    fx = rec.channel("l_arm_ft_force_x")
    assert np.ptp(fx) > 1.0  # N, the arm swing loads the F/T sensor


def test_noise_is_seeded(task):
    a = run_episode(task, (1, 1), 3)
    b = run_episode(task, (1, 1), 3)
    c = run_episode(task, (1, 1), 4)
    np.testing.assert_array_equal(a.values, b.values)
    assert not np.array_equal(a.values, c.values)
    quiet = SitUpTask(task.scene, noise=False)
    q = run_episode(quiet, (0, 0), 3)
    noisy = run_episode(task, (0, 0), 3)
    enc = q.index("torso_roll_enc")  # a joint that stays put: noise shows as white jitter
    assert np.std(np.diff(q.values[:, enc])) < 0.01
    assert np.std(np.diff(noisy.values[:, enc])) == pytest.approx(0.05 * np.sqrt(2), rel=0.3)


def test_recording_roundtrip(task, tmp_path):
    rec = run_episode(task, (1, 2), 1)
    path = tmp_path / "ep.npz"
    rec.save(str(path))
    back = Recording.load(str(path))
    np.testing.assert_array_equal(back.values, rec.values)
    assert back.channel_names == rec.channel_names and back.symbols == rec.symbols
    assert back.success == rec.success and back.kind == "ss"


def test_recording_validates_shapes():
    # The simulator's Recording is a pts.Recording: its checks apply.
    with pytest.raises(ValueError, match="channel names for 2 channels"):
        Recording(data=np.zeros((3, 2)), channel_names=("a",), time=np.arange(3.0), rate_hz=200.0, kind="ss")
    with pytest.raises(ValueError, match="time must have shape"):
        Recording(data=np.zeros((3, 1)), channel_names=("a",), time=np.arange(2.0), rate_hz=200.0, kind="ss")
    import pts

    assert isinstance(Recording(data=np.zeros((3, 1)), rate_hz=200.0), pts.Recording)
