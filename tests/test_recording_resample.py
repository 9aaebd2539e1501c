"""Recording.resample and pts.combine: the anti-aliasing low-pass when the rate goes down, and
plain linear interpolation (bit for bit as before) when it goes up or stays."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pts
from pts import _antialias
from pts.recording import Recording, combine

FS = 1000.0
T = np.arange(5000) / FS  # 5 s at 1 kHz


def _tone(f_hz: float, t: np.ndarray = T, **kw) -> Recording:  # type: ignore[no-untyped-def]
    return Recording(np.sin(2 * np.pi * f_hz * t)[:, None], **({"rate_hz": FS} | kw), channel_names=("x",))


def _amplitude(rec: Recording, f_hz: float) -> float:
    """Least-squares amplitude of the sinusoid at ``f_hz`` in channel 0."""
    t = rec.times
    basis = np.column_stack([np.sin(2 * np.pi * f_hz * t), np.cos(2 * np.pi * f_hz * t)])
    coef = np.linalg.lstsq(basis, rec.data[:, 0], rcond=None)[0]
    return float(np.hypot(*coef))


def _linear(rec: Recording, rate: float) -> np.ndarray:
    """What resample computed before the filter: np.interp of each channel onto the grid."""
    t = rec.times
    n = int(np.floor((t[-1] - t[0]) * rate + 1e-9)) + 1
    grid = t[0] + np.arange(n) / rate
    return np.column_stack([np.interp(grid, t, rec.data[:, c]) for c in range(rec.n_channels)])


def test_a_tone_above_the_new_nyquist_is_removed() -> None:
    # 180 Hz at 1 kHz -> 200 Hz: without the filter it folds back to 20 Hz at full amplitude.
    rec = _tone(180.0)
    aliased = rec.resample(200.0, antialias=False)
    filtered = rec.resample(200.0)
    assert _amplitude(aliased, 20.0) == pytest.approx(1.0, abs=1e-9)
    db = 20 * np.log10(_amplitude(filtered, 20.0) / _amplitude(aliased, 20.0))
    assert db <= -20.0
    assert db <= -60.0  # measured: -72 dB over the whole 5 s, the ends included (-126 dB inside)
    inner = filtered.data[40:-40, 0]  # away from the ends (the filter is 273 taps = 0.27 s)
    assert np.abs(inner).max() < 1e-4


def test_a_tone_well_below_the_new_nyquist_keeps_its_amplitude() -> None:
    for f in (10.0, 50.0, 75.0):  # 75 Hz: inside the flat band (up to 0.8 x 100 Hz)
        got = _amplitude(_tone(f).resample(200.0), f)
        assert got == pytest.approx(1.0, rel=1e-2)
        assert got == pytest.approx(1.0, rel=1e-3)  # measured: within 2e-5 (4e-6 at 10 Hz)


@pytest.mark.parametrize("ratio", [0.999, 0.5, 0.2, 0.1, 0.01])
def test_the_filter_is_flat_to_0_8_and_80_db_down_from_the_new_nyquist(ratio: float) -> None:
    h = _antialias.lowpass_taps(ratio)
    assert len(h) % 2 == 1 and np.array_equal(h, h[::-1]) and h.sum() == pytest.approx(1.0, abs=1e-12)
    n_fft = 1 << 18
    f = np.arange(n_fft // 2 + 1) / n_fft  # cycles per old sample
    gain = np.abs(np.fft.rfft(h, n_fft))  # zero phase about the middle tap: |H| is the gain
    nyquist = ratio / 2
    assert np.abs(gain[f <= 0.8 * nyquist] - 1).max() <= 1e-4
    assert 20 * np.log10(gain[f >= nyquist].max()) <= -80.0
    assert 20 * np.log10(np.interp(0.9 * nyquist, f, gain)) == pytest.approx(-6.02, abs=0.05)


def test_upsampling_and_the_same_rate_are_linear_interpolation_bit_for_bit() -> None:
    rng = np.random.default_rng(0)
    t = np.cumsum(rng.uniform(0.5e-3, 1.5e-3, 400))  # an uneven clock near 1 kHz
    uneven = Recording(rng.standard_normal((400, 3)), time=t)
    even = Recording(rng.standard_normal((400, 2)), rate_hz=FS)
    stamped = Recording(even.data, time=1e4 + np.arange(400) / FS)
    for rec in (uneven, even, stamped):
        for rate in (5000.0, 2000.0, 1000.0, 999.5):  # up, same, and within 0.1 % below
            np.testing.assert_array_equal(rec.resample(rate).data, _linear(rec, rate))
    np.testing.assert_array_equal(even.resample(FS).data, even.data)


def test_antialias_false_is_the_linear_interpolation_of_before() -> None:
    rec = Recording(np.random.default_rng(1).standard_normal((3000, 2)), rate_hz=FS)
    for rate in (200.0, 33.3):
        np.testing.assert_array_equal(rec.resample(rate, antialias=False).data, _linear(rec, rate))
        assert not np.array_equal(rec.resample(rate).data, _linear(rec, rate))


def test_constants_trends_and_the_end_values_are_kept() -> None:
    t = T[:1200]
    rec = Recording(np.column_stack([np.full_like(t, 3.5), 2.0 - 0.7 * t, np.sin(2 * np.pi * 180 * t)]), rate_hz=FS)
    out = rec.resample(100.0)
    np.testing.assert_allclose(out.data[:, 0], 3.5, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out.data[:, 1], 2.0 - 0.7 * out.times, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out.data[0], rec.data[0], rtol=0, atol=1e-12)  # odd reflection keeps the first value
    assert out.rate_hz == 100.0 and out.is_uniform and out.units == rec.units


def test_a_span_uses_the_samples_around_it() -> None:
    rec = Recording(np.random.default_rng(2).standard_normal((4000, 1)), rate_hz=FS)
    whole = rec.resample(100.0)
    part = rec.resample(100.0, start_s=1.0, stop_s=2.0)
    np.testing.assert_allclose(part.times, whole.times[100:201], rtol=0, atol=1e-12)
    np.testing.assert_allclose(part.data, whole.data[100:201], rtol=0, atol=1e-12)


def test_an_uneven_clock_is_filtered_too() -> None:
    rng = np.random.default_rng(3)
    t = np.arange(5000) / FS + rng.uniform(-0.2e-3, 0.2e-3, 5000)  # +-20 % jitter, as ROS stamps have
    assert not Recording(np.zeros(5000), time=t).is_uniform
    db = 20 * np.log10(_amplitude(_tone(180.0, t, time=t).resample(200.0), 20.0))
    assert db <= -20.0
    assert _amplitude(_tone(10.0, t, time=t).resample(200.0), 10.0) == pytest.approx(1.0, rel=1e-2)


def test_combine_filters_the_faster_recording() -> None:
    fast = _tone(180.0)
    slow = Recording(np.arange(0.1, 4.0, 0.01)[:, None], time=np.arange(0.1, 4.0, 0.01), channel_names=("enc",))
    both = combine([fast, slow], rate_hz=100.0)
    assert both.channel_names == ("x", "enc")
    assert 20 * np.log10(_amplitude(both, 20.0)) <= -20.0  # 180 Hz would alias to 20 Hz at 100 Hz
    np.testing.assert_allclose(both.channel("enc"), both.times, atol=1e-12)  # same rate: untouched
    old = combine([fast, slow], rate_hz=100.0, antialias=False)
    assert _amplitude(old, 20.0) == pytest.approx(1.0, abs=1e-6)
    assert pts.combine is combine


def test_short_recordings_and_big_ratios() -> None:
    short = Recording(np.random.default_rng(4).standard_normal((50, 2)), rate_hz=FS)  # far shorter than the filter
    out = short.resample(10.0)
    assert len(out) == 1 and np.isfinite(out.data).all()
    assert len(_antialias.lowpass_taps(0.01)) == 5435 and len(_antialias.lowpass_taps(0.01, 101)) == 101  # capped
    np.testing.assert_allclose(Recording(np.arange(3.0), rate_hz=FS).resample(500.0).data[:, 0], [0.0, 2.0], atol=1e-12)
    out = _tone(0.5).resample(2.0)  # 1 kHz -> 2 Hz: 27k taps
    np.testing.assert_allclose(out.data[:, 0], np.sin(2 * np.pi * 0.5 * out.times), atol=2e-3)


def test_nan_is_refused_or_filled_before_resampling_as_before(tmp_path: Path) -> None:
    # A Recording never holds NaN: the readers reject it or fill it (nan="interpolate"), and
    # resample works on what they return, as it did before the filter.
    with pytest.raises(ValueError, match="finite"):
        Recording(np.array([[0.0], [np.nan], [1.0]]), rate_hz=FS)
    x = np.sin(2 * np.pi * 3 * T[:2000])
    x[500:520] = np.nan
    p = tmp_path / "gap.csv"
    rows = (f"{t!r},{'' if np.isnan(v) else repr(v)}" for t, v in zip(T.tolist(), x.tolist()))
    p.write_text("time,x\n" + "\n".join(rows) + "\n")
    with pytest.raises(ValueError, match="NaN"):
        pts.io.load(p)
    rec = pts.io.load(p, nan="interpolate")
    filled = x.copy()
    filled[500:520] = np.interp(T[500:520], T[:2000][~np.isnan(x)], x[~np.isnan(x)])
    np.testing.assert_array_equal(rec.data[:, 0], filled)
    out = rec.resample(100.0)
    assert np.isfinite(out.data).all()
    np.testing.assert_array_equal(out.data, Recording(filled, time=T[:2000]).resample(100.0).data)
