"""Roll-and-rise analysis on tiny synthetic inputs (no simulator): Fig. 12(c), Table IV,
random transition strings, report files."""

from __future__ import annotations

import json

import numpy as np
import pytest

import pts
from pts.experiments.rar import analysis as ra
from pts.experiments.rar import report as rar_report
from pts.experiments.demonstration import from_recordings

SPECS = [pts.SensorSpec("A", 8, 8, channel="a"), pts.SensorSpec("B", 8, 8, channel="b")]


def _motion(n: int, shift: int, amp: float, seed: int, bumps: int = 1) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(n)
    # one step up and half back per bump, 60 samples apart (more bumps: more transitions)
    a = sum(amp * ((t > 30 + shift + 60 * k) & (t <= 60 + shift + 60 * k)) for k in range(bumps))
    b = amp * np.clip((t - 50 - shift) / 15, 0, 1)
    return np.column_stack([a, b]) + 0.01 * rng.standard_normal((n, 2))


@pytest.fixture(scope="module")
def demo():
    return from_recordings([_motion(160, s, 1.0, s) for s in (0, 4, 8)], SPECS)


def test_fig12c_groups_boundary_and_inside(demo) -> None:
    far = [_motion(400, 0, 5.0, 9, bumps=5)]
    near = [_motion(160, 2, 1.0, 11)]
    f = ra.fig12c(demo, {"near": near, "far": far})
    assert set(f["groups"]) == {"TS", "near", "far"}
    assert len(f["groups"]["TS"]["PTS"]) == 2  # the reference is excluded
    for m in ra.MEASURES:
        assert f["boundary"][m] == min(f["groups"]["TS"][m])
        assert all(0.0 <= v <= 1.0 for g in f["groups"].values() for v in g[m])
    assert f["inside"]["far"]["ED"] == 0.0 and f["inside"]["far"]["TW"] == 0.0
    assert f["groups"]["far"]["length"][0] > f["groups"]["near"]["length"][0]
    assert f["reference_length"] == demo.reference_codes.size


def test_table_iv_stats_next_to_paper() -> None:
    t4 = ra.table_iv({"TS": [30, 34], "RAR": [40, 44, 48], "X": []})
    assert t4["RAR"]["mean"] == pytest.approx(44.0) and t4["RAR"]["var"] == pytest.approx(16.0)
    assert t4["RAR"]["std"] == pytest.approx(4.0) and t4["RAR"]["paper_mean"] == 45.67
    assert t4["TS"]["paper_mean"] == 35.39 and t4["X"]["n"] == 0 and t4["X"]["paper_mean"] is None
    assert ra.length_stats([7])["var"] == 0.0


def test_random_strings_grow_more_similar_with_length() -> None:
    ref = np.random.default_rng(0).integers(0, 11, 30)
    lengths = [0, 5, 10, 20, 40, 80, 160, 320]
    r = ra.random_sequence_similarity(ref, lengths, n_symbols=11, per_length=60, seed=1)
    mu = np.asarray(r["mean"])
    assert r["lengths"] == lengths and mu[0] == 0.0
    assert np.all(np.diff(mu) > -0.02)  # monotone up to sampling noise
    assert mu[-1] > 0.85 and mu[-1] > 3 * mu[2]
    assert all(lo <= m <= hi for lo, m, hi in zip(r["min"], r["mean"], r["max"]))
    again = ra.random_sequence_similarity(ref, lengths, n_symbols=11, per_length=60, seed=1)
    assert again == r  # seeded


def test_random_strings_respect_weights_and_validate() -> None:
    ref = np.array([0, 0, 1, 1, 0], dtype=np.int64)
    only_two = ra.random_sequence_similarity(ref, [50], n_symbols=3, per_length=10, weights=np.array([0, 0, 1.0]))
    assert only_two["mean"] == [0.0]  # symbol 2 never occurs in the reference
    all_zero = ra.random_sequence_similarity(ref, [50], n_symbols=3, per_length=10, weights=np.array([1.0, 0, 0]))
    assert all_zero["mean"] == [pytest.approx(3 / 5)]
    with pytest.raises(ValueError, match="empty"):
        ra.random_sequence_similarity(np.array([], dtype=np.int64), [3], n_symbols=3)
    with pytest.raises(ValueError, match="lengths"):
        ra.random_sequence_similarity(ref, [-1], n_symbols=3)


def test_symbol_frequencies() -> None:
    f = ra.symbol_frequencies([np.array([0, 1, 1]), np.array([1])], 3)
    assert f.tolist() == [0.25, 0.75, 0.0]
    assert ra.symbol_frequencies([], 4).tolist() == [0.25] * 4


def test_length_matched_and_report_files(demo, tmp_path) -> None:
    f = ra.fig12c(demo, {"RAR": [_motion(300, 0, 2.0, 3, bumps=3)]})
    n = len(demo.specs)
    mixes = {"RAR": np.full(n, 1.0 / n)}
    rows = ra.length_matched(f, demo.reference_codes, mixes, n_symbols=n, per_length=20)
    assert [r["group"] for r in rows] == ["TS", "TS", "RAR"]
    assert all(0.0 <= r["random_uniform"] <= 1.0 for r in rows)
    t4 = ra.table_iv({"TS": [len(e) for e in demo.encodings], "RAR": [int(x) for x in f["groups"]["RAR"]["length"]]})
    rnd = {"uniform": ra.random_sequence_similarity(demo.reference_codes, [0, 5, 10], n_symbols=n, per_length=5)}
    results = {"params": {"seed": 0}, "fig12c": f, "table_iv": t4, "random": rnd, "length_matched": rows,
               "trials": {"n": 1, "successful": 1, "lean_deg": [25.0]}, "notes": ["- a note"]}
    (tmp_path / "report.md").write_text("# Sit-up\n\nbody\n")
    rar_report.write_tables(tmp_path, f, t4, rnd)
    rar_report.write_report(tmp_path, results, [])
    rar_report.write_report(tmp_path, results, [])  # twice: the section is replaced, not repeated
    rep = (tmp_path / "report.md").read_text()
    assert rep.startswith("# Sit-up") and rep.count(rar_report.BEGIN) == 1 and "- a note" in rep
    assert (tmp_path / "rar.md").read_text().startswith("# Roll-and-rise")
    lines = (tmp_path / "rar_fig12c.csv").read_text().splitlines()
    assert lines[0] == "measure,motion,index,similarity,pts_length" and len(lines) == 1 + 3 * 3
    assert "| RAR |" in (tmp_path / "rar_table_iv.md").read_text()
    assert len((tmp_path / "rar_random.csv").read_text().splitlines()) == 4
    assert json.loads((tmp_path / "rar_results.json").read_text())["trials"]["n"] == 1


def test_length_only_model_grows_with_length() -> None:
    m = ra.length_only_model(10, [5, 10, 40], n_symbols=4, n_refs=4, per_length=10, seed=0)
    assert m["n_ref"] == 10 and m["lengths"] == [5, 10, 40]
    assert m["mean"][0] < m["mean"][1] < m["mean"][2] <= 1.0
    with pytest.raises(ValueError, match="n_ref"):
        ra.length_only_model(0, [3], n_symbols=4)
