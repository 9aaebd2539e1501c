"""Default scales c^E, c^T of eqs. (9)–(10), calibrated on the demonstrations.

Eqs. (9)–(10) turn a summed distance D into 1 / (1 + c D); g^P (eq. 11) is a fraction in
[0, 1]. To give the three sub-goals comparable ranges, c = 1 / median_j D(o_j, o_r) over the
demonstrations j other than the reference r: a typical demonstration then scores 0.5 under
ED and TW, while its PTS similarity is a fraction of the same order.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..baselines import similarity_ed, similarity_tw


def ed_distance(reference: Any, current: Any) -> float:
    """Σ_i ‖cur_i − ref_i‖₂ over the common span (sensor units); eq. (9)'s sum."""
    return 1.0 / similarity_ed(reference, current, c_e=1.0) - 1.0


def tw_distance(reference: Any, current: Any, *, window: int | None = None) -> float:
    """Σ_i DTW(cur_i, ref_i) (sensor units); eq. (10)'s sum."""
    return 1.0 / similarity_tw(reference, current, c_t=1.0, window=window) - 1.0


def scale_from_distances(distances: Sequence[float] | np.ndarray) -> float:
    """c = 1 / median(distances); 1.0 if the median is 0 (identical demonstrations)."""
    d = np.asarray(distances, dtype=np.float64)
    if d.size == 0:
        raise ValueError("need at least one distance to calibrate a scale (two demonstrations)")
    m = float(np.median(d))
    return 1.0 / m if m > 0 else 1.0


def calibrate_scales(demos: Sequence[np.ndarray], reference_index: int, *, window: int | None = None) -> dict[str, Any]:
    """c^E and c^T from demonstrations (each (N_j, C), the sub-goal channels, sensor units).

    Returns:
        ``{"c_e", "c_t", "ed_distances", "tw_distances"}``: the scales and the distances (demo j to
        the reference, j ≠ reference) they came from.
    """
    ref = demos[reference_index]
    others = [d for j, d in enumerate(demos) if j != reference_index]
    ed = [ed_distance(ref, d) for d in others]
    tw = [tw_distance(ref, d, window=window) for d in others]
    return {"c_e": scale_from_distances(ed), "c_t": scale_from_distances(tw), "ed_distances": ed, "tw_distances": tw}
