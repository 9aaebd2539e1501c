"""DTW rows of benches/compare.py: pts.dtw and g^T against dtaidistance."""

from __future__ import annotations

import numpy as np

import pts
from _timing import Row, best_of


def cases(quick: bool, repeat: int) -> list[Row]:
    """The DTW rows; the peer columns are None where dtaidistance is not installed."""
    rows: list[Row] = []
    rng = np.random.default_rng(1)
    ref = rng.normal(size=(320, 11))
    cur = rng.normal(size=(240, 11))
    t_tw = best_of(lambda: pts.similarity_tw(ref, cur), repeat)
    try:
        from dtaidistance import dtw as dtai  # type: ignore[import-not-found]

        cols_r = [np.ascontiguousarray(ref[:, i]) for i in range(11)]
        cols_c = [np.ascontiguousarray(cur[:, i]) for i in range(11)]
        want = sum(dtai.distance_fast(c, r) for c, r in zip(cols_c, cols_r))
        got = sum(pts.dtw(c, r) for c, r in zip(cols_c, cols_r))
        assert abs(want - got) < 1e-9 * max(1.0, want), (want, got)
        t_dt = best_of(lambda: [dtai.distance_fast(c, r) for c, r in zip(cols_c, cols_r)], repeat)
    except ImportError:
        t_dt = None
    rows.append(("g^T over 11 channels, 240 vs 320 samples", t_tw, t_dt, "11 x dtaidistance distance_fast",
                 f"{11 * 240 * 320 / t_tw / 1e6:.0f}M cells/s"))

    return rows
