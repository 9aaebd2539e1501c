"""Parquet recordings (needs pyarrow: ``pip install 'pts[io]'``).

One float column per channel plus a ``time`` column (s) when the recording has stamps. Units and
the nominal rate travel in the schema metadata (key ``pts``, JSON); column names of the form
``name [unit]`` are understood too, as in CSV.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..recording import Recording
from ._common import RecordingFileError, build, check_writable_names, find_time_column, split_header

SUFFIXES = (".parquet", ".pq")
_META_KEY = b"pts"


def _pyarrow() -> tuple[Any, Any]:
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise ImportError("reading or writing Parquet needs pyarrow: pip install 'pts[io]'") from None
    return pa, pq


def read(
    path: str | Path,
    *,
    rate_hz: float | None = None,
    time_column: str | None = None,
    channels: Sequence[str] | None = None,
    nan: str = "reject",
) -> Recording:
    """Read a Parquet recording; arguments as :func:`pts.io.csv.read`. Nulls count as NaN."""
    pa, pq = _pyarrow()
    try:
        table = pq.read_table(path)
    except (pa.ArrowInvalid, OSError) as e:
        if isinstance(e, FileNotFoundError):
            raise
        raise RecordingFileError(path, f"not a readable Parquet file ({e})") from None
    meta = _metadata(path, (table.schema.metadata or {}).get(_META_KEY))
    names, units = [], []
    for col in table.column_names:
        n, u = split_header(col)
        names.append(n)
        units.append(meta["units"].get(n, u))
    cols = []
    for col, field in zip(table.columns, table.schema):
        if not (pa.types.is_floating(field.type) or pa.types.is_integer(field.type)):
            raise RecordingFileError(path, f"column {field.name!r} is not numeric ({field.type})")
        cols.append(col.cast(pa.float64()).to_numpy(zero_copy_only=False))
    data = np.column_stack(cols) if cols else np.empty((table.num_rows, 0))
    ti, scale = find_time_column(path, names, units, time_column)
    time = None
    if ti is not None:
        time = data[:, ti] * scale
        keep = [c for c in range(len(names)) if c != ti]
        data, names, units = data[:, keep], [names[c] for c in keep], [units[c] for c in keep]
    rate = rate_hz if rate_hz is not None else meta.get("rate_hz")
    return build(path, data=data, names=names, units=units, time=time, rate_hz=rate, nan=nan, channels=channels)


def _metadata(path: str | Path, raw: bytes | None) -> dict[str, Any]:
    """The ``pts`` schema metadata: a JSON object with ``units`` (name -> str) and ``rate_hz``."""
    if not raw:
        return {"units": {}}
    try:
        meta = json.loads(raw)
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise RecordingFileError(path, f"metadata 'pts' is not JSON ({e})") from None
    if not isinstance(meta, dict):
        raise RecordingFileError(path, f"metadata 'pts' must be a JSON object, got {type(meta).__name__}")
    units = meta.get("units", {})
    if not isinstance(units, dict) or not all(isinstance(u, str) for u in units.values()):
        raise RecordingFileError(path, "metadata 'pts': 'units' must map channel names to strings")
    rate = meta.get("rate_hz")
    if rate is not None and (isinstance(rate, bool) or not isinstance(rate, (int, float))):
        raise RecordingFileError(path, f"metadata 'pts': 'rate_hz' must be a number, got {rate!r}")
    return {**meta, "units": units}


def write(rec: Recording, path: str | Path) -> None:
    """Write ``rec`` as Parquet: ``time`` (s, always written) and one float64 column per channel."""
    pa, pq = _pyarrow()
    check_writable_names(rec.channel_names)
    arrays = [pa.array(rec.times)] + [pa.array(np.ascontiguousarray(rec.data[:, c])) for c in range(rec.n_channels)]
    meta = {"rate_hz": rec.rate_hz, "units": dict(zip(rec.channel_names, rec.units)), "time_unit": "s"}
    table = pa.table(arrays, names=["time", *rec.channel_names]).replace_schema_metadata(
        {_META_KEY: json.dumps(meta).encode()}
    )
    pq.write_table(table, path)
