"""The ED and DTW baselines as evaluation methods, on z-scored channels.

Each channel of each recording is z-scored on its own (mean 0, standard deviation 1; a constant
channel becomes zeros), so that channels in different units weigh alike and an offset or gain
between trials does not count.

``ed``: paper eq. (9), ``1 / (1 + Σ_i ‖cur_i − ref_i‖₂)`` over the common time span
(:func:`pts.similarity_ed` with c_e = 1; the scale does not change any rank-based metric).
``dtw``: ``−Σ_i DTW(ref_i, cur_i)``, per-channel unconstrained DTW (:func:`pts.dtw`, Euclidean),
summed. Both pick the medoid as class reference.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .. import _core
from .._validate import FloatArray
from ..recording import Recording
from .methods import Method


def zscore(x: FloatArray) -> FloatArray:
    """Channels of ``x`` ``(N, C)`` scaled to mean 0 and standard deviation 1 (constant → 0)."""
    x = np.asarray(x, dtype=np.float64)
    sd = x.std(axis=0)
    out = (x - x.mean(axis=0)) / np.where(sd > 0, sd, 1.0)
    return np.ascontiguousarray(out)


class _ZScored(Method):
    def prepare(self, recordings: Sequence[Recording]) -> list[FloatArray]:
        return [zscore(r.data) for r in recordings]


class Euclidean(_ZScored):
    """Eq. (9) on z-scored channels; reference = medoid."""

    name = "ed"

    def similarity(self, reference: FloatArray, current: FloatArray) -> float:
        return 1.0 / (1.0 + float(_core.euclidean_sum(reference, current)))


class Dtw(_ZScored):
    """Per-channel DTW on z-scored channels, summed; similarity = −distance; reference = medoid.

    Args:
        window: Sakoe–Chiba band in samples (``None``: unconstrained).
    """

    name = "dtw"

    def __init__(self, window: int | None = None) -> None:
        self.window = window

    def similarity(self, reference: FloatArray, current: FloatArray) -> float:
        return -float(_core.dtw_sum(reference, current, window=self.window, metric="euclidean"))
