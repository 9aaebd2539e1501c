"""The two timed steps of an evaluation — encoding every recording once, comparing the pairs the
metrics need — in this process or spread over a process pool (``jobs`` processes).

The times returned are the sums of the time spent inside the method's own calls (``prepare``,
``similarity``), measured where they ran: work done, not wall-clock, so they do not change with
``jobs`` (up to the cores' contention).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from typing import Any

import numpy as np

from .._validate import FloatArray
from ..recording import Recording
from .methods import Method

Progress = Callable[[int, int, str], None]  # (done, total, what)

_worker_state: dict[str, Any] = {}


def _prepare_chunk(method: Method, recs: Sequence[Recording]) -> tuple[list[Any], float]:
    t0 = time.perf_counter()
    reps = method.prepare(recs)
    return reps, time.perf_counter() - t0


def _init_compare(method: Method, reps: Sequence[Any]) -> None:
    _worker_state["method"], _worker_state["reps"] = method, reps


def _compare_chunk(pairs: Sequence[tuple[int, int]]) -> tuple[list[float], float]:
    method, reps = _worker_state["method"], _worker_state["reps"]
    sim = method.similarity
    t0 = time.perf_counter()
    out = [sim(reps[a], reps[b]) for a, b in pairs]
    return out, time.perf_counter() - t0


def _chunks(n: int, jobs: int, per_job: int) -> list[range]:
    size = max(1, math.ceil(n / (jobs * per_job)))
    return [range(i, min(n, i + size)) for i in range(0, n, size)]


def _pool(jobs: int, **kw: Any) -> ProcessPoolExecutor:
    # spawn: pts may have threads (the Rust core's pool) that fork would copy in a bad state.
    return ProcessPoolExecutor(max_workers=jobs, mp_context=get_context("spawn"), **kw)


def prepare_all(
    method: Method, recordings: Sequence[Recording], *, jobs: int = 1, progress: Progress | None = None,
) -> tuple[list[Any], float]:
    """``(reps, seconds)``: ``method.prepare`` of every recording, in order, and the total time
    it took (s). ``method.setup`` runs first, here, on the whole collection."""
    n = len(recordings)
    method.setup(recordings)
    label = f"{method.name}: encode"
    if jobs <= 1 or n < 2:
        reps, seconds = [], 0.0
        for i, r in enumerate(recordings, start=1):
            part, dt = _prepare_chunk(method, [r])
            reps += part
            seconds += dt
            if progress:
                progress(i, n, label)
        return reps, seconds
    chunks = _chunks(n, jobs, 4)
    reps, seconds, done = [], 0.0, 0
    with _pool(jobs) as pool:
        futures = [pool.submit(_prepare_chunk, method, [recordings[i] for i in c]) for c in chunks]
        for c, fut in zip(chunks, futures):
            part, dt = fut.result()
            reps += part
            seconds += dt
            done += len(c)
            if progress:
                progress(done, n, label)
    return reps, seconds


def compare_all(
    method: Method, reps: Sequence[Any], pairs: Sequence[tuple[int, int]], *, jobs: int = 1,
    progress: Progress | None = None,
) -> tuple[FloatArray, float]:
    """``(S, seconds)``: ``S[a, b] = method.similarity(reps[a], reps[b])`` for each pair (NaN
    elsewhere), ``(n, n)`` float64, and the total time of the comparisons (s)."""
    n = len(reps)
    S = np.full((n, n), np.nan)
    pairs = list(pairs)
    label = f"{method.name}: compare"
    chunks = _chunks(len(pairs), max(1, jobs), 10)
    seconds, done = 0.0, 0
    if jobs <= 1 or len(chunks) < 2:
        _init_compare(method, reps)
        results = (_compare_chunk([pairs[i] for i in c]) for c in chunks)
        for c, (vals, dt) in zip(chunks, results):
            seconds += dt
            done += _store(S, pairs, c, vals)
            if progress:
                progress(done, len(pairs), label)
        _worker_state.clear()
        return S, seconds
    with _pool(jobs, initializer=_init_compare, initargs=(method, list(reps))) as pool:
        futures = [pool.submit(_compare_chunk, [pairs[i] for i in c]) for c in chunks]
        for c, fut in zip(chunks, futures):
            vals, dt = fut.result()
            seconds += dt
            done += _store(S, pairs, c, vals)
            if progress:
                progress(done, len(pairs), label)
    return S, seconds


def _store(S: FloatArray, pairs: Sequence[tuple[int, int]], idx: range, vals: Sequence[float]) -> int:
    for i, v in zip(idx, vals):
        a, b = pairs[i]
        S[a, b] = v
    return len(idx)
