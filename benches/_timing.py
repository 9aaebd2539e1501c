"""Timing helpers shared by the comparison benchmarks (best-of wall time, readable units)."""

from __future__ import annotations

import time
from collections.abc import Callable

#: One table row: (case, pts seconds per call, peer seconds per call or None, peer name, notes).
Row = tuple[str, float, float | None, str, str]


def best_of(fn: Callable[[], object], repeat: int, min_time: float = 0.2) -> float:
    """Best wall time of one call (s), over `repeat` rounds of enough calls to last `min_time`."""
    fn()
    calls = 1
    while True:
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        dt = time.perf_counter() - t0
        if dt >= min_time or calls > 1_000_000:
            break
        calls *= 4
    best = dt / calls
    for _ in range(repeat - 1):
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, (time.perf_counter() - t0) / calls)
    return best


def fmt_time(s: float) -> str:
    for unit, f in (("s", 1), ("ms", 1e3), ("µs", 1e6), ("ns", 1e9)):
        if s * f >= 1 or unit == "ns":
            return f"{s * f:.3g} {unit}"
    return f"{s:.3g} s"
