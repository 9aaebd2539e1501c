"""Streaming RSST and online PTS encoding (the paper's "online approach", Sec. II-C).

Both wrap Rust state: each Hankel block is decomposed once, as it completes, and old samples
are dropped. Their outputs equal the offline ones exactly (see the tests).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Unpack

import numpy as np

from . import _core
from ._validate import FloatArray, IntArray, as_recording, as_series, check_int
from .encoding import render
from .scores import RsstOptions, rsst_options
from .spec import SensorSpec


class RsstStream:
    """RSST of a stream: ``push(samples)`` returns the scores that became final.

    The score at t needs samples up to ``t + latency`` (``rsst_latency = g + n_r + n_c − 2``
    for the RSST window; the noise filter and local normalisation add theirs). Scores come out
    in time order from t = 0; together with :meth:`finish` they equal
    ``pts.rsst(x, ..., normalize=normalize)`` on the whole series, bit for bit.

    Args:
        n_r, n_c, and every keyword: as :func:`pts.rsst`, except ``normalize`` (default
            ``"local"``), which must be ``"local"`` (for peaks) or ``"none"`` (raw scores):
            a global maximum is not known before the end.
    """

    def __init__(self, n_r: int, n_c: int, **options: Unpack[RsstOptions]) -> None:
        merged: RsstOptions = {"normalize": "local", **options}
        opts = rsst_options(**merged)
        self._s = _core.RsstStream(check_int(n_r, "n_r"), check_int(n_c, "n_c"), opts)

    @property
    def latency(self) -> int:
        """Samples of look-ahead of an emitted score."""
        return int(self._s.latency)

    @property
    def rsst_latency(self) -> int:
        """Look-ahead of the RSST window alone: g + n_r + n_c − 2 samples."""
        return int(self._s.rsst_latency)

    def __len__(self) -> int:
        return len(self._s)

    def push(self, samples: Any) -> FloatArray:
        """Appends samples (a scalar or a 1-D array); returns the newly final scores."""
        a = np.atleast_1d(np.asarray(samples))
        return self._s.push(as_series(a, "samples"))

    def finish(self) -> FloatArray:
        """Ends the stream; returns every remaining score."""
        return self._s.finish()


class PtsStream:
    """Online PTS encoder: ``push(frames)`` returns the codes of newly confirmed transitions.

    Every spec must have ``normalize="local"``. A transition is released once every channel
    has decided all its transitions up to that time, so :attr:`codes` is at every moment a
    prefix of the offline ``pts.encode(recording, specs).codes`` (same specs) and equals it
    after :meth:`finish`. Use it to compute eq. (11) while an episode runs.

    Args:
        specs: one :class:`SensorSpec` per channel, in the column order of the frames
            (``channel`` is ignored here).
    """

    def __init__(self, specs: Sequence[SensorSpec]) -> None:
        specs = list(specs)
        if not specs or not all(isinstance(s, SensorSpec) for s in specs):
            raise TypeError("specs must be a non-empty sequence of pts.SensorSpec")
        symbols = [s.symbol for s in specs]
        if len(set(symbols)) != len(symbols):
            raise ValueError(f"symbols must be unique, got {symbols}")
        self._s = _core.PtsStream([s.core_options() for s in specs])
        self.symbols: tuple[str, ...] = tuple(symbols)
        self._codes: list[IntArray] = []
        self._times: list[IntArray] = []

    def push(self, frames: Any) -> IntArray:
        """Pushes one frame (``(n_channels,)``) or several (``(n, n_channels)``); returns the
        int64 codes released by this call."""
        a = np.asarray(frames)
        if a.ndim == 1:
            a = a[None, :]
        x = as_recording(a, "frames")
        codes, times = self._s.push(x)
        self._codes.append(codes)
        self._times.append(times)
        return codes

    def finish(self) -> IntArray:
        """Ends the stream; returns the remaining codes."""
        codes, times = self._s.finish()
        self._codes.append(codes)
        self._times.append(times)
        return codes

    @property
    def codes(self) -> IntArray:
        """All codes released so far (int64)."""
        return np.concatenate(self._codes) if self._codes else np.zeros(0, dtype=np.int64)

    @property
    def event_times(self) -> IntArray:
        """Sample index of each released code (int64)."""
        return np.concatenate(self._times) if self._times else np.zeros(0, dtype=np.int64)

    @property
    def string(self) -> str:
        """The released PTS as text."""
        return render(self.codes, self.symbols)
