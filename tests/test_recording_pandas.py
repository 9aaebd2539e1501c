"""Recording.from_pandas / to_pandas, and pts.encode of a DataFrame (real pandas)."""

from __future__ import annotations

import numpy as np
import pytest

import pts
from pts import Recording

pd = pytest.importorskip("pandas")


def _df() -> "pd.DataFrame":
    rng = np.random.default_rng(0)
    x = np.r_[np.zeros(150), np.ones(150)] + 0.01 * rng.standard_normal(300)
    return pd.DataFrame({"force": x, "enc": np.sin(np.arange(300) / 20)})


def test_round_trip_keeps_data_names_clock_and_units() -> None:
    rec = Recording(np.arange(12.0).reshape(4, 3), rate_hz=200.0, time=1.0 + np.arange(4) / 200,
                    channel_names=("a", "b", "c"), units=("N", "deg", ""))
    df = rec.to_pandas()
    assert list(df.columns) == ["a", "b", "c"] and df.index.name == "time"
    assert Recording.from_pandas(df) == rec


def test_the_clock_from_a_datetime_index_a_time_column_or_the_rate() -> None:
    df = _df()
    by_rate = Recording.from_pandas(df, rate_hz=100)
    assert by_rate.channel_names == ("force", "enc") and by_rate.rate_hz == 100 and by_rate.time is None
    dt = df.set_index(pd.date_range("2023-12-18 10:00", periods=300, freq="10ms"))
    rec = Recording.from_pandas(dt)
    assert rec.times[0] == pd.Timestamp("2023-12-18 10:00").timestamp()
    np.testing.assert_allclose(np.diff(rec.times), 0.01, atol=1e-6)  # float64 POSIX s: ~0.2 µs
    with_col = df.assign(t_s=np.arange(300) / 50)
    rec = Recording.from_pandas(with_col, time="t_s")
    assert rec.channel_names == ("force", "enc") and rec.times[-1] == pytest.approx(299 / 50)


def test_errors_say_what_is_missing() -> None:
    with pytest.raises(ValueError, match="no clock"):
        Recording.from_pandas(_df())
    with pytest.raises(TypeError, match=r"columns \['label'\] are not numeric"):
        Recording.from_pandas(_df().assign(label="x"), rate_hz=10)
    with pytest.raises(TypeError, match="DataFrame"):
        Recording.from_pandas(np.zeros((3, 2)), rate_hz=10)


def test_encode_reads_a_dataframes_column_names() -> None:
    df = _df()
    spec = [pts.SensorSpec("F", channel="force", n_r=8, n_c=8)]
    by_name = pts.encode(df, spec)
    assert by_name.string == pts.encode(df[["force"]].to_numpy(), [pts.SensorSpec("F", n_r=8, n_c=8)]).string
    assert "F" in by_name.string
    with pytest.raises(ValueError, match="'nope' not among the channel names"):
        pts.encode(df, [pts.SensorSpec("X", channel="nope", n_r=8, n_c=8)])
