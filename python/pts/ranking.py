"""A set of trials against each other: the reference of eq. (1) and the PTS similarity matrix."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ._validate import FloatArray, IntArray
from .encoding import Encoding
from .sequences import lcs_matrix, select_reference


@dataclass(frozen=True)
class ReferenceChoice:
    """The outcome of eq. (1) over a set of trials.

    Attributes:
        index: the chosen reference trial i^r (ties → lowest index).
        scores: int64 ``(n,)``, Σ_{j≠i} |LCS(o_i, o_j)| of each trial.
        similarity: float64 ``(n,)``, each trial's ``|LCS(o_r, o_j)| / |o_r|`` to the reference
            (0 when the reference has no events).
    """

    index: int
    scores: IntArray
    similarity: FloatArray


def choose_reference(encodings: Sequence[Encoding]) -> ReferenceChoice:
    """Eq. (1): the trial whose PTS shares the most with all others."""
    codes = [e.codes for e in encodings]
    idx, scores = select_reference(codes)
    m = lcs_matrix([codes[idx]], codes)[0]
    n_ref = len(codes[idx])
    sim = m / n_ref if n_ref else np.zeros(len(codes))
    return ReferenceChoice(int(idx), np.asarray(scores, dtype=np.int64), np.asarray(sim, dtype=np.float64))


def similarity_matrix(encodings: Sequence[Encoding]) -> FloatArray:
    """``S[i, j] = |LCS(o_i, o_j)| / |o_i|`` (trial i as the reference; row of an empty PTS is 0),
    float64 ``(n, n)``; the diagonal is 1 for every non-empty PTS."""
    codes = [e.codes for e in encodings]
    m = lcs_matrix(codes).astype(np.float64)
    lengths = np.array([len(c) for c in codes], dtype=np.float64)
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.where(lengths[:, None] > 0, m / lengths[:, None], 0.0)
    return s
