"""LCS rows of benches/compare.py: pts.lcs_len and pts.lcs_matrix against rapidfuzz."""

from __future__ import annotations

import numpy as np

import pts
from _timing import Row, best_of


def cases(quick: bool, repeat: int) -> list[Row]:
    """The LCS rows; the peer columns are None where rapidfuzz is not installed."""
    rows: list[Row] = []
    rng = np.random.default_rng(1)
    seqs = [rng.integers(0, 11, size=50) for _ in range(1000 if not quick else 200)]
    strs = ["".join(chr(97 + int(c)) for c in s) for s in seqs]
    try:
        from rapidfuzz.distance import LCSseq  # type: ignore[import-not-found]
        from rapidfuzz.process import cdist  # type: ignore[import-not-found]
    except ImportError:
        LCSseq = None  # noqa: N806
    t_one = best_of(lambda: pts.lcs_len(strs[0], strs[1]), repeat)
    t_one_rf = best_of(lambda: LCSseq.similarity(strs[0], strs[1]), repeat) if LCSseq else None
    rows.append(("one LCS call from Python, 50x50 (str)", t_one, t_one_rf, "rapidfuzz LCSseq.similarity", ""))
    n = len(strs)  # the many-vs-many case: every string against every string
    # threads=1: single-threaded like every row (cdist's default workers=1).
    t_mat = best_of(lambda: pts.lcs_matrix(seqs, seqs, threads=1), repeat, 0.5)
    t_mat_rf = best_of(lambda: cdist(strs, strs, scorer=LCSseq.similarity), repeat, 0.5) if LCSseq else None
    rows.append((f"LCS matrix {n}x{n}, 50 symbols", t_mat, t_mat_rf, "rapidfuzz process.cdist",
                 f"{n * n / t_mat / 1e6:.1f}M pairs/s"))

    return rows
