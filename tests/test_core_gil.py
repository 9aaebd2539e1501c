"""The core releases the GIL while it computes (issue 2: "The GIL is released during computation").

A worker thread runs a long core call; the main thread keeps stamping the clock. If the GIL were
held for the whole Rust computation, the main thread would be frozen for (almost) all of it.
"""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest

import pts

RNG = np.random.default_rng(0)
CALLS = {
    "rsst": lambda: pts.rsst(RNG.normal(size=30_000), 10, 10),
    "dtw": lambda: pts.dtw(RNG.normal(size=6_000), RNG.normal(size=6_000)),
    "lcs_matrix": lambda: pts.lcs_matrix([RNG.integers(0, 6, 2_000) for _ in range(30)]),
}


@pytest.mark.parametrize("name", list(CALLS))
def test_gil_released(name):
    fn = CALLS[name]
    fn()  # warm-up (imports, allocations)
    done = threading.Event()
    span: list[float] = []

    def work() -> None:
        t0 = time.perf_counter()
        fn()
        span.append(time.perf_counter() - t0)
        done.set()

    worker = threading.Thread(target=work)
    stamps = [time.perf_counter()]
    worker.start()
    while not done.is_set():
        stamps.append(time.perf_counter())
    worker.join()
    duration = span[0]
    if duration < 0.05:
        pytest.skip(f"{name} finished in {duration:.3f}s: too fast to tell")
    largest_gap = float(np.max(np.diff(stamps))) if len(stamps) > 1 else duration
    assert largest_gap < 0.5 * duration, (
        f"main thread frozen for {largest_gap:.3f}s of a {duration:.3f}s {name} call: GIL held?"
    )
