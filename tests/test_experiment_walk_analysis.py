"""The walk experiment's analysis and report on synthetic runs and motions (no simulator)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pts.experiments.walk import analysis as walk_analysis
from pts.experiments.walk import report as walk_report
from pts.experiments.demonstration import from_recordings
from pts.experiments.walk.experiment import WalkParams
from pts.experiments.walk.demonstration import WalkDemos, walk_specs


def _run(converged: bool, speed: int | None, episodes: int, last: list[list[int]]) -> dict:
    acts = [[0, 0, 0]] * (episodes - len(last)) + last
    return {"converged": converged, "speed": speed, "episodes": episodes, "actions": acts,
            "returns": [0.0] * episodes, "successes": [False] * episodes}


def _motion(rng: np.random.Generator, n: int, shift: float) -> np.ndarray:
    t = np.arange(n) / 200.0
    cols = [np.tanh(8 * (t - 0.3 - 0.1 * k - shift)) * (1 + 0.2 * k) for k in range(7)]
    return np.column_stack(cols) + 0.01 * rng.standard_normal((n, 7))


@pytest.fixture(scope="module")
def demos() -> WalkDemos:
    rng = np.random.default_rng(3)
    phase = from_recordings([_motion(rng, 320, 0.02 * j) for j in range(4)], walk_specs())
    return WalkDemos(phase=phase, bad=(_motion(rng, 320, 0.3),), bad_success=(False,))


def test_table_iii_walk_counts_failures_at_the_limit_and_within_200() -> None:
    runs = {"none": [_run(True, 150, 150, [[1, 2, 1]] * 3), _run(False, None, 1000, [])],
            "PTS": [_run(True, 90, 90, [[1, 2, 1]] * 3), _run(True, 400, 400, [[1, 2, 1]] * 3)]}
    rows = walk_analysis.table_iii_walk(runs, 1000)
    none, pts = rows
    assert none["avg_speed"] == pytest.approx(575.0) and none["avg_speed_converged"] == 150.0
    assert none["successful"] == 1 and none["within_200"] == 1
    assert pts["avg_speed"] == pytest.approx(245.0) and pts["successful"] == 2 and pts["within_200"] == 1
    assert pts["vs_none"] == {"faster": 2, "same": 0, "slower": 0}
    assert pts["paper_avg_speed"] == 390.0 and none["paper_within_200"] == 1


def test_learned_sequence_is_the_most_common_streak_sequence() -> None:
    runs = {"none": [_run(True, 10, 10, [[1, 2, 1], [1, 2, 1], [1, 2]])],
            "PTS": [_run(True, 5, 5, [[2, 1], [2, 1], [1, 2, 1]]), _run(False, None, 7, [])]}
    assert walk_analysis.learned_sequence(runs, 3) == (1, 2, 1)
    assert walk_analysis.learned_sequence({"none": [_run(False, None, 4, [])]}, 3) is None


def test_robustness_walk_boundary_is_the_least_similar_good_demo(demos: WalkDemos) -> None:
    rng = np.random.default_rng(9)
    far = [10 * rng.standard_normal((320, 7))]
    rob = walk_analysis.robustness_walk(demos, {"bad": demos.bad, "ss": [demos.phase.demos[0]], "failure": far})
    assert rob["n"] == {"good": 3, "bad": 1, "ss": 1, "failure": 1}
    for m in ("ED", "TW", "PTS"):
        d = rob["measures"][m]
        assert d["boundary"] == min(d["values"]["good"])
        assert d["inside"]["good"] == 1.0
        assert all(0.0 <= v <= 1.0 for vs in d["values"].values() for v in vs)
    # a copy of a good demonstration is inside under every measure; pure noise is outside under ED and PTS
    assert all(rob["measures"][m]["inside"]["ss"] == 1.0 for m in ("ED", "TW", "PTS"))
    assert rob["measures"]["ED"]["inside"]["failure"] == 0.0


def test_report_writes_tables_and_names_disagreements(demos: WalkDemos, tmp_path: Path) -> None:
    runs = {"none": [_run(True, 100, 100, [[1, 2, 1]] * 3)], "PTS": [_run(True, 300, 300, [[1, 2, 1]] * 3)]}
    rows = walk_analysis.table_iii_walk(runs, 1000)
    rob = walk_analysis.robustness_walk(demos, {"bad": demos.bad, "ss": [], "failure": []})
    t4 = walk_analysis.table_iv_walk(demos, [12, 14])
    notes = walk_report.disagreements(rows, rob, t4)
    assert any("did not speed learning up" in n for n in notes)
    walk_report.write_tables(tmp_path, rows, t4, rob)
    for f in ("table_iii_walk.csv", "table_iii_walk.md", "table_iv_walk.csv", "table_iv_walk.md", "fig12b.csv", "fig12b.md"):
        assert (tmp_path / f).is_file(), f
    assert "| PTS | 1 | 300.0 |" in (tmp_path / "table_iii_walk.md").read_text()
    assert t4["SS"]["n"] == 2 and t4["SS"]["mean"] == 13.0 and t4["TS"]["paper_mean"] == 50.7


def test_walk_params_reject_nonsense() -> None:
    with pytest.raises(ValueError, match="rewards"):
        WalkParams(rewards=("PTS", "DTW"))
    with pytest.raises(ValueError, match="runs"):
        WalkParams(runs=0)
    assert WalkParams().run.max_episodes == 1000 and WalkParams.quick().runs == 1
