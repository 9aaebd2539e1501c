"""Small, deliberately naive reference implementations of the pts core.

Written straight from ``docs/rsst.md`` and ``docs/api.md``; they share no code or approach
with the Rust core (plain loops, one ``np.linalg.svd`` per Hankel block, textbook dynamic
programming).  Speed is irrelevant here, readability is everything.

Readings of the contract chosen where it is not explicit (see docs/rsst.md, "Where the definition leaves a choice"):
- ``l_rule="fixed"`` with ``l_fixed > min(n_r, n_c)`` keeps all ``min(n_r, n_c)`` vectors (clamp).
- ``l_rule="gap"`` with a single singular value keeps 1; ties → the first (largest) drop.
- ``noise_filter="score"`` half width ``h = round(n_r / 2)`` rounds halves away from zero
  (MATLAB's ``round``, MC2's language), i.e. ``h = (n_r + 1) // 2``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

TANGENT_TOL = 1e-12
DEGENERATE_SIGMA = 1e-9

L_RULES = ("tangent", "energy", "gap", "fixed")
SCORES = ("cos", "cos2", "angle")
WEIGHTS = ("eig", "sv", "uniform")
NOISE_FILTERS = ("signal", "score", "none")
SPREADS = ("std", "var")
NORMALIZES = ("global", "local", "none")


# --------------------------------------------------------------------------------------------
# RSST
# --------------------------------------------------------------------------------------------
def min_length(n_r: int, n_c: int, g: int = 0) -> int:
    """Shortest series with at least one scored t (api.md)."""
    return 2 * (n_r + n_c - 1) + g


def scored_range(n: int, n_r: int, n_c: int, g: int = 0) -> tuple[int, int]:
    """Inclusive range [lo, hi] of score indices t (rsst.md); empty when lo > hi."""
    return n_r + n_c - 1, n - n_r - n_c + 1 - g


def hankel_block(x: np.ndarray, k: int, n_r: int, n_c: int) -> np.ndarray:
    """B_k = [W_k, ..., W_{k+n_c-1}], W_j = x[j : j+n_r]  (n_r x n_c)."""
    cols = [x[k + j : k + j + n_r] for j in range(n_c)]
    block = np.column_stack(cols)
    assert block.shape == (n_r, n_c)
    return block


def decompose(block: np.ndarray, method: str = "svd") -> tuple[np.ndarray, np.ndarray]:
    """Left singular vectors (n_r x r) and singular values (r,), descending."""
    n_r, n_c = block.shape
    r = min(n_r, n_c)
    if method == "svd":
        u, s, _ = np.linalg.svd(block, full_matrices=False)
        return u[:, :r], s[:r]
    if method == "eigh":
        lam, vec = np.linalg.eigh(block @ block.T)
        order = np.argsort(lam)[::-1][:r]
        return vec[:, order], np.sqrt(np.maximum(lam[order], 0.0))
    raise ValueError(method)


def n_keep(
    sigma: np.ndarray, l_rule: str, l_fixed: int | None = None, l_max: int | None = None
) -> int:
    """Number of singular vectors kept for one block."""
    r = len(sigma)
    if l_rule == "tangent":
        mean = float(np.mean(sigma))
        count = 0
        for s in sigma:
            if s >= mean * (1.0 - TANGENT_TOL):
                count += 1
        l = count
    elif l_rule == "energy":
        total = float(np.sum(sigma))
        l = r
        acc = 0.0
        for k in range(r):
            acc += float(sigma[k])
            if total > 0 and acc / total > 0.95:
                l = k + 1
                break
    elif l_rule == "gap":
        l = 1
        best = -math.inf
        for k in range(r - 1):
            drop = float(sigma[k] - sigma[k + 1])
            if drop > best:
                best = drop
                l = k + 1
    elif l_rule == "fixed":
        assert l_fixed is not None
        l = l_fixed
    else:
        raise ValueError(l_rule)
    l = max(1, min(l, r))
    if l_max is not None:
        l = min(l, l_max)
    return l


def _window_stats(series: np.ndarray, width: int, spread: str) -> tuple[np.ndarray, np.ndarray]:
    """mean and spread of series[j : j+width] for every j (index = window start)."""
    if spread not in ("std", "var"):
        raise ValueError(spread)
    if len(series) < width:
        return np.zeros(0), np.zeros(0)
    win = np.lib.stride_tricks.sliding_window_view(series, width)
    mean = win.mean(axis=1)
    spr = win.std(axis=1) if spread == "std" else win.var(axis=1)  # ddof 0
    return mean, spr


def rsst_raw(
    x: Sequence[float] | np.ndarray,
    n_r: int,
    n_c: int,
    *,
    g: int = 0,
    l_rule: str = "tangent",
    l_fixed: int | None = None,
    l_max: int | None = None,
    score: str = "cos",
    weights: str = "eig",
    method: str = "svd",
) -> np.ndarray:
    """Preliminary score x̂(t) (before noise filter and normalisation), length N."""
    x = np.asarray(x, dtype=np.float64)
    n = len(x)
    xhat = np.zeros(n)
    lo, hi = scored_range(n, n_r, n_c, g)
    cache: dict[int, tuple[np.ndarray, np.ndarray, int]] = {}

    def block(k: int) -> tuple[np.ndarray, np.ndarray, int]:
        if k not in cache:
            u, s = decompose(hankel_block(x, k, n_r, n_c), method)
            cache[k] = (u, s, n_keep(s, l_rule, l_fixed, l_max))
        return cache[k]

    for t in range(lo, hi + 1):
        u_p, s_p, l_p = block(t - n_r - n_c + 1)
        u_f, s_f, l_f = block(t + g)
        if s_p[0] < DEGENERATE_SIGMA or s_f[0] < DEGENERATE_SIGMA:
            xhat[t] = 0.0
            continue
        past = u_p[:, :l_p]
        num = 0.0
        den = 0.0
        for i in range(l_f):
            chi = u_f[:, i]
            p = min(1.0, float(np.linalg.norm(past.T @ chi)))
            if score == "cos":
                cs = 1.0 - p
            elif score == "cos2":
                cs = 1.0 - p * p
            elif score == "angle":
                cs = (2.0 / math.pi) * math.acos(p)
            else:
                raise ValueError(score)
            if weights == "eig":
                w = float(s_f[i]) ** 2
            elif weights == "sv":
                w = float(s_f[i])
            elif weights == "uniform":
                w = 1.0
            else:
                raise ValueError(weights)
            num += w * cs
            den += w
        xhat[t] = num / den
    return xhat


def noise_filter_series(
    x: np.ndarray,
    xhat: np.ndarray,
    n_r: int,
    *,
    noise_filter: str = "signal",
    e_mu: float | None = None,
    e_sigma: float | None = None,
    spread: str = "std",
) -> np.ndarray:
    """x̃ from x̂ (rsst.md, 'Noise filter')."""
    x = np.asarray(x, dtype=np.float64)
    n = len(x)
    if noise_filter == "none":
        return xhat.copy()
    out = np.zeros(n)
    if noise_filter == "signal":
        e_mu = 1.0 if e_mu is None else e_mu
        e_sigma = 1.0 if e_sigma is None else e_sigma
        mean, spr = _window_stats(x, n_r, spread)
        for t in range(n):
            if t - n_r < 0 or t + n_r > n:
                continue
            past, fut = t - n_r, t  # window starts: x[t-n_r : t] and x[t : t+n_r]
            dmu = abs(mean[fut] - mean[past])
            ds = abs(spr[fut] - spr[past])
            out[t] = xhat[t] * dmu**e_mu * ds**e_sigma
        return out
    if noise_filter == "score":
        e_mu = 1.5 if e_mu is None else e_mu
        e_sigma = 0.0 if e_sigma is None else e_sigma
        h = (n_r + 1) // 2  # round(n_r/2), halves away from zero
        mean, spr = _window_stats(xhat, h, spread)
        for t in range(n):
            if t - h < 0 or t + 1 + h > n:
                continue
            past, fut = t - h, t + 1  # window starts: x̂[t-h : t] and x̂[t+1 : t+1+h]
            dmu = abs(mean[fut] - mean[past])
            ds = abs(spr[fut] - spr[past])
            out[t] = xhat[t] * dmu**e_mu * ds**e_sigma
        return out
    raise ValueError(noise_filter)


def normalize_series(xt: np.ndarray, n_r: int, n_c: int, normalize: str = "global") -> np.ndarray:
    n = len(xt)
    if normalize == "none":
        return xt.copy()
    if normalize == "global":
        m = float(np.max(xt)) if n else 0.0
        if m <= 0:
            return np.zeros(n)
        return xt / m
    if normalize == "local":
        h = n_r + n_c
        out = np.zeros(n)
        for t in range(n):
            m = float(np.max(xt[max(0, t - h) : min(n, t + h + 1)]))
            if m > 0:
                out[t] = xt[t] / m
        return out
    raise ValueError(normalize)


def rsst(
    x: Sequence[float] | np.ndarray,
    n_r: int,
    n_c: int,
    *,
    g: int = 0,
    l_rule: str = "tangent",
    l_fixed: int | None = None,
    l_max: int | None = None,
    score: str = "cos",
    weights: str = "eig",
    noise_filter: str = "signal",
    e_mu: float | None = None,
    e_sigma: float | None = None,
    spread: str = "std",
    normalize: str = "global",
    method: str = "svd",
) -> np.ndarray:
    """Full RSST, same signature as ``pts.rsst`` (no input validation)."""
    x = np.asarray(x, dtype=np.float64)
    xhat = rsst_raw(
        x, n_r, n_c, g=g, l_rule=l_rule, l_fixed=l_fixed, l_max=l_max, score=score,
        weights=weights, method=method,
    )
    xt = noise_filter_series(
        x, xhat, n_r, noise_filter=noise_filter, e_mu=e_mu, e_sigma=e_sigma, spread=spread
    )
    return normalize_series(xt, n_r, n_c, normalize)


# --------------------------------------------------------------------------------------------
# Peaks
# --------------------------------------------------------------------------------------------
def find_transitions(y: Sequence[float] | np.ndarray, *, w: int, threshold: float = 0.1) -> np.ndarray:
    y = np.asarray(y, dtype=np.float64)
    n = len(y)
    out: list[int] = []
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    top = float(np.max(y))
    for t in range(n):
        v = y[t]
        if not v > 0:
            continue
        if v < threshold * top:
            continue
        if any(v < y[s] for s in range(t + 1, min(n, t + w + 1))):
            continue
        if any(v <= y[s] for s in range(max(0, t - w), t)):
            continue
        out.append(t)
    return np.array(out, dtype=np.int64)


# --------------------------------------------------------------------------------------------
# Encoding
# --------------------------------------------------------------------------------------------
@dataclass
class RefEncoding:
    codes: np.ndarray
    event_times: np.ndarray
    times: tuple[np.ndarray, ...]
    scores: np.ndarray
    symbols: tuple[str, ...]
    string: str

    def __len__(self) -> int:
        return len(self.codes)


_RSST_FIELDS = (
    "g", "l_rule", "l_fixed", "l_max", "score", "weights", "noise_filter", "e_mu", "e_sigma",
    "spread", "normalize",
)


def spec_rsst_kwargs(spec: Any) -> dict[str, Any]:
    return {f: getattr(spec, f) for f in _RSST_FIELDS}


def encode(recording: Any, specs: Sequence[Any], *, channel_names: Sequence[str] | None = None) -> RefEncoding:
    """Reference PTS encoding; ``specs`` are any objects with SensorSpec's attributes."""
    if isinstance(recording, np.ndarray) and recording.ndim == 2:
        rec = np.asarray(recording, dtype=np.float64)
    else:
        rec = np.column_stack([np.asarray(c, dtype=np.float64) for c in recording])
    n = rec.shape[0]
    times: list[np.ndarray] = []
    scores = np.zeros((n, len(specs)))
    for i, spec in enumerate(specs):
        ch = spec.channel
        if ch is None:
            ch = i
        elif isinstance(ch, str):
            assert channel_names is not None
            ch = list(channel_names).index(ch)
        x = rec[:, ch]
        if n < min_length(spec.n_r, spec.n_c, spec.g):
            times.append(np.zeros(0, dtype=np.int64))
            continue
        y = rsst(x, spec.n_r, spec.n_c, **spec_rsst_kwargs(spec))
        scores[:, i] = y
        w = spec.n_r if spec.peak_window is None else spec.peak_window
        times.append(find_transitions(y, w=w, threshold=spec.threshold))
    events = sorted((int(t), i) for i, ts in enumerate(times) for t in ts)
    codes = np.array([i for _, i in events], dtype=np.int64)
    event_times = np.array([t for t, _ in events], dtype=np.int64)
    symbols = tuple(s.symbol for s in specs)
    sep = "" if all(len(s) == 1 for s in symbols) else " "
    string = sep.join(symbols[c] for c in codes)
    return RefEncoding(codes, event_times, tuple(times), scores, symbols, string)


# --------------------------------------------------------------------------------------------
# LCS
# --------------------------------------------------------------------------------------------
def lcs_table(a: Sequence[Any], b: Sequence[Any]) -> list[list[int]]:
    """Paper eq. (3): L[i][j] = |LCS(a[:i], b[:j])|."""
    a, b = list(a), list(b)
    n, m = len(a), len(b)
    L = [[0] * (m + 1) for _ in range(n + 1)]
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            if a[i - 1] == b[j - 1]:
                L[i][j] = L[i - 1][j - 1] + 1
            else:
                L[i][j] = max(L[i - 1][j], L[i][j - 1])
    return L


def lcs_len(a: Sequence[Any], b: Sequence[Any]) -> int:
    return lcs_table(a, b)[len(a)][len(b)]


def is_subsequence(s: Sequence[Any], a: Sequence[Any]) -> bool:
    it = iter(list(a))
    return all(any(c == d for d in it) for c in list(s))


def is_lcs(s: Sequence[Any], a: Sequence[Any], b: Sequence[Any]) -> bool:
    """True iff s is a common subsequence of a and b of maximal length."""
    return len(s) == lcs_len(a, b) and is_subsequence(s, a) and is_subsequence(s, b)


def similarity_pts(reference: Sequence[Any], current: Sequence[Any]) -> float:
    return lcs_len(reference, current) / len(reference)


def select_reference(seqs: Sequence[Sequence[Any]]) -> tuple[int, np.ndarray]:
    n = len(seqs)
    scores = np.zeros(n, dtype=np.int64)
    for i in range(n):
        for j in range(n):
            if j != i:
                scores[i] += lcs_len(seqs[i], seqs[j])
    best = 0
    for i in range(n):
        if scores[i] > scores[best]:
            best = i
    return best, scores


# --------------------------------------------------------------------------------------------
# DTW and the ED/TW baselines
# --------------------------------------------------------------------------------------------
def dtw(a: Sequence[float], b: Sequence[float], *, window: int | None = None, metric: str = "euclidean") -> float:
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    n, m = len(a), len(b)
    inf = math.inf
    D = [[inf] * (m + 1) for _ in range(n + 1)]
    D[0][0] = 0.0
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            if window is not None and abs(i - j) > window:
                continue
            d = float(a[i - 1] - b[j - 1])
            cost = d * d if metric == "euclidean" else abs(d)
            D[i][j] = cost + min(D[i - 1][j], D[i][j - 1], D[i - 1][j - 1])
    total = D[n][m]
    return math.sqrt(total) if metric == "euclidean" else total


def _channels(x: Any) -> np.ndarray:
    x = np.asarray(x, dtype=np.float64)
    return x[:, None] if x.ndim == 1 else x


def similarity_ed(reference: Any, current: Any, *, c_e: float = 1.0) -> float:
    ref, cur = _channels(reference), _channels(current)
    t = min(len(ref), len(cur))
    total = sum(float(np.sqrt(np.sum((cur[:t, i] - ref[:t, i]) ** 2))) for i in range(ref.shape[1]))
    return 1.0 / (1.0 + c_e * total)


def similarity_tw(
    reference: Any, current: Any, *, c_t: float = 1.0, window: int | None = None, metric: str = "euclidean"
) -> float:
    ref, cur = _channels(reference), _channels(current)
    total = sum(dtw(cur[:, i], ref[:, i], window=window, metric=metric) for i in range(ref.shape[1]))
    return 1.0 / (1.0 + c_t * total)


# --------------------------------------------------------------------------------------------
# Test signals
# --------------------------------------------------------------------------------------------
def piecewise_signal(rng: np.random.Generator, n: int, n_segments: int = 4, noise: float = 0.05) -> np.ndarray:
    """Piecewise sine / AR(1) segments with different level, amplitude and dynamics, plus noise.

    No plateaus, no exact symmetries: ties in the l rules and in peak picking are vanishingly
    unlikely, so reference and core must agree sample by sample.
    """
    bounds = np.sort(rng.choice(np.arange(1, n), size=min(n_segments - 1, n - 1), replace=False))
    edges = [0, *bounds.tolist(), n]
    out = np.empty(n)
    for s, e in zip(edges[:-1], edges[1:]):
        m = e - s
        level = rng.normal(0.0, 1.0)
        if rng.random() < 0.5:
            freq = rng.uniform(0.02, 0.3)
            amp = rng.uniform(0.3, 2.0)
            seg = level + amp * np.sin(2 * np.pi * freq * np.arange(m) + rng.uniform(0, 2 * np.pi))
        else:
            phi = rng.uniform(-0.9, 0.95)
            scale = rng.uniform(0.2, 1.5)
            seg = np.empty(m)
            v = 0.0
            for k in range(m):
                v = phi * v + scale * rng.normal()
                seg[k] = level + v
        out[s:e] = seg
    return out + noise * rng.normal(size=n)
