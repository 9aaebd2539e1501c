"""Streaming RSST and the online PTS encoder equal their offline counterparts exactly."""

from __future__ import annotations

import numpy as np
import pytest

import pts


def regime_signal(n: int, seed: int, period: int = 70) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(n)
    slow = np.sin(0.25 * t + seed)
    fast = 2.5 * np.cos(0.8 * t) + 1.5
    return np.where((t // period) % 2 == 0, slow, fast) + 0.1 * rng.standard_normal(n)


@pytest.mark.parametrize("noise_filter", ["signal", "score", "none"])
@pytest.mark.parametrize("normalize", ["local", "none"])
@pytest.mark.parametrize("chunk", [1, 17, 1000])
@pytest.mark.parametrize("n_r,n_c", [(8, 6), (24, 20)])  # both lane routes (docs/speed.md)
def test_rsst_stream_equals_offline_bit_for_bit(
    noise_filter: str, normalize: str, chunk: int, n_r: int, n_c: int
) -> None:
    x = 40.0 * regime_signal(300, seed=1)
    want = pts.rsst(x, n_r, n_c, noise_filter=noise_filter, normalize=normalize)
    s = pts.RsstStream(n_r, n_c, noise_filter=noise_filter, normalize=normalize)
    parts = []
    for i in range(0, x.size, chunk):
        parts.append(s.push(x[i : i + chunk]))
        emitted = sum(p.size for p in parts)
        assert emitted + s.latency >= len(s)  # nothing is held back longer than declared
    parts.append(s.finish())
    got = np.concatenate(parts)
    assert got.shape == want.shape
    np.testing.assert_array_equal(got, want)


def test_rsst_stream_latency_and_errors() -> None:
    s = pts.RsstStream(10, 10, normalize="none", noise_filter="none")
    assert s.rsst_latency == 18 and s.latency == 18
    x = regime_signal(60, seed=2)
    # t < n_r + n_c - 1 = 19 is 0 by definition and final at once; t = 19 needs x[19 + 18].
    assert s.push(x[:37]).size == 19
    assert s.push(x[37]).size == 1
    with pytest.raises(ValueError, match="global"):
        pts.RsstStream(5, 5, normalize="global")
    with pytest.raises(ValueError, match="finite|NaN"):
        s.push([np.nan])
    with pytest.raises(ValueError, match="n_r"):
        pts.RsstStream(1, 5)


def local_specs() -> list[pts.SensorSpec]:
    return [
        pts.SensorSpec("A", 6, 6, normalize="local", threshold=0.3),
        pts.SensorSpec("B", 8, 4, normalize="local", threshold=0.3),
        pts.SensorSpec("C", 10, 10, normalize="local", threshold=0.3, peak_window=5),
    ]


@pytest.mark.parametrize("chunk", [1, 9, 500])
def test_online_pts_is_a_prefix_then_equals_offline(chunk: int) -> None:
    rec = np.column_stack([regime_signal(500, seed=s, period=60 + 25 * s) for s in range(3)])
    specs = local_specs()
    want = pts.encode(rec, specs)
    assert len(want) > 5
    enc = pts.PtsStream(specs)
    for i in range(0, rec.shape[0], chunk):
        frame = rec[i] if chunk == 1 else rec[i : i + chunk]
        enc.push(frame)
        got = enc.codes
        np.testing.assert_array_equal(got, want.codes[: got.size])
    enc.finish()
    np.testing.assert_array_equal(enc.codes, want.codes)
    np.testing.assert_array_equal(enc.event_times, want.event_times)
    assert enc.string == want.string
    # eq. (11) online equals eq. (11) offline at the end
    assert pts.similarity_pts(want.codes, enc.codes) == 1.0


def test_online_pts_rejects_bad_input() -> None:
    with pytest.raises(ValueError, match="local"):
        pts.PtsStream([pts.SensorSpec("A", 5, 5)])
    enc = pts.PtsStream(local_specs())
    with pytest.raises(ValueError, match="channels"):
        enc.push(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="finite|NaN"):
        enc.push(np.array([0.0, np.inf, 1.0]))
    with pytest.raises(TypeError):
        pts.PtsStream(["A"])  # type: ignore[list-item]
