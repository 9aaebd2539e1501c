"""pts.detect: change points without tuning (multi-scale RSST + a penalised AR likelihood)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import lfilter

import pts


def ar1_cost(x: np.ndarray, a: int, b: int) -> float:
    """Reference segment cost: m·ln(RSS/(m−2)) of x_t on (1, x_{t−1}) for t in [a+1, b)."""
    y, z = x[a + 1:b], x[a:b - 1]
    design = np.column_stack([np.ones_like(z), z])
    coef, *_ = np.linalg.lstsq(design, y, rcond=None)
    rss = float(np.sum((y - design @ coef) ** 2))
    m = len(y)
    return m * np.log(rss / (m - 2))


def steps(rng: np.random.Generator) -> np.ndarray:
    x = rng.normal(size=1500)
    x[500:1000] += 3.0
    x[1000:] *= 3.0
    return x


def test_finds_level_and_spread_changes_within_a_few_samples():
    cps = pts.detect(steps(np.random.default_rng(0)))
    assert cps.dtype == np.int64
    assert len(cps) == 2 and abs(cps[0] - 500) <= 3 and abs(cps[1] - 1000) <= 5


def test_a_single_change_lands_on_the_reference_costs_best_split():
    rng = np.random.default_rng(4)
    x = rng.normal(size=600)
    x[250:] += 1.5
    (cp,) = pts.detect(x)
    z = (x - np.median(x)) / x.std()
    ts = range(16, 600 - 16 + 1)
    best = min(ts, key=lambda t: ar1_cost(z, 0, t) + ar1_cost(z, t, 600))
    assert cp == best


@pytest.mark.parametrize("kind", ["white", "random walk", "ar 0.9", "ar 0.99"])
def test_noise_without_change_gives_none(kind):
    rng = np.random.default_rng(11)
    found = 0
    for n in (1000, 5000, 20000):
        e = rng.normal(size=n)
        x = {"white": e, "random walk": np.cumsum(e),
             "ar 0.9": lfilter([1], [1, -0.9], e), "ar 0.99": lfilter([1], [1, -0.99], e)}[kind]
        found += len(pts.detect(x))
    assert found == 0


def test_per_channel_and_joint_change_points_and_scores():
    rng = np.random.default_rng(2)
    x = rng.normal(size=(1200, 3))
    x[600:, 1] += 2.5
    res = pts.detect(x, full=True)
    assert len(res.change_points) == 1 and abs(res.change_points[0] - 600) <= 3
    assert [len(c) for c in res.per_channel] == [0, 1, 0]
    assert res.scores.shape == (1200, 3) and 0 <= res.scores.min() and res.scores.max() <= 1


def test_a_change_of_correlation_alone_is_seen_through_channel_products():
    rng = np.random.default_rng(3)
    a = rng.multivariate_normal([0, 0], [[1, 0.9], [0.9, 1]], size=700)
    b = rng.multivariate_normal([0, 0], [[1, -0.9], [-0.9, 1]], size=700)
    x = np.vstack([a, b])
    (cp,) = pts.detect(x)
    assert abs(cp - 700) <= 10
    assert len(pts.detect(x, products=False)) == 0


def test_accepts_recordings_and_dataframes_and_min_size_in_seconds():
    pd = pytest.importorskip("pandas")
    x = steps(np.random.default_rng(0))
    want = pts.detect(x)
    rec = pts.Recording(x[:, None], rate_hz=100.0, channel_names=("a",))
    assert np.array_equal(pts.detect(rec), want)
    assert np.array_equal(pts.detect(pd.DataFrame({"a": x})), want)
    assert np.array_equal(pts.detect(x, rate=100.0, min_size=0.16), want)
    assert len(pts.detect(x, min_size=600)) <= 1


def test_short_and_constant_series_have_no_change():
    assert pts.detect(np.zeros(10)).size == 0
    assert pts.detect(np.full(5000, 3.0)).size == 0


@pytest.mark.parametrize("bad, err", [
    (np.array([]), ValueError), (np.array([1.0, np.nan, 2.0]), ValueError),
    (np.zeros((2, 3, 4)), ValueError), ("abc", TypeError), (np.ones(50, complex), TypeError),
])
def test_bad_input_is_a_clear_error(bad, err):
    with pytest.raises(err):
        pts.detect(bad)


@pytest.mark.parametrize("opts", [dict(window=1), dict(order=7), dict(beta=0.0), dict(beta=float("nan")),
                                  dict(min_size=3), dict(min_size=-1), dict(rate=-1.0, min_size=1.0)])
def test_bad_options_are_value_errors(opts):
    with pytest.raises(ValueError):
        pts.detect(np.zeros(200), **opts)


def test_ruptures_estimator_speaks_ruptures():
    rpt = pytest.importorskip("ruptures")
    import ruptures.metrics

    signal, bkps = rpt.pw_constant(1000, 2, 3, noise_std=1.0, seed=5)
    pred = pts.Rsst().fit(signal).predict()
    assert pred[-1] == 1000 and pred == sorted(pred)
    assert pred == pts.Rsst().fit_predict(signal)
    precision, recall = ruptures.metrics.precision_recall(bkps, pred, margin=5)
    assert precision == 1.0 and recall == 1.0
    assert ruptures.metrics.hausdorff(bkps, pred) <= 5
    import matplotlib

    matplotlib.use("Agg")
    fig, _ = rpt.display(signal, bkps, pred)
    import matplotlib.pyplot as plt

    plt.close(fig)
    with pytest.raises(RuntimeError):
        pts.Rsst().predict()
    with pytest.raises(TypeError):
        pts.Rsst(n_r=3)
