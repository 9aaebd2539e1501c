"""Sub-goals shared by many motions: the LCS of k phase transfer sequences (paper Sec. IV-2).

The paper read the typical sit-up sub-goals off pairwise LCSs ("b, 54, 1, 67, 2, a") and
pointed to the MLCS algorithm for doing it properly; :func:`mlcs` is that algorithm (exact
dominant-point search in the Rust core) and :func:`subgoals` applies it to recordings.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _core
from ._validate import IntArray, as_symbol_list, check_int
from .encoding import Encoding, encode, render
from .recording import Recording
from .spec import SensorSpec


@dataclass(frozen=True)
class Mlcs:
    """One longest common subsequence of k sequences.

    Attributes:
        codes: int64 ``(L,)``, the common subsequence.
        positions: int64 ``(L, k)``, index of each of its symbols in each sequence.
        exact: False if a search level was truncated (``max_front``); then ``codes`` is common
            to all sequences but possibly not the longest.
    """

    codes: IntArray
    positions: IntArray
    exact: bool

    def __len__(self) -> int:
        return int(self.codes.size)


def mlcs(seqs: Any, *, max_front: int = 20_000, max_seconds: float | None = 10.0) -> Mlcs:
    """The longest common subsequence of all ``seqs`` (str, integer arrays or Encodings).

    Exact (dominant-point search) while no search level exceeds ``max_front`` points — ample
    for ten PTSs of about fifty symbols (≈ 1 ms); beyond, a beam search (``exact=False``).
    After ``max_seconds`` (``None``: no bound) every further level keeps at most 64 points, so
    the search ends soon after (``exact=False``). Ctrl-C stops it (KeyboardInterrupt).

    Raises:
        ValueError: no sequences, negative symbols, ``max_front < 1``, ``max_seconds < 0``.
    """
    lists = as_symbol_list(seqs, "seqs")
    if not lists:
        raise ValueError("mlcs needs at least one sequence")
    if max_seconds is not None:
        if isinstance(max_seconds, bool) or not isinstance(max_seconds, (int, float)):
            raise TypeError(f"max_seconds must be a number or None, got {type(max_seconds).__name__}")
        if not (max_seconds >= 0 and max_seconds != float("inf")):
            raise ValueError(f"max_seconds must be a finite number >= 0 or None, got {max_seconds}")
    codes, positions, exact = _core.mlcs(
        lists, max_front=check_int(max_front, "max_front", 1),
        max_seconds=None if max_seconds is None else float(max_seconds),
    )
    return Mlcs(codes, positions, bool(exact))


@dataclass(frozen=True)
class SubGoals:
    """The sub-goal sequence common to a set of motions.

    Attributes:
        codes: int64 ``(L,)`` spec indices, in order.
        symbols: the specs' symbols, in spec order (``render(codes, symbols)`` is the string).
        names: the sensor of each sub-goal (the spec's ``name``, else its channel or symbol).
        mean_time_s: ``(L,)`` mean time of each sub-goal over the motions, seconds from each
            recording's first sample.
        times_s: ``(L, k)`` the time of each sub-goal in each motion (s).
        encodings: the motions' encodings.
        exact: whether the MLCS search was exact.
    """

    codes: IntArray
    symbols: tuple[str, ...]
    names: tuple[str, ...]
    mean_time_s: np.ndarray
    times_s: np.ndarray
    encodings: tuple[Encoding, ...]
    exact: bool

    @property
    def string(self) -> str:
        """The sub-goal sequence as PTS text."""
        return render(self.codes, self.symbols)

    def table(self) -> str:
        """One line per sub-goal: order, symbol, sensor, mean time."""
        lines = [f"{'#':>3}  {'symbol':<6}  {'sensor':<32}  mean time (s)"]
        for j, c in enumerate(self.codes):
            lines.append(f"{j + 1:>3}  {self.symbols[int(c)]:<6}  {self.names[j]:<32}  {self.mean_time_s[j]:.3f}")
        return "\n".join(lines)


def subgoals(
    recordings: Sequence[Any],
    specs: Sequence[SensorSpec],
    *,
    rate_hz: float | None = None,
    channel_names: Sequence[str] | None = None,
    max_front: int = 20_000,
) -> SubGoals:
    """Encodes every recording and returns the MLCS of their PTSs with sensor names and times.

    Args:
        recordings: :class:`pts.Recording` s (or pts.sim recordings, or samples × channels
            arrays with ``rate_hz``), e.g. demonstrations and self-sustained trials.
        specs: one :class:`SensorSpec` per sensor used.
        rate_hz: sampling rate of array inputs (Hz); recordings carry their own clock.
        channel_names: column names of array inputs, for specs that name their channel.
    """
    if isinstance(recordings, (str, bytes)) or not recordings:
        raise ValueError("subgoals needs at least one recording")
    recs = [Recording.from_any(r, rate_hz=rate_hz, channel_names=channel_names) for r in recordings]
    encs = tuple(encode(r, specs) for r in recs)
    m = mlcs([e.codes for e in encs], max_front=max_front)
    times = np.zeros((len(m), len(recs)))
    for i, (r, e) in enumerate(zip(recs, encs)):
        if len(m):
            times[:, i] = r.times[e.event_times[m.positions[:, i]]] - r.times[0]
    specs = list(specs)
    names = tuple(specs[int(c)].name or str(specs[int(c)].channel or specs[int(c)].symbol) for c in m.codes)
    return SubGoals(
        codes=m.codes, symbols=tuple(s.symbol for s in specs), names=names,
        mean_time_s=times.mean(axis=1) if len(recs) else np.zeros(len(m)), times_s=times,
        encodings=encs, exact=m.exact,
    )
