"""Bad input: every public core function raises ValueError / TypeError with a useful message.

Matches are deliberately loose (a key word of the message) so the wording can be tuned.
"""

from __future__ import annotations

import numpy as np
import pytest

import pts
from pts import SensorSpec

try:
    from . import reference as R
except ImportError:
    import reference as R

X = R.piecewise_signal(np.random.default_rng(0), 200)
NONFINITE = "NaN|nan|finite|inf"


def with_bad(value: float) -> np.ndarray:
    x = X.copy()
    x[57] = value
    return x


# ---------------------------------------------------------------------------------------------
# rsst
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_rsst_nonfinite(bad):
    with pytest.raises(ValueError, match=NONFINITE):
        pts.rsst(with_bad(bad), 5, 5)
    with pytest.raises(ValueError, match=NONFINITE):
        pts.rsst(with_bad(bad).astype(np.float32), 5, 5)
    with pytest.raises(ValueError, match=NONFINITE):
        pts.rsst(with_bad(bad).tolist(), 5, 5)


def test_rsst_empty():
    with pytest.raises(ValueError, match="empty|length|at least"):
        pts.rsst(np.zeros(0), 3, 3)
    with pytest.raises(ValueError, match="empty|length|at least"):
        pts.rsst([], 3, 3)


@pytest.mark.parametrize("n_r,n_c,g", [(5, 5, 0), (2, 1, 0), (10, 3, 4), (6, 4, -3), (4, 4, -6)])
def test_rsst_too_short_names_the_minimum(n_r, n_c, g):
    need = R.min_length(n_r, n_c, g)
    pts.rsst(R.piecewise_signal(np.random.default_rng(1), need), n_r, n_c, g=g)  # just enough
    with pytest.raises(ValueError, match=str(need)):
        pts.rsst(X[: need - 1], n_r, n_c, g=g)
    with pytest.raises(ValueError, match=str(need)):
        pts.rsst(X[:1], n_r, n_c, g=g)


@pytest.mark.parametrize("n_r", [1, 0, -3])
def test_rsst_n_r(n_r):
    with pytest.raises(ValueError, match="n_r"):
        pts.rsst(X, n_r, 5)


@pytest.mark.parametrize("n_c", [0, -1])
def test_rsst_n_c(n_c):
    with pytest.raises(ValueError, match="n_c"):
        pts.rsst(X, 5, n_c)


@pytest.mark.parametrize("n_r,n_c", [(5, 5), (2, 1), (10, 4)])
def test_rsst_g_lower_bound(n_r, n_c):
    g_min = -(n_r + n_c - 2)
    pts.rsst(X, n_r, n_c, g=g_min)  # allowed
    with pytest.raises(ValueError, match=r"\bg\b"):
        pts.rsst(X, n_r, n_c, g=g_min - 1)
    with pytest.raises(ValueError, match=r"\bg\b"):
        pts.rsst(X, n_r, n_c, g=-1000)


def test_rsst_huge_g_is_too_short_not_a_crash():
    with pytest.raises(ValueError, match="length|short|at least|minimum|g"):
        pts.rsst(X, 5, 5, g=10**6)


@pytest.mark.parametrize("shape", [(20, 10), (200, 1), (1, 200), (2, 3, 40)])
def test_rsst_not_1d(shape):
    with pytest.raises(ValueError, match="1-D|1D|one-dimensional|dimension|ndim|shape"):
        pts.rsst(np.ones(shape), 3, 3)


def test_rsst_scalar():
    with pytest.raises((ValueError, TypeError), match="1-D|1D|dimension|ndim|shape|scalar"):
        pts.rsst(3.0, 3, 3)


@pytest.mark.parametrize("bad", ["abc", b"abc", np.array(["a", "b"] * 30), None,
                                 X.astype(np.complex128), {"a": 1}])
def test_rsst_wrong_type(bad):
    with pytest.raises(TypeError):
        pts.rsst(bad, 3, 3)


def test_rsst_ragged():
    with pytest.raises((ValueError, TypeError)):
        pts.rsst([[1.0, 2.0], [3.0]], 2, 1)


@pytest.mark.parametrize("option,value", [
    ("l_rule", "tangents"), ("l_rule", "Tangent"), ("l_rule", ""),
    ("score", "cosine"), ("weights", "eigen"), ("noise_filter", "both"),
    ("spread", "mad"), ("normalize", "max"), ("normalize", "Global"),
])
def test_rsst_unknown_option_strings(option, value):
    with pytest.raises(ValueError, match=option):
        pts.rsst(X, 5, 5, **{option: value})


@pytest.mark.parametrize("option", ["l_rule", "score", "weights", "noise_filter", "spread",
                                    "normalize"])
def test_rsst_option_wrong_type(option):
    with pytest.raises((TypeError, ValueError), match=option):
        pts.rsst(X, 5, 5, **{option: 3})


def test_rsst_l_fixed_misuse():
    with pytest.raises(ValueError, match="l_fixed"):
        pts.rsst(X, 5, 5, l_rule="fixed")               # fixed needs l_fixed
    for bad in (0, -2):
        with pytest.raises(ValueError, match="l_fixed"):
            pts.rsst(X, 5, 5, l_rule="fixed", l_fixed=bad)
    for rule in ("tangent", "energy", "gap"):
        with pytest.raises(ValueError, match="l_fixed"):
            pts.rsst(X, 5, 5, l_rule=rule, l_fixed=2)   # l_fixed with another rule
    with pytest.raises(ValueError, match="l_fixed"):
        pts.rsst(X, 5, 5, l_fixed=2)                    # default rule is tangent


@pytest.mark.parametrize("bad", [0, -1])
def test_rsst_l_max(bad):
    with pytest.raises(ValueError, match="l_max"):
        pts.rsst(X, 5, 5, l_max=bad)
    with pytest.raises(ValueError, match="l_max"):
        pts.rsst(X, 5, 5, l_rule="fixed", l_fixed=2, l_max=bad)


@pytest.mark.parametrize("noise_filter", ["signal", "score"])
@pytest.mark.parametrize("name", ["e_mu", "e_sigma"])
@pytest.mark.parametrize("bad", [-0.5, -1e-12, np.nan, np.inf])
def test_rsst_exponents(noise_filter, name, bad):
    with pytest.raises(ValueError, match=name):
        pts.rsst(X, 5, 5, noise_filter=noise_filter, **{name: bad})


@pytest.mark.parametrize("kw", [{"n_r": "5"}, {"n_c": "5"}, {"n_r": None}, {"n_c": [5]}])
def test_rsst_parameter_types(kw):
    args = {"n_r": 5, "n_c": 5, **kw}
    with pytest.raises(TypeError):
        pts.rsst(X, args["n_r"], args["n_c"])


def test_rsst_g_type():
    with pytest.raises(TypeError):
        pts.rsst(X, 5, 5, g="1")


# ---------------------------------------------------------------------------------------------
# find_transitions
# ---------------------------------------------------------------------------------------------
Y = np.abs(np.sin(np.arange(100) / 5))


@pytest.mark.parametrize("w", [0, -1])
def test_peaks_w(w):
    with pytest.raises(ValueError, match=r"\bw\b|window"):
        pts.find_transitions(Y, w=w)


@pytest.mark.parametrize("threshold", [-0.01, 1.01, 2.0, np.nan, np.inf])
def test_peaks_threshold(threshold):
    with pytest.raises(ValueError, match="threshold"):
        pts.find_transitions(Y, w=3, threshold=threshold)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_peaks_nonfinite(bad):
    y = Y.copy()
    y[10] = bad
    with pytest.raises(ValueError, match=NONFINITE):
        pts.find_transitions(y, w=3)


def test_peaks_not_1d_and_wrong_type():
    with pytest.raises(ValueError, match="1-D|1D|dimension|ndim|shape"):
        pts.find_transitions(np.zeros((10, 10)), w=3)
    with pytest.raises(TypeError):
        pts.find_transitions("abc", w=3)
    with pytest.raises(TypeError):
        pts.find_transitions(Y.astype(complex), w=3)


def test_peaks_w_is_required():
    with pytest.raises(TypeError):
        pts.find_transitions(Y)  # type: ignore[call-arg]


# ---------------------------------------------------------------------------------------------
# SensorSpec / encode / encode_prefixes
# ---------------------------------------------------------------------------------------------
REC = np.column_stack([X, X[::-1], X**2])


def _spec_or_encode_raises(exc, match, **spec_kw):
    """Invalid spec: rejected when the spec is made or at the latest when it is used."""
    with pytest.raises(exc, match=match or None):
        spec = SensorSpec(**spec_kw)
        pts.encode(REC, [spec])


@pytest.mark.parametrize("kw,match", [
    ({"symbol": "", "n_r": 5, "n_c": 5}, "symbol"),
    ({"symbol": "a", "n_r": 1, "n_c": 5}, "n_r"),
    ({"symbol": "a", "n_r": 5, "n_c": 0}, "n_c"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "g": -9}, r"\bg\b"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "l_rule": "best"}, "l_rule"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "score": "sine"}, "score"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "weights": "w"}, "weights"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "noise_filter": "x"}, "noise_filter"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "spread": "x"}, "spread"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "normalize": "x"}, "normalize"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "l_rule": "fixed"}, "l_fixed"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "l_fixed": 2}, "l_fixed"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "l_max": 0}, "l_max"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "e_mu": -1.0}, "e_mu"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "e_sigma": -1.0}, "e_sigma"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "threshold": 1.5}, "threshold"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "threshold": -0.1}, "threshold"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "peak_window": 0}, "peak_window|w"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "channel": 3}, "channel"),
    ({"symbol": "a", "n_r": 5, "n_c": 5, "channel": -4}, "channel"),
])
def test_bad_specs(kw, match):
    _spec_or_encode_raises(ValueError, match, **kw)


@pytest.mark.parametrize("kw", [
    {"symbol": 3, "n_r": 5, "n_c": 5},          # api.md: wrong types → TypeError
    {"symbol": "a", "n_r": "5", "n_c": 5},
    {"symbol": "a", "n_r": 5, "n_c": 5.0},
    {"symbol": "a", "n_r": 5, "n_c": 5, "channel": 1.5},
    {"symbol": "a", "n_r": 5, "n_c": 5, "l_rule": 1},
])
def test_bad_spec_types(kw):
    _spec_or_encode_raises(TypeError, None, **kw)


def test_bad_spec_is_rejected_even_when_the_recording_is_short():
    # short recordings give empty PTS, but they must not hide an invalid option
    with pytest.raises(ValueError, match="l_rule"):
        pts.encode(REC[:5], [SensorSpec("a", 5, 5, l_rule="nope")])
    with pytest.raises(ValueError, match="n_r"):
        pts.encode(REC[:5], [SensorSpec("a", 1, 5)])


def test_encode_duplicate_symbols():
    with pytest.raises(ValueError, match="symbol|unique|duplicate"):
        pts.encode(REC, [SensorSpec("a", 5, 5), SensorSpec("a", 6, 6)])


def test_encode_channel_names():
    with pytest.raises(ValueError, match="channel"):
        pts.encode(REC, [SensorSpec("a", 5, 5, channel="fx")])  # no names given
    with pytest.raises(ValueError, match="channel|fq"):
        pts.encode(REC, [SensorSpec("a", 5, 5, channel="fq")], channel_names=["fx", "fy", "fz"])
    # 2 names for 3 columns: the names cannot describe this recording
    with pytest.raises(ValueError, match="channel|name"):
        pts.encode(REC, [SensorSpec("a", 5, 5)], channel_names=["fx", "fy"])


def test_encode_more_specs_than_channels():
    specs = [SensorSpec(s, 5, 5) for s in "abcd"]  # channel=None → position 3 does not exist
    with pytest.raises(ValueError, match="channel"):
        pts.encode(REC, specs)


def test_encode_mismatched_channel_lengths():
    with pytest.raises(ValueError, match="length|channel"):
        pts.encode([X, X[:150]], [SensorSpec("a", 5, 5), SensorSpec("b", 5, 5)])


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_encode_nonfinite(bad):
    rec = REC.copy()
    rec[20, 1] = bad
    with pytest.raises(ValueError, match=NONFINITE):
        pts.encode(rec, [SensorSpec("a", 5, 5)])
    with pytest.raises(ValueError, match=NONFINITE):
        pts.encode_prefixes(rec, [SensorSpec("a", 5, 5)], [100])


def test_encode_bad_recording():
    with pytest.raises(ValueError, match="2-D|2D|dimension|ndim|shape"):
        pts.encode(np.zeros((10, 3, 2)), [SensorSpec("a", 2, 1)])
    with pytest.raises(TypeError):
        pts.encode("recording", [SensorSpec("a", 2, 1)])
    with pytest.raises(TypeError):
        pts.encode(REC.astype(complex), [SensorSpec("a", 2, 1)])


def test_encode_prefixes_bad_ends():
    # one nested element is not one prefix end (must not be flattened into two ends)
    with pytest.raises(ValueError, match="end|1-D|dimension|shape"):
        pts.encode_prefixes(REC, [SensorSpec("a", 5, 5)], [[10, 20]])


def test_encode_prefixes_end_type():
    with pytest.raises(TypeError):
        pts.encode_prefixes(REC, [SensorSpec("a", 5, 5)], [10.5])


# ---------------------------------------------------------------------------------------------
# LCS
# ---------------------------------------------------------------------------------------------
GOOD = np.array([1, 2, 3])


@pytest.mark.parametrize("fn", ["lcs_len", "lcs", "similarity_pts"])
def test_negative_symbols(fn):
    f = getattr(pts, fn)
    with pytest.raises(ValueError, match="negative|>= 0|≥ 0|non-negative|symbol"):
        f(np.array([1, -2, 3]), GOOD)
    with pytest.raises(ValueError, match="negative|>= 0|≥ 0|non-negative|symbol"):
        f(GOOD, [0, -1])


def test_negative_symbols_in_batches():
    with pytest.raises(ValueError, match="negative|>= 0|≥ 0|non-negative|symbol"):
        pts.lcs_many(GOOD, [GOOD, np.array([-1])])
    with pytest.raises(ValueError, match="negative|>= 0|≥ 0|non-negative|symbol"):
        pts.lcs_matrix([GOOD], [np.array([-5])])
    with pytest.raises(ValueError, match="negative|>= 0|≥ 0|non-negative|symbol"):
        pts.lcs_matrix([np.array([-5])])
    with pytest.raises(ValueError, match="negative|>= 0|≥ 0|non-negative|symbol"):
        pts.select_reference([GOOD, np.array([2, -3])])


@pytest.mark.parametrize("fn", ["lcs_len", "lcs", "similarity_pts"])
def test_lcs_not_1d(fn):
    with pytest.raises(ValueError, match="1-D|1D|dimension|ndim|shape"):
        getattr(pts, fn)(np.zeros((3, 3), dtype=np.int64), GOOD)


@pytest.mark.parametrize("bad", [np.array([1.5, 2.0]), np.array([1.0, np.nan]),
                                 np.array([1 + 2j])])
def test_lcs_non_integer_symbols(bad):
    with pytest.raises((ValueError, TypeError)):
        pts.lcs_len(bad, GOOD)


def test_lcs_wrong_types():
    with pytest.raises(TypeError):
        pts.lcs_len(None, GOOD)
    with pytest.raises((TypeError, ValueError)):
        pts.lcs_len(3, GOOD)


def test_similarity_pts_empty_reference():
    with pytest.raises(ValueError, match="empty|reference"):
        pts.similarity_pts(np.array([], dtype=np.int64), GOOD)
    with pytest.raises(ValueError, match="empty|reference"):
        pts.similarity_pts("", "abc")


def test_select_reference_needs_one_sequence():
    with pytest.raises(ValueError, match="empty|at least|sequence"):
        pts.select_reference([])


# ---------------------------------------------------------------------------------------------
# DTW / ED / TW
# ---------------------------------------------------------------------------------------------
A = np.sin(np.arange(30) / 3.0)
B = np.cos(np.arange(24) / 3.0)


def test_dtw_empty():
    with pytest.raises(ValueError, match="empty|length"):
        pts.dtw(np.zeros(0), B)
    with pytest.raises(ValueError, match="empty|length"):
        pts.dtw(A, [])


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_dtw_nonfinite(bad):
    a = A.copy()
    a[3] = bad
    with pytest.raises(ValueError, match=NONFINITE):
        pts.dtw(a, B)
    with pytest.raises(ValueError, match=NONFINITE):
        pts.dtw(B, a, metric="abs")


def test_dtw_window_too_narrow():
    pts.dtw(A, B, window=6)  # |30 - 24| = 6: just wide enough
    for w in (5, 0):
        with pytest.raises(ValueError, match="window"):
            pts.dtw(A, B, window=w)


def test_dtw_bad_window_and_metric():
    with pytest.raises(ValueError, match="window"):
        pts.dtw(A, A, window=-1)
    with pytest.raises(ValueError, match="metric"):
        pts.dtw(A, B, metric="manhattan")
    with pytest.raises((ValueError, TypeError), match="metric"):
        pts.dtw(A, B, metric=None)
    with pytest.raises(TypeError):
        pts.dtw(A, B, window=2.5)


def test_dtw_not_1d():
    with pytest.raises(ValueError, match="1-D|1D|dimension|ndim|shape"):
        pts.dtw(np.zeros((5, 2)), B)
    with pytest.raises(TypeError):
        pts.dtw("abc", B)


def test_similarity_mismatched_channels():
    ref = np.zeros((20, 3))
    cur = np.zeros((20, 2))
    with pytest.raises(ValueError, match="channel"):
        pts.similarity_ed(ref, cur)
    with pytest.raises(ValueError, match="channel"):
        pts.similarity_tw(ref, cur)
    with pytest.raises(ValueError, match="channel"):
        pts.similarity_ed(np.zeros(20), cur)  # 1-D is one channel


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_similarity_nonfinite(bad):
    ref = np.zeros((20, 2))
    cur = np.zeros((20, 2))
    cur[4, 1] = bad
    with pytest.raises(ValueError, match=NONFINITE):
        pts.similarity_ed(ref, cur)
    with pytest.raises(ValueError, match=NONFINITE):
        pts.similarity_tw(cur, ref)


def test_similarity_bad_shapes_and_options():
    with pytest.raises(ValueError, match="2-D|2D|dimension|ndim|shape"):
        pts.similarity_ed(np.zeros((4, 2, 2)), np.zeros((4, 2, 2)))
    with pytest.raises(ValueError, match="window"):
        pts.similarity_tw(np.zeros((30, 1)), np.zeros((20, 1)), window=3)
    with pytest.raises(ValueError, match="metric"):
        pts.similarity_tw(np.zeros((30, 1)), np.zeros((20, 1)), metric="cosine")
    with pytest.raises(ValueError, match="empty|length|sample"):
        pts.similarity_tw(np.zeros((0, 1)), np.zeros((20, 1)))


# ---------------------------------------------------------------------------------------------
# integers too large for the core's integer types: still ValueError (or TypeError), never
# OverflowError (api.md: every function rejects bad input with ValueError or TypeError)
# ---------------------------------------------------------------------------------------------
HUGE = 2**64


@pytest.mark.parametrize("call,must_raise", [
    (lambda: pts.rsst(X, HUGE, 5), True),
    (lambda: pts.rsst(X, 5, HUGE), True),
    (lambda: pts.rsst(X, 5, 5, g=HUGE), True),
    (lambda: pts.rsst(X, 5, 5, g=-HUGE), True),
    (lambda: pts.rsst(X, 5, 5, l_rule="fixed", l_fixed=HUGE), False),  # may clamp to r
    (lambda: pts.rsst(X, 5, 5, l_max=HUGE), False),
    (lambda: pts.find_transitions(X, w=HUGE), False),
    (lambda: pts.dtw(X, X[:50], window=HUGE), False),
    (lambda: pts.encode(REC, [SensorSpec("a", 5, 5, peak_window=HUGE)]), False),
    (lambda: pts.encode_prefixes(REC, [SensorSpec("a", 5, 5)], [HUGE]), True),
], ids=["n_r", "n_c", "g", "-g", "l_fixed", "l_max", "w", "window", "peak_window", "ends"])
def test_huge_integers(call, must_raise):
    try:
        call()
    except (ValueError, TypeError):
        return
    except OverflowError as e:
        pytest.fail(f"OverflowError reached the user: {e}")
    assert not must_raise, "a huge value was accepted"


def test_options_are_keyword_only():
    # api.md signatures: options after `*`
    with pytest.raises(TypeError):
        pts.rsst(X, 5, 5, 0)  # type: ignore[misc]
    with pytest.raises(TypeError):
        pts.find_transitions(Y, 3)  # type: ignore[misc]
    with pytest.raises(TypeError):
        pts.dtw(A, B, 3)  # type: ignore[misc]
    with pytest.raises(TypeError):
        pts.similarity_ed(A, B, 2.0)  # type: ignore[misc]
    with pytest.raises(TypeError):
        pts.similarity_tw(A, B, 2.0)  # type: ignore[misc]


def test_unknown_keyword():
    with pytest.raises(TypeError):
        pts.rsst(X, 5, 5, l_rules="gap")  # type: ignore[call-arg]
    with pytest.raises(TypeError):
        pts.dtw(A, B, windows=3)  # type: ignore[call-arg]
