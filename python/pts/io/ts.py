"""The UEA/sktime ``.ts`` format: many labelled cases in one file (time-series classification
archives, e.g. BasicMotions).

Layout read::

    # comment lines
    @problemName BasicMotions
    @timeStamps false
    @univariate false
    @dimensions 6
    @classLabel true Standing Running Walking Badminton
    @data
    0.1,0.2,0.3:1.0,1.1,1.2:Standing      <- one case: channels split by ':', values by ','

The last ``:``-field of a case is its class label when ``@classLabel true`` (or its target with
``@targetLabel true``). ``?`` is a missing value (NaN, rejected unless ``nan="interpolate"``).
With ``@timeStamps true`` a channel is ``(t,v),(t,v),…`` and the stamps (s) become the clock.
Each case becomes one :class:`~pts.Recording` with channels ``dim_0``, ``dim_1``, … (sktime's
names); all channels of one case must have the same length. The format has no sampling rate:
pass ``rate_hz`` (BasicMotions: 10 Hz), else one sample per second is assumed.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .._validate import FloatArray
from ..recording import Recording
from ._common import RecordingFileError, build

SUFFIXES = (".ts",)

# Sampling rate (Hz) assumed when neither the file nor the caller gives one.
DEFAULT_RATE_HZ = 1.0

_PAIR = re.compile(r"\(\s*([^,()]+?)\s*,\s*([^,()]+?)\s*\)")


def _number(path: str | Path, lineno: int, cell: str) -> float:
    cell = cell.strip()
    if cell in ("?", ""):
        return float("nan")
    try:
        return float(cell)
    except ValueError:
        raise RecordingFileError(path, f"line {lineno}: {cell!r} is not a number") from None


def _flag(path: str | Path, lineno: int, key: str, words: list[str]) -> bool:
    if not words or words[0].lower() not in ("true", "false"):
        raise RecordingFileError(path, f"line {lineno}: {key} must be followed by true or false")
    return words[0].lower() == "true"


def _channel(path: str | Path, lineno: int, field: str, stamped: bool) -> tuple[FloatArray, FloatArray | None]:
    """One channel's values ``(n,)`` and, when stamped, its time stamps ``(n,)``."""
    if stamped:
        pairs = _PAIR.findall(field)
        if not pairs and field.strip():
            raise RecordingFileError(path, f"line {lineno}: expected (time,value) pairs, got {field[:40]!r}")
        t = np.array([_number(path, lineno, a) for a, _ in pairs])
        v = np.array([_number(path, lineno, b) for _, b in pairs])
        return v, t
    return np.array([_number(path, lineno, c) for c in field.split(",")]) if field.strip() else np.empty(0), None


def _where(lineno: int) -> Callable[[int], str]:
    return lambda i: f"line {lineno}, sample {i}"


def read_cases(
    path: str | Path, rate_hz: float | None = None, *, nan: str = "reject"
) -> list[tuple[Recording, str]]:
    """Every case of a ``.ts`` file as ``(recording, label)``, in file order.

    Args:
        rate_hz: sampling rate (Hz) of files without time stamps (default
            :data:`DEFAULT_RATE_HZ`, one sample per second: the format stores no rate).
        nan: ``"reject"`` (default) or ``"interpolate"`` missing values (``?``).

    Returns:
        one ``(Recording, label)`` per data line: ``N × C`` samples (C = ``@dimensions``),
        channels ``dim_0 … dim_{C-1}``; ``label`` is ``""`` when the file has no labels.
        ``recording.meta`` holds ``problem`` (the ``@problemName``) and ``case`` (0-based).

    Raises:
        RecordingFileError: (a ValueError) naming the file and line: no ``@data``, a case with
            a different number of channels, channels of different lengths, a bad number, a
            label not among the ``@classLabel`` names.
    """
    rate = DEFAULT_RATE_HZ if rate_hz is None else rate_hz
    problem, stamped, labelled, classes, dims = "", False, False, None, None
    in_data = False
    out: list[tuple[Recording, str]] = []
    with open(path, encoding="utf-8-sig") as fh:
        lines = fh.read().splitlines()
    for lineno, raw in enumerate(lines, start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        if not in_data:
            if not line.startswith("@"):
                raise RecordingFileError(path, f"line {lineno}: expected a @keyword before @data, got {line[:40]!r}")
            key, *words = line.split()
            key = key.lower()
            if key == "@problemname":
                problem = " ".join(words)
            elif key == "@timestamps":
                stamped = _flag(path, lineno, key, words)
            elif key in ("@classlabel", "@targetlabel"):
                labelled = _flag(path, lineno, key, words)
                classes = words[1:] if key == "@classlabel" and labelled and len(words) > 1 else None
            elif key == "@dimensions":
                try:
                    dims = int(words[0])
                except (IndexError, ValueError):
                    raise RecordingFileError(path, f"line {lineno}: @dimensions needs a whole number") from None
            elif key == "@data":
                in_data = True
            continue  # @univariate, @equalLength, @seriesLength, @missing: checked by the data
        fields = line.split(":")
        label = ""
        if labelled:
            label = fields.pop().strip()
            if classes is not None and label not in classes:
                raise RecordingFileError(path, f"line {lineno}: label {label!r} is not one of {classes}")
        if dims is None:
            dims = len(fields)
        if len(fields) != dims:
            raise RecordingFileError(path, f"line {lineno}: {len(fields)} channels, but the file has {dims}")
        chans = [_channel(path, lineno, f, stamped) for f in fields]
        lengths = {v.size for v, _ in chans}
        if len(lengths) != 1:
            raise RecordingFileError(
                path, f"line {lineno}: channels of different lengths {sorted(lengths)}; one Recording needs one length"
            )
        time = chans[0][1]
        if time is not None and any(t is None or not np.array_equal(t, time) for _, t in chans):
            raise RecordingFileError(path, f"line {lineno}: channels have different time stamps")
        data = np.column_stack([v for v, _ in chans])
        rec = build(
            path, data=data, names=[f"dim_{i}" for i in range(dims)], units=[""] * dims, time=time,
            rate_hz=None if stamped else rate, nan=nan, where=_where(lineno),
        )
        rec.meta.update(problem=problem, case=len(out))
        out.append((rec, label))
    if not in_data:
        raise RecordingFileError(path, "no @data line: not a .ts file")
    return out
