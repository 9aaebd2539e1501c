"""Bootstrap intervals and the Wilcoxon signed-rank test of the learning statistics, against scipy."""

from __future__ import annotations

import numpy as np
import pytest

from pts.experiments.statistics import (bootstrap_ci, format_statistics, reward_statistics,
                                        wilcoxon_signed_rank)

stats = pytest.importorskip("scipy.stats")


@pytest.mark.parametrize("n, seed, ties", [(8, 0, False), (20, 1, False), (60, 2, False), (40, 3, True)])
def test_wilcoxon_matches_scipy(n, seed, ties):
    rng = np.random.default_rng(seed)
    x = rng.integers(5, 40, n) if ties else rng.normal(size=n)
    y = rng.integers(5, 40, n) if ties else rng.normal(0.4, 1.0, size=n)
    got = wilcoxon_signed_rank(x, y)
    method = "exact" if (n <= 25 and not ties) else "approx"
    want = stats.wilcoxon(x, y, zero_method="wilcox", correction=False, method=method).pvalue
    assert got == pytest.approx(want, rel=1e-6, abs=1e-12)


def test_wilcoxon_edge_cases():
    assert wilcoxon_signed_rank([1, 2, 3], [1, 2, 3]) == 1.0
    with pytest.raises(ValueError):
        wilcoxon_signed_rank([1, 2], [1, 2, 3])


def test_bootstrap_interval_covers_and_is_reproducible():
    x = np.random.default_rng(0).normal(10, 2, 200)
    lo, hi = bootstrap_ci(x)
    assert lo < np.median(x) < hi and hi - lo < 1.5
    assert bootstrap_ci(x) == [lo, hi]
    assert bootstrap_ci([3.0]) == [3.0, 3.0]
    with pytest.raises(ValueError):
        bootstrap_ci([])


def test_reward_statistics_pairs_with_none_and_counts_failures_as_max():
    none = [{"speed": s, "converged": True} for s in (20, 22, 25, 30, 18, 21, 24, 26)]
    pts_ = [{"speed": s - 5, "converged": True} for s in (20, 22, 25, 30, 18, 21, 24, 26)]
    pts_[0] = {"speed": 40, "converged": False}
    st = reward_statistics({"none": none, "PTS": pts_}, max_episodes=40, fast_episodes=14)
    assert st["none"]["median"] == 23.0 and "wilcoxon_p_vs_none" not in st["none"]
    p = st["PTS"]
    assert p["success_rate"] == 7 / 8 and p["median_paired_diff_vs_none"] == -5.0
    assert p["wilcoxon_p_vs_none"] == pytest.approx(
        stats.wilcoxon([40] + [s - 5 for s in (22, 25, 30, 18, 21, 24, 26)],
                       [20, 22, 25, 30, 18, 21, 24, 26], method="approx", correction=False).pvalue)  # |d| ties
    text = format_statistics(st)
    assert "PTS" in text and "Wilcoxon" in text


def test_first_success_counts_runs_without_one_past_the_limit():
    from pts.experiments.statistics import first_success

    assert first_success({"successes": [False, False, True, True]}, 40) == 3
    assert first_success({"successes": [False] * 40}, 40) == 41
    runs = {"none": [{"converged": True, "speed": 5, "successes": [False, True, True, True, True]},
                     {"converged": False, "speed": None, "successes": [False] * 6}]}
    assert reward_statistics(runs, 6, 14)["none"]["median_first_success"] == pytest.approx((2 + 7) / 2)
