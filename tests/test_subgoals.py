"""MLCS of k sequences (against brute force) and the sub-goals of many recordings."""

from __future__ import annotations

import itertools
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import pts
from pts.cli import main
from pts.demo import example_recordings, example_specs


def is_subsequence(sub: list[int], seq: list[int]) -> bool:
    it = iter(seq)
    return all(any(c == d for d in it) for c in sub)


def brute_mlcs_len(seqs: list[list[int]]) -> int:
    short = min(seqs, key=len)
    for n in range(len(short), 0, -1):
        for idx in itertools.combinations(range(len(short)), n):
            sub = [short[i] for i in idx]
            if all(is_subsequence(sub, s) for s in seqs):
                return n
    return 0


seq = st.lists(st.integers(0, 3), min_size=0, max_size=9)


@settings(max_examples=150, deadline=None)
@given(seqs=st.lists(seq, min_size=1, max_size=5))
def test_mlcs_is_a_longest_common_subsequence(seqs: list[list[int]]) -> None:
    m = pts.mlcs(seqs)
    assert m.exact
    assert len(m) == brute_mlcs_len(seqs)
    codes = m.codes.tolist()
    for i, s in enumerate(seqs):
        assert is_subsequence(codes, s)
        if codes:
            assert [s[p] for p in m.positions[:, i]] == codes
            assert np.all(np.diff(m.positions[:, i]) > 0)


def test_mlcs_of_two_is_the_lcs_and_big_inputs_are_fast_and_exact() -> None:
    rng = np.random.default_rng(0)
    a, b = rng.integers(0, 11, 50), rng.integers(0, 11, 50)
    assert len(pts.mlcs([a, b])) == pts.lcs_len(a, b)
    ten = [rng.integers(0, 11, 50) for _ in range(10)]
    m = pts.mlcs(ten)
    assert m.exact and m.positions.shape == (len(m), 10)
    beam = pts.mlcs(ten, max_front=1)
    assert len(beam) <= len(m)
    assert all(is_subsequence(beam.codes.tolist(), s.tolist()) for s in ten)


def test_mlcs_rejects_bad_input() -> None:
    with pytest.raises(ValueError, match="at least one"):
        pts.mlcs([])
    with pytest.raises(ValueError, match=">= 0"):
        pts.mlcs([[1, -2]])
    with pytest.raises(ValueError, match="max_front"):
        pts.mlcs([[1, 2]], max_front=0)
    with pytest.raises(TypeError):
        pts.mlcs([[1.5, 2.0]])


def demo_motions() -> list[np.ndarray]:
    out = []
    for seed in range(3):
        ref, copy = example_recordings(seed)
        out += [ref, copy]
    return out


def test_subgoals_of_warped_copies_keep_the_common_transitions() -> None:
    motions = demo_motions()
    specs = example_specs()
    sg = pts.subgoals(motions, specs, rate_hz=200.0)
    encs = [pts.encode(m, specs) for m in motions]
    assert sg.exact and len(sg.codes) >= 3
    assert len(sg.codes) <= min(len(e) for e in encs)
    for e in encs:
        assert pts.lcs_len(sg.codes, e.codes) == len(sg.codes)  # common to every motion
    assert sg.times_s.shape == (len(sg.codes), len(motions))
    assert np.all(np.diff(sg.mean_time_s) >= 0)  # sub-goals in time order
    assert sg.names[0].startswith("sensor ")
    assert set(sg.string) <= set("ABCD")


def test_pts_subgoals_command(tmp_path, capsys: pytest.CaptureFixture[str]) -> None:
    paths = []
    for i, m in enumerate(demo_motions()):
        rec = pts.Recording(m, rate_hz=200.0, channel_names=("A", "B", "C", "D"))
        p = tmp_path / f"t{i}.csv"
        pts.io.save(rec, p)
        paths.append(str(p))
    assert main(["subgoals", *paths, "--json", "-q"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["exact"] is True and len(out["steps"]) >= 3
    assert all(s["mean_time_s"] >= 0 for s in out["steps"])
