"""RSST fast mode (approximate): what it promises and how far it is from the exact mode."""

from __future__ import annotations

import numpy as np
import pytest

import pts


def regime_signal(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(n)
    return np.where((t // 400) % 2 == 0, np.sin(0.05 * t), 2 * np.sin(0.2 * t) + 1) + 0.1 * rng.standard_normal(n)


def test_fast_mode_tracks_a_single_leading_vector_closely() -> None:
    # With l fixed to 1 the warm-started subspace iteration converges to the exact top vector.
    x = regime_signal(3000)
    exact = pts.rsst(x, 10, 10, l_rule="fixed", l_fixed=1)
    fast = pts.rsst(x, 10, 10, l_rule="fixed", l_fixed=1, method="fast")
    assert np.abs(fast - exact).max() < 5e-3
    np.testing.assert_array_equal(pts.find_transitions(fast, w=10), pts.find_transitions(exact, w=10))


@pytest.mark.parametrize("m, rank", [(30, 4), (30, 8), (12, 6)])
def test_fast_mode_stays_close_to_exact_under_the_default_rule(m: int, rank: int) -> None:
    # The bar: max |fast - exact| <= 0.02 and the same transitions. Blocks the fast
    # step cannot vouch for (l undecided, residuals too large) are solved exactly.
    x = regime_signal(3000, seed=1)
    exact = pts.rsst(x, m, m)
    fast = pts.rsst(x, m, m, method="fast", fast_rank=rank)
    assert np.abs(fast - exact).max() <= 0.02
    np.testing.assert_array_equal(pts.find_transitions(fast, w=m), pts.find_transitions(exact, w=m))


@pytest.mark.parametrize("shape", [(12, 12), (16, 8), (8, 16), (3, 3), (70, 66)])
@pytest.mark.parametrize("rule", ["tangent", "energy", "gap", "fixed"])
def test_fast_mode_stays_close_to_exact_on_every_route_and_rule(shape: tuple[int, int], rule: str) -> None:
    # Lifted (n_c < n_r), lane, tiny and faer (> 64) routes for the exact fallback; every l rule
    # through the certification.
    x = regime_signal(1200 if shape[0] < 64 else 700, seed=2)
    kw: dict[str, object] = {"l_rule": rule}
    if rule == "fixed":
        kw["l_fixed"] = 2
    exact = pts.rsst(x, *shape, **kw)
    fast = pts.rsst(x, *shape, method="fast", **kw)
    assert np.abs(fast - exact).max() <= 0.02
    w = shape[0]
    np.testing.assert_array_equal(pts.find_transitions(fast, w=w), pts.find_transitions(exact, w=w))


def test_fast_mode_output_is_a_valid_score() -> None:
    x = regime_signal(2000, seed=3)
    y = pts.rsst(x, 30, 30, method="fast", fast_rank=6)
    assert y.shape == x.shape and np.isfinite(y).all()
    assert y.min() >= 0 and y.max() == pytest.approx(1.0)
    assert (y[: 30 + 30 - 1] == 0).all()


def test_fast_mode_streams_like_offline() -> None:
    x = regime_signal(900, seed=4)
    want = pts.rsst(x, 8, 8, method="fast", normalize="local")
    s = pts.RsstStream(8, 8, method="fast")
    got = np.concatenate([s.push(x[:450]), s.push(x[450:]), s.finish()])
    np.testing.assert_array_equal(got, want)


def test_fast_mode_options_are_checked() -> None:
    x = regime_signal(500)
    with pytest.raises(ValueError, match="fast_rank"):
        pts.rsst(x, 10, 10, fast_rank=4)  # only with method="fast"
    with pytest.raises(ValueError, match="fast_rank"):
        pts.rsst(x, 10, 10, method="fast", fast_rank=0)
    with pytest.raises(ValueError, match="method"):
        pts.rsst(x, 10, 10, method="lanczos")
