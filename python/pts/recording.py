"""``Recording``: one trial's sensor log — samples × channels, on a clock, with names and units.

A Recording is what every pts function that takes "a recording" accepts (``pts.encode`` reads its
``.data`` and ``.channel_names``). Its clock is either a constant rate (``rate_hz``) or explicit
time stamps (``time``, seconds, strictly increasing); RSST counts samples, so recordings whose
stamps are not evenly spaced, or whose channels were logged at different rates, should be put on
one grid first with :meth:`Recording.resample` or :func:`combine`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, overload

import numpy as np

from . import _antialias
from ._validate import FloatArray

# Spread of sample intervals still called "uniform", relative to the mean interval: float noise
# and rounded stamps in text logs, far below what would move a transition by a sample.
_UNIFORM_RTOL = 1e-3
# A new rate within this relative difference of the old one is the same rate (no low-pass).
_SAME_RATE_RTOL = 1e-3
#: The most float64 values (samples × (channels + 1)) :meth:`Recording.resample` makes: 2 GiB.
MAX_RESAMPLED_VALUES = 2**28


def _as_time(time: Any, n: int) -> FloatArray:
    t = np.asarray(time, dtype=np.float64)
    if t.shape != (n,):
        raise ValueError(f"time must have shape ({n},) (one stamp per sample), got {t.shape}")
    if not np.isfinite(t).all():
        raise ValueError(f"time stamps must be finite; first bad one at sample {int(np.flatnonzero(~np.isfinite(t))[0])}")
    d = np.diff(t)
    if d.size and not (d > 0).all():
        i = int(np.flatnonzero(d <= 0)[0])
        raise ValueError(
            f"time must be strictly increasing: sample {i + 1} at {float(t[i + 1])!r} s follows {float(t[i])!r} s"
        )
    return t


def _labels(channel_names: Any, units: Any, c: int) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """Checked channel names (default ch0, ch1, …) and units (default "") for C channels."""
    names = tuple(channel_names) or tuple(f"ch{i}" for i in range(c))
    if len(names) != c:
        raise ValueError(f"{len(names)} channel names for {c} channels")
    for nm in names:
        if not isinstance(nm, str) or not nm:
            raise ValueError(f"channel names must be non-empty str, got {nm!r}")
    if len(set(names)) != c:
        raise ValueError(f"channel names must be unique; repeated: {sorted({x for x in names if names.count(x) > 1})}")
    u = tuple(units) or ("",) * c
    if len(u) != c or not all(isinstance(x, str) for x in u):
        raise ValueError(f"units must be {c} str (one per channel), got {units!r}")
    return names, u


@dataclass(frozen=True, eq=False)
class Recording:
    """One trial: ``data`` (samples × channels) with its clock, channel names and units.

    Attributes:
        data: float64 ``(N, C)``, finite, in the channels' units. Stored read-only.
        channel_names: ``C`` unique non-empty names (default ``"ch0"``, ``"ch1"``, …).
        rate_hz: sampling rate (Hz, > 0), or ``None`` when only ``time`` is known.
        time: ``(N,)`` time stamps in seconds, strictly increasing, or ``None`` for
            ``k / rate_hz``. At least one of ``rate_hz`` and ``time`` must be given; with both,
            ``rate_hz`` is the nominal rate and ``time`` the stamps.
        units: ``C`` unit strings (``"N"``, ``"deg"``, ``""`` for unknown); default all ``""``.
        meta: free-form labels (trial kind, seed, …); kept by slicing, not written to files,
            not compared by ``==``.
    """

    data: FloatArray
    rate_hz: float | None = None
    time: FloatArray | None = None
    channel_names: tuple[str, ...] = ()
    units: tuple[str, ...] = ()
    meta: dict[str, Any] = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        d = np.asarray(self.data)
        if d.dtype.kind not in "biuf":
            raise TypeError(f"data must hold real numbers, got dtype {d.dtype}")
        if d.ndim == 1:
            d = d[:, None]
        if d.ndim != 2:
            raise ValueError(f"data must be 2-D (samples × channels), got shape {d.shape}")
        d = np.array(d, dtype=np.float64, order="C")  # own copy: the record is immutable
        if not np.isfinite(d).all():
            r, c = (int(v[0]) for v in np.nonzero(~np.isfinite(d)))
            raise ValueError(f"data must be finite (no NaN or inf); first bad value at sample {r}, channel {c}")
        d.setflags(write=False)
        n, c = d.shape
        names, units = _labels(self.channel_names, self.units, c)
        if self.rate_hz is None and self.time is None:
            raise ValueError("a Recording needs rate_hz (Hz) or time (s stamps, one per sample)")
        rate = None
        if self.rate_hz is not None:
            if isinstance(self.rate_hz, bool) or not isinstance(self.rate_hz, (int, float, np.integer, np.floating)):
                raise TypeError(f"rate_hz must be a number, got {type(self.rate_hz).__name__}")
            rate = float(self.rate_hz)
            if not (np.isfinite(rate) and rate > 0):
                raise ValueError(f"rate_hz must be finite and > 0 Hz, got {self.rate_hz}")
        t = None
        if self.time is not None:
            t = _as_time(self.time, n).copy()
            t.setflags(write=False)
        for k, v in (("data", d), ("channel_names", names), ("units", units), ("rate_hz", rate), ("time", t)):
            object.__setattr__(self, k, v)

    def __eq__(self, other: object) -> bool:
        """Same samples, time stamps (:attr:`times`), rate, names and units (not ``meta``)."""
        if not isinstance(other, Recording):
            return NotImplemented
        return (
            self.channel_names == other.channel_names and self.units == other.units
            and self.rate_hz == other.rate_hz and np.array_equal(self.times, other.times)
            and np.array_equal(self.data, other.data)
        )

    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Unpickling (processes, vector environments) keeps the arrays read-only."""
        for k, v in state.items():
            object.__setattr__(self, k, v)
        for k in ("data", "time"):
            a = state.get(k)
            if isinstance(a, np.ndarray):
                a.setflags(write=False)

    # -- construction ---------------------------------------------------------------------
    @classmethod
    def from_any(cls, obj: Any, *, rate_hz: float | None = None, channel_names: Sequence[str] | None = None) -> Recording:
        """A Recording from a Recording (returned as is), a pts.sim recording (``values``,
        ``times``, ``rate``, ``channel_names``), or a samples × channels array (then ``rate_hz``
        is required)."""
        if isinstance(obj, Recording):
            return obj
        if hasattr(obj, "values") and hasattr(obj, "channel_names") and not isinstance(obj, np.ndarray):
            rate = getattr(obj, "rate", None) or getattr(obj, "rate_hz", None)
            return cls(
                np.asarray(obj.values), rate_hz=rate, time=getattr(obj, "times", None),
                channel_names=tuple(obj.channel_names), units=tuple(getattr(obj, "units", ()) or ()),
            )
        if rate_hz is None:
            raise ValueError("an array has no clock: pass rate_hz (Hz)")
        return cls(np.asarray(obj), rate_hz=rate_hz, channel_names=tuple(channel_names or ()))

    @classmethod
    def from_pandas(cls, df: Any, *, rate_hz: float | None = None, time: Any = None) -> Recording:
        """A Recording of a pandas DataFrame (columns → channels; see :func:`pts._pandas.frame_parts`
        for the clock: ``time=`` column or stamps, a DatetimeIndex, an index named ``time``, or
        ``rate_hz``). Needs pandas.

        Raises:
            TypeError: not a DataFrame, or a column that is not numeric (named).
            ValueError: no clock, or what the constructor rejects.
        """
        from ._pandas import frame_parts

        return cls(**frame_parts(df, rate_hz=rate_hz, time=time))

    def to_pandas(self) -> Any:
        """This recording as a pandas DataFrame: columns = channels, index = :attr:`times` (s,
        named ``time``), units and rate in ``attrs``. Needs pandas."""
        from ._pandas import to_pandas

        return to_pandas(self)

    # -- shape and clock ------------------------------------------------------------------
    def __len__(self) -> int:
        return int(self.data.shape[0])

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        return self.data if dtype is None else self.data.astype(dtype)

    @property
    def n_channels(self) -> int:
        """Number of channels C."""
        return int(self.data.shape[1])

    @property
    def times(self) -> FloatArray:
        """Time stamps (s), ``(N,)``: ``time`` if given, else ``k / rate_hz`` from 0."""
        if self.time is not None:
            return self.time
        return np.arange(len(self), dtype=np.float64) / float(self.rate_hz)  # type: ignore[arg-type]

    @property
    def duration_s(self) -> float:
        """Time from the first to the last sample (s); 0 for fewer than two samples."""
        t = self.times
        return float(t[-1] - t[0]) if t.size > 1 else 0.0

    @property
    def is_uniform(self) -> bool:
        """Whether the samples are evenly spaced (intervals within 0.1 % of their mean; always
        true without explicit stamps)."""
        if self.time is None or len(self) < 3:
            return True
        d = np.diff(self.time)
        return bool(np.ptp(d) <= _UNIFORM_RTOL * float(np.mean(d)))

    @property
    def sample_rate_hz(self) -> float:
        """``rate_hz`` if given, else 1 / mean sample interval (Hz); needs 2 samples then."""
        if self.rate_hz is not None:
            return self.rate_hz
        if len(self) < 2:
            raise ValueError("the rate of a single time-stamped sample is unknown")
        return float((len(self) - 1) / (self.time[-1] - self.time[0]))  # type: ignore[index]

    # -- channels -------------------------------------------------------------------------
    def index(self, name: str) -> int:
        """Column of channel ``name``; ValueError listing the channels if it is absent."""
        try:
            return self.channel_names.index(name)
        except ValueError:
            raise ValueError(f"no channel {name!r}; channels: {list(self.channel_names)}") from None

    def channel(self, name: str) -> FloatArray:
        """One channel's samples, ``(N,)`` (read-only view)."""
        return self.data[:, self.index(name)]

    def unit(self, name: str) -> str:
        """The unit of channel ``name`` (``""`` if unknown)."""
        return self.units[self.index(name)]

    def select(self, names: Sequence[str]) -> Recording:
        """The named channels, in that order, as a Recording on the same clock.

        Raises:
            ValueError: naming every missing channel.
        """
        if isinstance(names, str):
            raise TypeError("select takes a list of channel names; use channel(name) for one")
        missing = [n for n in names if n not in self.channel_names]
        if missing:
            raise ValueError(f"missing channels {missing}; channels: {list(self.channel_names)}")
        cols = [self.channel_names.index(n) for n in names]
        return Recording(
            self.data[:, cols], rate_hz=self.rate_hz, time=self.time,
            channel_names=tuple(names), units=tuple(self.units[c] for c in cols), meta=dict(self.meta),
        )

    # -- time slicing ---------------------------------------------------------------------
    @overload
    def __getitem__(self, key: slice) -> Recording: ...
    @overload
    def __getitem__(self, key: str) -> FloatArray: ...
    def __getitem__(self, key: slice | str) -> Recording | FloatArray:
        """``rec[a:b]``: samples a..b-1 (sample indices, as in numpy); ``rec["name"]``: a channel."""
        if isinstance(key, str):
            return self.channel(key)
        if not isinstance(key, slice):
            raise TypeError(f"index a Recording with a slice of samples or a channel name, got {type(key).__name__}")
        step = 1 if key.step is None else int(key.step)
        if step < 1:
            raise ValueError(f"slice step must be >= 1 (time must increase), got {key.step}")
        # Decimating by k divides the rate by k; explicit stamps are simply sliced.
        rate = None if self.rate_hz is None else self.rate_hz / step
        start = key.indices(len(self))[0]
        # Keep each sample's time: a slice not starting at 0 needs explicit stamps.
        time = self.time[key] if self.time is not None else (self.times[key] if start > 0 else None)
        return Recording(self.data[key], rate_hz=rate, time=time, channel_names=self.channel_names,
                         units=self.units, meta=dict(self.meta))

    def between(self, start_s: float, stop_s: float) -> Recording:
        """The samples with ``start_s <= time < stop_s`` (seconds, on :attr:`times`)."""
        t = self.times
        a, b = np.searchsorted(t, [start_s, stop_s], side="left")
        return self[int(a) : int(b)]

    # -- resampling -----------------------------------------------------------------------
    def resample(self, rate_hz: float, *, start_s: float | None = None, stop_s: float | None = None,
                 antialias: bool = True) -> Recording:
        """This recording on an even grid at ``rate_hz`` (Hz), each channel interpolated linearly.

        The grid is ``start_s + k / rate_hz`` (s) for every k with time <= ``stop_s`` (defaults: the
        first and last stamps), so it never extrapolates. The result has explicit stamps
        (``time``) and ``rate_hz``.

        Lowering the rate (``rate_hz`` more than 0.1 % below the recording's rate: ``rate_hz`` or
        the mean stamp interval when uniform, the median interval when not) first low-passes each
        channel, so that what lies above the new Nyquist frequency ``rate_hz / 2`` is removed
        instead of folding back into the band: a linear-phase FIR (Kaiser-windowed sinc, no
        delay) with its cutoff at 0.9 × ``rate_hz / 2``, flat (within 0.01 %) up to 0.8 ×,
        ≥ 80 dB down from ``rate_hz / 2`` on; the ends are extended by odd reflection, so the
        first and last values, constants and linear trends are kept (see :mod:`pts._antialias`).
        Raising the rate, or keeping it, is plain linear interpolation.

        Args:
            rate_hz: the new rate (Hz, > 0).
            start_s, stop_s: the grid's span (s), within the recording's.
            antialias: ``False``: linear interpolation alone, also when lowering the rate (the
                behaviour before the filter; aliases whatever lies above ``rate_hz / 2``).
        """
        rate = float(rate_hz)
        if not (np.isfinite(rate) and rate > 0):
            raise ValueError(f"rate_hz must be finite and > 0 Hz, got {rate_hz}")
        if len(self) == 0:
            raise ValueError("cannot resample an empty recording")
        t = self.times
        t0 = float(t[0]) if start_s is None else float(start_s)
        t1 = float(t[-1]) if stop_s is None else float(stop_s)
        if t0 < t[0] or t1 > t[-1] or t1 < t0:
            raise ValueError(f"resampling span [{t0}, {t1}] s must lie within the recording's [{t[0]}, {t[-1]}] s")
        # +1e-9 sample: a stop exactly on the grid counts despite float rounding.
        n = int(np.floor((t1 - t0) * rate + 1e-9)) + 1
        values = n * (self.n_channels + 1)  # the grid and every channel, float64
        if values > MAX_RESAMPLED_VALUES:
            raise ValueError(f"resampling {t1 - t0:g} s to {rate:g} Hz makes {n:,} samples × {self.n_channels} "
                             f"channels ({values * 8 / 2**30:.3g} GiB, more than the {MAX_RESAMPLED_VALUES * 8 / 2**30:g} "
                             "GiB allowed); choose a lower rate")
        grid = t0 + np.arange(n) / rate
        if not self.n_channels:
            data = np.empty((n, 0))
        elif antialias and len(self) > 1 and rate < (1.0 - _SAME_RATE_RTOL) * (
                src := self._rate_for_filter()):
            data = _antialias.downsample(t, self.data, src, rate, grid, uniform=self.is_uniform,
                                         max_values=MAX_RESAMPLED_VALUES)
        else:
            data = np.column_stack([np.interp(grid, t, self.data[:, c]) for c in range(self.n_channels)])
        return Recording(data, rate_hz=rate, time=grid, channel_names=self.channel_names,
                         units=self.units, meta=dict(self.meta))

    def _rate_for_filter(self) -> float:
        """The rate (Hz) the samples are taken at, for the anti-aliasing filter."""
        if self.time is None:
            return float(self.rate_hz)  # type: ignore[arg-type]
        return _antialias.source_rate(self.time, self.is_uniform)


def combine(recordings: Sequence[Recording], rate_hz: float, *, antialias: bool = True) -> Recording:
    """Channels logged on different clocks (e.g. a 1 kHz F/T file and a 100 Hz encoder file)
    as one Recording at ``rate_hz`` (Hz), over the time span (s) all of them cover.

    Each recording is put on the grid by :meth:`Recording.resample`, so one faster than
    ``rate_hz`` is low-passed first (``antialias=False``: linear interpolation alone).

    Raises:
        ValueError: no recordings, a repeated channel name, or no common time span.
    """
    if not recordings:
        raise ValueError("combine needs at least one recording")
    names = [n for r in recordings for n in r.channel_names]
    if len(set(names)) != len(names):
        raise ValueError(f"channel names repeat across the recordings: {sorted({n for n in names if names.count(n) > 1})}")
    t0 = max(float(r.times[0]) for r in recordings)
    t1 = min(float(r.times[-1]) for r in recordings)
    if t1 < t0:
        raise ValueError(f"the recordings share no time span (latest start {t0} s > earliest end {t1} s)")
    parts = [r.resample(rate_hz, start_s=t0, stop_s=t1, antialias=antialias) for r in recordings]
    n = min(len(p) for p in parts)  # equal up to float rounding of the grid ends
    return Recording(
        np.column_stack([p.data[:n] for p in parts]), rate_hz=float(rate_hz), time=parts[0].times[:n],
        channel_names=tuple(names), units=tuple(u for p in parts for u in p.units),
    )
