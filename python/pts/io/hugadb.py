"""HuGaDB text files (Human Gait Database v2): leg IMUs + EMG with an activity id per sample.

Layout read::

    #Activity	sitting standing_up standing ...     <- comment lines (``#``)
    #ActivityID	5 7 8 ...
    acc_rf_x	acc_rf_y	...	EMG_l	act          <- header, tab-separated
    -7684	-1200	...	127	5                    <- one row per sample, integers

The ``act`` column is the activity id of each sample (1 walking, 2 running, 3 going up, 4 going
down, 5 sitting, 6 sitting down, 7 standing up, 8 standing, 9 bicycling, 10 up by elevator,
11 down by elevator, 12 sitting in car); every other column is a channel (raw sensor counts).
The files carry no clock: the database holds 2.11 M samples in 35,903 s, so
:data:`RATE_HZ` ≈ 58.8 Hz is assumed unless ``rate_hz`` is given.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from .._validate import IntArray
from ..recording import Recording
from ._common import RecordingFileError, build

# Mean sampling rate of HuGaDB v2 (Hz): 2.11 M samples in 35,903 s.
RATE_HZ = 2.11e6 / 35_903

ACTIVITIES = {
    1: "walking", 2: "running", 3: "going_up", 4: "going_down", 5: "sitting", 6: "sitting_down",
    7: "standing_up", 8: "standing", 9: "bicycling", 10: "up_by_elevator", 11: "down_by_elevator",
    12: "sitting_in_car",
}

LABEL_COLUMN = "act"


def read_labelled(path: str | Path, rate_hz: float | None = None) -> tuple[Recording, IntArray]:
    """The whole file: its channels as one Recording and the activity id of each sample.

    Args:
        rate_hz: sampling rate (Hz); default :data:`RATE_HZ`.

    Returns:
        ``(recording, act)``: ``N × C`` channels (every column but ``act``, in file order) and
        int64 ``(N,)`` activity ids.

    Raises:
        RecordingFileError: no header, no ``act`` column, a ragged row or a non-number.
    """
    rate = RATE_HZ if rate_hz is None else rate_hz
    with open(path, encoding="utf-8-sig") as fh:
        lines = [(n, ln) for n, ln in enumerate(fh.read().splitlines(), start=1)
                 if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise RecordingFileError(path, "no header row (empty file)")
    names = [c.strip() for c in lines[0][1].split("\t")]
    if LABEL_COLUMN not in names:
        raise RecordingFileError(path, f"no {LABEL_COLUMN!r} column; columns: {names}")
    body = lines[1:]
    try:
        table = np.loadtxt(io.StringIO("\n".join(ln for _, ln in body)), delimiter="\t", ndmin=2)
    except ValueError:
        for lineno, ln in body:  # name the first bad line
            cells = ln.split("\t")
            if len(cells) != len(names):
                raise RecordingFileError(path, f"line {lineno}: {len(cells)} fields, the header has {len(names)}") from None
            for c in cells:
                try:
                    float(c)
                except ValueError:
                    raise RecordingFileError(path, f"line {lineno}: {c.strip()!r} is not a number") from None
        raise
    if table.size == 0:
        table = np.empty((0, len(names)))
    if table.shape[1] != len(names):
        raise RecordingFileError(path, f"rows have {table.shape[1]} fields, the header has {len(names)}")
    k = names.index(LABEL_COLUMN)
    act = table[:, k]
    if not np.array_equal(act, np.round(act)):
        raise RecordingFileError(path, f"the {LABEL_COLUMN!r} column must hold whole activity ids")
    keep = [i for i in range(len(names)) if i != k]
    rec = build(path, data=table[:, keep], names=[names[i] for i in keep], units=[""] * len(keep), time=None,
                rate_hz=rate, where=lambda i: f"line {body[i][0]}")
    return rec, act.astype(np.int64)


def segments(act: IntArray) -> list[tuple[int, int, int]]:
    """Runs of one activity: ``(activity_id, start, stop)`` sample indices, ``stop`` exclusive."""
    a = np.asarray(act)
    if a.size == 0:
        return []
    cuts = np.flatnonzero(np.diff(a) != 0) + 1
    starts = np.concatenate([[0], cuts])
    stops = np.concatenate([cuts, [a.size]])
    return [(int(a[s]), int(s), int(e)) for s, e in zip(starts, stops)]


def read_segments(path: str | Path, rate_hz: float | None = None) -> list[tuple[Recording, int, int, int]]:
    """Each run of one activity as ``(recording, activity_id, start, stop)``, in file order.

    ``start``/``stop`` are sample indices of the whole file (``stop`` exclusive); the recording
    is ``rec[start:stop]`` of :func:`read_labelled` (channels without ``act``), with
    ``meta["activity"]`` the activity's name.
    """
    rec, act = read_labelled(path, rate_hz)
    out = []
    for a, s, e in segments(act):
        seg = rec[s:e]
        seg.meta.update(activity=ACTIVITIES.get(a, str(a)), activity_id=a, start=s, stop=e)
        out.append((seg, a, s, e))
    return out
