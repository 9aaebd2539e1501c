"""NPZ recordings (``numpy.savez``): arrays by name, no pickles.

Keys written: ``data`` (N × C float64), ``channel_names`` and ``units`` (str arrays), ``time``
(N stamps in s, when the recording has them) and ``rate_hz`` (a scalar, when known). Files
written by ``pts.sim`` (``values``, ``times``, ``rate``, ``channel_names``) are read as well.
"""

from __future__ import annotations

import zipfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..recording import Recording
from ._common import RecordingFileError, build

SUFFIXES = (".npz",)

# (data, time, rate) key names of the layouts we know: ours, then pts.sim's Recording.save.
_LAYOUTS = (("data", "time", "rate_hz"), ("values", "times", "rate"))


def read(
    path: str | Path,
    *,
    rate_hz: float | None = None,
    channels: Sequence[str] | None = None,
    nan: str = "reject",
    time_column: str | None = None,
) -> Recording:
    """Read an NPZ recording; arguments as :func:`pts.io.csv.read`. ``time_column`` is not
    used: an NPZ file keeps its stamps in the array ``time`` (pts.sim's: ``times``).

    Raises:
        RecordingFileError: not an NPZ file, unknown keys, or bad contents.
    """
    try:
        z = np.load(path, allow_pickle=False)
    except (zipfile.BadZipFile, ValueError, EOFError) as e:
        raise RecordingFileError(path, f"not a readable .npz file ({e})") from None
    with z:
        keys = set(z.files)
        layout = next((lay for lay in _LAYOUTS if lay[0] in keys), None)
        if layout is None or "channel_names" not in keys:
            raise RecordingFileError(
                path, f"expected arrays 'data' and 'channel_names' (and 'time' or 'rate_hz'); found {sorted(keys)}"
            )
        dk, tk, rk = layout
        try:
            data = np.asarray(z[dk], dtype=np.float64)
        except (TypeError, ValueError):
            raise RecordingFileError(path, f"array {dk!r} is not numeric (dtype {z[dk].dtype})") from None
        if data.ndim != 2:
            raise RecordingFileError(path, f"array {dk!r} must be 2-D (samples × channels), got shape {data.shape}")
        names = [str(s) for s in z["channel_names"].tolist()]
        units = [str(s) for s in z["units"].tolist()] if "units" in keys else [""] * len(names)
        if len(names) != data.shape[1] or len(units) != data.shape[1]:
            raise RecordingFileError(
                path, f"{len(names)} channel names and {len(units)} units for {data.shape[1]} channels"
            )
        time = np.asarray(z[tk], dtype=np.float64) if tk in keys else None
        if time is not None and time.shape != (data.shape[0],):
            raise RecordingFileError(path, f"'{tk}' has shape {time.shape}, expected ({data.shape[0]},)")
        rate = rate_hz if rate_hz is not None else (float(z[rk]) if rk in keys else None)
    return build(path, data=data, names=names, units=units, time=time, rate_hz=rate, nan=nan, channels=channels)


def write(rec: Recording, path: str | Path) -> None:
    """Write ``rec`` as an uncompressed NPZ file (fast to read; floats exact)."""
    arrays: dict[str, Any] = dict(
        data=rec.data, channel_names=np.array(rec.channel_names, dtype=str),
        units=np.array(rec.units, dtype=str),
    )
    if rec.time is not None:
        arrays["time"] = rec.time
    if rec.rate_hz is not None:
        arrays["rate_hz"] = np.float64(rec.rate_hz)
    with open(path, "wb") as fh:  # a file object: savez would otherwise append ".npz"
        np.savez(fh, **arrays)
