"""Sub-goals g^E, g^T, g^P (eqs. 9–11) on prefixes, against the library by hand, and calibration."""

from __future__ import annotations

import numpy as np
import pytest

import pts
from pts.learn import (
    EuclideanSubGoal,
    PTSSubGoal,
    TimeWarpSubGoal,
    calibrate_scales,
    ed_distance,
    scale_from_distances,
    select_channels,
    tw_distance,
)


def _signals(n: int, shift: int, amp: float, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(n)
    a = amp * (t > 40 + shift) + 0.01 * rng.standard_normal(n)
    b = amp * np.clip((t - 70 - shift) / 20, 0, 1) + 0.01 * rng.standard_normal(n)
    return np.column_stack([a, b, rng.standard_normal(n)])  # 3rd column: not a sub-goal channel


NAMES = ("a", "b", "noise")


def test_select_channels_by_name_and_index() -> None:
    x = np.arange(12.0).reshape(4, 3)
    np.testing.assert_array_equal(select_channels(x, ["b", "a"], NAMES), x[:, [1, 0]])
    np.testing.assert_array_equal(select_channels(x, [2], None), x[:, [2]])
    with pytest.raises(ValueError, match="no channel"):
        select_channels(x, ["zz"], NAMES)
    with pytest.raises(ValueError, match="no channel names"):
        select_channels(x, ["a"], None)


def test_ed_subgoal_is_eq_9_on_each_prefix() -> None:
    ref, cur = _signals(150, 0, 1.0, 0), _signals(120, 5, 1.3, 1)
    sg = EuclideanSubGoal(ref[:, :2], scale=0.2, channels=["a", "b"])
    g = sg.values(cur, [0, 60, 120], NAMES)
    assert np.isnan(g[0])
    for e, v in zip([60, 120], g[1:]):
        d = sum(np.linalg.norm(cur[:e, i] - ref[:e, i]) for i in range(2))
        assert v == pytest.approx(1.0 / (1.0 + 0.2 * d))


def test_tw_subgoal_compares_the_prefix_with_the_whole_reference() -> None:
    ref, cur = _signals(150, 0, 1.0, 0), _signals(120, 5, 1.3, 1)
    sg = TimeWarpSubGoal(ref[:, :2], scale=0.1, channels=[0, 1])
    g = sg.values(cur, [60, 120])
    for e, v in zip([60, 120], g):
        d = sum(pts.dtw(cur[:e, i], ref[:, i]) for i in range(2))
        assert v == pytest.approx(1.0 / (1.0 + 0.1 * d))


def test_pts_subgoal_is_eq_11_on_each_prefix() -> None:
    specs = [pts.SensorSpec("A", 8, 8, channel="a"), pts.SensorSpec("B", 8, 8, channel="b")]
    ref, cur = _signals(150, 0, 1.0, 0), _signals(140, 8, 2.0, 1)
    o_r = pts.encode(ref, specs, channel_names=NAMES).codes
    assert o_r.size >= 2
    sg = PTSSubGoal(o_r, specs)
    ends = [0, 30, 90, 140]
    g = sg.values(cur, ends, NAMES)
    assert np.isnan(g[0])
    for e, v in zip(ends[1:], g[1:]):
        o_c = pts.encode(cur[:e], specs, channel_names=NAMES).codes
        assert v == pytest.approx(pts.similarity_pts(o_r, o_c))
    assert g[-1] > 0  # the shifted, rescaled copy shares phase transitions with the reference


def test_identical_motion_scores_one_under_all_three() -> None:
    ref = _signals(150, 0, 1.0, 0)
    specs = [pts.SensorSpec("A", 8, 8, channel=0), pts.SensorSpec("B", 8, 8, channel=1)]
    o_r = pts.encode(ref, specs).codes
    n = len(ref)
    assert EuclideanSubGoal(ref[:, :2], 1.0, [0, 1]).values(ref, [n])[0] == pytest.approx(1.0)
    assert TimeWarpSubGoal(ref[:, :2], 1.0, [0, 1]).values(ref, [n])[0] == pytest.approx(1.0)
    assert PTSSubGoal(o_r, specs).values(ref, [n])[0] == pytest.approx(1.0)


def test_subgoals_reject_bad_references() -> None:
    with pytest.raises(ValueError, match="2-D"):
        EuclideanSubGoal(np.zeros(5), 1.0)
    with pytest.raises(ValueError, match="scale"):
        TimeWarpSubGoal(np.zeros((5, 1)), -1.0)
    with pytest.raises(ValueError, match="non-empty"):
        PTSSubGoal(np.zeros(0, dtype=np.int64), [pts.SensorSpec("A", 4, 4)])


def test_distances_invert_the_similarities() -> None:
    a, b = _signals(100, 0, 1.0, 0)[:, :2], _signals(90, 3, 1.5, 1)[:, :2]
    d = sum(np.linalg.norm(a[:90, i] - b[:, i]) for i in range(2))
    assert ed_distance(a, b) == pytest.approx(d, rel=1e-9)
    assert tw_distance(a, b) == pytest.approx(sum(pts.dtw(b[:, i], a[:, i]) for i in range(2)), rel=1e-9)


def test_scale_is_one_over_the_median_distance() -> None:
    assert scale_from_distances([1.0, 4.0, 10.0]) == pytest.approx(0.25)
    assert scale_from_distances([0.0, 0.0]) == 1.0
    with pytest.raises(ValueError, match="at least one"):
        scale_from_distances([])


def test_calibrated_scales_put_the_median_demo_at_one_half() -> None:
    demos = [_signals(120 + 5 * j, j, 1.0 + 0.1 * j, j)[:, :2] for j in range(6)]
    cal = calibrate_scales(demos, reference_index=2)
    assert len(cal["ed_distances"]) == 5
    g_e = [pts.similarity_ed(demos[2], d, c_e=cal["c_e"]) for j, d in enumerate(demos) if j != 2]
    g_t = [pts.similarity_tw(demos[2], d, c_t=cal["c_t"]) for j, d in enumerate(demos) if j != 2]
    assert np.median(g_e) == pytest.approx(0.5) and np.median(g_t) == pytest.approx(0.5)
