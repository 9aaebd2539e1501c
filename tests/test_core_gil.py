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
    "rsst": lambda: pts.rsst(RNG.normal(size=200_000), 10, 10),  # ≈ 0.25 s with 16-lane blocks
    "dtw": lambda: pts.dtw(RNG.normal(size=20_000), RNG.normal(size=20_000)),  # ≈ 0.15 s
    "lcs_matrix": lambda: pts.lcs_matrix([RNG.integers(0, 6, 5_000) for _ in range(60)]),  # ≈ 0.1 s
    "dtw_matrix": lambda: pts.dtw_matrix(RNG.normal(size=(400, 300)), threads=1),  # ≈ 0.3 s
    # 150k-symbol strings and arrays: ≈ 0.3 s each (bit-parallel, ⌈n/64⌉·n words)
    "lcs_len str": lambda: pts.lcs_len("".join(RNG.choice(list("abcd"), 150_000)),
                                       "".join(RNG.choice(list("abcd"), 150_000))),
    "lcs_len codes": lambda: pts.lcs_len(RNG.integers(0, 4, 150_000), RNG.integers(0, 4, 150_000)),
    "similarity_pts": lambda: pts.similarity_pts(RNG.integers(0, 4, 150_000), RNG.integers(0, 4, 150_000)),
    "detect": lambda: pts.detect(RNG.normal(size=(200_000, 2))),
}


@pytest.mark.parametrize("name", list(CALLS))
def test_gil_released(name):
    fn = CALLS[name]
    pts.rsst(RNG.normal(size=100), 5, 5)  # warm-up (first-call costs)
    pts.dtw(RNG.normal(size=10), RNG.normal(size=10))
    pts.lcs_matrix([RNG.integers(0, 6, 10)])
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


def test_concurrent_calls_give_the_sequential_results():
    # with the GIL released, calls run truly in parallel: no shared workspace may leak between them
    from concurrent.futures import ThreadPoolExecutor

    rng = np.random.default_rng(1)
    jobs = []
    for k in range(16):
        n_r, n_c = [(10, 10), (4, 7), (12, 3), (6, 6)][k % 4]
        x = np.cumsum(rng.normal(size=3_000 + 137 * k))
        opts = [{}, {"noise_filter": "score", "normalize": "local"}, {"l_rule": "gap", "g": 2},
                {"score": "angle", "weights": "uniform"}][(k // 4) % 4]
        jobs.append((x, n_r, n_c, opts))
    seq_rsst = [pts.rsst(x, a, b, **o) for x, a, b, o in jobs]
    seqs = [rng.integers(0, 5, 100 + 50 * k) for k in range(16)]
    seq_lcs = [pts.lcs(seqs[k], seqs[-1 - k]) for k in range(16)]
    seq_dtw = [pts.dtw(jobs[k][0][:400], jobs[-1 - k][0][:300], window=150) for k in range(16)]
    with ThreadPoolExecutor(max_workers=4) as ex:
        par_rsst = list(ex.map(lambda j: pts.rsst(j[0], j[1], j[2], **j[3]), jobs * 2))
        par_lcs = list(ex.map(lambda k: pts.lcs(seqs[k], seqs[-1 - k]), list(range(16)) * 2))
        par_dtw = list(ex.map(lambda k: pts.dtw(jobs[k][0][:400], jobs[-1 - k][0][:300],
                                                window=150), list(range(16)) * 2))
    for a, b in zip(seq_rsst * 2, par_rsst):
        np.testing.assert_array_equal(a, b)
    for a, b in zip(seq_lcs * 2, par_lcs):
        np.testing.assert_array_equal(a, b)
    assert seq_dtw * 2 == par_dtw
