"""g^M: a sub-goal value from the shared sub-goals of the demonstrations (beyond the paper).

The paper's future work (Sec. IV-2): the sub-goals typical of a motion are the MLCS of the
demonstrations' PTSs (:func:`pts.subgoals.mlcs`). g^M rewards reaching them *in order*:
g^M(s_k) = m / L, where L is the number of shared sub-goals and m the number of them, taken
from the first, that the PTS of the recording's prefix contains as a subsequence (matched
greedily, which finds the largest such m). g^M grows by 1/L each time the next sub-goal is
reached, and never falls while the motion keeps its earlier transitions.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..encoding import encode, encode_prefixes
from ..spec import SensorSpec


def reached(subgoals: Sequence[int] | np.ndarray, codes: Sequence[int] | np.ndarray) -> int:
    """How many of ``subgoals``, from the first, occur in order in ``codes`` (greedy match)."""
    goals = [int(c) for c in subgoals]
    m = 0
    for c in codes:
        if m == len(goals):
            break
        if int(c) == goals[m]:
            m += 1
    return m


class MlcsSubGoal:
    """g^M = (sub-goals reached in order) / (number of sub-goals), on the prefix's PTS.

    Args:
        subgoals: the shared sub-goal codes in order (e.g. ``pts.mlcs(demo_codes).codes``),
            int, non-empty, in the code space of ``variant``.
        specs: the sensor specs the PTSs are encoded with.
        variant: the PTS variant of the codes (:mod:`pts.variants`; ``paper`` by default).
    """

    name = "MLCS"

    def __init__(self, subgoals: Any, specs: Sequence[SensorSpec], *, variant: str = "paper") -> None:
        from ..variants import resolve

        self.subgoals = np.asarray(subgoals, dtype=np.int64)
        if self.subgoals.ndim != 1 or self.subgoals.size == 0:
            raise ValueError("MLCS sub-goals need a non-empty 1-D code sequence (the demonstrations share none?), "
                             f"got shape {self.subgoals.shape}")
        self.specs = tuple(specs)
        self.variant = resolve(variant)

    def values(self, recording: Any, ends: Sequence[int], channel_names: Sequence[str] | None = None) -> np.ndarray:
        """g^M at each prefix end, float64 ``(len(ends),)``; NaN for an empty prefix."""
        ends = [int(e) for e in ends]
        x = np.asarray(recording, dtype=np.float64)
        names = None if channel_names is None else list(channel_names)
        codes: list[Any]
        if self.variant == "paper":
            codes = list(encode_prefixes(x, self.specs, ends, channel_names=names))
        else:
            codes = [encode(x[:e], self.specs, channel_names=names, variant=self.variant).codes if e > 0 else []
                     for e in ends]
        g = np.array([reached(self.subgoals, c) / self.subgoals.size for c in codes], dtype=np.float64)
        g[np.asarray(ends) == 0] = np.nan
        return g
