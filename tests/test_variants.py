"""Representation variants (pts.variants): the paper's unchanged, ``robust`` against small references."""

from __future__ import annotations

import numpy as np
import pytest

import pts
from pts import variants


def lcs_timed_reference(a, ta, b, tb, tol):
    """Textbook O(nm) DP of the time-aware LCS."""
    L = np.zeros((len(a) + 1, len(b) + 1), int)
    for i in range(len(a)):
        for j in range(len(b)):
            if a[i] == b[j] and abs(ta[i] - tb[j]) <= tol:
                L[i + 1, j + 1] = L[i, j] + 1
            else:
                L[i + 1, j + 1] = max(L[i, j + 1], L[i + 1, j])
    return int(L[-1, -1])


def test_time_aware_lcs_matches_the_reference():
    rng = np.random.default_rng(0)
    for _ in range(200):
        na, nb = rng.integers(0, 15, 2)
        a, b = rng.integers(0, 4, na), rng.integers(0, 4, nb)
        ta, tb = np.sort(rng.random(na)), np.sort(rng.random(nb))
        tol = float(rng.choice([0.0, 0.1, 0.3, np.inf]))
        assert pts._core.lcs_len_timed(a, ta, b, tb, tol) == lcs_timed_reference(a, ta, b, tb, tol)
    m = pts._core.lcs_timed_matrix([(a, ta), (b, tb)], [(b, tb)], 0.2)
    assert m.shape == (2, 1) and m[1, 0] == lcs_timed_reference(b, tb, b, tb, 0.2)
    with pytest.raises(ValueError):
        pts._core.lcs_len_timed(a, ta[:-1] if na else np.ones(1), b, tb, 0.1)
    with pytest.raises(ValueError):
        pts._core.lcs_len_timed(a, ta, b, tb, -0.1)


def test_paper_variant_is_the_paper_encoding_bit_for_bit():
    rng = np.random.default_rng(1)
    x = np.cumsum(rng.normal(size=(400, 2)), axis=0)
    specs = [pts.SensorSpec("A", 10, 10), pts.SensorSpec("B", 8, 4)]
    a, b = pts.encode(x, specs), pts.encode(x, specs, variant="paper")
    assert np.array_equal(a.codes, b.codes) and np.array_equal(a.scores, b.scores)
    assert pts.similarity(a, b) == pts.similarity_pts(a.codes, b.codes) == 1.0
    with pytest.raises(TypeError, match="needs specs"):
        pts.encode(x)


def test_robust_symbols_say_which_channel_and_which_way():
    rng = np.random.default_rng(2)
    x = rng.normal(size=(900, 2))
    x[300:, 0] += 3.0
    x[600:, 1] -= 3.0
    enc = pts.encode(x, variant="recommended", channel_names=("hip", "knee"))
    names = [enc.symbols[c] for c in enc.codes]
    assert names[0] in ("hipn", "kneen") and "hip+" in names and "knee-" in names
    assert names.index("hip+") < names.index("knee-")
    assert enc.symbols[:6] == ("hip+", "hip-", "hip~", "hipn", "hipw", "hips")


def test_change_kinds_and_states_match_their_definitions():
    x = np.r_[np.zeros(50), np.ones(50) * 2, np.ones(50) * 2.05]
    x = x + np.tile([0.3, -0.3], 75)
    kinds = variants.change_kinds(x, np.array([50, 100]))
    assert kinds.tolist() == [0, 2]  # a rise; then 0.05 against a pooled sd of 0.3: "~"
    smooth = np.sin(np.linspace(0, 3, 200))
    noisy = np.tile([1.0, -1.0], 100)
    assert variants.segment_states(np.r_[smooth, noisy], np.array([200])).tolist() == [2, 0]


def test_robust_similarity_is_symmetric_tolerant_in_time_and_its_reference_the_medoid():
    rng = np.random.default_rng(3)
    encs = []
    for shift in (0, 10, 20, 250):
        x = rng.normal(size=(600, 1))
        x[200 + shift:] += 3.0
        encs.append(pts.encode(x, variant="robust"))
    s01 = pts.similarity(encs[0], encs[1], variant="robust")
    assert s01 == pts.similarity(encs[1], encs[0], variant="robust") == 1.0
    assert pts.similarity(encs[0], encs[3], variant="robust") < 1.0  # 250 samples = 0.42 of the motion
    i, sums = variants.select_reference(encs, variant="robust")
    assert i in (0, 1, 2) and sums.shape == (4,)
    m = variants.similarity_matrix(encs, encs, variant="robust")
    assert np.allclose(m, m.T) and np.allclose(np.diag(m), 1.0)
    with pytest.raises(ValueError, match="unknown variant"):
        pts.similarity(encs[0], encs[1], variant="nope")


def test_same_channel_changes_close_in_time_are_one_burst():
    groups = variants.merge_bursts(np.array([10, 30, 40, 300, 320, 900]), 1000)  # gap 50 samples
    assert [g.tolist() for g in groups] == [[10, 30, 40], [300, 320], [900]]
    rng = np.random.default_rng(5)
    x = rng.normal(scale=0.2, size=(1000, 1))
    for k, start in enumerate(range(200, 400, 40)):  # a train of pulls: up, down, up, ...
        x[start:start + 20, 0] += 3.0 if k % 2 == 0 else -3.0
    enc = pts.encode(x, variant="robust")
    assert len(enc) <= 4, enc.string  # the train is one change (and its segment), not ten
