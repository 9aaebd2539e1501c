"""The ED and TW baselines of the paper: DTW and the indices of eqs. (9) and (10)."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _core
from ._validate import FloatArray, as_recording, as_series, check_int, check_scale

METRICS = ("euclidean", "abs")


def _window(window: Any) -> int | None:
    return None if window is None else check_int(window, "window", 0)


def _metric(metric: Any) -> str:
    if not isinstance(metric, str):
        raise TypeError(f"metric must be one of {METRICS}, got {type(metric).__name__}")
    return metric


def dtw(a: Any, b: Any, *, window: int | None = None, metric: str = "euclidean") -> float:
    """Dynamic time warping distance between two 1-D series.

    Args:
        a, b: finite, non-empty series (any lengths; float64 arrays are read in place).
        window: Sakoe–Chiba band, ``|i - j| <= window`` samples; ``None`` = unconstrained.
            Must be at least ``|len(a) - len(b)|``. (dtaidistance's ``window=w`` is the band
            ``|i - j| < w`` widened by the length difference; for equal lengths it is
            ``window = w - 1`` here. See docs/api.md.)
        metric: ``"euclidean"``: sqrt of the minimal Σ(a_i − b_j)² (what
            ``dtaidistance.dtw.distance`` returns); ``"abs"``: minimal Σ|a_i − b_j|.

    Returns:
        The distance, in the units of the series.
    """
    return _core.dtw(a, b, window=window, metric=metric)


def _series_list(x: Any, name: str) -> list[FloatArray]:
    """Series from a 2-D array (its rows) or a sequence of 1-D array-likes, each checked."""
    if isinstance(x, (str, bytes)):
        raise TypeError(f"{name} must be a sequence of 1-D series or a 2-D array, got {type(x).__name__}")
    if isinstance(x, np.ndarray):
        if x.ndim != 2:
            raise ValueError(f"{name} must be a 2-D array (one series per row) or a sequence of 1-D series, "
                             f"got shape {x.shape}")
        if x.dtype.kind not in "biuf":
            raise TypeError(f"{name} must hold real numbers, got dtype {x.dtype}")
        rows = np.ascontiguousarray(x, dtype=np.float64)
        if rows.shape[0] and rows.shape[1] == 0:
            raise ValueError(f"{name}[0] is empty")
        bad = np.flatnonzero(~np.isfinite(rows).all(axis=1))
        if bad.size:
            i = int(bad[0])
            j = int(np.flatnonzero(~np.isfinite(rows[i]))[0])
            raise ValueError(f"{name}[{i}] must be finite (no NaN or inf); first bad value at flat index {j}")
        return list(rows)
    try:
        items = list(x)
    except TypeError:
        raise TypeError(f"{name} must be a sequence of 1-D series or a 2-D array, got {type(x).__name__}") from None
    return [as_series(s, f"{name}[{i}]") for i, s in enumerate(items)]


def dtw_matrix(
    A: Any,
    B: Any = None,
    *,
    window: int | None = None,
    metric: str = "euclidean",
    threads: int | None = None,
) -> FloatArray:
    """DTW distances of every pair: float64 ``(len(A), len(B))``, entry ``[i, j]`` equal to
    ``dtw(A[i], B[j], window=window, metric=metric)`` bit for bit.

    Args:
        A, B: sequences of finite, non-empty 1-D series (lengths may differ), or 2-D arrays
            whose rows are the series. ``B=None`` pairs ``A`` with itself (each pair computed
            once; the diagonal is 0).
        window: Sakoe–Chiba band ``|i - j| <= window`` (see :func:`dtw`); it must be at least
            the length difference of every pair.
        metric: ``"euclidean"`` or ``"abs"`` (see :func:`dtw`).
        threads: worker threads (``None``: all cores; matrices under ~4 M cells run on one).

    Returns:
        The distances, in the units of the series.

    Raises:
        ValueError: an empty or non-finite series (named ``A[i]`` / ``B[j]``), a window
            narrower than some pair's length difference (naming the pair).
    """
    a = _series_list(A, "A")
    b = None if B is None else _series_list(B, "B")
    t = None if threads is None else check_int(threads, "threads", 1)
    return _core.dtw_matrix(a, b, window=_window(window), metric=_metric(metric), threads=t)


def _pair(reference: Any, current: Any) -> tuple[FloatArray, FloatArray]:
    r = as_recording(reference, "reference")
    c = as_recording(current, "current")
    if r.shape[1] != c.shape[1]:
        raise ValueError(f"reference has {r.shape[1]} channels, current has {c.shape[1]}; they must match")
    if r.shape[0] == 0 or c.shape[0] == 0:
        raise ValueError("reference and current must have at least one sample")
    return r, c


def similarity_ed(reference: Any, current: Any, *, c_e: float = 1.0) -> float:
    """g^E of paper eq. (9): ``1 / (1 + c_e · Σ_i ‖cur_i − ref_i‖₂)`` over the common time span.

    Args:
        reference, current: samples × channels (same channel count; 1-D = one channel).
        c_e: scale of the summed distance (units: 1 / sensor units), ``>= 0``.
    """
    c = check_scale(c_e, "c_e")
    r, cur = _pair(reference, current)
    return 1.0 / (1.0 + c * float(_core.euclidean_sum(r, cur)))


def similarity_tw(
    reference: Any,
    current: Any,
    *,
    c_t: float = 1.0,
    window: int | None = None,
    metric: str = "euclidean",
) -> float:
    """g^T of paper eq. (10): ``1 / (1 + c_t · Σ_i DTW(cur_i, ref_i))``, the current prefix
    against the whole reference, channel by channel (see :func:`dtw`)."""
    c = check_scale(c_t, "c_t")
    r, cur = _pair(reference, current)
    return 1.0 / (1.0 + c * float(_core.dtw_sum(r, cur, window=_window(window), metric=_metric(metric))))
