"""RSST scores every finite input: signals decaying towards zero, steps down to 1e-80, tiny
constants in a stream (blocks that do not converge at the series' scale are solved at their own)."""

from __future__ import annotations

import numpy as np
import pytest

import pts

try:
    from . import reference as R
except ImportError:  # pytest's rootdir-relative import mode
    import reference as R

CASES = {
    "exp decay": np.exp(-0.5 * np.arange(600.0)),
    "step to 1e-80": np.r_[np.ones(300), np.full(300, 1e-80)],
    "decay with noise": np.exp(-0.3 * np.arange(800.0)) * (1 + 0.1 * np.random.default_rng(0).normal(size=800)),
}


@pytest.mark.parametrize("name", list(CASES))
def test_offline_scores_match_the_reference(name):
    x = CASES[name]
    got = pts.rsst(x, 10, 10)
    assert np.isfinite(got).all() and 0 <= got.min() and got.max() <= 1
    # The preliminary score is the definition's to 1e-9. (An exponential is a rank-1 Hankel
    # matrix: its x̂ is rounding noise, ~1e-16, which global normalisation blows up to 1, so the
    # final scores of that case are not comparable.)
    raw = pts.rsst(x, 10, 10, noise_filter="none", normalize="none")
    np.testing.assert_allclose(raw, R.rsst_raw(x, 10, 10), atol=1e-9)
    if name != "exp decay":
        np.testing.assert_allclose(got, R.rsst(x, 10, 10), atol=1e-9)


@pytest.mark.parametrize("level", [1e-80, 1e-120, 1e-160, 1e-310])
def test_streams_take_tiny_constants(level):
    x = np.full(400, level)
    s = pts.RsstStream(10, 10)
    out = np.concatenate([s.push(x), s.finish()])
    assert out.shape == (400,) and np.all(out == 0.0)
    specs = [pts.SensorSpec("a", 10, 10, normalize="local")]
    p = pts.PtsStream(specs)
    p.push(x[:, None])
    p.finish()
    assert len(p.codes) == 0


@pytest.mark.parametrize("n_r, n_c", [(65, 1), (100, 5), (300, 2), (128, 30), (65, 65), (100, 100)])
def test_blocks_above_64_rows_are_solved_by_the_small_solvers(n_r, n_c):
    # Above n_r = 64 the dense route cost ≈ 1000× more for tall blocks (512 × 1 on 1,500 samples:
    # 143 s) and 12× at 65 × 65; through BᵀB and the lane solver these take milliseconds.
    x = np.cumsum(np.random.default_rng(n_r).normal(size=1500))
    np.testing.assert_allclose(pts.rsst(x, n_r, n_c), R.rsst(x, n_r, n_c), atol=1e-9)
