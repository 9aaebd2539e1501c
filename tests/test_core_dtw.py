"""DTW and the ED/TW similarity baselines (api.md 'Baselines', paper eqs. 9 and 10)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import pts

try:
    from . import reference as R
except ImportError:
    import reference as R

METRICS = ["euclidean", "abs"]
values = st.floats(-100.0, 100.0, allow_nan=False, allow_infinity=False, width=64)
series = st.lists(values, min_size=1, max_size=30)


def close(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9)


@settings(max_examples=150, deadline=None)
@given(a=series, b=series, metric=st.sampled_from(METRICS))
def test_dtw_properties(a, b, metric):
    d = pts.dtw(np.array(a), np.array(b), metric=metric)
    assert isinstance(d, float)
    assert close(d, R.dtw(a, b, metric=metric)), (d, R.dtw(a, b, metric=metric))
    assert d >= 0.0
    assert close(d, pts.dtw(np.array(b), np.array(a), metric=metric))
    assert pts.dtw(np.array(a), np.array(a), metric=metric) == 0.0
    w = max(len(a), len(b))
    assert close(d, pts.dtw(np.array(a), np.array(b), window=w, metric=metric))


@settings(max_examples=150, deadline=None)
@given(a=series, b=series, extra=st.integers(0, 8), metric=st.sampled_from(METRICS))
def test_dtw_window(a, b, extra, metric):
    w = abs(len(a) - len(b)) + extra
    d = pts.dtw(np.array(a), np.array(b), window=w, metric=metric)
    want = R.dtw(a, b, window=w, metric=metric)
    assert close(d, want), (d, want)
    # a band can only remove paths
    assert d >= pts.dtw(np.array(a), np.array(b), metric=metric) - 1e-9


@pytest.mark.parametrize("metric", METRICS)
@pytest.mark.parametrize("n,m", [(1, 1), (1, 50), (64, 64), (100, 37), (200, 260)])
def test_dtw_random_sizes(n, m, metric):
    rng = np.random.default_rng([n, m])
    a, b = rng.normal(size=n), rng.normal(size=m)
    assert close(pts.dtw(a, b, metric=metric), R.dtw(a, b, metric=metric))
    w = abs(n - m) + 3
    assert close(pts.dtw(a, b, window=w, metric=metric), R.dtw(a, b, window=w, metric=metric))


def test_dtw_known_values():
    assert pts.dtw(np.array([0.0, 1, 2]), np.array([0.0, 1, 2])) == 0.0
    assert pts.dtw(np.array([1.0, 2, 3]), np.array([1.0, 2, 2, 2, 3])) == 0.0
    assert close(pts.dtw(np.array([0.0]), np.array([3.0])), 3.0)
    assert close(pts.dtw(np.array([0.0]), np.array([3.0]), metric="abs"), 3.0)
    assert close(pts.dtw(np.array([0.0, 0.0]), np.array([1.0, 1.0])), math.sqrt(2.0))
    assert close(pts.dtw(np.array([0.0, 0.0]), np.array([1.0, 1.0]), metric="abs"), 2.0)
    # euclidean is sqrt of the minimal squared sum, not the minimal sum of |.|
    a, b = np.array([0.0, 3.0, 0.0]), np.array([0.0, 0.0, 0.0])
    assert close(pts.dtw(a, b), 3.0)
    assert close(pts.dtw(a, b, metric="abs"), 3.0)
    a, b = np.array([0.0, 1.0, 2.0]), np.array([0.0, 2.0])
    assert close(pts.dtw(a, b), 1.0)  # 1 matched with 0 or 2: cost 1
    # window 0 on equal lengths: the diagonal only
    rng = np.random.default_rng(1)
    x, y = rng.normal(size=40), rng.normal(size=40)
    assert close(pts.dtw(x, y, window=0), float(np.linalg.norm(x - y)))
    assert close(pts.dtw(x, y, window=0, metric="abs"), float(np.sum(np.abs(x - y))))
    assert pts.dtw(x, y, window=0) > pts.dtw(x, y)
    # the default metric is euclidean
    assert pts.dtw(x, y) == pts.dtw(x, y, metric="euclidean")
    assert pts.dtw(x, y) != pts.dtw(x, y, metric="abs")


def test_dtw_window_exactly_the_length_difference():
    a = np.arange(10.0)
    b = np.arange(13.0)
    assert close(pts.dtw(a, b, window=3), R.dtw(a, b, window=3))


@pytest.mark.parametrize("kind", ["list", "float32", "int", "strided", "negative stride"])
def test_dtw_accepted_inputs(kind):
    rng = np.random.default_rng(2)
    a = np.round(rng.normal(size=30) * 10)
    b = np.round(rng.normal(size=25) * 10)
    conv = {
        "list": lambda v: v.tolist(),
        "float32": lambda v: v.astype(np.float32),
        "int": lambda v: v.astype(np.int64),
        "strided": lambda v: np.repeat(v, 3)[::3],
        "negative stride": lambda v: v[::-1].copy()[::-1],
    }[kind]
    assert pts.dtw(conv(a), conv(b)) == pts.dtw(a, b)
    assert pts.dtw(conv(a), conv(b), window=7, metric="abs") == pts.dtw(a, b, window=7, metric="abs")


# ---------------------------------------------------------------------------------------------
# ED / TW similarities
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("channels", [None, 1, 3])
@pytest.mark.parametrize("n_ref,n_cur", [(50, 50), (50, 30), (30, 50), (1, 7)])
@pytest.mark.parametrize("c", [1.0, 0.05, 3.0])
def test_similarity_ed_and_tw(channels, n_ref, n_cur, c):
    rng = np.random.default_rng([n_ref, n_cur, channels or 0])
    shape = (lambda n: (n,)) if channels is None else (lambda n: (n, channels))
    ref = rng.normal(size=shape(n_ref))
    cur = rng.normal(size=shape(n_cur))
    ed = pts.similarity_ed(ref, cur, c_e=c)
    assert isinstance(ed, float) and 0 < ed <= 1
    assert close(ed, R.similarity_ed(ref, cur, c_e=c))
    for metric in METRICS:
        tw = pts.similarity_tw(ref, cur, c_t=c, metric=metric)
        assert isinstance(tw, float) and 0 < tw <= 1
        assert close(tw, R.similarity_tw(ref, cur, c_t=c, metric=metric))
        w = abs(n_ref - n_cur) + 2
        assert close(pts.similarity_tw(ref, cur, c_t=c, window=w, metric=metric),
                     R.similarity_tw(ref, cur, c_t=c, window=w, metric=metric))


def test_similarity_defaults_and_identity():
    rng = np.random.default_rng(4)
    ref = rng.normal(size=(40, 2))
    cur = ref + 0.1 * rng.normal(size=(40, 2))
    assert pts.similarity_ed(ref, ref) == 1.0
    assert pts.similarity_tw(ref, ref) == 1.0
    assert pts.similarity_ed(ref, cur) == pts.similarity_ed(ref, cur, c_e=1.0)
    assert pts.similarity_tw(ref, cur) == pts.similarity_tw(ref, cur, c_t=1.0, window=None,
                                                             metric="euclidean")
    # ED only looks at the common span; a longer reference tail does not matter
    longer = np.vstack([ref, rng.normal(size=(20, 2))])
    assert pts.similarity_ed(longer, cur) == pts.similarity_ed(ref, cur)
    # TW compares with the whole reference: the tail matters
    assert pts.similarity_tw(longer, cur) < pts.similarity_tw(ref, cur)
    # time-warped copy: TW sees it as identical, ED does not
    warped = np.repeat(ref, 2, axis=0)
    assert pts.similarity_tw(ref, warped) == 1.0
    assert pts.similarity_ed(ref, warped) < 1.0
    # per-channel sum, scaled: 1/(1 + c·Σ)
    d = sum(pts.dtw(cur[:, i], ref[:, i]) for i in range(2))
    assert close(pts.similarity_tw(ref, cur, c_t=0.5), 1 / (1 + 0.5 * d))


def test_similarity_1d_equals_single_column():
    rng = np.random.default_rng(5)
    ref, cur = rng.normal(size=35), rng.normal(size=28)
    assert pts.similarity_ed(ref, cur) == pts.similarity_ed(ref[:, None], cur[:, None])
    assert pts.similarity_tw(ref, cur) == pts.similarity_tw(ref[:, None], cur[:, None])


@pytest.mark.parametrize("kind", ["float32", "int", "fortran", "strided"])
def test_similarity_accepted_inputs(kind):
    rng = np.random.default_rng(6)
    ref = np.round(rng.normal(size=(40, 3)) * 10)
    cur = np.round(rng.normal(size=(33, 3)) * 10)
    conv = {
        "float32": lambda v: v.astype(np.float32),
        "int": lambda v: v.astype(np.int64),
        "fortran": np.asfortranarray,
        "strided": lambda v: np.repeat(v, 2, axis=0)[::2],
    }[kind]
    assert pts.similarity_ed(conv(ref), conv(cur), c_e=0.1) == pts.similarity_ed(ref, cur, c_e=0.1)
    assert pts.similarity_tw(conv(ref), conv(cur), c_t=0.1) == pts.similarity_tw(ref, cur, c_t=0.1)
    assert close(pts.similarity_tw(ref, cur, c_t=0.1), R.similarity_tw(ref, cur, c_t=0.1))
