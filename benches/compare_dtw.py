"""DTW rows of benches/compare.py: pts.dtw, pts.dtw_matrix and g^T against dtaidistance.

Windows: pts's ``window=w`` is the band |i - j| <= w; dtaidistance's ``window=w`` is
-(w-1) - max(0, n-m) <= j - i <= (w-1) + max(0, m-n). For equal lengths they coincide at
dtaidistance ``w + 1`` (values checked equal); for 240 vs 320 no setting coincides, so the
windowed row gives both bands the same width (2w + 1 = 80 + 2w' - 1 diagonals) and says so.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

import pts
from _timing import Row, best_of

try:
    from dtaidistance import dtw as dtai  # type: ignore[import-not-found]
except ImportError:
    dtai = None


def once(fn: Callable[[], object], repeat: int) -> float:
    """Best wall time of `repeat` single calls (for calls of a second or more)."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= 1e-9 * max(1.0, abs(b))


def pair_rows(repeat: int) -> list[Row]:
    """pts.dtw per call against dtaidistance distance_fast, with and without a band."""
    rows: list[Row] = []
    rng = np.random.default_rng(2)
    # (n, m, pts window, dtaidistance window, same band?)
    for n, m, wp, wd, same in ((240, 320, None, None, True), (240, 320, 100, 61, False),
                               (50, 50, None, None, True), (50, 50, 5, 6, True)):
        a, b = rng.normal(size=n), rng.normal(size=m)
        kp = {} if wp is None else {"window": wp}
        kd = {} if wd is None else {"window": wd}
        t_p = best_of(lambda: pts.dtw(a, b, **kp), repeat)
        t_d = None
        if dtai is not None:
            if same:
                assert _close(pts.dtw(a, b, **kp), dtai.distance_fast(a, b, **kd))
            t_d = best_of(lambda: dtai.distance_fast(a, b, **kd), repeat)
        band = "" if wp is None else (f", window {wp} (peer window={wd}: " +
                                      ("the same band)" if same else "a band as wide)"))
        rows.append((f"dtw {n} vs {m} samples{band}", t_p, t_d, "dtaidistance distance_fast",
                     f"{n * m / t_p / 1e9:.2f}G cells/s (full table)"))
    return rows


def matrix_rows(quick: bool, repeat: int) -> list[Row]:
    """pts.dtw_matrix against dtaidistance distance_matrix_fast, one core and two."""
    rows: list[Row] = []
    rng = np.random.default_rng(3)
    k_var, k_eq = (60, 300) if quick else (200, 1000)
    cases = [
        (f"{k_var} series of 100-300 samples", [rng.normal(size=int(k)) for k in rng.integers(100, 301, k_var)]),
        (f"{k_eq} series of 50 samples", list(rng.normal(size=(k_eq, 50)))),
    ]
    reps = 1 if quick else min(repeat, 2)
    for label, S in cases:
        cells = sum(len(x) * len(y) for i, x in enumerate(S) for y in S[i + 1:])
        got = pts.dtw_matrix(S, threads=1)
        if dtai is not None:
            want = dtai.distance_matrix_fast(S, parallel=False)
            iu = np.triu_indices(len(S), 1)
            assert np.max(np.abs(got[iu] - want[iu]) / want[iu]) <= 1e-9
        for threads, parallel in ((1, False), (2, True)):
            t_p = once(lambda: pts.dtw_matrix(S, threads=threads), max(reps, 2))
            t_d = None
            if dtai is not None:
                t_d = once(lambda: dtai.distance_matrix_fast(S, parallel=parallel), reps)
            rows.append((f"dtw_matrix {label}, threads={threads}", t_p, t_d,
                         f"distance_matrix_fast parallel={parallel}", f"{cells / t_p / 1e9:.2f}G cells/s"))
    return rows


def cases(quick: bool, repeat: int) -> list[Row]:
    """The DTW rows; the peer columns are None where dtaidistance is not installed."""
    rows: list[Row] = []
    rng = np.random.default_rng(1)
    ref = rng.normal(size=(320, 11))
    cur = rng.normal(size=(240, 11))
    t_tw = best_of(lambda: pts.similarity_tw(ref, cur), repeat)
    t_dt = None
    if dtai is not None:
        cols_r = [np.ascontiguousarray(ref[:, i]) for i in range(11)]
        cols_c = [np.ascontiguousarray(cur[:, i]) for i in range(11)]
        want = sum(dtai.distance_fast(c, r) for c, r in zip(cols_c, cols_r))
        got = sum(pts.dtw(c, r) for c, r in zip(cols_c, cols_r))
        assert abs(want - got) < 1e-9 * max(1.0, want), (want, got)
        t_dt = best_of(lambda: [dtai.distance_fast(c, r) for c, r in zip(cols_c, cols_r)], repeat)
    rows.append(("g^T over 11 channels, 240 vs 320 samples", t_tw, t_dt, "11 x dtaidistance distance_fast",
                 f"{11 * 240 * 320 / t_tw / 1e6:.0f}M cells/s"))
    rows += pair_rows(repeat)
    rows += matrix_rows(quick, repeat)
    return rows


if __name__ == "__main__":
    import argparse

    from _timing import fmt_time

    ap = argparse.ArgumentParser(description="The DTW rows of benches/compare.py alone.")
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    print(f"SIMD path: {pts.simd_path()}")
    for case, tp, tq, peer, note in cases(args.quick, 2 if args.quick else 5):
        ratio = f"{tq / tp:.2f}x" if tq else "-"
        print(f"{case:<70} {fmt_time(tp):>10} {fmt_time(tq) if tq else '-':>10} {ratio:>8}  {peer:<36} {note}")
