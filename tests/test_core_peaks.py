"""pts.find_transitions against the reference peak picker (api.md, 'Transitions')."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import pts

try:
    from . import reference as R
except ImportError:
    import reference as R


def check(y, w, threshold):
    got = pts.find_transitions(y, w=w, threshold=threshold)
    want = R.find_transitions(y, w=w, threshold=threshold)
    assert isinstance(got, np.ndarray)
    assert got.dtype == np.int64, got.dtype
    assert got.ndim == 1
    np.testing.assert_array_equal(got, want, f"w={w} threshold={threshold} y={list(y)}")
    return got


@pytest.mark.parametrize(
    "y,w,threshold,want",
    [
        ([0, 1, 0], 1, 0.1, [1]),
        ([0, 1, 1, 0], 1, 0.1, [1]),             # plateau: first sample only
        ([0, 1, 1, 1, 1, 0], 1, 0.1, [1]),       # long plateau, w smaller than it
        ([1, 1, 0, 0], 3, 0.1, [0]),             # plateau at the left edge
        ([0, 0, 1, 1], 3, 0.1, [2]),             # plateau at the right edge
        ([1.0], 1, 0.1, [0]),
        ([0.0], 1, 0.1, []),
        ([0.5, 0, 0, 0, 1.0], 3, 0.1, [0, 4]),    # edges: neighbourhoods clipped
        ([0.5, 0, 0, 1.0], 3, 0.1, [3]),          # 0.5 is within w of 1.0
        ([1, 0, 0.05, 0, 0], 1, 0.1, [0]),         # 0.05 < 0.1 * max
        ([1, 0, 0.1, 0, 0], 1, 0.1, [0, 2]),       # >= threshold * max is enough
        ([1, 0, 0.3, 0, 0], 1, 0.5, [0]),
        ([1, 0, 0.3, 0, 0], 1, 0.0, [0, 2]),
        ([1, 0, 0.3, 0, 1], 1, 1.0, [0, 4]),       # threshold 1: only the global maxima
        ([0, 0, 0, 0], 2, 0.0, []),               # y[t] > 0 required, even at threshold 0
        ([-1, -0.5, -1], 1, 0.0, []),             # negative scores are never transitions
        ([-1, 0.2, -1, 0.5], 1, 0.1, [1, 3]),
        ([0, 2, 1, 3, 0], 1, 0.1, [1, 3]),
        ([0, 2, 1, 3, 0], 2, 0.1, [3]),
        ([3, 2, 1, 0, 1, 2, 3], 3, 0.1, [0, 6]),  # both edges at distance 6 > w
        ([3, 2, 1, 0, 1, 2, 3], 6, 0.1, [0]),     # right 3 is within w of an equal earlier 3
        ([0, 1, 0, 1, 0], 2, 0.1, [1]),           # equal later value within w: the first wins
        ([0, 1, 0, 1, 0], 1, 0.1, [1, 3]),
    ],
)
def test_hand_made_cases(y, w, threshold, want):
    got = check(np.array(y, dtype=float), w, threshold)
    np.testing.assert_array_equal(got, np.array(want, dtype=np.int64))


@pytest.mark.parametrize("seed", range(8))
@pytest.mark.parametrize("w", [1, 2, 5, 17, 1000])
@pytest.mark.parametrize("threshold", [0.0, 0.1, 0.5, 0.95, 1.0])
def test_random_with_plateaus(seed, w, threshold):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 300))
    # coarse levels produce many exact ties and plateaus; some zeros and negatives
    y = np.round(rng.random(n) * 5) / 5 - 0.2 * (rng.random(n) < 0.1)
    check(y, w, threshold)


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("w", [1, 3, 8, 30])
def test_on_rsst_scores(seed, w):
    rng = np.random.default_rng(seed)
    x = R.piecewise_signal(rng, 400, n_segments=6)
    y = pts.rsst(x, 8, 6)
    got = check(y, w, 0.1)
    assert np.all(np.diff(got) > 0)
    assert np.all(y[got] > 0)


@settings(max_examples=150, deadline=None)
@given(
    y=st.lists(st.sampled_from([0.0, 0.1, 0.25, 0.5, 0.5, 0.9, 1.0, 2.0, -0.3]), min_size=1,
               max_size=60),
    w=st.integers(1, 12),
    threshold=st.sampled_from([0.0, 0.05, 0.1, 0.3, 0.5, 1.0]),
)
def test_property_equals_reference(y, w, threshold):
    got = check(np.array(y), w, threshold)
    # a peak dominates its neighbourhood, so two peaks are more than w apart
    assert np.all(np.diff(got) > w)
    assert np.all(np.array(y)[got] > 0)


@settings(max_examples=100, deadline=None)
@given(
    y=st.lists(st.floats(-1.0, 10.0, allow_nan=False, width=64), min_size=1, max_size=80),
    w=st.integers(1, 20),
    threshold=st.floats(0.0, 1.0),
)
def test_property_continuous_values(y, w, threshold):
    got = check(np.array(y), w, threshold)
    yy = np.array(y)
    # peaks strictly dominate their left neighbourhood, so two peaks are more than w apart
    assert np.all(np.diff(got) > w)
    if np.max(yy) > 0:
        assert np.argmax(yy) in got  # the first global maximum is always a transition


@pytest.mark.parametrize("kind", ["list", "float32", "int64", "stride-2", "negative stride"])
def test_accepted_input_types(kind):
    rng = np.random.default_rng(3)
    y = np.round(rng.random(120) * 8)
    given_y = {
        "list": y.tolist(),
        "float32": y.astype(np.float32),
        "int64": y.astype(np.int64),
        "stride-2": np.repeat(y, 2)[::2],
        "negative stride": y[::-1].copy()[::-1],
    }[kind]
    np.testing.assert_array_equal(pts.find_transitions(given_y, w=3, threshold=0.2),
                                  R.find_transitions(y, w=3, threshold=0.2))


def test_default_threshold_is_0_1():
    y = np.array([1.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.099, 0.0])
    np.testing.assert_array_equal(pts.find_transitions(y, w=1), [0, 3])
