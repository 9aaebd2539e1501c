"""pts.rsst against the reference (tests/reference.py) and the invariants of rsst.md."""

from __future__ import annotations

import functools
import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import pts

try:
    from . import reference as R
except ImportError:
    import reference as R

ATOL = 1e-9


@functools.lru_cache(maxsize=None)
def signal(seed: int, n: int) -> np.ndarray:
    x = R.piecewise_signal(np.random.default_rng(seed), n)
    x.setflags(write=False)
    return x


@functools.lru_cache(maxsize=None)
def ref_raw(seed, n, n_r, n_c, g, l_rule, l_fixed, l_max, score, weights) -> np.ndarray:
    return R.rsst_raw(
        signal(seed, n), n_r, n_c, g=g, l_rule=l_rule, l_fixed=l_fixed, l_max=l_max,
        score=score, weights=weights,
    )


def ref_rsst(seed, n, n_r, n_c, *, g=0, l_rule="tangent", l_fixed=None, l_max=None, score="cos",
             weights="eig", noise_filter="signal", e_mu=None, e_sigma=None, spread="std",
             normalize="global") -> np.ndarray:
    xhat = ref_raw(seed, n, n_r, n_c, g, l_rule, l_fixed, l_max, score, weights)
    xt = R.noise_filter_series(signal(seed, n), xhat, n_r, noise_filter=noise_filter, e_mu=e_mu,
                               e_sigma=e_sigma, spread=spread)
    return R.normalize_series(xt, n_r, n_c, normalize)


def assert_matches(got, want, what="") -> None:
    assert isinstance(got, np.ndarray), type(got)
    assert got.dtype == np.float64, got.dtype
    assert got.shape == want.shape, (got.shape, want.shape)
    assert np.all(np.isfinite(got)), f"non-finite output {what}"
    scale = max(1.0, float(np.max(np.abs(want))))
    err = np.abs(got - want)
    worst = int(np.argmax(err))
    assert err[worst] <= ATOL * scale, (
        f"{what}: max |core - ref| = {err[worst]:.3g} at t={worst} "
        f"(core {got[worst]!r}, ref {want[worst]!r})"
    )


def run_both(seed, n, n_r, n_c, **kw):
    got = pts.rsst(signal(seed, n), n_r, n_c, **kw)
    want = ref_rsst(seed, n, n_r, n_c, **kw)
    assert_matches(got, want, f"seed={seed} n={n} n_r={n_r} n_c={n_c} {kw}")
    return got


# ---------------------------------------------------------------------------------------------
# Every option combination on one configuration (n_r > n_c, so no l rule spans all of R^n_r)
# ---------------------------------------------------------------------------------------------
L_VARIANTS = [
    ("tangent", None, None),
    ("tangent", None, 2),     # l_max cap
    ("energy", None, None),
    ("energy", None, 3),
    ("gap", None, None),
    ("fixed", 1, None),
    ("fixed", 3, None),
    ("fixed", 9, None),       # l_fixed > r = min(n_r, n_c) = 5: clamped
    ("fixed", 4, 2),          # l_max caps a fixed l
]
FILTERS = [
    ("signal", "std"),
    ("signal", "var"),
    ("score", "std"),
    ("score", "var"),
    ("none", "std"),
]


@pytest.mark.parametrize("normalize", R.NORMALIZES)
@pytest.mark.parametrize("noise_filter,spread", FILTERS)
@pytest.mark.parametrize("weights", R.WEIGHTS)
@pytest.mark.parametrize("score", R.SCORES)
@pytest.mark.parametrize("l_rule,l_fixed,l_max", L_VARIANTS)
def test_every_option_combination(l_rule, l_fixed, l_max, score, weights, noise_filter, spread,
                                  normalize):
    run_both(11, 260, 7, 5, l_rule=l_rule, l_fixed=l_fixed, l_max=l_max, score=score,
             weights=weights, noise_filter=noise_filter, spread=spread, normalize=normalize)


# ---------------------------------------------------------------------------------------------
# Many sizes / gaps, each with a seeded random subset of the option space
# ---------------------------------------------------------------------------------------------
# (n, n_r, n_c, g)
CONFIGS = [
    (200, 2, 1, 0),
    (150, 2, 2, 0),
    (220, 3, 1, 2),
    (300, 10, 10, 0),
    (300, 10, 10, 2 - 10),     # the paper's literal reading g = 2 - n_r
    (260, 4, 9, 0),            # n_r < n_c
    (260, 4, 9, -2),
    (240, 9, 4, 5),
    (240, 12, 3, 0),
    (230, 5, 6, -(5 + 6 - 2)),  # most negative g allowed
    (2 * (6 + 4 - 1), 6, 4, 0),  # exactly the minimum length: a single scored t
    (2 * (6 + 4 - 1) + 3, 6, 4, 3),
    # The exact path's routes by Gram size min(n_r, n_c) (docs/speed.md): every vector
    # accumulated up to 8, leading vectors by twisted factorisations 9 … 64, faer beyond.
    (250, 8, 8, 0),
    (250, 9, 9, 0),
    # g = 1, not 0: at g = 0 seed 0 draws the energy rule with l_max = 15, which keeps the
    # vectors of near-equal tiny σ — ill-posed: the scalar solver and the lane solver alike
    # differ from numpy's SVD by ≈ 5e-9 there (measured), five times the tolerance.
    (300, 16, 16, 1),
    (360, 40, 12, 0),          # lifted (n_c < n_r), n = 12
    (380, 20, 20, 0),
    (380, 24, 18, 1),          # lifted, n = 18
    (400, 17, 40, 0),          # n_r < n_c, n = 17
    (420, 30, 30, 0),
    (460, 64, 64, 0),
    (480, 70, 66, 0),
    (2 * (5 + 5 - 1) - 4, 5, 5, -4),
    (420, 30, 30, 0),
    (500, 16, 8, 1),
]


def random_options(rng: np.random.Generator, n_r: int, n_c: int, g: int) -> dict:
    r = min(n_r, n_c)
    # keep the past subspace a proper subspace of R^n_r (see docs/rsst.md)
    cap = n_r - 1 if n_r <= n_c else None
    l_rule = str(rng.choice(R.L_RULES))
    if g < 2 - n_r - 1:  # strongly overlapping blocks: only rules that never keep everything
        l_rule = str(rng.choice(["tangent", "gap"]))
    kw: dict = {"g": g, "l_rule": l_rule}
    if l_rule == "fixed":
        hi = r if cap is None else min(r, cap)
        kw["l_fixed"] = int(rng.integers(1, hi + 1)) if rng.random() < 0.8 else r + 3
        if kw["l_fixed"] > hi and cap is not None:
            kw["l_fixed"] = hi
    if l_rule == "energy" and cap is not None:
        kw["l_max"] = cap
    elif rng.random() < 0.25:
        kw["l_max"] = int(rng.integers(1, r + 2))
    kw["score"] = str(rng.choice(R.SCORES))
    kw["weights"] = str(rng.choice(R.WEIGHTS))
    kw["noise_filter"] = str(rng.choice(R.NOISE_FILTERS))
    kw["spread"] = str(rng.choice(R.SPREADS))
    kw["normalize"] = str(rng.choice(R.NORMALIZES))
    if kw["noise_filter"] != "none" and rng.random() < 0.3:
        kw["e_mu"] = float(rng.choice([0.0, 0.5, 1.0, 2.0]))
        kw["e_sigma"] = float(rng.choice([0.0, 0.5, 1.0, 1.5]))
    return kw


@pytest.mark.parametrize("n,n_r,n_c,g", CONFIGS)
@pytest.mark.parametrize("seed", range(3))
def test_random_configurations(n, n_r, n_c, g, seed):
    rng = np.random.default_rng([seed, n, n_r, n_c, g + 100])
    run_both(100 + seed, n, n_r, n_c, g=g)  # defaults
    for _ in range(6):
        run_both(100 + seed, n, n_r, n_c, **random_options(rng, n_r, n_c, g))


@pytest.mark.parametrize("noise_filter", ["signal", "score"])
@pytest.mark.parametrize("e_mu,e_sigma", [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (0.5, 2.0),
                                          (2.5, 0.25), (1.5, 0.0), (1.0, 1.0)])
@pytest.mark.parametrize("normalize", ["global", "none"])
def test_noise_filter_exponents(noise_filter, e_mu, e_sigma, normalize):
    run_both(5, 250, 8, 6, noise_filter=noise_filter, e_mu=e_mu, e_sigma=e_sigma,
             normalize=normalize)


@pytest.mark.parametrize("n_r,n_c", [(4, 4), (8, 5), (3, 10)])
def test_defaults_are_the_documented_ones(n_r, n_c):
    x = signal(21, 240)
    default = pts.rsst(x, n_r, n_c)
    explicit = pts.rsst(x, n_r, n_c, g=0, l_rule="tangent", l_fixed=None, l_max=None, score="cos",
                        weights="eig", noise_filter="signal", e_mu=1.0, e_sigma=1.0, spread="std",
                        normalize="global")
    np.testing.assert_array_equal(default, explicit)
    assert_matches(default, R.rsst(x, n_r, n_c), "defaults")
    # e_mu / e_sigma default to 1.5 / 0 for the score filter
    np.testing.assert_array_equal(
        pts.rsst(x, n_r, n_c, noise_filter="score"),
        pts.rsst(x, n_r, n_c, noise_filter="score", e_mu=1.5, e_sigma=0.0),
    )
    # ... and they matter: the score filter's defaults are not the signal filter's
    assert not np.allclose(pts.rsst(x, n_r, n_c, noise_filter="score"),
                           pts.rsst(x, n_r, n_c, noise_filter="score", e_mu=1.0, e_sigma=1.0))


def test_each_option_changes_the_result():
    """Guards against an option being accepted but ignored."""
    x = signal(31, 300)
    base = pts.rsst(x, 7, 5, normalize="none", noise_filter="none")
    for kw in [{"l_rule": "energy"}, {"l_rule": "gap"}, {"l_rule": "fixed", "l_fixed": 3},
               {"l_max": 1}, {"score": "cos2"}, {"score": "angle"}, {"weights": "sv"},
               {"weights": "uniform"}, {"g": 3}, {"g": -3}]:
        other = pts.rsst(x, 7, 5, normalize="none", noise_filter="none", **kw)
        assert np.max(np.abs(other - base)) > 1e-6, kw
    full = pts.rsst(x, 7, 5)
    for kw in [{"noise_filter": "score"}, {"noise_filter": "none"}, {"spread": "var"},
               {"normalize": "local"}, {"normalize": "none"}, {"e_mu": 2.0}, {"e_sigma": 0.0}]:
        assert np.max(np.abs(pts.rsst(x, 7, 5, **kw) - full)) > 1e-6, kw


# ---------------------------------------------------------------------------------------------
# Invariants (rsst.md "Properties worth testing")
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("c", [1e-3, 0.37, 12.5, 1e4])
@pytest.mark.parametrize("noise_filter,normalize", [
    ("signal", "global"), ("signal", "local"), ("score", "global"), ("score", "local"),
    ("none", "global"), ("none", "local"), ("none", "none"),
])
def test_scale_invariance(c, noise_filter, normalize):
    x = signal(41, 260)
    a = pts.rsst(x, 6, 6, noise_filter=noise_filter, normalize=normalize)
    b = pts.rsst(c * x, 6, 6, noise_filter=noise_filter, normalize=normalize)
    assert np.max(a) > 0
    np.testing.assert_allclose(b, a, rtol=0, atol=1e-9)


@pytest.mark.parametrize("shift", [-3.0, 0.5, 5.0, 100.0])
def test_not_shift_invariant(shift):
    x = signal(42, 260)
    a = pts.rsst(x, 6, 6)
    b = pts.rsst(x + shift, 6, 6)
    assert np.max(np.abs(a - b)) > 1e-3
    assert_matches(b, R.rsst(x + shift, 6, 6), f"shift {shift}")
    raw_a = pts.rsst(x, 6, 6, noise_filter="none", normalize="none")
    raw_b = pts.rsst(x + shift, 6, 6, noise_filter="none", normalize="none")
    assert np.max(np.abs(raw_a - raw_b)) > 1e-3


@pytest.mark.parametrize("n,n_r,n_c,g", CONFIGS)
def test_range_length_edges(n, n_r, n_c, g):
    x = signal(51, n)
    lo, hi = R.scored_range(n, n_r, n_c, g)
    assert lo <= hi
    for normalize in ("global", "local"):
        for nf in R.NOISE_FILTERS:
            y = pts.rsst(x, n_r, n_c, g=g, noise_filter=nf, normalize=normalize)
            assert y.shape == (n,) and y.dtype == np.float64
            assert np.all(np.isfinite(y))
            assert np.all(y >= 0.0) and np.all(y <= 1.0)
            assert np.all(y[:lo] == 0.0), "scores before n_r+n_c-1 must be exactly 0"
            assert np.all(y[hi + 1 :] == 0.0), "scores after N-n_r-n_c+1-g must be exactly 0"
            if normalize == "global" and np.any(y > 0):
                assert np.isclose(np.max(y), 1.0, rtol=0, atol=1e-12)
    # with no filter the score is positive on the whole scored range (random signal): the
    # zero edges are exactly where rsst.md puts them, not one sample more or less
    raw = pts.rsst(x, n_r, n_c, g=g, noise_filter="none", normalize="none")
    assert np.all(raw[lo : hi + 1] > 0.0), np.flatnonzero(raw[lo : hi + 1] <= 0) + lo
    assert np.all(raw >= 0) and np.all(raw <= 1 + 1e-12)


def test_signal_filter_zero_where_future_window_does_not_fit():
    # with g = -(n_r+n_c-2) the last scored t is N-1, but x[t : t+n_r] only fits for t <= N-n_r
    n, n_r, n_c = 200, 6, 5
    g = -(n_r + n_c - 2)
    x = signal(52, n)
    lo, hi = R.scored_range(n, n_r, n_c, g)
    assert hi == n - 1
    raw = pts.rsst(x, n_r, n_c, g=g, noise_filter="none", normalize="none")
    assert np.all(raw[n - n_r + 1 :] > 0)
    y = pts.rsst(x, n_r, n_c, g=g, normalize="none")
    assert np.all(y[n - n_r + 1 :] == 0.0)
    assert np.all(y[lo : n - n_r + 1] > 0)


@pytest.mark.parametrize("value", [3.7, -1.0, 1e-3, 250.0])
@pytest.mark.parametrize("n_r,n_c", [(2, 1), (5, 5), (10, 4), (3, 9)])
def test_constant_input_gives_zeros(value, n_r, n_c):
    x = np.full(180, value)
    np.testing.assert_array_equal(pts.rsst(x, n_r, n_c), np.zeros(180))
    for kw in [{"l_rule": "gap"}, {"score": "angle"}, {"weights": "uniform"},
               {"normalize": "local"}, {"spread": "var"}, {"normalize": "none"}]:
        np.testing.assert_array_equal(pts.rsst(x, n_r, n_c, **kw), np.zeros(180), str(kw))
    # other filters: x̂ is 0 only up to rounding; still finite and in [0, 1]
    for nf in ("score", "none"):
        y = pts.rsst(x, n_r, n_c, noise_filter=nf)
        assert np.all(np.isfinite(y)) and np.all((y >= 0) & (y <= 1))


@pytest.mark.parametrize("n_r,n_c,g", [(2, 1, 0), (5, 5, 0), (10, 4, 3), (3, 9, -10)])
def test_all_zero_input_gives_zeros_for_every_option(n_r, n_c, g):
    x = np.zeros(150)
    for score, weights, nf, normalize in itertools.product(R.SCORES, R.WEIGHTS, R.NOISE_FILTERS,
                                                            R.NORMALIZES):
        y = pts.rsst(x, n_r, n_c, g=g, score=score, weights=weights, noise_filter=nf,
                     normalize=normalize)
        np.testing.assert_array_equal(y, np.zeros(150))


def test_zero_stretch_inside_signal():
    # a block of exact zeros (degenerate blocks, σ₁ < 1e-9) inside a live signal: no NaN, and
    # scores whose past and future blocks both lie in the zero stretch are exactly 0
    x = signal(53, 300).copy()
    x[100:180] = 0.0
    for nf, normalize in itertools.product(R.NOISE_FILTERS, R.NORMALIZES):
        y = pts.rsst(x, 5, 4, noise_filter=nf, normalize=normalize)
        want = R.rsst(x, 5, 4, noise_filter=nf, normalize=normalize)
        assert_matches(y, want, f"{nf} {normalize}")
        assert np.all(y[108 : 180 - 8 + 1] == 0.0)


def test_tiny_but_nondegenerate_signal():
    # σ₁ well above 1e-9 although the samples are ~1e-7: must be scored, not zeroed
    x = 1e-7 * signal(54, 200)
    y = pts.rsst(x, 5, 5, noise_filter="none")
    assert np.max(y) == 1.0
    assert_matches(y, R.rsst(x, 5, 5, noise_filter="none"), "tiny")


# ---------------------------------------------------------------------------------------------
# Accepted inputs
# ---------------------------------------------------------------------------------------------
def _variants(x: np.ndarray):
    ints = np.round(100 * x).astype(np.int64)
    yield "list", x.tolist(), x
    yield "tuple", tuple(x.tolist()), x
    yield "float32", x.astype(np.float32), x.astype(np.float32).astype(np.float64)
    yield "int64", ints, ints.astype(np.float64)
    yield "int32", ints.astype(np.int32), ints.astype(np.float64)
    yield "int16", ints.astype(np.int16), ints.astype(np.float64)
    yield "uint16", (ints - ints.min()).astype(np.uint16), (ints - ints.min()).astype(np.float64)
    yield "big-endian", x.astype(">f8"), x
    wide = np.empty(2 * len(x))
    wide[::2] = x
    wide[1::2] = np.nan
    yield "stride-2 view", wide[::2], x
    yield "reversed view", x[::-1].copy()[::-1], x
    rev = x[::-1]
    yield "negative stride", rev, rev.copy()
    fort = np.asfortranarray(np.column_stack([x, -x, 2 * x]))
    yield "Fortran column", fort[:, 1], -x
    yield "C-order column", np.ascontiguousarray(np.column_stack([x, -x]))[:, 1], -x
    ro = x.copy()
    ro.setflags(write=False)
    yield "read-only", ro, x


@pytest.mark.parametrize("kind", [v[0] for v in _variants(np.zeros(3))])
def test_accepted_input_types(kind):
    x = signal(61, 220).copy()
    given, as_f64 = next((g, f) for k, g, f in _variants(x) if k == kind)
    for kw in [{}, {"noise_filter": "score", "normalize": "local"}, {"l_rule": "energy"}]:
        got = pts.rsst(given, 6, 5, **kw)
        want = pts.rsst(np.ascontiguousarray(as_f64, dtype=np.float64), 6, 5, **kw)
        np.testing.assert_array_equal(got, want, kind)
        assert got.dtype == np.float64 and got.shape == (220,)


def test_input_is_not_modified():
    x = signal(62, 200).copy()
    keep = x.copy()
    pts.rsst(x, 5, 5)
    np.testing.assert_array_equal(x, keep)


def test_output_is_a_fresh_writable_array():
    x = signal(63, 200).copy()
    y = pts.rsst(x, 5, 5)
    assert y.flags.writeable and y.flags.c_contiguous
    assert not np.shares_memory(x, y)


@pytest.mark.parametrize("n_r", [5, 9, 13])  # n_r/2 = 2.5, 4.5, 6.5: banker's rounding differs
def test_score_filter_half_width_rounds_half_up(n_r):
    n = 260
    x = signal(71, n)
    got = pts.rsst(x, n_r, 4, noise_filter="score", normalize="none")
    assert_matches(got, ref_rsst(71, n, n_r, 4, noise_filter="score", normalize="none"),
                   f"score filter n_r={n_r}")
    # and not the banker's-rounding half width
    xhat = R.rsst_raw(x, n_r, 4)
    h = round(n_r / 2)
    mu = [np.mean(xhat[t + 1 : t + 1 + h]) - np.mean(xhat[t - h : t]) if h <= t < n - h else 0.0
          for t in range(n)]
    wrong = xhat * np.abs(np.array(mu)) ** 1.5
    assert np.max(np.abs(got - wrong)) > 1e-6


@settings(max_examples=150, deadline=None, derandomize=True)  # tolerance-based: reproducible
@given(data=st.data())
def test_property_random_parameters(data):
    n_r = data.draw(st.integers(2, 9), label="n_r")
    n_c = data.draw(st.integers(1, 9), label="n_c")
    g = data.draw(st.integers(-(n_r + n_c - 2), 6), label="g")
    n = R.min_length(n_r, n_c, g) + data.draw(st.integers(0, 80), label="extra")
    seed = data.draw(st.integers(0, 2**16), label="seed")
    kw = random_options(np.random.default_rng(seed), n_r, n_c, g)
    x = R.piecewise_signal(np.random.default_rng(seed), n)
    got = pts.rsst(x, n_r, n_c, **kw)
    assert_matches(got, R.rsst(x, n_r, n_c, **kw), f"n={n} n_r={n_r} n_c={n_c} {kw}")
    lo, hi = R.scored_range(n, n_r, n_c, g)
    assert np.all(got[:lo] == 0) and np.all(got[hi + 1 :] == 0)


# ---------------------------------------------------------------------------------------------
# Extreme (finite) magnitudes: the right answer, or a clear ValueError — never NaN, never a
# silently wrong result
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("c", [1e-12, 1e-100, 1e-150, 1e-155, 1e-160, 1e-200, 1e-300])
@pytest.mark.parametrize("noise_filter", R.NOISE_FILTERS)
def test_tiny_magnitudes_are_degenerate_blocks(c, noise_filter):
    # every block has σ₁ < 1e-9 → x̂ = 0 everywhere (rsst.md, "Degenerate blocks")
    x = signal(81, 200)
    assert np.max(np.abs(c * x)) * 5 * 5 < 1e-9
    y = pts.rsst(c * x, 5, 5, noise_filter=noise_filter)
    np.testing.assert_array_equal(y, np.zeros(200))


@pytest.mark.parametrize("c", [1e100, 1e150, 1e154, 1e155, 1e200, 1e300])
@pytest.mark.parametrize("noise_filter,weights", [("signal", "eig"), ("score", "eig"),
                                                  ("none", "eig"), ("none", "uniform")])
def test_huge_magnitudes(c, noise_filter, weights):
    # scale invariance says the answer is rsst(x). Beyond ~1e150 the formula's intermediate
    # terms (σ², |Δμ|·|Δs|) overflow unless computed with care: a clear ValueError is then
    # acceptable, a silently wrong answer (e.g. all zeros) is not
    x = signal(82, 200)
    want = pts.rsst(x, 5, 5, noise_filter=noise_filter, weights=weights)
    try:
        y = pts.rsst(c * x, 5, 5, noise_filter=noise_filter, weights=weights)
    except ValueError:
        if c <= 1e150:
            raise
        return
    assert np.all(np.isfinite(y))
    np.testing.assert_allclose(y, want, rtol=0, atol=1e-9)


@pytest.mark.parametrize("kw", [{"e_mu": 400.0}, {"e_sigma": 300.0}, {"e_mu": 1e308},
                                {"e_mu": 200.0, "normalize": "local"},
                                {"noise_filter": "score", "e_mu": 1e5}])
def test_large_exponents_never_nan(kw):
    # rsst.md: "no NaN for finite input". |Δμ|^400 overflows for |Δμ| > ~6: the core must
    # either cope or reject the input, not return NaN
    x = 100 * signal(83, 200)
    try:
        y = pts.rsst(x, 5, 5, **kw)
    except ValueError:
        return
    assert not np.any(np.isnan(y)), f"{int(np.sum(np.isnan(y)))} NaN in the output"
    if kw.get("normalize", "global") != "none":
        assert np.all((y >= 0) & (y <= 1))


@pytest.mark.parametrize("amp", [1.0, 1 / 3, 0.7, 1e-3 * np.pi, 2.0**0.5])
@pytest.mark.parametrize("n_r,n_c", [(6, 4), (7, 3), (9, 5), (5, 5)])
@pytest.mark.parametrize("score", ["cos2", "cos"])
def test_tangent_rule_tolerance_on_equal_singular_values(amp, n_r, n_c, score):
    # an impulse train with period n_r: every block has orthogonal equal-norm columns, so all
    # σ are equal up to rounding; l = #{σ_k >= mean(σ)·(1-1e-12)} must keep all of them
    # (a strict σ_k >= mean drops some). All kept → U spans the whole column space, so the
    # score does not depend on the (arbitrary) basis inside that space.
    x = np.zeros(160)
    x[2::n_r] = amp
    kw = {"score": score, "noise_filter": "none", "normalize": "none"}
    assert_matches(pts.rsst(x, n_r, n_c, **kw), R.rsst(x, n_r, n_c, **kw), f"amp={amp}")


def test_degenerate_threshold_is_on_sigma():
    # amplitude ramps through the σ₁ = 1e-9 threshold: blocks below are zero, above are scored
    # (a threshold on λ = σ² or a relative one would zero/score different samples)
    n = 400
    env = np.logspace(-12, -7, n)
    x = env * signal(91, n)
    kw = {"noise_filter": "none", "normalize": "none"}
    got = pts.rsst(x, 5, 4, **kw)
    want = R.rsst(x, 5, 4, **kw)
    assert np.any(want[9:-8] == 0) and np.any(want > 0)
    np.testing.assert_array_equal(got == 0, want == 0)
    assert_matches(got, want, "threshold ramp")


@pytest.mark.parametrize("n_r,n_c,g", [(6, 5, 0), (4, 8, -3), (8, 3, 4)])
@pytest.mark.parametrize("noise_filter", R.NOISE_FILTERS)
def test_prefix_locality(n_r, n_c, g, noise_filter):
    # rsst.md "Streaming": the raw score at t is final once x[t+g+n_c+n_r-2] has arrived, so
    # the un-normalised score of a prefix equals the full series' score where the prefix scores
    x = signal(92, 300)
    full = pts.rsst(x, n_r, n_c, g=g, noise_filter=noise_filter, normalize="none")
    h = (n_r + 1) // 2 if noise_filter == "score" else 0  # the score filter looks h further ahead
    for e in (R.min_length(n_r, n_c, g) + 5, 101, 177, 299):
        pre = pts.rsst(x[:e], n_r, n_c, g=g, noise_filter=noise_filter, normalize="none")
        hi = R.scored_range(e, n_r, n_c, g)[1]
        np.testing.assert_allclose(pre[: hi + 1 - h], full[: hi + 1 - h], rtol=1e-12, atol=1e-15)
        assert np.all(pre[hi + 1 :] == 0.0)


@pytest.mark.parametrize("amp_loud,amp_quiet", [(1e3, 1e-2), (1e6, 1e-3), (1.0, 1e-6), (1e8, 1.0)])
def test_loud_then_quiet(amp_loud, amp_quiet):
    # guards incremental (rank-update / downdate) Gram schemes: after a loud stretch, the quiet
    # stretch's blocks must be decomposed as accurately as if the loud part never happened
    x = np.concatenate([amp_loud * signal(93, 300), amp_quiet * signal(94, 300),
                        amp_loud * signal(95, 120)])
    kw = {"noise_filter": "none", "normalize": "none"}
    assert_matches(pts.rsst(x, 8, 6, **kw), R.rsst(x, 8, 6, **kw), "loud/quiet")


@pytest.mark.parametrize("n,n_r,n_c", [(60_000, 10, 10), (8_000, 30, 30)])
def test_long_series_no_drift(n, n_r, n_c):
    # the end of a long series scores like a short series holding only its end (no accumulated
    # drift), and that short series matches the reference
    x = signal(96, n)
    kw = {"noise_filter": "none", "normalize": "none"}
    y = pts.rsst(x, n_r, n_c, **kw)
    s = n - 400
    tail = pts.rsst(x[s:], n_r, n_c, **kw)
    lo, hi = R.scored_range(400, n_r, n_c)
    np.testing.assert_allclose(y[s + lo : s + hi + 1], tail[lo : hi + 1], rtol=0, atol=1e-9)
    assert_matches(tail, R.rsst(x[s:], n_r, n_c, **kw), "tail")
    assert np.all(np.isfinite(y)) and np.all(y[lo : n - n_r - n_c + 2] > 0)


@pytest.mark.parametrize("n_r,n_c,l_rule,l_fixed,score,weights", [
    (30, 20, "fixed", 20, "cos", "eig"), (30, 20, "fixed", 12, "angle", "sv"),
    (30, 20, "energy", None, "cos2", "uniform"), (25, 25, "gap", None, "cos", "sv"),
    (40, 12, "energy", None, "angle", "eig"), (16, 16, "tangent", None, "cos", "uniform"),
])
def test_large_windows_many_vectors(n_r, n_c, l_rule, l_fixed, score, weights):
    # many kept vectors, including the clustered noise part of the spectrum
    x = R.piecewise_signal(np.random.default_rng([n_r, n_c]), 260, noise=0.3)
    kw = {"l_rule": l_rule, "l_fixed": l_fixed, "score": score, "weights": weights,
          "noise_filter": "none", "normalize": "none"}
    assert_matches(pts.rsst(x, n_r, n_c, **kw), R.rsst(x, n_r, n_c, **kw), str(kw))
