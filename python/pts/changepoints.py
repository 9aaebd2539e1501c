"""Change points without tuning: multi-scale RSST proposes, a penalised AR likelihood decides.

::

    cps = pts.detect(x)                       # (n,) or (n, d): int64 first samples of new segments
    res = pts.detect(x, full=True)            # DetectResult: .change_points, .per_channel, .scores
    bkps = pts.Rsst().fit(x).predict()        # ruptures' convention: segment ends, n included

How (docs/detect.md has the measurements):

1. **Scale**: each channel (standardised) and its block averages by 2, 4, 8, … are scored by
   RSST with n_r = n_c = ``window`` (8), so the windows run from 8 samples to about an eighth of
   the series; each level's peaks of x̂·(|Δμ| + |Δs|) are candidates, each moved to the best
   split of its neighbourhood.
2. **Significance**: a segment costs ``m·ln σ̂²`` under a Gaussian AR(``order``) model with an
   intercept (σ̂² its innovation variance); the segmentation among the candidates of least
   cost + ``beta·(order+2)·d·ln n`` per change is kept (a BIC-style penalty, β = 1.5 calibrated
   on white noise, random walks and AR(1) series so that ≥ 95 % of them get no change point).
   A change of level, spread or dynamics counts; the series' own autocorrelation does not.
3. **Channels**: the costs of all channels add up. With 2–4 channels, the products of
   standardised channel pairs propose candidates and a segment costs ``m·ln det Σ̂`` with Σ̂
   the covariance of the channels' innovations (penalty ``beta·(d·(order+1) + d(d+1)/2)·ln n``),
   so a change of correlation alone is seen. Each channel's own change points are in
   ``per_channel``.
4. **Placement**: each change point is placed between its neighbours with each segment's
   variance raised by ``shrink`` times its channel's (a prior toward the channel's own level),
   so the end of a gradual motion is not put where its last trace has died out.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _core
from ._validate import FloatArray, IntArray, check_int


@dataclass(frozen=True)
class DetectResult:
    """What :func:`detect` found in a recording of n samples × d channels.

    Attributes:
        change_points: int64 ``(k,)``, sorted first samples of new segments (never 0 or n),
            of all channels judged together.
        per_channel: one int64 array per channel: the same test on that channel alone.
        scores: float64 ``(n, d)``, the multi-scale RSST score of each channel in [0, 1]
            (each level normalised by its maximum; the maximum over levels).
    """

    change_points: IntArray
    per_channel: tuple[IntArray, ...]
    scores: FloatArray


def _as_samples(x: Any) -> FloatArray:
    if isinstance(x, (str, bytes)):
        raise TypeError("x must be an array of samples, not a str")
    data = getattr(x, "data", x) if hasattr(x, "channel_names") else x
    if hasattr(data, "to_numpy"):  # pandas
        data = data.to_numpy()
    arr = np.asarray(data)
    if arr.dtype.kind in "cOUSV" or arr.dtype == bool:
        raise TypeError(f"x must hold real numbers, got dtype {arr.dtype}")
    if arr.ndim == 1:
        arr = arr[:, None]
    if arr.ndim != 2:
        raise ValueError(f"x must be 1-D (n,) or 2-D (n, d), got shape {arr.shape}")
    if arr.shape[0] == 0 or arr.shape[1] == 0:
        raise ValueError(f"x is empty (shape {arr.shape})")
    arr = np.ascontiguousarray(arr, dtype=np.float64)
    if not np.isfinite(arr).all():
        i, j = np.argwhere(~np.isfinite(arr))[0]
        raise ValueError(f"x must be finite: {arr[i, j]} at sample {i}, channel {j}")
    return arr


def detect(
    x: Any,
    *,
    rate: float | None = None,
    min_size: int | None = None,
    window: int = 8,
    order: int = 1,
    beta: float = 1.5,
    products: bool = True,
    shrink: float = 0.05,
    full: bool = False,
) -> Any:
    """Change points of a series or a multichannel recording, with no parameter to set.

    Args:
        x: samples, ``(n,)`` or ``(n, d)`` (a numpy array, a :class:`pts.Recording`, a pandas
            DataFrame); finite, real.
        rate: sampling rate in Hz; only used with ``min_size`` in seconds (see below). ``None``:
            ``min_size`` counts samples.
        min_size: fewest samples of a segment (seconds if ``rate`` is given); default
            ``2·window`` (16 samples), at least ``2·(order + 2)``.
        window: RSST n_r = n_c at the finest scale (≥ 2; the ladder doubles it).
        order: AR order of the segment model (0 = independent samples; 0–6).
        beta: penalty factor (> 0); larger finds fewer changes.
        products: with 2–4 channels, products of channel pairs propose candidates and the joint
            test uses the full covariance of the channels, so correlation changes are seen.
        shrink: localisation prior (≥ 0): while a change point is placed, each segment's
            variance is raised by this fraction of its channel's; keeps the end of a gradual
            motion from being placed where its last trace has died out.
        full: return a :class:`DetectResult` instead of the change points alone.

    Returns:
        int64 ``(k,)``: sorted change points, each the first sample of a new segment, never 0
        or n (or a :class:`DetectResult` with ``full=True``). A series shorter than two
        segments of ``min_size`` has none.

    Raises:
        ValueError: empty, non-finite or badly shaped ``x``; an option out of range.
        TypeError: non-numeric ``x`` or options of the wrong type.
    """
    arr = _as_samples(x)
    window = check_int(window, "window")
    order = check_int(order, "order")
    if isinstance(beta, bool) or not isinstance(beta, (int, float, np.integer, np.floating)):
        raise TypeError(f"beta must be a number, got {type(beta).__name__}")
    if isinstance(shrink, bool) or not isinstance(shrink, (int, float, np.integer, np.floating)):
        raise TypeError(f"shrink must be a number, got {type(shrink).__name__}")
    ms: int | None = None
    if min_size is not None:
        if rate is not None:
            if not (isinstance(rate, (int, float)) and np.isfinite(rate) and rate > 0):
                raise ValueError(f"rate must be a finite number of Hz > 0, got {rate!r}")
            if not (isinstance(min_size, (int, float)) and min_size > 0):
                raise ValueError(f"min_size must be > 0 seconds, got {min_size!r}")
            ms = max(1, int(round(float(min_size) * float(rate))))
        else:
            ms = check_int(min_size, "min_size")
    cps, per, scores = _core.detect(
        arr, window=window, min_size=ms, order=order, beta=float(beta), products=bool(products),
        shrink=float(shrink),
    )
    if full:
        return DetectResult(cps, tuple(per), scores)
    return cps


class Rsst:
    """A ruptures-shaped estimator around :func:`detect`: ``Rsst().fit(signal).predict()``.

    ``predict`` returns ruptures' breakpoint convention (sorted segment ends, ``n`` included),
    so ``ruptures.metrics`` and ``ruptures.display`` take it as they take ``Pelt``'s. The
    keyword options are :func:`detect`'s (``min_size``, ``window``, ``order``, ``beta``,
    ``products``); ``predict(pen=...)`` overrides ``beta`` (ruptures' penalty argument).
    """

    def __init__(self, **options: Any) -> None:
        allowed = {"min_size", "window", "order", "beta", "products", "shrink", "rate"}
        unknown = set(options) - allowed
        if unknown:
            raise TypeError(f"unknown option(s) {sorted(unknown)}; allowed: {sorted(allowed)}")
        self.options = options
        self.signal: FloatArray | None = None

    def fit(self, signal: Any) -> Rsst:
        """Keeps the signal ``(n,)`` or ``(n, d)``; returns self."""
        self.signal = _as_samples(signal)
        return self

    def predict(self, pen: float | None = None) -> list[int]:
        """Breakpoints: sorted ends of segments, ``n`` last (ruptures' convention)."""
        if self.signal is None:
            raise RuntimeError("call fit(signal) before predict()")
        opts = dict(self.options)
        if pen is not None:
            opts["beta"] = pen
        cps = detect(self.signal, **opts)
        return [int(c) for c in cps] + [int(self.signal.shape[0])]

    def fit_predict(self, signal: Any, pen: float | None = None) -> list[int]:
        """``fit(signal).predict(pen)``."""
        return self.fit(signal).predict(pen)
