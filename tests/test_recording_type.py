"""pts.Recording: validation, clock, channel access, slicing, resampling, combining, encoding."""

from __future__ import annotations

import numpy as np
import pytest

import pts
from pts.recording import Recording, combine


def _rec(n: int = 50, rate: float = 100.0) -> Recording:
    rng = np.random.default_rng(0)
    return Recording(rng.standard_normal((n, 3)), rate_hz=rate, channel_names=("a", "b", "c"), units=("N", "deg", ""))


def test_defaults_copy_and_read_only() -> None:
    x = np.arange(12.0).reshape(6, 2)
    r = Recording(x, rate_hz=10)
    assert r.channel_names == ("ch0", "ch1") and r.units == ("", "") and r.rate_hz == 10.0
    x[0, 0] = 99.0  # the recording owns its samples
    assert r.data[0, 0] == 0.0
    with pytest.raises(ValueError):
        r.data[0, 0] = 1.0
    assert r.data.dtype == np.float64 and len(r) == 6 and r.n_channels == 2
    np.testing.assert_allclose(r.times, np.arange(6) / 10)
    assert r.duration_s == pytest.approx(0.5) and r.is_uniform
    one = Recording(np.arange(4), rate_hz=1.0)  # 1-D = one channel
    assert one.data.shape == (4, 1)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(data=np.zeros((3, 2))), "needs rate_hz"),
        (dict(data=np.zeros((3, 2)), rate_hz=0.0), "rate_hz must be finite and > 0"),
        (dict(data=np.zeros((3, 2)), rate_hz=-1.0), "rate_hz"),
        (dict(data=np.zeros((3, 2)), rate_hz=1, channel_names=("a",)), "1 channel names for 2"),
        (dict(data=np.zeros((3, 2)), rate_hz=1, channel_names=("a", "a")), "unique"),
        (dict(data=np.zeros((3, 2)), rate_hz=1, channel_names=("a", "")), "non-empty"),
        (dict(data=np.zeros((3, 2)), rate_hz=1, units=("N",)), "units must be 2"),
        (dict(data=np.zeros((3, 2, 1)), rate_hz=1), "2-D"),
        (dict(data=np.array([[0.0, np.nan]]), rate_hz=1), "sample 0, channel 1"),
        (dict(data=np.zeros((3, 1)), time=[0.0, 0.2, 0.1]), "strictly increasing: sample 2"),
        (dict(data=np.zeros((3, 1)), time=[0.0, 0.1]), r"shape \(3,\)"),
        (dict(data=np.zeros((2, 1)), time=[0.0, np.inf]), "finite"),
    ],
)
def test_bad_construction(kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        Recording(**kwargs)


def test_type_errors() -> None:
    with pytest.raises(TypeError):
        Recording(np.array([["a", "b"]]), rate_hz=1)
    with pytest.raises(TypeError):
        Recording(np.zeros((2, 1)), rate_hz="200")  # type: ignore[arg-type]


def test_channel_select_and_getitem() -> None:
    r = _rec()
    np.testing.assert_array_equal(r.channel("b"), r.data[:, 1])
    np.testing.assert_array_equal(r["c"], r.data[:, 2])
    assert r.unit("a") == "N" and r.index("c") == 2
    s = r.select(["c", "a"])
    assert s.channel_names == ("c", "a") and s.units == ("", "N") and s.rate_hz == r.rate_hz
    np.testing.assert_array_equal(s.data, r.data[:, [2, 0]])
    with pytest.raises(ValueError, match=r"missing channels \['x', 'y'\]"):
        r.select(["a", "x", "y"])
    with pytest.raises(ValueError, match="no channel 'x'"):
        r.channel("x")
    with pytest.raises(TypeError):
        r.select("a")
    with pytest.raises(TypeError):
        r[3]  # type: ignore[call-overload]


def test_time_slicing_keeps_the_clock() -> None:
    r = _rec(50, 100.0)
    head = r[:20]
    assert len(head) == 20 and head.rate_hz == 100.0
    np.testing.assert_array_equal(head.data, r.data[:20])
    tail = r[30:]
    assert tail.rate_hz == 100.0
    np.testing.assert_allclose(tail.times, r.times[30:])  # every sample keeps its time
    stamped = Recording(r.data, time=0.5 + np.arange(50) / 100.0, channel_names=r.channel_names)
    np.testing.assert_allclose(stamped[30:].times, 0.8 + np.arange(20) / 100.0)
    every2 = r[::2]
    assert every2.rate_hz == 50.0 and len(every2) == 25
    with pytest.raises(ValueError, match="step"):
        r[::-1]
    b = stamped.between(0.6, 0.7)
    np.testing.assert_allclose(b.times, [0.6, 0.61, 0.62, 0.63, 0.64, 0.65, 0.66, 0.67, 0.68, 0.69], atol=1e-12)


def test_equality() -> None:
    r = _rec()
    assert r == Recording(r.data.copy(), time=np.arange(50) / 100.0, rate_hz=100.0,
                          channel_names=r.channel_names, units=r.units)
    assert r != _rec(50, 50.0)
    assert r != r.select(["a", "b", "c"])[:49]
    assert r != Recording(r.data, rate_hz=100.0, channel_names=("a", "b", "x"), units=r.units)


def test_resample_linear_and_within_span() -> None:
    t = np.array([0.0, 0.1, 0.3, 0.6, 1.0])
    r = Recording(np.column_stack([2 * t, t**2]), time=t, channel_names=("lin", "sq"))
    assert not r.is_uniform
    with pytest.raises(ValueError, match="rate of a single"):
        Recording(np.zeros((1, 1)), time=[0.0]).sample_rate_hz
    assert r.sample_rate_hz == pytest.approx(4.0)
    u = r.resample(10.0)
    np.testing.assert_allclose(u.times, np.arange(11) / 10.0)
    np.testing.assert_allclose(u.channel("lin"), 2 * u.times)  # linear is exact
    np.testing.assert_allclose(u.channel("sq"), np.interp(u.times, t, t**2))
    assert u.is_uniform and u.rate_hz == 10.0
    with pytest.raises(ValueError, match="within"):
        r.resample(10.0, start_s=-0.5)
    with pytest.raises(ValueError, match="> 0"):
        r.resample(0.0)


def test_combine_channels_at_different_rates() -> None:
    fast = Recording(np.sin(np.arange(1001) / 1000.0)[:, None], rate_hz=1000.0, channel_names=("ft",), units=("N",))
    slow = Recording(np.arange(0.05, 0.96, 0.01)[:, None], time=np.arange(0.05, 0.96, 0.01), channel_names=("enc",))
    both = combine([fast, slow], rate_hz=200.0)
    assert both.channel_names == ("ft", "enc") and both.units == ("N", "")
    assert both.times[0] == pytest.approx(0.05) and both.times[-1] <= 0.95 + 1e-9
    np.testing.assert_allclose(both.channel("enc"), both.times, atol=1e-12)
    np.testing.assert_allclose(both.channel("ft"), np.sin(both.times), atol=1e-6)
    with pytest.raises(ValueError, match="repeat"):
        combine([fast, fast], 100.0)
    late = Recording(np.zeros((3, 1)), time=[5.0, 6.0, 7.0], channel_names=("x",))
    with pytest.raises(ValueError, match="no time span"):
        combine([fast, late], 100.0)


def test_encode_reads_a_recording_by_channel_name() -> None:
    r = _rec(300, 200.0)
    specs = [pts.SensorSpec("B", 8, 8, channel="b"), pts.SensorSpec("A", 8, 8, channel="a")]
    enc = pts.encode(r, specs)
    ref = pts.encode(r.data[:, [1, 0]], [pts.SensorSpec("B", 8, 8), pts.SensorSpec("A", 8, 8)])
    np.testing.assert_array_equal(enc.codes, ref.codes)
    np.testing.assert_array_equal(enc.scores, ref.scores)
    with pytest.raises(ValueError, match="not among the channel names"):
        pts.encode(r, [pts.SensorSpec("X", 8, 8, channel="missing")])


def test_from_any() -> None:
    r = _rec()
    assert Recording.from_any(r) is r
    a = Recording.from_any(np.zeros((4, 2)), rate_hz=50.0, channel_names=["x", "y"])
    assert a.channel_names == ("x", "y") and a.rate_hz == 50.0
    with pytest.raises(ValueError, match="rate_hz"):
        Recording.from_any(np.zeros((4, 2)))

    class SimLike:  # the attributes of a pts.sim recording
        values = np.ones((3, 1))
        channel_names = ("q",)
        times = np.array([0.005, 0.010, 0.015])
        rate = 200.0

    s = Recording.from_any(SimLike())
    assert s.rate_hz == 200.0 and s.channel_names == ("q",)
    np.testing.assert_array_equal(s.times, SimLike.times)


def test_uniform_means_intervals_within_a_thousandth() -> None:
    k = np.arange(100)
    rounded = np.round(1000.0 + k * 0.005, 6)  # stamps a text log rounded to microseconds
    assert Recording(np.zeros((100, 1)), time=rounded).is_uniform
    jitter = k * 0.005 + np.where(k % 2, 0.0001, 0.0)  # ±2 % jitter
    assert not Recording(np.zeros((100, 1)), time=jitter).is_uniform
    dropped = np.delete(k, 50) * 0.005  # one lost sample
    assert not Recording(np.zeros((99, 1)), time=dropped).is_uniform
