"""PTS encoding of a multi-channel recording (paper Algorithm 1)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from . import _core
from ._validate import IntArray, check_int
from .encoded import Encoding, render, resolve_channels
from .spec import SensorSpec

__all__ = ["Encoding", "encode", "encode_each", "encode_prefixes", "render", "resolve_channels"]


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
    x, specs = resolve_channels(recording, specs, channel_names)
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
    resolved = [resolve_channels(r, specs, None) for r in recordings]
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
    x, specs = resolve_channels(recording, specs, channel_names)
    ends_arr = np.asarray(ends)
    if ends_arr.ndim != 1:
        raise ValueError(f"ends must be a 1-D sequence of prefix lengths, got shape {ends_arr.shape}")
    ends_list = [check_int(e, "end", 0) for e in ends_arr.tolist()]
    return _core.encode_prefixes(x, _core_specs(specs), ends_list, threads=_threads(threads))
