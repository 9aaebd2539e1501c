"""LCS lengths through every input form the native readers take, against a plain DP.

Covers the multi-word kernels (lengths around word boundaries, 1,000 and 10,000 symbols), the
compact-alphabet tables (small, wide and huge alphabets, symbols beyond 2**32), the native
reading of strs, bytes, numpy arrays of every integer dtype, lists, tuples and Encodings, the
errors of the reference reader (pts._validate.as_symbols), lcs_matrix on lists of each form, and
the same results on every instruction-set path (PTS_SIMD).
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import pts


def dp_len(a, b) -> int:
    """|LCS| by the textbook DP, one numpy row at a time (cur = running max of
    max(prev, shifted prev + match))."""
    a = np.asarray([ord(c) for c in a] if isinstance(a, str) else a, dtype=np.int64)
    b = np.asarray([ord(c) for c in b] if isinstance(b, str) else b, dtype=np.int64)
    prev = np.zeros(b.size + 1, dtype=np.int64)
    for x in a:
        t = np.maximum(prev[1:], prev[:-1] + (b == x))
        prev = np.concatenate(([0], np.maximum.accumulate(t)))
    return int(prev[-1])


LENGTHS = [1, 31, 63, 64, 65, 127, 128, 129, 200, 256, 383, 384, 385, 511, 512, 513, 700, 1000, 1025]


@pytest.mark.parametrize("n", LENGTHS)
@pytest.mark.parametrize("alphabet", [2, 11, 30, 95, 300, 70_000])
def test_lengths_equal_the_dp(n: int, alphabet: int) -> None:
    rng = np.random.default_rng([n, alphabet])
    a = rng.integers(0, alphabet, n)
    for m in sorted({max(1, n // 3), n, n + 17}):
        b = rng.integers(0, alphabet, m)
        want = dp_len(a, b)
        assert pts.lcs_len(a, b) == want
        assert pts.lcs_len(b, a) == want
        if alphabet <= 95:
            sa = "".join(chr(32 + int(c)) for c in a)
            sb = "".join(chr(32 + int(c)) for c in b)
            assert pts.lcs_len(sa, sb) == want
            assert pts.lcs_len(sb, sa) == want
    # shared prefix and suffix (matched before the bit-parallel pass)
    b = np.concatenate([a[: n // 3], rng.integers(0, alphabet, 5), a[n // 2 :]])
    assert pts.lcs_len(a, b) == dp_len(a, b)


def test_ten_thousand_symbols() -> None:
    rng = np.random.default_rng(10_000)
    a = rng.integers(0, 20, 10_000)
    b = rng.integers(0, 20, 9_500)
    want = dp_len(a, b)
    assert pts.lcs_len(a, b) == want
    sa = "".join(chr(65 + int(c)) for c in a)
    sb = "".join(chr(65 + int(c)) for c in b)
    assert pts.lcs_len(sa, sb) == want
    assert pts.lcs_matrix([a, b], [b]).tolist() == [[want], [b.size]]


@pytest.mark.parametrize("n", [10, 64, 65, 300, 1000])
def test_unicode_strings(n: int) -> None:
    rng = np.random.default_rng(n)
    alphabet = "aé中😀bΩ€c"
    a = "".join(rng.choice(list(alphabet), n))
    b = "".join(rng.choice(list(alphabet + "xyz"), n + 5))
    want = dp_len(a, b)
    assert pts.lcs_len(a, b) == want
    ascii_a = "".join(rng.choice(list("abcxyz"), n))
    assert pts.lcs_len(ascii_a, b) == dp_len(ascii_a, b)  # ASCII against multi-byte text
    assert pts.lcs_len(b, ascii_a) == dp_len(ascii_a, b)
    assert pts.lcs_len(a, [ord(c) for c in b]) == want  # a str against code points
    assert pts.lcs_matrix([a, ascii_a], [b]).tolist() == [[want], [dp_len(ascii_a, b)]]


DTYPES = [np.int64, np.int32, np.int16, np.int8, np.uint64, np.uint32, np.uint16, np.uint8]


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("n", [20, 100, 700])
def test_every_integer_dtype(dtype, n: int) -> None:
    rng = np.random.default_rng(n)
    top = min(np.iinfo(dtype).max, 5000)
    a = rng.integers(0, top, n).astype(dtype)
    b = rng.integers(0, top, n + 3).astype(dtype)
    a[::4] = 3  # some matches whatever the range
    b[::5] = 3
    want = dp_len(a.astype(np.int64), b.astype(np.int64))
    assert pts.lcs_len(a, b) == want
    assert pts.lcs_len(a, b.astype(np.int64)) == want  # mixed dtypes
    assert pts.lcs_len(a[::-1].copy()[::-1], b) == want  # strided views
    big = np.repeat(a, 2)[::2]
    assert not big.flags.c_contiguous and pts.lcs_len(big, b) == want
    m = pts.lcs_matrix([a, b], [b, a])
    assert m.tolist() == [[want, n], [n + 3, want]]


def test_lists_tuples_bytes_and_encodings() -> None:
    rng = np.random.default_rng(1)
    a = rng.integers(0, 9, 150)
    b = rng.integers(0, 9, 120)
    want = dp_len(a, b)
    enc_a = type("Enc", (), {"codes": a})()
    forms = [a, a.tolist(), tuple(a.tolist()), bytes(a.astype(np.uint8)), enc_a]
    for fa in forms:
        for fb in [b, b.tolist(), tuple(b.tolist()), bytes(b.astype(np.uint8))]:
            assert pts.lcs_len(fa, fb) == want
    m = pts.lcs_matrix(forms, [b.tolist()])
    assert m.ravel().tolist() == [want] * len(forms)
    # a real Encoding
    x = np.cumsum(np.random.default_rng(2).normal(size=(400, 3)), axis=0)
    specs = [pts.SensorSpec(symbol=s, n_r=8, n_c=8) for s in "ABC"]
    e = pts.encode(x, specs)
    assert pts.lcs_len(e, e) == len(e) and pts.lcs_len(e, str(e)) == 0  # codes vs letters
    assert pts.lcs_len(e, e.codes.tolist()) == len(e)
    assert pts.lcs_matrix([e, e.codes]).tolist() == [[len(e)] * 2] * 2
    # numpy scalars and bools in a list take the reference reader (same rules as before)
    assert pts.lcs_len([np.int64(1), 2, 3], [1, 3]) == 2
    assert pts.lcs_len([True, 1, 2], [1, 2]) == 2  # numpy reads [True, 1, 2] as ints


def test_small_int_lists_read_in_one_pass() -> None:
    """Lists and tuples of ints 0..255 are read by address of the cached small ints; ints of
    the same value that are not the cached objects, values at and past 255, negative values,
    bools and other item types must give the same lengths (or the same errors)."""
    rng = np.random.default_rng(5)
    for n, m in [(1, 1), (10, 7), (64, 64), (65, 100), (300, 500), (600, 600)]:
        a = rng.integers(0, 256, n).tolist()
        b = rng.integers(0, 256, m).tolist()
        want = dp_len(a, b)
        assert pts.lcs_len(a, b) == want
        assert pts.lcs_len(tuple(a), b) == want
        assert pts.lcs_len(a, tuple(b)) == want
        # equal ints that are fresh objects (not the interpreter's cached small ints)
        fresh = [int.from_bytes(bytes([v, 0]), "little") for v in a]
        assert pts.lcs_len(fresh, b) == want
        big = [v + 1000 for v in a]
        assert pts.lcs_len(big, [v + 1000 for v in b]) == want
        assert pts.lcs_len(a + [255, 256], b + [256, 255]) == dp_len(a + [255, 256], b + [256, 255])
    assert pts.lcs_len([], []) == 0 and pts.lcs_len([], [1, 2]) == 0
    assert pts.lcs_len([0, 255, 0], [255, 0]) == 2
    with pytest.raises(TypeError):
        pts.lcs_len([1, 2, 2**70], [2, 3])  # beyond int64: the reference reader's error
    assert pts.lcs_len([False, 1, 2], [0, 2]) == 2
    with pytest.raises(ValueError):
        pts.lcs_len([1, -1, 2], [1, 2])
    with pytest.raises((TypeError, ValueError)):
        pts.lcs_len([1, 2.5], [1, 2])


def test_wide_symbols_are_remapped_jointly() -> None:
    a = [2**40, 5, 2**40 + 1, 2**62, 5]
    b = [5, 2**40 + 1, 2**62, 2**40]
    assert pts.lcs_len(a, b) == 3
    assert pts.lcs_len(np.array(a, dtype=np.uint64), np.array(b)) == 3
    assert pts.lcs_len([2**32 + 3], [3]) == 0
    assert pts.lcs_len(np.array([2**32 - 1, 7], dtype=np.uint32), [7, 2**32 - 1]) == 1
    m = pts.lcs_matrix([a, [5, 5]], [b, np.array([5], dtype=np.uint8)])
    assert m.tolist() == [[3, 1], [1, 1]]


def test_large_alphabet_matrix() -> None:
    # more distinct symbols than the interleaved tables hold: rows one by one
    rng = np.random.default_rng(3)
    A = [rng.integers(0, 5000, int(rng.integers(0, 200))) for _ in range(12)]
    B = [rng.integers(0, 5000, int(rng.integers(0, 200))) for _ in range(7)]
    A[0][:] = 17
    B[0][:3] = 17
    want = [[dp_len(x, y) for y in B] for x in A]
    assert pts.lcs_matrix(A, B).tolist() == want


@pytest.mark.parametrize("threads", [1, 2])
def test_matrix_of_every_form_and_length(threads: int) -> None:
    rng = np.random.default_rng(4)
    lens = [0, 1, 10, 63, 64, 65, 127, 128, 129, 190, 300, 513, 1030, 1100]
    codes = [rng.integers(0, 13, n) for n in lens for _ in range(2)]
    want = np.array([[dp_len(x, y) for y in codes] for x in codes])
    strs = ["".join(chr(97 + int(c)) for c in s) for s in codes]
    lists = [s.tolist() for s in codes]
    for form in (codes, strs, lists, [s.astype(np.int32) for s in codes]):
        np.testing.assert_array_equal(pts.lcs_matrix(form, threads=threads), want)
        np.testing.assert_array_equal(pts.lcs_matrix(form, form, threads=threads), want)
    points = [[ord(ch) for ch in s] for s in strs]
    np.testing.assert_array_equal(pts.lcs_matrix(tuple(strs), iter(points), threads=threads), want)
    # enough pairs for several threads, rows of mixed lengths
    big = [rng.integers(0, 7, int(rng.integers(1, 400))) for _ in range(130)]
    got = pts.lcs_matrix(big[:110], big[100:], threads=threads)
    for i in range(0, 110, 13):
        for j in range(0, 30, 7):
            assert got[i, j] == dp_len(big[i], big[100 + j])


def test_matrix_inputs() -> None:
    m = np.arange(12).reshape(3, 4) % 3  # a 2-D array: its rows
    assert pts.lcs_matrix(m).tolist() == [[dp_len(x, y) for y in m] for x in m]
    assert pts.lcs_matrix([], []).shape == (0, 0)
    assert pts.lcs_matrix(["ab"], []).shape == (1, 0) and pts.lcs_matrix([], ["ab"]).shape == (0, 1)
    assert pts.lcs_matrix([b"abc", "abc"]).tolist() == [[3, 3], [3, 3]]


GOOD = np.array([1, 2, 3])


@pytest.mark.parametrize("bad, err, match", [
    ([1, -2, 3], ValueError, r"a: symbols must be >= 0, got -2"),
    (np.array([4, -7, -1], dtype=np.int32), ValueError, r"a: symbols must be >= 0, got -7"),
    (np.array([1.5]), TypeError, "must be a str or an integer array, got dtype float64"),
    ([1.0, 2.0], TypeError, "got dtype float64"),
    ([True, False], TypeError, "got dtype bool"),
    (np.zeros((2, 2), dtype=np.int64), ValueError, r"a must be 1-D, got shape \(2, 2\)"),
    (np.array([2**64 - 1], dtype=np.uint64), ValueError, r"a: symbols must be < 2\*\*32"),
    ([2**70], TypeError, "got dtype object"),
    (None, TypeError, "must be a str or an integer array"),
    ([[1, 2], [3]], ValueError, "could not|inhomogeneous|setting an array"),
])
def test_errors_of_the_reference_reader(bad, err, match) -> None:
    with pytest.raises(err, match=match):
        pts.lcs_len(bad, GOOD)
    with pytest.raises(err, match=match.replace("a: ", "b: ").replace("a must", "b must")):
        pts.lcs_len(GOOD, bad)


def test_matrix_errors_name_the_item() -> None:
    with pytest.raises(ValueError, match=r"seqs_b\[1\]: symbols must be >= 0, got -1"):
        pts.lcs_matrix([GOOD], [GOOD, [4, -1]])
    with pytest.raises(ValueError, match=r"seqs_a\[0\]: symbols must be >= 0"):
        pts.lcs_matrix([np.array([-3], dtype=np.int8)])
    with pytest.raises(TypeError, match=r"seqs_a\[1\] must be a str or an integer array"):
        pts.lcs_matrix(["ab", 2.5])
    with pytest.raises(TypeError, match="seqs_a must be a sequence of sequences"):
        pts.lcs_matrix("abc")
    with pytest.raises(TypeError, match="seqs_b must be a sequence of sequences"):
        pts.lcs_matrix(["abc"], 5)
    with pytest.raises(ValueError, match="threads must be >= 1"):
        pts.lcs_matrix(["abc"], threads=0)


PROBE = r"""
import hashlib, numpy as np, pts
rng = np.random.default_rng(9)
h = hashlib.sha256()
lens = [5, 64, 65, 130, 256, 300, 500, 700, 1000, 1500, 4000]
seqs = [rng.integers(0, a, n) for n in lens for a in (4, 30, 3000)]
for s in seqs:
    for t in seqs[::5]:
        h.update(int(pts.lcs_len(s, t)).to_bytes(4, "little"))
strs = ["".join(chr(65 + int(c) % 50) for c in s) for s in seqs]
for s in strs:
    for t in strs[::4]:
        h.update(int(pts.lcs_len(s, t)).to_bytes(4, "little"))
h.update(pts.lcs_matrix(seqs, seqs[::2], threads=1).tobytes())
h.update(pts.lcs_matrix(strs, threads=2).tobytes())
print(pts.simd_path(), h.hexdigest())
"""


def test_every_simd_path_gives_the_same_lengths() -> None:
    env = {**os.environ, "PYTHONPATH": str(Path(pts.__file__).parents[1])}
    digests = {}
    order = ["portable", "avx2", "avx512"]
    best = pts.cpu.simd_detected()
    for setting in [None, *order[: order.index(best) + 1]]:
        e = dict(env)
        e.pop("PTS_SIMD", None)
        if setting:
            e["PTS_SIMD"] = setting
        out = subprocess.run([sys.executable, "-c", PROBE], env=e, capture_output=True, text=True, timeout=300)
        assert out.returncode == 0, out.stderr
        path, digest = out.stdout.split()
        assert path == (setting or best)
        digests[setting] = digest
    assert len(set(digests.values())) == 1, digests
    assert hashlib.sha256  # the probe's digest covers lcs_len and lcs_matrix results


def test_threads_give_the_serial_matrix() -> None:
    # enough work to split (about 1 ms): shares of unequal rows on each thread
    rng = np.random.default_rng(6)
    seqs = [rng.integers(0, 5, int(rng.integers(0, 600))) for _ in range(200)]
    strs = ["".join(chr(65 + int(c)) for c in s) for s in seqs]
    serial = pts.lcs_matrix(seqs, threads=1)
    for threads in (2, 3, None):
        np.testing.assert_array_equal(pts.lcs_matrix(seqs, threads=threads), serial)
        np.testing.assert_array_equal(pts.lcs_matrix(strs, threads=threads), serial)
    assert serial[7, 11] == dp_len(seqs[7], seqs[11])
