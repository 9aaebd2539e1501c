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
    with open(path, "rb") as fh:  # closed whatever the content (np.load leaks it on a bad archive)
        try:
            z = np.load(fh, allow_pickle=False)
        except (zipfile.BadZipFile, ValueError, EOFError, OSError) as e:
            raise RecordingFileError(path, f"not a readable .npz file ({e})") from None
        if not isinstance(z, np.lib.npyio.NpzFile):
            raise RecordingFileError(path, "holds a single .npy array, not an .npz archive of named arrays "
                                     "(save with numpy.savez(path, data=..., channel_names=..., rate_hz=...))")
        with z:
            keys = set(z.files)
            layout = next((lay for lay in _LAYOUTS if lay[0] in keys), None)
            if layout is None or "channel_names" not in keys:
                raise RecordingFileError(
                    path, f"expected arrays 'data' and 'channel_names' (and 'time' or 'rate_hz'); found {sorted(keys)}"
                )
            dk, tk, rk = layout
            data = _numeric(path, z, dk)
            if data.ndim != 2:
                raise RecordingFileError(path, f"array {dk!r} must be 2-D (samples × channels), got shape {data.shape}")
            names = _strings(path, z, "channel_names")
            units = _strings(path, z, "units") if "units" in keys else [""] * len(names)
            if len(names) != data.shape[1] or len(units) != data.shape[1]:
                raise RecordingFileError(
                    path, f"{len(names)} channel names and {len(units)} units for {data.shape[1]} channels"
                )
            time = _numeric(path, z, tk) if tk in keys else None
            if time is not None and time.shape != (data.shape[0],):
                raise RecordingFileError(path, f"'{tk}' has shape {time.shape}, expected ({data.shape[0]},)")
            rate = rate_hz if rate_hz is not None else (_scalar(path, z, rk) if rk in keys else None)
    return build(path, data=data, names=names, units=units, time=time, rate_hz=rate, nan=nan, channels=channels)


def _array(path: str | Path, z: Any, key: str) -> np.ndarray:
    try:
        return np.asarray(z[key])
    except ValueError as e:  # object arrays: numpy refuses them without pickles
        raise RecordingFileError(path, f"array {key!r} cannot be read ({e}); pickled objects are never loaded") from None
    except (zipfile.BadZipFile, EOFError, OSError) as e:
        raise RecordingFileError(path, f"array {key!r} is damaged ({e})") from None


def _numeric(path: str | Path, z: Any, key: str) -> np.ndarray:
    """A real (int, float or bool) array as float64; complex, text or objects are refused."""
    a = _array(path, z, key)
    if a.dtype.kind not in "biuf":
        what = "complex: keep the real part, or the magnitude, yourself" if a.dtype.kind == "c" else "not numeric"
        raise RecordingFileError(path, f"array {key!r} has dtype {a.dtype} ({what})")
    return a.astype(np.float64)


def _strings(path: str | Path, z: Any, key: str) -> list[str]:
    a = _array(path, z, key)
    if a.ndim != 1 or a.dtype.kind not in "US":
        raise RecordingFileError(path, f"array {key!r} must be a 1-D array of strings, got dtype {a.dtype} "
                                 f"and shape {a.shape}")
    return [s.decode("utf-8", "replace") if isinstance(s, bytes) else str(s) for s in a.tolist()]


def _scalar(path: str | Path, z: Any, key: str) -> float:
    a = _array(path, z, key)
    if a.size != 1 or a.dtype.kind not in "iuf":
        raise RecordingFileError(path, f"{key!r} must be one number (Hz), got dtype {a.dtype} and shape {a.shape}")
    return float(a.reshape(()))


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
