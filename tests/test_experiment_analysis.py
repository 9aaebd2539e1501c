"""Sit-up experiment numbers and files, on synthetic runs and demonstrations (no simulator)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import pts
from pts.experiments import analysis, paper, report
from pts.experiments.demonstration import DemoPhase, from_recordings
from pts.experiments.situp.experiment import unique
from pts.experiments.store import RunStore, params_key

SPECS = [pts.SensorSpec("A", 8, 8, channel="a"), pts.SensorSpec("B", 8, 8, channel="b")]


def _motion(n: int, shift: int, amp: float, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(n)
    a = amp * (t > 30 + shift) - 0.5 * amp * (t > 80 + shift)
    b = amp * np.clip((t - 50 - shift) / 15, 0, 1)
    return np.column_stack([a, b]) + 0.01 * rng.standard_normal((n, 2))


def _run(speed: int | None, n: int = 40) -> dict[str, object]:
    return {"converged": speed is not None, "speed": speed, "returns": [0.0] * (speed or n)}


def test_table_iii_counts_speed_success_and_fast_runs() -> None:
    runs = {"none": [_run(10), _run(20), _run(None)], "PTS": [_run(3), _run(14), _run(15)]}
    rows = {r["reward"]: r for r in analysis.table_iii(runs, max_episodes=40)}
    assert set(rows) == {"none", "PTS"}
    assert rows["none"]["avg_speed"] == pytest.approx((10 + 20 + 40) / 3)
    assert rows["none"]["avg_speed_converged"] == pytest.approx(15.0)
    assert (rows["none"]["successful"], rows["none"]["under_14"]) == (2, 1)
    assert (rows["PTS"]["successful"], rows["PTS"]["under_14"]) == (3, 2)  # 14 counts, 15 does not
    assert (rows["PTS"]["paper_avg_speed"], rows["PTS"]["paper_successful"], rows["PTS"]["paper_under_14"]) == (14.3, 9, 8)
    # Paired by run index: 3 < 10, 14 < 20, 15 < 40 (the failed run counts as 40).
    assert rows["PTS"]["vs_none"] == {"faster": 3, "same": 0, "slower": 0} and rows["none"]["vs_none"] is None


def test_paper_numbers_are_the_papers() -> None:
    assert paper.TABLE_III == {"none": (18.0, 10, 2), "PTS": (14.3, 9, 8), "ED": (19.9, 8, 4), "TW": (16.9, 10, 4)}
    assert paper.TABLE_IV == {"TS": (35.39, 6.63), "SS": (29.0, 7.4)}


def test_smooth_is_a_trailing_three_episode_mean() -> None:
    np.testing.assert_allclose(analysis.smooth([3.0, 0.0, 0.0, 3.0, 6.0]), [3.0, 1.5, 1.0, 1.0, 3.0])
    assert analysis.mean_convergence([_run(4), _run(None), _run(8)]) == 6.0
    assert analysis.mean_convergence([_run(None)]) is None


def _phase() -> DemoPhase:
    demos = [_motion(150 + 7 * j, 3 * j, 1.0 + 0.1 * j, j) for j in range(6)]  # odd count of others: exact median
    return from_recordings(demos, SPECS)


def test_demo_phase_selects_the_reference_by_eq_1_and_calibrates() -> None:
    ph = _phase()
    idx, scores = pts.select_reference([e.codes for e in ph.encodings])
    assert ph.reference == idx and np.array_equal(ph.lcs_scores, scores)
    ref = ph.demos[ph.reference]
    g = [pts.similarity_ed(ref, d, c_e=ph.c_e) for j, d in enumerate(ph.demos) if j != ph.reference]
    assert np.median(g) == pytest.approx(0.5)
    sg = ph.subgoal("PTS")
    assert ph.subgoal("none") is None and sg is not None and sg.name == "PTS"
    with pytest.raises(ValueError, match="reward"):
        ph.subgoal("XX")
    with pytest.raises(ValueError, match="samples, 2"):
        from_recordings([np.zeros((50, 3))], SPECS)


def test_robustness_boundary_is_the_least_similar_demonstration() -> None:
    ph = _phase()
    ss = [_motion(140, 10, 2.0, 9), ph.demos[ph.reference]]  # one far motion, one identical to the reference
    rob = analysis.robustness(ph, ss)
    assert rob["n_ts"] == 5 and rob["n_ss"] == 2
    for m in ("ED", "TW", "PTS"):
        d = rob["measures"][m]
        assert d["boundary"] == pytest.approx(min(d["ts"]))
        assert d["ss"][1] == pytest.approx(1.0)  # the reference itself
        assert d["ss_inside"] == pytest.approx(np.mean([v >= d["boundary"] for v in d["ss"]]))
    assert rob["ss_lengths"][1] == len(ph.encodings[ph.reference])


def test_table_iv_stats() -> None:
    ph = _phase()
    t4 = analysis.table_iv(ph, [10, 12, 14])
    lens = [len(e) for e in ph.encodings]
    assert t4["TS"]["mean"] == pytest.approx(np.mean(lens)) and t4["TS"]["var"] == pytest.approx(np.var(lens, ddof=1))
    assert (t4["SS"]["mean"], t4["SS"]["var"], t4["SS"]["std"]) == (12.0, 4.0, 2.0)
    assert analysis.table_iv(ph, [])["SS"]["mean"] is None


def test_disagreements_name_what_differs_from_the_paper() -> None:
    rows = analysis.table_iii({"none": [_run(10)], "PTS": [_run(20)]}, 40)
    rob = {"measures": {"PTS": {"ss_inside": 0.25, "boundary": 0.4, "paper_ss_inside": True},
                        "ED": {"ss_inside": 0.0, "boundary": 0.3, "paper_ss_inside": False}}}
    t4 = {"TS": {"mean": 30.0}, "SS": {"mean": 20.0}}
    notes = report.disagreements(rows, rob, t4)
    assert any("did not speed learning up" in n for n in notes)
    assert any(n.startswith("PTS: only 25 %") for n in notes)
    assert not any(n.startswith("ED") for n in notes)  # agrees with the paper
    ok_rows = analysis.table_iii({"none": [_run(20)], "PTS": [_run(10)]}, 40)
    assert report.disagreements(ok_rows, {"measures": {}}, t4) == []


def test_tables_are_written_with_the_papers_numbers_adjacent(tmp_path: Path) -> None:
    ph = _phase()
    rows = analysis.table_iii({k: [_run(5)] for k in paper.REWARDS}, 40)
    rob = analysis.robustness(ph, [_motion(140, 10, 2.0, 9)])
    t4 = analysis.table_iv(ph, rob["ss_lengths"])
    report.write_tables(tmp_path, rows, t4, rob)
    md = (tmp_path / "table_iii.md").read_text()
    assert "| PTS | 1 | 5.0 | 14.3 |" in md and "| Euclidean | 1 | 5.0 | 19.9 |" in md
    assert md.splitlines()[3].endswith("| 0/1/0 |")  # PTS vs none, same speed
    csv_lines = (tmp_path / "table_iii.csv").read_text().splitlines()
    assert csv_lines[0].startswith("reward,label,runs,avg_speed") and len(csv_lines) == 5
    assert csv_lines[0].endswith("vs_none_faster,vs_none_same,vs_none_slower") and csv_lines[2].endswith(",0,1,0")
    assert "35.39" in (tmp_path / "table_iv.md").read_text()
    assert len((tmp_path / "fig12a.csv").read_text().splitlines()) == 1 + 3 * (5 + 1)


def test_store_saves_atomically_and_resumes_only_matching_runs(tmp_path: Path) -> None:
    st = RunStore(tmp_path)
    recs = [np.arange(6.0).reshape(3, 2)]
    st.save("PTS", 3, {"key": "k1", "speed": 7}, recs)
    assert st.load("PTS", 3, "k1") == {"key": "k1", "speed": 7}
    assert st.load("PTS", 3, "other") is None and st.load("PTS", 4, "k1") is None
    np.testing.assert_array_equal(st.recordings("PTS", 3)[0], recs[0])
    assert not list((tmp_path / "runs").glob("*.tmp*"))
    (tmp_path / "runs" / "PTS-03.json").write_text("{broken")
    assert st.load("PTS", 3, "k1") is None
    assert json.loads(json.dumps(params_key({"a": 1}))) == params_key({"a": 1}) != params_key({"a": 2})


def test_unique_drops_repeated_recordings() -> None:
    a, b = np.zeros((3, 2)), np.ones((3, 2))
    out = unique([a, b, a.copy(), b])
    assert len(out) == 2 and out[0] is a and out[1] is b


def test_shaping_usage_finds_the_sub_goal_terms() -> None:
    runs = {"PTS": [{"successes": [True, False], "rewards": [[0.0, 1.2], [0.3, -1.0]]}]}
    u = analysis.shaping_usage(runs)["PTS"]
    assert u == {"transitions": 4, "nonzero_f": 2, "nonzero_f_on_final_success": 1,
                 "mean_f_on_final_success": pytest.approx(0.2),
                 "mean_early_f_success": 0.0, "mean_early_f_failure": pytest.approx(0.3)}
    md = report.shaping_markdown({"PTS": u, "none": u})
    assert "| PTS | 4 | 2 | 1 | 0.200 | 0.000 | 0.300 |" in md and "None" not in md


def test_shaping_note_says_when_sub_goals_only_rescaled_successes() -> None:
    only = {"transitions": 4, "nonzero_f": 1, "nonzero_f_on_final_success": 1, "mean_f_on_final_success": 0.1}
    assert "only rescale" in report.shaping_note({"PTS": only})
    mixed = only | {"nonzero_f": 2}
    assert "intermediate" in report.shaping_note({"PTS": mixed})
    assert "No sub-goal term" in report.shaping_note({"PTS": only | {"nonzero_f": 0, "nonzero_f_on_final_success": 0}})


def test_situp_specs_are_table_i_simulation_column() -> None:
    from pts.experiments.demonstration import situp_specs

    specs = situp_specs()
    assert [s.symbol for s in specs] == list("012345678ab")
    nrc = {s.symbol: (s.n_r, s.n_c) for s in specs}
    assert nrc["3"] == (8, 6) and nrc["4"] == (10, 10) and nrc["6"] == (10, 10) and nrc["b"] == (16, 4)
    assert specs[0].channel == "l_arm_ft_force_x" and specs[-1].channel == "head_gyro_y"
