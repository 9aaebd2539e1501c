"""PTS encoding of a multi-channel recording (paper Algorithm 1)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _core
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


def _resolve(
    recording: Any, specs: Sequence[SensorSpec], channel_names: Sequence[str] | None
) -> tuple[FloatArray, list[SensorSpec]]:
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


def _core_specs(specs: Sequence[SensorSpec]) -> list[_core.ChannelSpec]:
    """Each spec's :meth:`SensorSpec.core_spec`; an error names the spec's position."""
    out = []
    for i, s in enumerate(specs):
        try:
            out.append(s.core_spec())
        except ValueError as e:
            raise ValueError(f"spec {i}: {e}") from None
    return out


def _threads(threads: Any) -> int | None:
    return None if threads is None else check_int(threads, "threads", 1)


def encode(
    recording: Any,
    specs: Sequence[SensorSpec] | None = None,
    *,
    channel_names: Sequence[str] | None = None,
    threads: int | None = 1,
    variant: str = "paper",
) -> Encoding:
    """The phase transfer sequence of a recording.

    Args:
        recording: samples × channels (2-D array, a 1-D array for one channel, or a sequence of
            equal-length 1-D arrays), sampled at one rate; finite.
        specs: one :class:`SensorSpec` per channel to use (its ``channel`` picks the column).
        channel_names: names of the recording's columns, for specs that name their channel.
        threads: channels are encoded on up to this many threads (``None``: every core);
            recordings under 2,000 samples in all stay on one thread.
        variant: ``"paper"`` (default: the paper's PTS, bit for bit; needs ``specs``) or
            ``"robust"`` / ``"recommended"`` (:mod:`pts.variants`: automatic transitions with
            directions; ``specs`` optional, they pick channels and symbols).

    Returns:
        an :class:`Encoding`. A channel too short for its windows simply has no transitions
        (so short prefixes — even zero samples — give an empty PTS, not an error).

    Raises:
        ValueError: non-finite samples, a bad spec, duplicate symbols,
            or a channel that does not exist.
    """
    from .variants import encode_robust, resolve

    if resolve(variant) == "robust":
        return encode_robust(recording, specs, channel_names)
    if specs is None:
        raise TypeError("the paper variant needs specs (a sequence of SensorSpec); "
                        "variant='recommended' needs none")
    x, specs = _resolve(recording, specs, channel_names)
    codes, event_times, times, scores = _core.encode(
        x, _core_specs(specs), threads=_threads(threads)
    )
    return Encoding(codes, event_times, tuple(times), scores, tuple(s.symbol for s in specs))


def encode_each(
    recordings: Sequence[Any],
    specs: Sequence[SensorSpec],
    *,
    threads: int | None = 1,
) -> list[Encoding]:
    """:func:`encode` of each recording (same specs), the recordings spread over up to
    ``threads`` threads (``None``: every core) inside one call to the Rust core, which holds
    the GIL only to read the inputs and build the outputs.

    Raises:
        ValueError: as :func:`encode`; an encoding error names the recording's position.
    """
    resolved = [_resolve(r, specs, None) for r in recordings]
    if not resolved:
        return []
    opts = _core_specs(resolved[0][1])
    outs = _core.encode_many([x for x, _ in resolved], opts, threads=_threads(threads))
    return [
        Encoding(codes, event_times, tuple(times), scores, tuple(s.symbol for s in sp))
        for (codes, event_times, times, scores), (_, sp) in zip(outs, resolved)
    ]


def encode_prefixes(
    recording: Any,
    specs: Sequence[SensorSpec],
    ends: Sequence[int] | IntArray,
    *,
    channel_names: Sequence[str] | None = None,
    threads: int | None = 1,
) -> list[IntArray]:
    """PTS codes of the prefixes ``recording[:end]``, for each ``end`` (paper eq. 11's o_c(t)).

    Equal to ``[encode(recording[:e], specs).codes for e in ends]``, but each channel's RSST
    runs once: a prefix's preliminary score is the full one cut at the prefix's scored range.

    Args:
        ends: sample counts in ``[0, N]``.
        threads: as for :func:`encode`.
    """
    x, specs = _resolve(recording, specs, channel_names)
    ends_arr = np.asarray(ends)
    if ends_arr.ndim != 1:
        raise ValueError(f"ends must be a 1-D sequence of prefix lengths, got shape {ends_arr.shape}")
    ends_list = [check_int(e, "end", 0) for e in ends_arr.tolist()]
    return _core.encode_prefixes(x, _core_specs(specs), ends_list, threads=_threads(threads))
