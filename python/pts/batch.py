"""Many trials at once: one clock for all, encode each, and a plain summary of each PTS."""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

from .encoding import Encoding, encode
from .recording import Recording
from .spec import SensorSpec

# Two trials' rates are "the same" within this relative difference (rates estimated from
# rounded stamps differ a little).
_RATE_RTOL = 1e-3


def common_clock(recordings: Sequence[Recording], rate_hz: float | None = None) -> list[Recording]:
    """The recordings on one evenly spaced clock, as RSST (which counts samples) needs.

    With ``rate_hz``, each recording is resampled to it (linear interpolation). Without, they are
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
        rates.append(r.sample_rate_hz if len(r) > 1 or r.rate_hz else None)
    known = [x for x in rates if x is not None]
    if known and max(known) - min(known) > _RATE_RTOL * max(known):
        raise ValueError(
            f"trials have different rates ({min(known):g} to {max(known):g} Hz); n_r and n_c count samples, "
            "so resample them to one rate (rate_hz= / --rate HZ)"
        )
    return list(recordings)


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

    ``workers > 1`` encodes that many recordings at once on threads (the Rust core releases
    the GIL, so this scales with cores).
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
    with ThreadPoolExecutor(max_workers=workers) as pool:
        results = []
        for i, enc in enumerate(pool.map(lambda r: encode(r, specs), recordings), start=1):
            results.append(enc)
            if progress is not None:
                progress(i, n)
        return results


def summary(enc: Encoding, rec: Recording, label: str = "") -> dict[str, Any]:
    """A JSON-ready description of one trial's PTS: its string, and each event's symbol,
    sample index and time (s, on the recording's clock)."""
    t = rec.times
    return {
        "trial": label,
        "n_samples": len(rec),
        "rate_hz": rec.sample_rate_hz if len(rec) > 1 or rec.rate_hz else None,
        "duration_s": rec.duration_s,
        "pts": enc.string,
        "n_events": len(enc),
        "events": [
            {"symbol": enc.symbols[int(c)], "sample": int(k), "time_s": float(t[k])}
            for c, k in zip(enc.codes, enc.event_times)
        ],
    }
