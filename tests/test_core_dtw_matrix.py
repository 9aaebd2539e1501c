"""DTW kernels: pts.dtw (anti-diagonal) and pts.dtw_matrix (pairs in SIMD lanes) against the
full-table DP and against dtaidistance (api.md 'Baselines')."""

from __future__ import annotations

import math

import numpy as np
import pytest

import pts

try:
    from . import reference as R
except ImportError:
    import reference as R

METRICS = ["euclidean", "abs"]
LENGTHS = [(1, 1), (1, 2), (2, 3), (3, 17), (17, 17), (64, 65), (65, 64), (64, 64), (240, 320)]


def windows(n: int, m: int) -> list[int | None]:
    d = abs(n - m)
    return sorted({d, d + 1, max(n, m) + 5} | ({0} if d == 0 else set()) | ({1} if d <= 1 else set())) + [None]


@pytest.mark.parametrize("metric", METRICS)
@pytest.mark.parametrize("n,m", LENGTHS)
def test_dtw_equals_the_full_table_bit_for_bit(n, m, metric):
    rng = np.random.default_rng([n, m, len(metric)])
    a, b = rng.normal(size=n), rng.normal(size=m) * 2.0
    for w in windows(n, m):
        want = R.dtw(a, b, window=w, metric=metric)  # the same formula per cell: the same bits
        assert pts.dtw(a, b, window=w, metric=metric) == want, (n, m, w)
        assert pts.dtw(b, a, window=w, metric=metric) == want, (m, n, w)


def test_dtw_huge_values_stay_exact_or_infinite():
    a = np.array([1e300, -1e300, 0.0])
    b = np.array([-1e300, 1e300])
    assert pts.dtw(a, b) == math.inf  # (2e300)² overflows, as the full table's
    assert pts.dtw(a, b, metric="abs") == R.dtw(a, b, metric="abs")


def series_list(rng: np.random.Generator, lengths: list[int]) -> list[np.ndarray]:
    return [rng.normal(size=k) for k in lengths]


@pytest.mark.parametrize("metric", METRICS)
@pytest.mark.parametrize("threads", [1, 2])
def test_dtw_matrix_equals_pairwise_dtw(metric, threads):
    rng = np.random.default_rng(7)
    A = series_list(rng, [1, 2, 3, 17, 64, 65, 30, 31, 29, 5] * 4)
    B = series_list(rng, [2, 64, 17, 65, 1, 40, 33])
    got = pts.dtw_matrix(A, B, metric=metric, threads=threads)
    assert got.shape == (len(A), len(B)) and got.dtype == np.float64
    want = np.array([[pts.dtw(x, y, metric=metric) for y in B] for x in A])
    np.testing.assert_array_equal(got, want)
    sq = pts.dtw_matrix(A, metric=metric, threads=threads)
    want = np.array([[pts.dtw(x, y, metric=metric) for y in A] for x in A])
    np.testing.assert_array_equal(sq, want)
    assert np.all(np.diag(sq) == 0.0)


@pytest.mark.parametrize("metric", METRICS)
def test_dtw_matrix_windows(metric):
    rng = np.random.default_rng(8)
    A = series_list(rng, [20, 22, 25, 21, 20, 23] * 7)
    for w in (5, 6, 9, 100):
        got = pts.dtw_matrix(A, window=w, metric=metric, threads=2)
        want = np.array([[pts.dtw(x, y, window=w, metric=metric) for y in A] for x in A])
        np.testing.assert_array_equal(got, want)
    X = rng.normal(size=(40, 30))
    got = pts.dtw_matrix(X, window=0, metric=metric)
    for i in range(0, 40, 7):
        for j in range(0, 40, 5):
            assert got[i, j] == R.dtw(X[i], X[j], window=0, metric=metric)


def test_dtw_matrix_inputs_and_shapes():
    rng = np.random.default_rng(9)
    X = rng.normal(size=(12, 20))
    Y = rng.normal(size=(5, 17))
    want = np.array([[pts.dtw(x, y) for y in Y] for x in X])
    np.testing.assert_array_equal(pts.dtw_matrix(X, Y), want)
    np.testing.assert_array_equal(pts.dtw_matrix(list(X), [y.tolist() for y in Y]), want)
    np.testing.assert_array_equal(pts.dtw_matrix(np.asfortranarray(X), Y.astype(np.float32)),
                                  pts.dtw_matrix(X, Y.astype(np.float32).astype(np.float64)))
    np.testing.assert_array_equal(pts.dtw_matrix(X[:, ::2], Y), pts.dtw_matrix(X[:, ::2].copy(), Y))
    assert pts.dtw_matrix([]).shape == (0, 0)
    assert pts.dtw_matrix(X, []).shape == (12, 0)
    assert pts.dtw_matrix([], Y).shape == (0, 5)
    assert pts.dtw_matrix([X[0]]).tolist() == [[0.0]]


def test_dtw_matrix_errors_name_the_series():
    good = [np.arange(5.0), np.arange(7.0)]
    with pytest.raises(ValueError, match=r"A\[1\] is empty"):
        pts.dtw_matrix([np.arange(3.0), []])
    with pytest.raises(ValueError, match=r"B\[2\] must be finite"):
        pts.dtw_matrix(good, [np.ones(3), np.ones(4), np.array([1.0, np.nan])])
    X = np.ones((4, 6))
    X[2, 3] = np.inf
    with pytest.raises(ValueError, match=r"A\[2\] must be finite .* index 3"):
        pts.dtw_matrix(X)
    with pytest.raises(ValueError, match=r"A\[0\] is empty"):
        pts.dtw_matrix(np.ones((3, 0)))
    with pytest.raises(ValueError, match=r"window 1 is narrower than the length difference 2 of A\[1\] .* A\[0\]"):
        pts.dtw_matrix(good, window=1)
    with pytest.raises(ValueError, match=r"A\[0\] .* B\[0\]"):
        pts.dtw_matrix(good, [np.ones(20)], window=3)
    with pytest.raises(ValueError, match="metric"):
        pts.dtw_matrix(good, metric="cosine")
    with pytest.raises(TypeError, match="metric"):
        pts.dtw_matrix(good, metric=None)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="threads"):
        pts.dtw_matrix(good, threads=0)
    with pytest.raises(ValueError, match="window"):
        pts.dtw_matrix(good, window=-1)
    with pytest.raises(TypeError):
        pts.dtw_matrix("abc")
    with pytest.raises(TypeError):
        pts.dtw_matrix(5)
    with pytest.raises(ValueError, match="2-D"):
        pts.dtw_matrix(np.ones(5))
    with pytest.raises(ValueError, match=r"A\[1\] must be 1-D"):
        pts.dtw_matrix([np.ones(3), np.ones((2, 2))])
    with pytest.raises(TypeError):
        pts.dtw_matrix(good, window=2.0)


# ---------------------------------------------------------------------------------------------
# dtaidistance: the same values where the semantics coincide
# ---------------------------------------------------------------------------------------------
def _rel(a: float, b: float) -> float:
    return abs(a - b) / max(abs(b), 1e-300)


@pytest.mark.parametrize("n,m", [(1, 1), (3, 17), (50, 50), (64, 65), (240, 320)])
def test_dtw_equals_dtaidistance(n, m):
    dtai = pytest.importorskip("dtaidistance.dtw")
    rng = np.random.default_rng([n, m, 1])
    a, b = rng.normal(size=n), rng.normal(size=m)
    assert _rel(pts.dtw(a, b), dtai.distance_fast(a, b)) <= 1e-9
    assert _rel(pts.dtw(a, b), dtai.distance(a, b)) <= 1e-9
    if n == m:
        # Equal lengths: dtaidistance's window=w is the band |i - j| < w, pts's window=w - 1.
        for w in (1, 2, 5, n):
            assert _rel(pts.dtw(a, b, window=w - 1), dtai.distance_fast(a, b, window=w)) <= 1e-9


def test_dtaidistance_window_is_shifted_by_the_length_difference():
    # For n != m dtaidistance's band is -(w-1) <= j - i <= (m - n) + (w-1): wider than pts's
    # symmetric |i - j| <= window on one side; docs/api.md spells out the relation.
    dtai = pytest.importorskip("dtaidistance.dtw")
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=30), rng.normal(size=40)
    w = 4
    lo, hi = -(w - 1), (40 - 30) + (w - 1)
    D = np.full((31, 41), np.inf)
    D[0, 0] = 0.0
    for i in range(1, 31):
        for j in range(1, 41):
            if lo <= j - i <= hi:
                D[i, j] = (a[i - 1] - b[j - 1]) ** 2 + min(D[i - 1, j - 1], D[i - 1, j], D[i, j - 1])
    assert _rel(math.sqrt(D[30, 40]), dtai.distance_fast(a, b, window=w)) <= 1e-9


def test_dtw_matrix_equals_dtaidistance():
    dtai = pytest.importorskip("dtaidistance.dtw")
    rng = np.random.default_rng(4)
    S = [rng.normal(size=k) for k in rng.integers(10, 60, 25)]
    want = dtai.distance_matrix_fast(S, parallel=False)  # upper triangle, inf elsewhere
    got = pts.dtw_matrix(S)
    iu = np.triu_indices(len(S), 1)
    assert np.max(np.abs(got[iu] - want[iu]) / want[iu]) <= 1e-9
    X = rng.normal(size=(20, 35))
    want = dtai.distance_matrix_fast(X, window=4, parallel=False)
    got = pts.dtw_matrix(X, window=3)
    iu = np.triu_indices(20, 1)
    assert np.max(np.abs(got[iu] - want[iu]) / want[iu]) <= 1e-9
