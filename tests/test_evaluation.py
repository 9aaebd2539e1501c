"""pts.evaluation: every metric on a hand-computed case, the protocols, the methods, evaluate()."""

from __future__ import annotations

import sys
import types
from collections.abc import Sequence
from typing import Any

import numpy as np
import pytest

import pts
from pts import evaluation as ev
from pts.evaluation import metrics
from pts.evaluation.protocol import Fold, folds, needed_pairs
from pts.evaluation.pts_methods import variants_available

try:
    from .dev_data import require
except ImportError:
    from dev_data import require

# The hand-computed case: recordings 0-3 train, 4-6 test; S[ref, cur].
LABELS = ["A", "A", "B", "B", "A", "B", "A"]
CONDITIONS = ["TS", "TS", "TS", "TS", "SS", "TS", "SS"]
FOLD = [Fold(np.array([0, 1, 2, 3]), np.array([4, 5, 6]))]
REFS = [{"A": 0, "B": 2}]


def _S() -> np.ndarray:
    S = np.full((7, 7), np.nan)
    S[:4, 4] = [0.9, 0.2, 0.5, 0.1]
    S[:4, 5] = [0.3, 0.3, 0.3, 0.8]
    S[:4, 6] = [0.5, 0.1, 0.7, 0.2]
    S[0, 1] = S[1, 0] = 0.6  # class A's training pair
    S[2, 3] = S[3, 2] = 0.4  # class B's
    S[0, 2] = S[2, 0] = S[0, 3] = S[3, 0] = S[1, 2] = S[2, 1] = S[1, 3] = S[3, 1] = 0.0
    return S


def test_ref_accuracy_counts_ties_as_a_fraction() -> None:
    # item 4: A 0.9 > B 0.5, right; item 5: A 0.3 = B 0.3, half; item 6: A 0.5 < B 0.7, wrong.
    assert metrics.ref_accuracy(_S(), LABELS, FOLD, REFS) == pytest.approx(1.5 / 3)
    # A class without a reference cannot be answered: its items count as wrong.
    assert metrics.ref_accuracy(_S(), LABELS, FOLD, [{"B": 2}]) == pytest.approx(1 / 3)


def test_nn_accuracy() -> None:
    # item 4: nearest 0 (A), right; 5: nearest 3 (B), right; 6: nearest 2 (B), wrong.
    assert metrics.nn_accuracy(_S(), LABELS, FOLD) == pytest.approx(2 / 3)
    tie = _S()
    tie[:4, 4] = [0.9, 0.2, 0.9, 0.9]  # one A and two B equally near: 1/3
    assert metrics.nn_accuracy(tie, LABELS, FOLD) == pytest.approx((1 / 3 + 1 + 0) / 3)


def test_auc_is_mann_whitney_with_ties_half() -> None:
    _, scored = needed_pairs(FOLD)
    # same label: .9 .2 .3 .8 .5 .1, different: .5 .1 .3 .3 .7 .2; pairs won (ties half):
    # .9: 6, .2: 1 + .5, .3: 2 + 1, .8: 6, .5: 4 + .5, .1: .5  -> 21.5 of 36.
    assert metrics.auc(_S(), LABELS, scored) == pytest.approx(21.5 / 36)
    assert metrics.mann_whitney_auc(np.array([1.0, 2.0]), np.array([0.0])) == 1.0
    assert metrics.mann_whitney_auc(np.array([1.0]), np.array([1.0, 1.0])) == 0.5
    assert np.isnan(metrics.mann_whitney_auc(np.array([]), np.array([1.0])))


def test_auc_matches_brute_force() -> None:
    rng = np.random.default_rng(3)
    p, q = rng.integers(0, 5, 40).astype(float), rng.integers(0, 5, 30).astype(float)
    brute = np.mean([(a > b) + 0.5 * (a == b) for a in p for b in q])
    assert metrics.mann_whitney_auc(p, q) == pytest.approx(brute)


def test_boundary_inside_per_condition() -> None:
    S = _S()
    # Boundaries: A = S[0, 1] = 0.6, B = S[2, 3] = 0.4.
    assert metrics.boundaries(S, LABELS, [0, 1, 2, 3], REFS[0]) == {"A": 0.6, "B": 0.4}
    # SS: item 4 (A, 0.9 >= 0.6) inside, item 6 (A, 0.5) outside; TS: item 5 (B, 0.3 < 0.4) outside.
    assert metrics.boundary_inside(S, LABELS, FOLD, REFS, CONDITIONS) == {"SS": 0.5, "TS": 0.0}
    # At the boundary is inside (>=); a class with only its reference has no boundary.
    S[2, 5] = 0.4
    assert metrics.boundary_inside(S, LABELS, FOLD, REFS, CONDITIONS)["TS"] == 1.0
    lone = [Fold(np.array([0, 1, 2]), np.array([4, 5, 6]))]
    got = metrics.boundary_inside(S, LABELS, lone, REFS, CONDITIONS)
    assert got["SS"] == 0.5 and np.isnan(got["TS"])


class Table(ev.Method):
    """A method whose representations are indices and whose similarity is a given table."""

    name = "table"

    def __init__(self, S: np.ndarray) -> None:
        self.S = np.nan_to_num(S, nan=0.0)

    def prepare(self, recordings: Sequence[Any]) -> list[int]:
        return [int(r.meta["i"]) for r in recordings]

    def similarity(self, reference: int, current: int) -> float:
        return float(self.S[reference, current])


def _recs(n: int, length: int = 50, channels: int = 2) -> list[pts.Recording]:
    rng = np.random.default_rng(0)
    return [pts.Recording(rng.normal(size=(length, channels)), rate_hz=10.0, meta={"i": i}) for i in range(n)]


def test_evaluate_gives_the_hand_computed_metrics() -> None:
    splits = ["train"] * 4 + ["test"] * 3
    res = ev.evaluate(_recs(7), LABELS, ["g"] * 7, methods=[Table(_S())], protocol="split", splits=splits,
                      conditions=CONDITIONS)
    assert set(res) == {"protocol", "n_recordings", "methods"}
    assert res["protocol"] == "split" and res["n_recordings"] == 7
    m = res["methods"]["table"]
    assert m["ref_accuracy"] == pytest.approx(0.5)  # the medoids are 0 (A, lowest on a tie) and 2 (B)
    assert m["nn_accuracy"] == pytest.approx(2 / 3)
    assert m["auc"] == pytest.approx(21.5 / 36)
    assert m["boundary_inside"] == {"SS": 0.5, "TS": 0.0}
    assert m["seconds_per_comparison"] > 0 and m["seconds_per_encoding"] > 0
    assert "boundary_inside" not in ev.evaluate(_recs(7), LABELS, ["g"] * 7, methods=[Table(_S())],
                                                protocol="split", splits=splits)["methods"]["table"]


def test_folds_and_needed_pairs() -> None:
    fs = folds("logo", ["s2", "s1", "s2", "s1"])
    assert [f.name for f in fs] == ["s1", "s2"]
    assert fs[0].train.tolist() == [0, 2] and fs[0].test.tolist() == [1, 3]
    compared, scored = needed_pairs(fs)
    assert scored == {(0, 1), (0, 3), (2, 1), (2, 3), (1, 0), (1, 2), (3, 0), (3, 2)}  # across groups
    assert compared == scored | {(0, 2), (2, 0), (1, 3), (3, 1)}
    (split,) = folds("split", ["g"] * 3, ["train", "TEST", "train"])
    assert split.train.tolist() == [0, 2] and split.test.tolist() == [1]
    for args, message in [(("logo", ["a", "a"]), "two groups"), (("split", ["a"]), "needs a split"),
                          (("split", ["a", "a"], ["train", "dev"]), "train or test"),
                          (("split", ["a"], ["train"]), "needs train and test"), (("kfold", ["a"]), "unknown protocol")]:
        with pytest.raises(ValueError, match=message):
            folds(*args)  # type: ignore[arg-type]


def test_pts_paper_method_is_the_papers_pts() -> None:
    assert [ev.paper_window(n) for n in (1000, 80, 79, 40, 8)] == [10, 10, 9, 5, 2]
    recs = _recs(3, length=60, channels=3)
    m = ev.get_method("pts_paper")
    assert isinstance(m, ev.PtsPaper)
    reps = m.prepare(recs)
    assert m.n == 7  # 60 // 8
    specs = [pts.SensorSpec(symbol=str(i), channel=i, n_r=7, n_c=7, threshold=0.1) for i in range(3)]
    for r, rep in zip(recs, reps):
        np.testing.assert_array_equal(rep, pts.encode(r.data, specs).codes)
    assert m.similarity(reps[0], reps[1]) == pts.similarity_pts(reps[0], reps[1])
    assert m.similarity(np.array([], dtype=np.int64), reps[1]) == 0.0
    assert m.select_reference(reps) == pts.select_reference(reps)[0]
    assert ev.PtsPaper(n=10).specs(2)[1].n_r == 10


def test_ed_and_dtw_work_on_z_scored_channels() -> None:
    a, b = _recs(2, length=30, channels=2)
    za, zb = ev.zscore(a.data), ev.zscore(b.data)
    np.testing.assert_allclose(za.mean(axis=0), 0, atol=1e-12)
    np.testing.assert_allclose(za.std(axis=0), 1)
    np.testing.assert_array_equal(ev.zscore(np.ones((5, 1))), np.zeros((5, 1)))
    ed, dtw = ev.get_method("ed"), ev.get_method("dtw")
    (ra, rb) = ed.prepare([a, b])
    assert ed.similarity(ra, rb) == pytest.approx(pts.similarity_ed(za, zb))
    # An offset and a gain change nothing after z-scoring.
    moved = pts.Recording(3 * a.data + 5, rate_hz=10.0)
    assert dtw.similarity(*dtw.prepare([a, moved])) == pytest.approx(0.0, abs=1e-9)
    want = -(pts.dtw(za[:, 0], zb[:, 0]) + pts.dtw(za[:, 1], zb[:, 1]))
    assert dtw.similarity(*dtw.prepare([a, b])) == pytest.approx(want)
    assert dtw.select_reference(dtw.prepare(_recs(3))) in (0, 1, 2)


def test_medoid_is_the_largest_row_sum() -> None:
    S = np.array([[0, 1, 1], [3, 0, 3], [2, 2, 0]], dtype=float)
    assert ev.medoid([0, 1, 2], lambda a, b: S[a, b]) == 1
    assert ev.medoid([0, 1, 2], lambda a, b: 0.0, S) == 1


def test_registry() -> None:
    assert {"pts", "pts_paper", "ed", "dtw"} <= set(ev.method_names())
    with pytest.raises(ValueError, match="unknown method 'nope'; known: pts, pts_paper, ed, dtw"):
        ev.get_method("nope")
    ev.register_method("table_test", lambda: Table(np.zeros((1, 1))))
    assert ev.get_method("table_test").name == "table"
    with pytest.raises(ValueError, match="without commas"):
        ev.register_method("a,b", Table)


def test_pts_is_the_recommended_variant_and_separates_rises_from_falls() -> None:
    assert variants_available() is None
    m = ev.get_method("pts")
    assert isinstance(m, ev.PtsVariant) and m.variant == "recommended"
    rng = np.random.default_rng(0)
    recs, labels, groups = [], [], []
    for g in range(3):
        for label, sign in (("rise", 1.0), ("fall", -1.0)):
            x = rng.normal(size=(300, 2))
            x[100 + 10 * g:, 0] += 3.0 * sign
            recs.append(pts.Recording(x, rate_hz=50.0))
            labels.append(label)
            groups.append(f"s{g}")
    res = ev.evaluate(recs, labels, groups, methods=["pts"], protocol="logo")
    assert res["methods"]["pts"]["nn_accuracy"] == 1.0 and res["methods"]["pts"]["auc"] == 1.0


def test_pts_plugs_into_the_variants_when_they_exist(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[str] = []

    def encode(recording: Any, specs: Any = None, *, variant: str = "paper") -> Any:
        calls.append(variant)
        return float(np.mean(recording.data))

    monkeypatch.setitem(sys.modules, "pts.variants", types.ModuleType("pts.variants"))
    monkeypatch.setattr(pts, "encode", encode)
    monkeypatch.setattr(pts, "similarity", lambda a, b, variant="paper": -abs(a - b), raising=False)
    m = ev.get_method("pts")
    assert isinstance(m, ev.PtsVariant) and m.name == "pts"
    res = ev.evaluate(_recs(4), "AABB", "abab", methods=["pts"])
    assert set(calls) == {"recommended"} and 0 <= res["methods"]["pts"]["auc"] <= 1


def test_evaluate_checks_its_inputs() -> None:
    recs = _recs(4)
    with pytest.raises(ValueError, match="3 labels for 4 recordings"):
        ev.evaluate(recs, "AAB", "abab", methods=["ed"])
    with pytest.raises(ValueError, match="different channel counts"):
        ev.evaluate(recs[:3] + _recs(1, channels=3), "AABB", "abab", methods=["ed"])
    with pytest.raises(ValueError, match="named twice"):
        ev.evaluate(recs, "AABB", "abab", methods=["ed", "ed"])
    with pytest.raises(ValueError, match="jobs"):
        ev.evaluate(recs, "AABB", "abab", methods=["ed"], jobs=0)


def test_jobs_give_the_same_metrics_and_progress_is_reported() -> None:
    recs, labels, groups = _recs(6), "AABBAB", "aabbcc"
    seen: list[tuple[int, int, str]] = []
    one = ev.evaluate(recs, labels, groups, methods=["ed"], progress=lambda *a: seen.append(a))
    two = ev.evaluate(recs, labels, groups, methods=["ed"], jobs=2)
    for k in ("ref_accuracy", "nn_accuracy", "auc"):
        assert one["methods"]["ed"][k] == two["methods"]["ed"][k]
    assert (6, 6, "ed: encode") in seen and seen[-1][2] == "ed: compare" and seen[-1][0] == seen[-1][1]


def test_table_puts_methods_side_by_side() -> None:
    res = ev.evaluate(_recs(4), "AABB", "abab", methods=["ed", "dtw"], conditions=["x", "y", "x", "y"])
    text = ev.format_table(res)
    lines = text.splitlines()
    assert lines[0].split()[-2:] == ["ed", "dtw"] and lines[0].startswith("logo, 4 recordings")
    for row in ("reference accuracy", "1-NN accuracy", "same/different AUC", "inside boundary: x",
                "inside boundary: y", "time per comparison", "time per encoding"):
        assert any(line.startswith(row) for line in lines)


def test_development_collections() -> None:
    bm = ev.datasets.basic_motions(require("BasicMotions"))
    assert len(bm) == 80 and bm.splits is not None and bm.splits.count("train") == 40
    hg = ev.datasets.hugadb_sit_stand(require("HuGaDB/HuGaDB_v2_various_01_00.txt"))
    assert hg.labels == ["standing_up", "sitting_down"] * 4
    assert hg.groups == [f"cycle{k}" for k in range(4) for _ in range(2)]
    res = ev.evaluate(hg.recordings, hg.labels, hg.groups, methods=["dtw"])
    assert res["methods"]["dtw"]["nn_accuracy"] == 1.0
