"""The ED and TW baselines of the paper: DTW and the indices of eqs. (9) and (10)."""

from __future__ import annotations

from typing import Any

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
        a, b: finite, non-empty series (any lengths).
        window: Sakoe–Chiba band, ``|i - j| <= window`` samples; ``None`` = unconstrained.
            Must be at least ``|len(a) - len(b)|``.
        metric: ``"euclidean"``: sqrt of the minimal Σ(a_i − b_j)² (what
            ``dtaidistance.dtw.distance`` returns); ``"abs"``: minimal Σ|a_i − b_j|.
    """
    return float(
        _core.dtw(as_series(a, "a"), as_series(b, "b"), window=_window(window), metric=_metric(metric))
    )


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
