"""What an encoding is: the :class:`Encoding` result, its text form, and the channels a list of
specs reads from a recording. Shared by :mod:`pts.encoding` (the paper's PTS) and
:mod:`pts.variants` (the other PTS variants), which import it and not each other's internals.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._validate import FloatArray, IntArray, as_recording, check_int
from .spec import SensorSpec


def render(codes: Sequence[int] | IntArray, symbols: Sequence[str]) -> str:
    """The PTS string of ``codes``: symbols joined, with spaces if any symbol is longer than 1."""
    sep = "" if all(len(s) == 1 for s in symbols) else " "
    return sep.join(symbols[int(c)] for c in codes)


@dataclass(frozen=True)
class Encoding:
    """The PTS of one recording and what it was made from.

    Attributes:
        codes: int64 ``(n_events,)``, the spec index of each transition, sorted by time
            (ties in spec order) — the PTS itself; pass it to :func:`pts.lcs_len` etc.
        event_times: int64 ``(n_events,)``, sample index of each entry of ``codes``.
        times: one int64 array of transition sample indices per spec.
        scores: float64 ``(N, n_specs)``, the normalised change score of each channel.
        symbols: the specs' symbols, in spec order.
    """

    codes: IntArray
    event_times: IntArray
    times: tuple[IntArray, ...]
    scores: FloatArray
    symbols: tuple[str, ...]

    @property
    def string(self) -> str:
        """The PTS as text, e.g. ``"ABBA"``."""
        return render(self.codes, self.symbols)

    def __len__(self) -> int:
        return int(self.codes.size)

    def __str__(self) -> str:
        return self.string


def resolve_channels(
    recording: Any, specs: Sequence[SensorSpec], channel_names: Sequence[str] | None
) -> tuple[FloatArray, list[SensorSpec]]:
    """The columns ``specs`` read from ``recording``, float64 (N, len(specs)) C-contiguous, and the
    specs as a list (their ``channel``: an index, a name in ``channel_names`` — or the recording's
    own names — or None for the spec's position).

    Raises:
        TypeError, ValueError: specs that are not unique SensorSpecs, or channels that do not exist.
    """
    x = as_recording(recording)
    if channel_names is None:
        channel_names = getattr(recording, "channel_names", None)
    if channel_names is None and hasattr(recording, "columns") and hasattr(recording, "to_numpy"):
        channel_names = [str(c) for c in recording.columns]  # a pandas DataFrame
    if isinstance(specs, SensorSpec) or not isinstance(specs, Sequence):
        raise TypeError("specs must be a sequence of SensorSpec")
    specs = list(specs)
    if not specs:
        raise ValueError("at least one SensorSpec is needed")
    symbols = [s.symbol for s in specs if isinstance(s, SensorSpec)]
    if len(symbols) != len(specs):
        raise TypeError("every spec must be a pts.SensorSpec")
    if len(set(symbols)) != len(symbols):
        raise ValueError(f"symbols must be unique, got {symbols}")
    if channel_names is not None and len(list(channel_names)) != x.shape[1]:
        raise ValueError(
            f"{len(list(channel_names))} channel names given for a recording with {x.shape[1]} channels"
        )
    cols: list[int] = []
    for i, s in enumerate(specs):
        ch = s.channel
        if ch is None:
            col = i
        elif isinstance(ch, str):
            if channel_names is None or ch not in list(channel_names):
                raise ValueError(f"spec {s.symbol!r}: channel {ch!r} not among the channel names {channel_names}")
            col = list(channel_names).index(ch)
        else:
            col = check_int(ch, "channel")
        if not 0 <= col < x.shape[1]:
            raise ValueError(
                f"spec {s.symbol!r} reads channel {col}, but the recording has {x.shape[1]} channels"
            )
        cols.append(col)
    if cols == list(range(x.shape[1])):
        return x, specs  # as_recording's array is already C-contiguous float64
    return np.ascontiguousarray(x[:, cols]), specs
