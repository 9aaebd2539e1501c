"""LCS kernels (lcs_len, lcs, lcs_many, lcs_matrix, similarity_pts, select_reference)."""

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


def small_seqs(alphabet: int = 4, max_size: int = 40):
    return st.lists(st.integers(0, alphabet - 1), min_size=0, max_size=max_size)


def arr(s) -> np.ndarray:
    return np.asarray(s, dtype=np.int64)


def check_lcs_result(got, a, b) -> None:
    want = R.lcs_len(a, b)
    assert len(got) == want
    assert R.is_lcs(list(got), list(a), list(b)), (list(got), list(a), list(b))


# ---------------------------------------------------------------------------------------------
# properties (hypothesis)
# ---------------------------------------------------------------------------------------------
@settings(max_examples=200, deadline=None)
@given(a=small_seqs(), b=small_seqs())
def test_lcs_len_properties(a, b):
    n = pts.lcs_len(arr(a), arr(b))
    assert isinstance(n, int)
    assert n == R.lcs_len(a, b)
    assert n == pts.lcs_len(arr(b), arr(a))
    assert 0 <= n <= min(len(a), len(b))
    assert pts.lcs_len(arr(a), arr(a)) == len(a)


@settings(max_examples=150, deadline=None)
@given(a=small_seqs(3, 60), b=small_seqs(3, 60))
def test_lcs_sequence_properties(a, b):
    got = pts.lcs(arr(a), arr(b))
    assert isinstance(got, np.ndarray) and got.dtype == np.int64 and got.ndim == 1
    check_lcs_result(got, a, b)
    np.testing.assert_array_equal(pts.lcs(arr(a), arr(a)), arr(a))


@settings(max_examples=60, deadline=None)
@given(a=small_seqs(4, 300), b=small_seqs(4, 300), alphabet=st.sampled_from([2, 4, 9]))
def test_long_sequences_multiword(a, b, alphabet):
    # > 64 and > 128 symbols: several machine words in a bit-parallel implementation
    a = [s % alphabet for s in a]
    b = [s % alphabet for s in b]
    assert pts.lcs_len(arr(a), arr(b)) == R.lcs_len(a, b)
    assert pts.lcs_len(arr(b), arr(a)) == R.lcs_len(a, b)


BIG = [0, 1, 63, 64, 65, 1000, 10**6, 2**31 + 7, 2**32 - 1]


@settings(max_examples=100, deadline=None)
@given(a=st.lists(st.sampled_from(BIG), max_size=50), b=st.lists(st.sampled_from(BIG), max_size=50))
def test_large_symbol_values(a, b):
    assert pts.lcs_len(arr(a), arr(b)) == R.lcs_len(a, b)
    check_lcs_result(pts.lcs(arr(a), arr(b)), a, b)


def test_symbols_beyond_32_bits():
    # api.md: "Integer symbols must be >= 0" (codes are int64): no upper bound is documented
    a = arr([2**40, 5, 2**40 + 1, 2**62, 5])
    b = arr([5, 2**40 + 1, 2**62, 2**40])
    assert pts.lcs_len(a, b) == 3
    check_lcs_result(pts.lcs(a, b), a.tolist(), b.tolist())
    # symbols equal modulo 2**32 must not be confused
    assert pts.lcs_len(arr([2**32 + 3]), arr([3])) == 0


@settings(max_examples=100, deadline=None)
@given(a=st.text(alphabet="ABCab01é中😀", max_size=40), b=st.text(alphabet="ABCab01é中😀", max_size=40))
def test_strings(a, b):
    assert pts.lcs_len(a, b) == R.lcs_len(a, b)
    got = pts.lcs(a, b)
    assert isinstance(got, str)
    check_lcs_result(got, a, b)


def test_lcs_len_call_forms():
    """Two positional strs take the native fast-call entry; every other form is parsed and
    validated by the full function, with the same results and errors."""
    import inspect
    import pickle

    class Sub(str):
        pass

    want = 2
    assert pts.lcs_len("ABBA", "BAAB") == want
    assert pts.lcs_len(a="ABBA", b="BAAB") == want
    assert pts.lcs_len("ABBA", b="BAAB") == want
    assert pts.lcs_len(Sub("ABBA"), "BAAB") == want
    assert pts.lcs_len([0, 1, 1, 0], np.array([1, 0, 0, 1])) == want
    assert pts.lcs_len("x" * 64, "x" * 200) == 64 and pts.lcs_len("", "") == 0
    with pytest.raises(TypeError, match="missing 1 required positional argument"):
        pts.lcs_len("a")
    with pytest.raises(TypeError, match="takes 2 positional arguments but 3"):
        pts.lcs_len("a", "b", "c")
    with pytest.raises(TypeError, match="unexpected keyword argument 'c'"):
        pts.lcs_len("a", c="b")
    with pytest.raises(TypeError, match="multiple values for argument 'a'"):
        pts.lcs_len("a", a="b")
    for pair in [("\ud800", "a"), ("a", "\ud800")]:
        with pytest.raises(UnicodeEncodeError):
            pts.lcs_len(*pair)
    assert str(inspect.signature(pts.lcs_len)) == "(a, b)"
    assert pickle.loads(pickle.dumps(pts.lcs_len)) is pts.lcs_len
    assert "bit-parallel" in (pts.lcs_len.__doc__ or "")


@settings(max_examples=60, deadline=None)
@given(a=small_seqs(3, 30), seqs=st.lists(small_seqs(3, 30), max_size=6),
       more=st.lists(small_seqs(3, 30), max_size=5))
def test_batches_consistent_with_lcs_len(a, seqs, more):
    many = pts.lcs_many(arr(a), [arr(s) for s in seqs])
    assert isinstance(many, np.ndarray) and many.dtype == np.int64 and many.shape == (len(seqs),)
    np.testing.assert_array_equal(many, [R.lcs_len(a, s) for s in seqs])
    if not seqs or not more:
        return
    m = pts.lcs_matrix([arr(s) for s in seqs], [arr(s) for s in more])
    assert m.dtype == np.int64 and m.shape == (len(seqs), len(more))
    np.testing.assert_array_equal(m, [[R.lcs_len(s, t) for t in more] for s in seqs])
    sq = pts.lcs_matrix([arr(s) for s in seqs])
    assert sq.dtype == np.int64 and sq.shape == (len(seqs), len(seqs))
    np.testing.assert_array_equal(sq, sq.T)
    np.testing.assert_array_equal(np.diag(sq), [len(s) for s in seqs])
    np.testing.assert_array_equal(sq, [[R.lcs_len(s, t) for t in seqs] for s in seqs])


@settings(max_examples=100, deadline=None)
@given(seqs=st.lists(small_seqs(3, 15), min_size=1, max_size=7))
def test_select_reference(seqs):
    idx, scores = pts.select_reference([arr(s) for s in seqs])
    want_idx, want_scores = R.select_reference(seqs)
    assert isinstance(idx, int)
    assert scores.dtype == np.int64 and scores.shape == (len(seqs),)
    np.testing.assert_array_equal(scores, want_scores)
    assert idx == want_idx


@settings(max_examples=100, deadline=None)
@given(ref=small_seqs(4, 30).filter(len), cur=small_seqs(4, 30))
def test_similarity_pts(ref, cur):
    s = pts.similarity_pts(arr(ref), arr(cur))
    assert isinstance(s, float)
    assert s == R.lcs_len(ref, cur) / len(ref)
    assert 0.0 <= s <= 1.0


# ---------------------------------------------------------------------------------------------
# deterministic cases
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("n", [1, 31, 32, 33, 63, 64, 65, 127, 128, 129, 191, 192, 193, 257, 700])
@pytest.mark.parametrize("alphabet", [2, 5, 26])
def test_word_boundaries(n, alphabet):
    rng = np.random.default_rng([n, alphabet])
    a = rng.integers(0, alphabet, n)
    for m in sorted({1, n // 2 + 1, n, n + 1, 2 * n if n < 300 else 150}):
        b = rng.integers(0, alphabet, m)
        want = R.lcs_len(a.tolist(), b.tolist())
        assert pts.lcs_len(a, b) == want
        assert pts.lcs_len(b, a) == want
    b = a.copy()
    b[n // 2] = alphabet  # one substitution with an unseen symbol
    assert pts.lcs_len(a, b) == n - 1
    assert pts.lcs_len(a, a[::-1].copy()) == R.lcs_len(a.tolist(), a[::-1].tolist())


def test_long_sequence_results():
    rng = np.random.default_rng(7)
    a = rng.integers(0, 6, 1000)
    b = np.concatenate([a[:400], rng.integers(0, 6, 50), a[500:]])
    want = R.lcs_len(a.tolist(), b.tolist())
    assert pts.lcs_len(a, b) == want
    check_lcs_result(pts.lcs(a, b), a.tolist(), b.tolist())


def test_known_values():
    assert pts.lcs_len("ABBA", "ABBA") == 4
    assert pts.lcs_len("ABBA", "BAB") == 2
    assert pts.lcs_len("ABCBDAB", "BDCABA") == 4
    assert pts.lcs_len("", "ABC") == 0
    assert pts.lcs_len(arr([]), arr([1, 2])) == 0
    assert pts.lcs_len(arr([]), arr([])) == 0
    assert pts.lcs("", "ABC") == ""
    assert pts.lcs("XYZ", "ABC") == ""
    assert pts.lcs("ABC", "ABC") == "ABC"
    got = pts.lcs(arr([]), arr([3]))
    assert isinstance(got, np.ndarray) and got.dtype == np.int64 and len(got) == 0
    assert pts.lcs_len(arr([1, 2, 3, 4]), arr([2, 4])) == 2
    assert pts.lcs_len(arr([5] * 100), arr([5] * 70)) == 70
    assert pts.similarity_pts(arr([1, 2, 3, 4]), arr([2, 4])) == 0.5
    assert pts.similarity_pts(arr([1, 2]), arr([])) == 0.0
    assert pts.similarity_pts("abcd", "xbxd") == 0.5


def test_select_reference_ties_and_edge_cases():
    idx, scores = pts.select_reference([arr([1, 2, 3])])
    assert idx == 0
    np.testing.assert_array_equal(scores, [0])
    idx, scores = pts.select_reference([arr([1, 2]), arr([1, 2]), arr([1, 2])])
    assert idx == 0
    np.testing.assert_array_equal(scores, [4, 4, 4])
    # index 2 and 3 tie for the best score → the lower index
    seqs = [arr([9, 9]), arr([1]), arr([1, 2, 3]), arr([1, 2, 3])]
    idx, scores = pts.select_reference(seqs)
    np.testing.assert_array_equal(scores, [0, 2, 4, 4])
    assert idx == 2
    # the best is not the first
    seqs = [arr([0]), arr([1, 2, 3]), arr([1, 2, 4]), arr([1, 3])]
    idx, scores = pts.select_reference(seqs)
    np.testing.assert_array_equal(scores, R.select_reference(seqs)[1])
    assert idx == 1
    idx, _ = pts.select_reference([arr([]), arr([])])
    assert idx == 0


def test_batches_with_encoding_codes_and_strings():
    seqs = ["ABBA", "BAB", "", "AAAB"]
    m = pts.lcs_matrix(seqs)
    np.testing.assert_array_equal(m, [[R.lcs_len(s, t) for t in seqs] for s in seqs])
    np.testing.assert_array_equal(pts.lcs_many("ABBA", seqs), [4, 2, 0, 2])
    assert pts.lcs_matrix([arr([1]), arr([2])], []).shape == (2, 0)
    assert pts.lcs_matrix([], [arr([1])]).shape == (0, 1)
    assert pts.lcs_matrix([]).shape == (0, 0)
    assert pts.lcs_matrix([arr([1])], []).dtype == np.int64
    assert pts.lcs_many(arr([1]), []).shape == (0,)
    assert pts.lcs_many(arr([1]), []).dtype == np.int64
    idx, scores = pts.select_reference(seqs)
    assert scores.tolist() == [4, 4, 0, 4]
    assert idx == 0


@pytest.mark.parametrize("kind", ["list", "tuple", "int32", "uint8", "uint64", "strided",
                                  "negative stride", "read-only"])
def test_accepted_symbol_types(kind):
    rng = np.random.default_rng(5)
    a = rng.integers(0, 7, 90)
    b = rng.integers(0, 7, 70)
    conv = {
        "list": lambda v: v.tolist(),
        "tuple": lambda v: tuple(v.tolist()),
        "int32": lambda v: v.astype(np.int32),
        "uint8": lambda v: v.astype(np.uint8),
        "uint64": lambda v: v.astype(np.uint64),
        "strided": lambda v: np.repeat(v, 2)[::2],
        "negative stride": lambda v: v[::-1].copy()[::-1],
        "read-only": lambda v: np.frombuffer(v.tobytes(), dtype=np.int64),
    }[kind]
    want = R.lcs_len(a.tolist(), b.tolist())
    assert pts.lcs_len(conv(a), conv(b)) == want
    check_lcs_result(pts.lcs(conv(a), conv(b)), a.tolist(), b.tolist())
    np.testing.assert_array_equal(pts.lcs_many(conv(a), [conv(b), conv(a)]), [want, 90])
    np.testing.assert_array_equal(pts.lcs_matrix([conv(a)], [conv(b)]), [[want]])
    assert pts.similarity_pts(conv(a), conv(b)) == want / 90


def test_lcs_matrix_of_int64_codes_names_the_array_with_a_negative_symbol() -> None:
    # int64 code arrays take a vectorised validation path; a bad one must still be named
    good = np.array([1, 2, 3], dtype=np.int64)
    with pytest.raises(ValueError, match=r"seqs_b\[1\]: symbols must be >= 0"):
        pts.lcs_matrix([good], [good, np.array([4, -1], dtype=np.int64)])
    enc_like = type("Enc", (), {"codes": good})()
    assert pts.lcs_matrix([enc_like, good[::-1]], [good]).tolist() == [[3], [1]]
