"""Choosing RSST windows (n_r, n_c) per sensor from the demonstrations alone.

The paper tuned n_r and n_c by eye on the TS demonstrations (Sec. III). :func:`tune` does it by
grid search: for each sensor and each (n_r, n_c), find the sensor's transitions in every
demonstration and score how consistently they recur across pairs of demonstrations (a, b):

    r(a, b) = matched(a, b) / max(|a|, |b|),

where ``matched`` is the longest order-preserving matching of the two transition lists in which
matched transitions lie within ``tolerance`` of each other in normalised time (t / duration).
With ``tolerance=None`` r is the LCS ratio of the sensor's single-symbol sequences (counts only).
Many transitions match by chance, so r is corrected like Cohen's kappa,
``(r - e) / (1 - e)`` with e the mean r of the same lists shifted circularly against each other
— 1 is perfect agreement, 0 is chance level — and the score is the mean over pairs. Candidates whose mean
number of transitions per demonstration falls outside ``[min_events, max_events]`` are passed
over. Ties go to more transitions (more of the motion found consistently), then to shorter
windows. Only the demonstrations are used: no labels, no trials of a learner.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from concurrent.futures import ThreadPoolExecutor
from itertools import combinations

import numpy as np

from ._validate import FloatArray, IntArray
from .encoding import encode, resolve_channels
from .spec import SensorSpec

DEFAULT_N_R = (4, 6, 8, 10, 12, 14, 16, 20)
DEFAULT_N_C = (4, 6, 8, 10, 12, 14, 16)
_CHANCE_SHIFTS = 32


def matched(a: Sequence[float] | FloatArray, b: Sequence[float] | FloatArray, tolerance: float | None) -> int:
    """Longest order-preserving matching of sorted event times ``a``, ``b`` (normalised time)
    with ``|a_i - b_j| <= tolerance`` for every matched pair (any pair if ``tolerance`` is None).

    Greedy is optimal here: the earliest unmatched event of either list either matches the
    other's earliest (and may as well take it) or can match nothing later."""
    if tolerance is None:
        return min(len(a), len(b))  # LCS of two runs of one symbol
    x, y = list(map(float, a)), list(map(float, b))
    i = j = n = 0
    while i < len(x) and j < len(y):
        d = x[i] - y[j]
        if abs(d) <= tolerance:
            n, i, j = n + 1, i + 1, j + 1
        elif d < 0:
            i += 1
        else:
            j += 1
    return n


def chance_ratio(a: FloatArray, b: FloatArray, tolerance: float) -> float:
    """The ratio ``matched / max(|a|, |b|)`` expected by chance: its mean over ``b`` shifted
    circularly by k / K of the duration (k = 0..K-1). Shifting keeps each list's spacing (peaks
    are at least a peak window apart, so they are far from uniformly random) and breaks only
    the alignment of the two."""
    longest = max(len(a), len(b))
    if not len(a) or not len(b):
        return 0.0
    shifted = np.sort((np.asarray(b)[None, :] + np.arange(_CHANCE_SHIFTS)[:, None] / _CHANCE_SHIFTS) % 1.0, axis=1)
    return float(np.mean([matched(a, row, tolerance) for row in shifted])) / longest


def consistency(events: Sequence[FloatArray], tolerance: float | None, *, chance: bool = True) -> float:
    """Mean over pairs of ``r = matched / max(|a|, |b|)`` — chance-corrected to
    ``(r - e) / (1 - e)`` (e: :func:`chance_ratio`) when ``chance`` and a tolerance are given.
    A pair with no events at all scores 0. Event times are normalised to [0, 1]."""
    pairs = list(combinations(events, 2))
    total = 0.0
    for a, b in pairs:
        longest = max(len(a), len(b))
        if not longest:
            continue
        r = matched(a, b, tolerance) / longest
        if chance and tolerance is not None:
            e = chance_ratio(a, b, float(tolerance))
            r = (r - e) / (1.0 - e) if e < 1.0 else 0.0
        total += r
    return total / len(pairs)


@dataclass(frozen=True)
class SensorTuning:
    """The grid search of one sensor.

    Attributes:
        spec: the chosen spec (the template with the winning n_r, n_c).
        score: its consistency: 1 = the same transitions in every demo, 0 = chance level.
        mean_events: its mean number of transitions per demonstration.
        scores: float64 ``(len(n_r), len(n_c))``, consistency of every grid point
            (NaN where the mean number of transitions was outside the allowed range).
        events: float64, same shape, mean transitions per demonstration.
        in_range: False if no grid point met the event range (the best one is taken anyway).
    """

    spec: SensorSpec
    score: float
    mean_events: float
    scores: FloatArray
    events: FloatArray
    in_range: bool


@dataclass(frozen=True)
class TuneResult:
    """:func:`tune`'s result: one :class:`SensorTuning` per sensor, and the grid it searched."""

    sensors: tuple[SensorTuning, ...]
    n_r: tuple[int, ...]
    n_c: tuple[int, ...]

    @property
    def specs(self) -> list[SensorSpec]:
        """The tuned specs, in the template's order."""
        return [s.spec for s in self.sensors]


def _column(demo: object, spec: SensorSpec, position: int) -> FloatArray:
    """The ``(N, 1)`` column ``spec`` reads in ``demo`` (by name or index, as pts.encode does)."""
    one = spec if spec.channel is not None else dataclasses.replace(spec, channel=position)
    x, _ = resolve_channels(demo, [one], None)
    return x


def _grid_events(
    columns: Sequence[FloatArray], spec: SensorSpec, grid: list[tuple[int, int]], workers: int
) -> list[list[IntArray]]:
    """Transition sample indices ``[grid point][demo]`` (one encode call per demo for all points,
    demos on ``workers`` threads: the core releases the GIL)."""
    grid_specs = [
        dataclasses.replace(spec, symbol=str(k), channel=0, n_r=nr, n_c=nc) for k, (nr, nc) in enumerate(grid)
    ]
    with ThreadPoolExecutor(max_workers=workers) as pool:
        per_demo = list(pool.map(lambda x: encode(x, grid_specs).times, columns))
    return [[times[k] for times in per_demo] for k in range(len(grid))]


def _tune_one(
    columns: Sequence[FloatArray], spec: SensorSpec, n_r: Sequence[int], n_c: Sequence[int],
    tolerance: float | None, min_events: float, max_events: float, chance: bool, workers: int,
) -> SensorTuning:
    grid = [(int(a), int(b)) for a in n_r for b in n_c]
    per_grid = _grid_events(columns, spec, grid, workers)
    counts = np.array([np.mean([len(e) for e in evs]) for evs in per_grid])
    span = [max(len(x) - 1, 1) for x in columns]  # normalised time t / (N - 1)
    scores = np.array([consistency([e / n for e, n in zip(evs, span)], tolerance, chance=chance) for evs in per_grid])
    ok = (counts >= min_events) & (counts <= max_events)
    candidates = np.flatnonzero(ok) if ok.any() else np.arange(len(grid))
    # Best score; ties → more transitions (more of the motion's structure found consistently),
    # then shorter windows (sharper timing), then grid order.
    best = min(candidates, key=lambda k: (-scores[k], -counts[k], sum(grid[k]), k))
    return SensorTuning(
        spec=dataclasses.replace(spec, n_r=grid[best][0], n_c=grid[best][1]),
        score=float(scores[best]), mean_events=float(counts[best]),
        scores=np.where(ok, scores, np.nan).reshape(len(n_r), len(n_c)),
        events=counts.reshape(len(n_r), len(n_c)), in_range=bool(ok.any()),
    )


def tune(
    demos: Sequence[object],
    specs: Sequence[SensorSpec],
    *,
    n_r: Sequence[int] = DEFAULT_N_R,
    n_c: Sequence[int] = DEFAULT_N_C,
    tolerance: float | None = 0.1,
    min_events: float = 1.0,
    max_events: float = 12.0,
    chance: bool = True,
    workers: int = 1,
) -> TuneResult:
    """Pick (n_r, n_c) per sensor from the grid ``n_r × n_c`` by consistency across ``demos``.

    Args:
        demos: at least two demonstrations (Recordings or samples × channels arrays), on one
            clock (same rate).
        specs: templates, one per sensor: symbol, channel and every other option are kept,
            only n_r and n_c are searched.
        n_r, n_c: candidate window lengths / window counts (samples).
        tolerance: how far apart in normalised time (fraction of each demo's duration)
            matched transitions may be; None = compare counts only.
        min_events, max_events: allowed mean number of transitions per demonstration.
        chance: correct each pair's ratio for chance matches (see the module doc).
        workers: threads encoding the demonstrations.

    Raises:
        ValueError: fewer than 2 demos, an empty grid, a bad tolerance, a missing channel.
    """
    if len(demos) < 2:
        raise ValueError(f"tuning needs at least 2 demonstrations to compare, got {len(demos)}")
    if not len(n_r) or not len(n_c):
        raise ValueError("the n_r and n_c grids must not be empty")
    if tolerance is not None and not tolerance > 0:
        raise ValueError(f"tolerance must be > 0 (a fraction of the duration) or None, got {tolerance}")
    if not specs:
        raise ValueError("at least one sensor spec (template) is needed")
    out = []
    for position, spec in enumerate(specs):
        columns = [_column(d, spec, position) for d in demos]
        out.append(_tune_one(columns, spec, n_r, n_c, tolerance, min_events, max_events, chance, max(1, workers)))
    return TuneResult(tuple(out), tuple(int(v) for v in n_r), tuple(int(v) for v in n_c))
