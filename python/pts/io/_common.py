"""What every file format shares: the error type, header conventions, the time column, and the
checks that turn raw columns into a :class:`~pts.recording.Recording` (NaN policy, clock, channels).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from .._validate import FloatArray
from ..recording import Recording

NAN_POLICIES = ("reject", "interpolate")

# Header names taken as the time column (case-insensitive), and time units in seconds.
TIME_NAMES = ("time", "t", "timestamp", "time_s", "time_ms", "time_us", "time_ns")
TIME_UNITS = {"s": 1.0, "sec": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "ns": 1e-9}
_HEADER = re.compile(r"^(?P<name>.*?)\s*\[(?P<unit>[^\[\]]*)\]$")


class RecordingFileError(ValueError):
    """A recording file that cannot be read as one: says which file and where."""

    def __init__(self, path: str | Path, message: str):
        self.path = str(path)
        super().__init__(f"{path}: {message}")


def split_header(cell: str) -> tuple[str, str]:
    """``"l_hip_pitch_enc [deg]"`` → ``("l_hip_pitch_enc", "deg")``; no brackets → unit ``""``."""
    cell = cell.strip()
    m = _HEADER.match(cell)
    return (m["name"].strip(), m["unit"].strip()) if m else (cell, "")


def join_header(name: str, unit: str) -> str:
    """The inverse of :func:`split_header`."""
    return f"{name} [{unit}]" if unit else name


def find_time_column(
    path: str | Path, names: Sequence[str], units: Sequence[str], time_column: str | None
) -> tuple[int | None, float]:
    """Index of the time column (or None) and the factor that converts it to seconds."""
    if time_column is not None:
        if time_column not in names:
            raise RecordingFileError(path, f"no time column {time_column!r}; columns: {list(names)}")
        i = list(names).index(time_column)
    else:
        hits = [i for i, n in enumerate(names) if n.lower() in TIME_NAMES]
        if not hits:
            return None, 1.0
        if len(hits) > 1:
            raise RecordingFileError(
                path, f"several time columns {[names[i] for i in hits]}; choose one with time_column="
            )
        i = hits[0]
    unit = units[i].strip()
    suffix = names[i].lower().rpartition("_")[2]
    if not unit and names[i].lower().startswith("time_") and suffix in TIME_UNITS:
        unit = suffix
    if unit and unit not in TIME_UNITS:
        raise RecordingFileError(path, f"time column {names[i]!r} has unit {unit!r}; known: {sorted(TIME_UNITS)}")
    return i, TIME_UNITS[unit] if unit else 1.0


def check_writable_names(names: Sequence[str]) -> None:
    """A channel may not be named like a time column: the file would not read back."""
    clash = [n for n in names if n.lower() in TIME_NAMES]
    if clash:
        raise ValueError(f"channel names {clash} clash with the time column (names {list(TIME_NAMES)} are read as time)")


def _interpolate_nan(path: str | Path, t: FloatArray, x: FloatArray, names: Sequence[str]) -> FloatArray:
    x = x.copy()
    for c in range(x.shape[1]):
        bad = np.isnan(x[:, c])
        if bad.all():
            raise RecordingFileError(path, f"channel {names[c]!r} has no values (all NaN/empty)")
        if bad.any():
            # Linear in time between valid neighbours; the ends hold the nearest valid value.
            x[bad, c] = np.interp(t[bad], t[~bad], x[~bad, c])
    return x


def build(
    path: str | Path,
    *,
    data: FloatArray,
    names: Sequence[str],
    units: Sequence[str],
    time: FloatArray | None,
    rate_hz: float | None,
    nan: str = "reject",
    channels: Sequence[str] | None = None,
    where: Callable[[int], str] = lambda i: f"row {i}",
) -> Recording:
    """A Recording from a file's columns, with the file-level checks and error messages.

    Args:
        data: float64 ``(N, C)``; NaN marks a missing value.
        time: ``(N,)`` stamps in seconds, or None (then ``rate_hz`` is required).
        nan: ``"reject"`` (NaN is an error) or ``"interpolate"`` (linear in time).
        channels: if given, these channels must exist; the result holds only them, in this order.
        where: names a data row for messages (e.g. ``"line 7"``).
    """
    if nan not in NAN_POLICIES:
        raise ValueError(f"nan must be one of {NAN_POLICIES}, got {nan!r}")
    names, units = list(names), list(units)
    if len(set(names)) != len(names):
        raise RecordingFileError(path, f"repeated column names {sorted({n for n in names if names.count(n) > 1})}")
    if any(not n for n in names):
        raise RecordingFileError(path, f"a column has no name (header {names})")
    if channels is not None:
        missing = [c for c in channels if c not in names]
        if missing:
            raise RecordingFileError(path, f"missing channels {missing}; the file has {names}")
        cols = [names.index(c) for c in channels]
        data, names, units = data[:, cols], [names[c] for c in cols], [units[c] for c in cols]
    if time is not None:
        if np.isnan(time).any():
            raise RecordingFileError(path, f"{where(int(np.flatnonzero(np.isnan(time))[0]))}: the time stamp is missing")
        d = np.diff(time)
        if d.size and not (d > 0).all():
            i = int(np.flatnonzero(~(d > 0))[0]) + 1
            raise RecordingFileError(
                path, f"{where(i)}: time is not increasing ({float(time[i])!r} s after {float(time[i - 1])!r} s)"
            )
    elif rate_hz is None:
        raise RecordingFileError(
            path, f"no time column (name one {'/'.join(TIME_NAMES[:3])}, e.g. 'time [s]') and no rate given; "
            "pass time_column= or rate_hz="
        )
    if np.isinf(data).any():
        r, c = (int(v[0]) for v in np.nonzero(np.isinf(data)))
        raise RecordingFileError(path, f"{where(r)}, channel {names[c]!r}: infinite value")
    if np.isnan(data).any():
        if nan == "reject":
            r, c = (int(v[0]) for v in np.nonzero(np.isnan(data)))
            n_bad = int(np.isnan(data).sum())
            raise RecordingFileError(
                path, f"{where(r)}, channel {names[c]!r}: missing or NaN value ({n_bad} in all); "
                "pass nan='interpolate' (CLI: --nan interpolate) to fill gaps linearly in time"
            )
        t = time if time is not None else np.arange(len(data)) / float(rate_hz)  # type: ignore[arg-type]
        data = _interpolate_nan(path, t, data, names)
    try:
        return Recording(data, rate_hz=rate_hz, time=time, channel_names=tuple(names), units=tuple(units))
    except ValueError as e:
        raise RecordingFileError(path, str(e)) from None
