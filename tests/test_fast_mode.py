"""RSST fast mode (approximate): what it promises and how far it is from the exact mode."""

from __future__ import annotations

import numpy as np
import pytest

import pts


def regime_signal(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(n)
    return np.where((t // 400) % 2 == 0, np.sin(0.05 * t), 2 * np.sin(0.2 * t) + 1) + 0.1 * rng.standard_normal(n)


FAST_TOL = 0.01  # rust/src/rsst/skip.rs: fast mode's bound on |fast - exact|


@pytest.mark.parametrize("m", [10, 30])
def test_fast_mode_skips_only_scores_below_its_tolerance(m: int) -> None:
    # Up to 40x40 fast mode decomposes blocks exactly, but only those read by the t whose
    # filter factor lets the score reach FAST_TOL of the maximum: every other score is exact
    # bit for bit, the skipped ones are 0 where the exact score is at most FAST_TOL.
    x = regime_signal(3000, seed=1)
    exact = pts.rsst(x, m, m)
    fast = pts.rsst(x, m, m, method="fast")
    differ = fast != exact
    assert differ.any()  # it does skip on this signal
    assert (fast[differ] == 0).all()
    assert exact[differ].max() <= FAST_TOL
    np.testing.assert_array_equal(pts.find_transitions(fast, w=m), pts.find_transitions(exact, w=m))


def test_fast_mode_skips_nothing_without_global_normalisation() -> None:
    x = regime_signal(2000, seed=1)
    for kw in ({"normalize": "none"}, {"normalize": "local"}, {"noise_filter": "score"}):
        np.testing.assert_array_equal(pts.rsst(x, 20, 20, method="fast", **kw), pts.rsst(x, 20, 20, **kw))


def test_fast_mode_subspace_iteration_tracks_a_single_leading_vector_closely() -> None:
    # Above 40x40 blocks take the warm-started subspace iteration; with l fixed to 1 it
    # converges to the exact top vector (no normalisation: no skipping either).
    x = regime_signal(1500)
    kw = {"l_rule": "fixed", "l_fixed": 1, "normalize": "none"}
    exact = pts.rsst(x, 48, 48, **kw)
    fast = pts.rsst(x, 48, 48, method="fast", **kw)
    assert np.abs(fast - exact).max() < 5e-3 * exact.max()


@pytest.mark.parametrize("m, rank", [(48, 4), (48, 8), (44, 6)])
def test_fast_mode_stays_close_to_exact_under_the_default_rule(m: int, rank: int) -> None:
    # The bar: max |fast - exact| <= 0.02 and the same transitions. Blocks the fast
    # step cannot vouch for (l undecided, residuals too large) are solved exactly.
    x = regime_signal(1500, seed=1)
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
    y = pts.rsst(x, 44, 44, method="fast", fast_rank=6)
    assert y.shape == x.shape and np.isfinite(y).all()
    assert y.min() >= 0 and y.max() == pytest.approx(1.0)
    assert (y[: 44 + 44 - 1] == 0).all()


@pytest.mark.parametrize("m", [8, 44])
def test_fast_mode_streams_like_offline(m: int) -> None:
    x = regime_signal(900, seed=4)
    want = pts.rsst(x, m, m, method="fast", normalize="local")
    s = pts.RsstStream(m, m, method="fast")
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
