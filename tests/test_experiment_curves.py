"""Learning curves with 95 % bands: fraction of runs converged by each episode."""

from __future__ import annotations

import numpy as np
import pytest

from pts.experiments.curves import convergence_curve, fig_convergence, wilson_interval


def test_wilson_interval_matches_published_values() -> None:
    # Wilson (1927) score intervals, z = 1.96: 0/10 -> [0, 0.2775]; 5/10 -> [0.2366, 0.7634].
    lo, hi = wilson_interval(np.array([0, 5, 10]), 10)
    np.testing.assert_allclose(lo, [0.0, 0.2366, 0.7225], atol=1e-4)
    np.testing.assert_allclose(hi, [0.2775, 0.7634, 1.0], atol=1e-4)
    with pytest.raises(ValueError, match="n must be"):
        wilson_interval(np.array([0]), 0)


def test_convergence_curve_by_hand() -> None:
    runs = [{"converged": True, "speed": 3}, {"converged": False, "speed": None}, {"converged": True, "speed": 5}]
    c = convergence_curve(runs, 6)
    np.testing.assert_array_equal(c["episode"], [1, 2, 3, 4, 5, 6])
    np.testing.assert_allclose(c["fraction"], [0, 0, 1 / 3, 1 / 3, 2 / 3, 2 / 3])
    assert np.all(c["lo"] <= c["fraction"]) and np.all(c["fraction"] <= c["hi"])
    with pytest.raises(ValueError, match="at least one run"):
        convergence_curve([], 5)


def test_figure_is_written(tmp_path) -> None:
    pytest.importorskip("matplotlib")
    runs = {"none": [{"converged": True, "speed": s} for s in (4, 9, 12)],
            "PTS": [{"converged": True, "speed": s} for s in (3, 5, 20)]}
    fig_convergence(runs, 40, tmp_path / "bands.png", "test")
    assert (tmp_path / "bands.png").stat().st_size > 1000
