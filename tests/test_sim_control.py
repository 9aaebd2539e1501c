"""Minimum-jerk trajectories and servo modes."""

import conftest_sim  # noqa: F401
import numpy as np
import pytest

from pts.sim import control, model


def test_rest_to_rest_is_bell_shaped():
    mj = control.MinJerk(np.zeros(2), np.zeros(2), np.zeros(2), np.array([1.0, -0.5]), 2.0)
    ts = np.linspace(0, 2.0, 2001)
    v = np.array([mj(t)[1] for t in ts])
    assert np.argmax(v[:, 0]) == 1000  # peak at mid-time
    assert v[:, 0].max() == pytest.approx(control.PEAK_FACTOR * 1.0 / 2.0, rel=1e-6)
    assert (v[:, 0] >= -1e-12).all()  # monotone
    q, vend, a = mj(2.0)
    np.testing.assert_allclose(q, [1.0, -0.5])
    np.testing.assert_allclose(vend, 0.0)


def test_starts_from_moving_reference():
    q0, v0, a0 = np.array([0.1]), np.array([0.5]), np.array([2.0])
    mj = control.MinJerk(q0, v0, a0, np.array([1.5]), 0.7)
    q, v, a = mj(0.0)
    np.testing.assert_allclose([q[0], v[0], a[0]], [0.1, 0.5, 2.0])
    q, v, a = mj(0.7 - 1e-9)
    np.testing.assert_allclose([q[0], v[0], a[0]], [1.5, 0.0, 0.0], atol=1e-6)
    h = 1e-6
    assert (mj(0.3 + h)[0] - mj(0.3 - h)[0])[0] / (2 * h) == pytest.approx(mj(0.3)[1][0], rel=1e-6)


def test_duration_respects_max_velocity():
    T = control.move_duration(np.deg2rad([88.0, -88.0, 8.0]), np.deg2rad(160.0), 0.05)
    assert T == pytest.approx(1.875 * 88.0 / 160.0)
    assert control.move_duration(np.zeros(3), 1.0, 0.05) == 0.05


def test_bad_trajectory_arguments():
    with pytest.raises(ValueError, match="duration must be > 0"):
        control.MinJerk(np.zeros(1), np.zeros(1), np.zeros(1), np.ones(1), 0.0)
    with pytest.raises(ValueError, match="one shape"):
        control.MinJerk(np.zeros(1), np.zeros(2), np.zeros(1), np.ones(1), 1.0)
    with pytest.raises(ValueError, match="max_velocity must be > 0"):
        control.move_duration(np.ones(1), 0.0, 0.05)


def test_free_and_restore_servo():
    m = model.build_model()
    kp0, kv0 = control.servo_gains(m)
    control.set_servo(m, np.array([0, 1]), 0.0, 0.0)
    kp, kv = control.servo_gains(m)
    assert kp[0] == kp[1] == 0 and kv[0] == kv[1] == 0 and kp[2] == kp0[2]
    control.set_servo(m, slice(None), kp0, kv0)
    np.testing.assert_array_equal(control.servo_gains(m)[0], kp0)
