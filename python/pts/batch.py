"""Many trials at once: one clock for all, encode each, and a plain summary of each PTS."""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .encoding import Encoding, encode, encode_each
from .recording import Recording
from .spec import SensorSpec

if TYPE_CHECKING:
    from .execution import Backend

# Two trials' rates are "the same" within this relative difference (rates estimated from
# rounded stamps differ a little).
_RATE_RTOL = 1e-3


def common_clock(recordings: Sequence[Recording], rate_hz: float | None = None) -> list[Recording]:
    """The recordings on one evenly spaced clock, as RSST (which counts samples) needs.

    With ``rate_hz``, each recording is resampled to it (:meth:`Recording.resample`: linear
    interpolation, low-passed first where it lowers the rate). Without, they are
    returned as they are, after checking that each is evenly sampled and all share one rate.

    Raises:
        ValueError: uneven time stamps or different rates (pass ``rate_hz`` to resample).
    """
    if rate_hz is not None:
        return [r.resample(rate_hz) for r in recordings]
    rates = []
    for i, r in enumerate(recordings):
        if not r.is_uniform:
            raise ValueError(f"trial {i}: time stamps are not evenly spaced; resample it (rate_hz= / --rate HZ)")
        rates.append(_rate(r))
    _check_rates(rates)
    return list(recordings)


def _rate(r: Recording) -> float | None:
    return r.sample_rate_hz if len(r) > 1 or r.rate_hz else None


def _check_rates(rates: Sequence[float | None]) -> None:
    known = [x for x in rates if x is not None]
    if known and max(known) - min(known) > _RATE_RTOL * max(known):
        raise ValueError(
            f"trials have different rates ({min(known):g} to {max(known):g} Hz); n_r and n_c count samples, "
            "so resample them to one rate (rate_hz= / --rate HZ)"
        )


def load_trials(
    paths: Sequence[str | Path],
    *,
    rate_hz: float | None = None,
    progress: Callable[[int, int, str], None] | None = None,
    **load_options: Any,
) -> list[Recording]:
    """Read trial files (:func:`pts.io.load_many`) and put them on one clock
    (:func:`common_clock`): the first step of ``pts encode`` / ``reference`` / ``tune``.

    Args:
        rate_hz: resample every trial to this rate (Hz); None = keep, but check they agree.
        load_options: passed to :func:`pts.io.load` (``nan=``, ``channels=``, ``time_column=``,
            and ``input_rate_hz=`` for files without time stamps).
    """
    from . import io

    if "input_rate_hz" in load_options:
        load_options["rate_hz"] = load_options.pop("input_rate_hz")
    recs = io.load_many(paths, progress=progress, **load_options)
    try:
        return common_clock(recs, rate_hz)
    except ValueError as e:
        m = re.match(r"trial (\d+): (.*)", str(e))
        if m:  # name the file rather than its position
            raise ValueError(f"{paths[int(m[1])]}: {m[2]}") from None
        raise


def encode_many(
    recordings: Sequence[Recording],
    specs: Sequence[SensorSpec],
    *,
    progress: Callable[[int, int], None] | None = None,
    workers: int = 1,
) -> list[Encoding]:
    """:func:`pts.encode` of each recording, in order; ``progress(i, n)`` after each.

    ``workers > 1`` encodes chunks of recordings on that many threads, each chunk in one call
    to the Rust core (:func:`pts.encoding.encode_each`, the GIL released once per chunk, so this
    scales with cores); ``progress`` is then called after each chunk, for each recording in it.
    """
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    n = len(recordings)
    if workers == 1 or n < 2:
        out = []
        for i, r in enumerate(recordings, start=1):
            out.append(encode(r, specs))
            if progress is not None:
                progress(i, n)
        return out
    # Chunks of recordings, one core call each (one GIL release per chunk, not per
    # recording), on `workers` threads: one thread's Python work (resolving inputs, building
    # results) overlaps another's encoding.
    # At most 16 per chunk, and at least 8 chunks per thread: Ctrl-C (or an error) cancels the
    # chunks not started and waits only for those running (the core cannot be stopped from a
    # thread), so a chunk must be a small part of the whole.
    size = max(1, min(16, math.ceil(n / (8 * workers))))
    results: list[Encoding] = []
    pool = ThreadPoolExecutor(max_workers=workers)
    try:
        futures = [pool.submit(encode_each, recordings[i : i + size], specs, threads=1) for i in range(0, n, size)]
        for start, fut in zip(range(0, n, size), futures):
            try:
                part = fut.result()
            except ValueError as e:
                m = re.match(r"recording (\d+): (.*)", str(e))
                if m:  # the position in the whole list, not in the chunk
                    raise ValueError(f"recording {start + int(m[1])}: {m[2]}") from None
                raise
            for enc in part:
                results.append(enc)
                if progress is not None:
                    progress(len(results), n)
    except BaseException:
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown()
    return results


def summary(enc: Encoding, rec: Recording, label: str = "") -> dict[str, Any]:
    """A JSON-ready description of one trial's PTS: its string, and each event's symbol,
    sample index and time (s, on the recording's clock)."""
    t = rec.times
    return {
        "trial": label,
        "n_samples": len(rec),
        "rate_hz": _rate(rec),
        "duration_s": rec.duration_s,
        "pts": enc.string,
        "n_events": len(enc),
        "events": [
            {"symbol": enc.symbols[int(c)], "sample": int(k), "time_s": float(t[k])}
            for c, k in zip(enc.codes, enc.event_times)
        ],
    }


def summarize_files(
    paths: Sequence[str | Path],
    specs: Sequence[SensorSpec],
    *,
    backend: Backend,
    rate_hz: float | None = None,
    chunk_size: int | None = None,
    progress: Callable[[int, int, str], None] | None = None,
    **load_options: Any,
) -> list[dict[str, Any]]:
    """:func:`summary` of each file, in order, with the files read and encoded on ``backend``
    (:mod:`pts.execution`): the many-files form of ``pts encode``, for a cluster.

    Each unit is a chunk of ``chunk_size`` files (default: about 64 units, at most 64 files each)
    that a worker reads, puts on the clock (``rate_hz``) and encodes; only the summaries come
    back. The result is the same as :func:`load_trials` + :func:`encode_many` + :func:`summary`.
    The workers read the paths themselves: on a cluster they must see the same files (shared
    storage). Stops at the first file that fails, like the local path.

    Raises:
        ValueError: ``chunk_size < 1``, a data error in a file (named), or trials at different
            rates (without ``rate_hz``).
        OSError: a file a worker cannot read.
    """
    from .execution import UnitsFailed

    n = len(paths)
    if chunk_size is None:
        chunk_size = max(1, min(64, math.ceil(n / 64)))
    if not isinstance(chunk_size, int) or chunk_size < 1:
        raise ValueError(f"chunk_size must be an int >= 1, got {chunk_size!r}")
    if "input_rate_hz" in load_options:
        load_options["rate_hz"] = load_options.pop("input_rate_hz")
    chunks = [(i, tuple(str(p) for p in paths[i:i + chunk_size])) for i in range(0, n, chunk_size)]
    fn = functools.partial(_summarize_chunk, tuple(specs), rate_hz, load_options)
    out: list[dict[str, Any] | None] = [None] * n
    done = 0
    try:
        for (start, chunk), summaries in backend.map_unordered(fn, chunks, fail_fast=True):
            out[start:start + len(chunk)] = summaries
            done += len(chunk)
            if progress is not None:
                progress(done, n, chunk[-1])
    except UnitsFailed as e:
        cause = e.failures[0].error
        if isinstance(cause, (ValueError, OSError)):
            raise cause from None  # the file's own error, as the local path reports it
        raise
    if rate_hz is None:
        _check_rates([s["rate_hz"] for s in out if s is not None])
    return [s for s in out if s is not None]


def _summarize_chunk(
    specs: tuple[SensorSpec, ...], rate_hz: float | None, load_options: dict[str, Any],
    unit: tuple[int, tuple[str, ...]],
) -> list[dict[str, Any]]:
    from . import io

    out = []
    for path in unit[1]:
        rec = io.load(path, **load_options)
        if rate_hz is not None:
            rec = rec.resample(rate_hz)
        elif not rec.is_uniform:
            raise ValueError(f"{path}: time stamps are not evenly spaced; resample it (rate_hz= / --rate HZ)")
        out.append(summary(encode(rec, specs), rec, path))
    return out
