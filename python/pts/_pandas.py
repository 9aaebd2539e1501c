"""Recordings to and from pandas DataFrames (pandas is optional: imported only here, on use).

This module knows DataFrames, not :class:`pts.Recording`: it turns a frame into the Recording's
constructor arguments and reads a Recording's attributes back, so that ``recording.py`` can
import it lazily without an import circle.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def _seconds(index: Any) -> np.ndarray:
    """Time stamps (s) of a DatetimeIndex (POSIX seconds; naive = UTC) or a numeric index."""
    import pandas as pd

    if isinstance(index, pd.DatetimeIndex):
        ns = index.tz_convert("UTC").tz_localize(None) if index.tz is not None else index
        return np.asarray((ns - pd.Timestamp(0)) / pd.Timedelta(seconds=1), dtype=np.float64)
    return np.asarray(index, dtype=np.float64)


def frame_parts(df: Any, *, rate_hz: float | None = None, time: Any = None) -> dict[str, Any]:
    """The :class:`pts.Recording` constructor arguments of a DataFrame: one channel per column
    (names = ``str(column)``), data (N, C) float64.

    The clock: ``time`` (a column name, which is then not a channel, or N stamps in s); else a
    DatetimeIndex (POSIX s) or a numeric index named ``time`` (s); else ``rate_hz`` (Hz). Units
    come from ``df.attrs["units"]`` if :meth:`to_pandas` put them there.

    Raises:
        TypeError: not a DataFrame, or a column that is not numeric (named).
        ValueError: no clock, or what :class:`Recording` rejects.
    """
    import pandas as pd

    if not isinstance(df, pd.DataFrame):
        raise TypeError(f"from_pandas takes a pandas.DataFrame, got {type(df).__name__}")
    stamps = None
    if isinstance(time, str):
        if time not in df.columns:
            raise ValueError(f"no time column {time!r}; columns: {[str(c) for c in df.columns]}")
        stamps = _seconds(pd.Index(df[time]) if not pd.api.types.is_datetime64_any_dtype(df[time])
                          else pd.DatetimeIndex(df[time]))
        df = df.drop(columns=[time])
    elif time is not None:
        stamps = np.asarray(time, dtype=np.float64)
    elif isinstance(df.index, pd.DatetimeIndex) or (
            df.index.name == "time" and pd.api.types.is_numeric_dtype(df.index)):
        stamps = _seconds(df.index)
    if stamps is None and rate_hz is None:
        raise ValueError("the DataFrame has no clock: pass rate_hz= (Hz) or time= (a column or stamps in s), "
                         "or index it by a DatetimeIndex or a numeric index named 'time'")
    bad = [str(c) for c in df.columns if not pd.api.types.is_numeric_dtype(df[c]) or pd.api.types.is_bool_dtype(df[c])]
    if bad:
        raise TypeError(f"columns {bad} are not numeric")
    names = tuple(str(c) for c in df.columns)
    units = tuple(df.attrs.get("units", ()))
    if len(units) != len(names):
        units = ()
    nominal = rate_hz if rate_hz is not None else df.attrs.get("rate_hz")
    return {"data": df.to_numpy(dtype=np.float64, na_value=np.nan), "rate_hz": nominal, "time": stamps,
            "channel_names": names, "units": units}


def to_pandas(rec: Any) -> Any:
    """A :class:`pts.Recording` ``rec`` as a DataFrame: one column per channel, indexed by
    ``rec.times`` (s, named ``time``); ``attrs["units"]`` and ``attrs["rate_hz"]`` keep the units
    and nominal rate."""
    import pandas as pd

    df = pd.DataFrame(np.array(rec.data), columns=list(rec.channel_names),
                      index=pd.Index(np.array(rec.times), name="time"))
    df.attrs["units"] = list(rec.units)
    df.attrs["rate_hz"] = rec.rate_hz
    return df
