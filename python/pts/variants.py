"""PTS representation variants: the paper's, and ``robust`` (recommended), selectable by name.

::

    enc = pts.encode(rec, variant="recommended")         # no specs, no parameters
    pts.similarity(ref, enc, variant="recommended")      # in [0, 1], symmetric
    i_r = pts.variants.select_reference(encs, variant="recommended")

Variants (``recommended`` is an alias of whichever is recommended, now ``robust``):

- ``paper`` — the paper exactly: per-spec RSST peaks (Table I windows, threshold 0.1 of the
  channel's maximum), symbol = sensor, similarity ``|LCS(o_r, o_c)| / |o_r|`` (eq. 11),
  reference by eq. (1). Bit for bit :func:`pts.encode` with specs.
- ``robust`` — transitions from :func:`pts.detect` on each channel alone (multi-scale RSST
  and a significance test: a channel without changes gives none, oscillation trains are one
  process), each labelled with its sensor **and its direction**: ``+`` (the level rises),
  ``-`` (falls), ``~`` (spread or dynamics change with the level within a quarter of the
  pooled standard deviation); similarity ``2·|LCS_τ(a, b)| / (|a| + |b|)``, where LCS_τ
  pairs equal symbols only within τ = 0.15 of the motion's duration (times normalised to
  [0, 1]); reference = the medoid under that similarity.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from . import _core
from ._validate import IntArray, as_recording
from .encoded import Encoding, resolve_channels

VARIANTS = ("paper", "robust")
ALIASES = {"recommended": "robust"}
KINDS = ("+", "-", "~")
STATES = ("n", "w", "s")  # a segment's dynamics: lag-1 autocorrelation < 0.5, < 0.9, >= 0.9
STATE_EDGES = (0.5, 0.9)
LEVEL_FRACTION = 0.25  # |Δμ| below this many pooled sds: a change of spread or dynamics ("~")
TIME_TOLERANCE = 0.15  # of the motion's duration
BURST_GAP = 0.05  # same-channel changes closer than this fraction of the duration are one burst


def resolve(variant: str) -> str:
    """The variant a name stands for (``recommended`` → ``robust``).

    Raises:
        ValueError: an unknown name.
    """
    if not isinstance(variant, str):
        raise TypeError(f"variant must be a str, got {type(variant).__name__}")
    name = ALIASES.get(variant, variant)
    if name not in VARIANTS:
        raise ValueError(f"unknown variant {variant!r}; known: {list(VARIANTS) + list(ALIASES)}")
    return name


def merge_bursts(cps: IntArray, n: int) -> list[IntArray]:
    """Groups of one channel's change points (sorted) where each is within ``BURST_GAP·n``
    samples of the previous: an oscillation train (a teacher's pulls) is one event."""
    gap = BURST_GAP * n
    groups: list[list[int]] = []
    for t in cps.tolist():
        if groups and t - groups[-1][-1] < gap:
            groups[-1].append(int(t))
        else:
            groups.append([int(t)])
    return [np.asarray(g, np.int64) for g in groups]


def change_kinds(x: np.ndarray, cps: IntArray) -> IntArray:
    """Kind index (0 ``+``, 1 ``-``, 2 ``~``) of each change point of one channel ``x`` (n,):
    the sign of the mean of the segment after it minus the one before (segments between the
    channel's change points), ``~`` where that is under a quarter of the pooled sd."""
    if cps.size == 0:
        return np.zeros(0, np.int64)
    edges = np.concatenate([[0], cps, [len(x)]])
    c1 = np.concatenate([[0.0], np.cumsum(x)])
    c2 = np.concatenate([[0.0], np.cumsum(x * x)])
    m = np.diff(edges).astype(float)
    mean = (c1[edges[1:]] - c1[edges[:-1]]) / m
    var = np.maximum((c2[edges[1:]] - c2[edges[:-1]]) / m - mean**2, 0.0)
    dmu = mean[1:] - mean[:-1]
    pooled = np.sqrt(0.5 * (var[1:] + var[:-1]))
    kinds = np.where(dmu > 0, 0, 1)
    return np.where(np.abs(dmu) < LEVEL_FRACTION * np.maximum(pooled, 1e-300), 2, kinds).astype(np.int64)


def segment_states(x: np.ndarray, cps: IntArray) -> IntArray:
    """Dynamics class (0 ``n`` noisy, 1 ``w`` wavy, 2 ``s`` smooth) of each segment of one
    channel: its lag-1 autocorrelation against 0.5 and 0.9 (scale-free, unlike a level)."""
    edges = np.concatenate([[0], cps, [len(x)]]).astype(int)
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        seg = x[a:b] - x[a:b].mean()
        den = float(seg @ seg)
        r = float(seg[1:] @ seg[:-1]) / den if den > 0 and b - a > 2 else 1.0
        out.append(int(np.searchsorted(STATE_EDGES, r, side="right")))
    return np.asarray(out, np.int64)


def encode_robust(recording: Any, specs: Sequence[Any] | None, channel_names: Sequence[str] | None) -> Any:
    """The ``robust`` encoding (see the module doc); specs, when given, pick channels and symbols."""
    from .changepoints import detect
    from .spec import SensorSpec

    if specs is None:
        x = as_recording(recording)
        names = channel_names or getattr(recording, "channel_names", None) or [str(j) for j in range(x.shape[1])]
        base = [str(n) for n in names]
    else:
        x, sp = resolve_channels(recording, specs, channel_names)
        base = [s.symbol for s in sp if isinstance(s, SensorSpec)]
    n, d = x.shape
    per_ch = len(KINDS) + len(STATES)
    symbols = tuple(f"{b}{k}" for b in base for k in KINDS + STATES)
    if n == 0:
        return Encoding(np.zeros(0, np.int64), np.zeros(0, np.int64), tuple(np.zeros(0, np.int64) for _ in range(d)),
                        np.zeros((0, d)), symbols)
    res = detect(x, full=True)
    codes, times, per = [], [], []
    for j, cps_all in enumerate(res.per_channel):
        bursts = merge_bursts(cps_all, n)
        # A burst is one change: from the segment before its first change point to the one
        # after its last (its direction), "~" when it rises and falls within.
        firsts = np.array([b[0] for b in bursts], np.int64)
        lasts = np.array([b[-1] for b in bursts], np.int64)
        kinds = np.zeros(len(bursts), np.int64)
        for i, b in enumerate(bursts):
            inner = change_kinds(x[:, j], b)
            if len(b) == 1:
                kinds[i] = inner[0]
            else:
                k = set(inner.tolist()) - {2}
                kinds[i] = k.pop() if len(k) == 1 else 2
        cps = firsts
        states = segment_states(x[:, j], lasts)
        starts = np.concatenate([[0], firsts]).astype(np.int64)
        # Each change's direction, then the dynamics of the segment it opens (t = 0 included).
        codes.append(np.concatenate([per_ch * j + kinds, per_ch * j + len(KINDS) + states]))
        times.append(np.concatenate([cps, starts]))
        per.append(cps)
    all_t = np.concatenate(times) if times else np.zeros(0, np.int64)
    all_c = np.concatenate(codes) if codes else np.zeros(0, np.int64)
    order = np.lexsort((all_c, all_t))
    return Encoding(all_c[order].astype(np.int64), all_t[order].astype(np.int64), tuple(per),
                    np.asarray(res.scores), symbols)


def _normalised_times(enc: Any) -> np.ndarray:
    n = max(int(enc.scores.shape[0]), 1)
    return np.asarray(enc.event_times, dtype=np.float64) / n


def similarity(reference: Any, current: Any, *, variant: str = "paper") -> float:
    """Similarity of two encodings of one variant, in [0, 1].

    ``paper``: ``|LCS(o_r, o_c)| / |o_r|`` (eq. 11; ``reference`` first, an empty reference is
    an error). ``robust``: ``2·|LCS_τ| / (|a| + |b|)``, symmetric; 1 for two empty PTSs.
    """
    name = resolve(variant)
    if name == "paper":
        from .sequences import similarity_pts

        return float(similarity_pts(reference.codes, current.codes))
    la, lb = len(reference.codes), len(current.codes)
    if la + lb == 0:
        return 1.0
    if la == 0 or lb == 0:
        return 0.0
    common = _core.lcs_len_timed(
        np.asarray(reference.codes, np.int64), _normalised_times(reference),
        np.asarray(current.codes, np.int64), _normalised_times(current), TIME_TOLERANCE,
    )
    return 2.0 * common / (la + lb)


def similarity_matrix(rows: Sequence[Any], cols: Sequence[Any], *, variant: str = "robust") -> np.ndarray:
    """``similarity(rows[i], cols[j])`` for every pair, float64 ``(len(rows), len(cols))``; for
    ``robust`` in one call to the core."""
    if resolve(variant) == "paper":
        return np.array([[similarity(a, b, variant="paper") for b in cols] for a in rows]).reshape(len(rows), len(cols))
    pa = [(np.asarray(e.codes, np.int64), _normalised_times(e)) for e in rows]
    pb = [(np.asarray(e.codes, np.int64), _normalised_times(e)) for e in cols]
    lcs = _core.lcs_timed_matrix(pa, pb, TIME_TOLERANCE).astype(float)
    la = np.array([len(c) for c, _ in pa], float)[:, None]
    lb = np.array([len(c) for c, _ in pb], float)[None, :]
    tot = la + lb
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.where(tot > 0, 2 * lcs / np.where(tot > 0, tot, 1), 1.0)
    return s


def select_reference(encodings: Sequence[Any], *, variant: str = "paper") -> tuple[int, np.ndarray]:
    """The reference among demonstrations and each one's score: eq. (1) (``paper``: Σ|LCS|) or
    the medoid (``robust``: Σ similarity to the others). Ties → lowest index."""
    encs = list(encodings)
    if not encs:
        raise ValueError("select_reference needs at least one encoding")
    if resolve(variant) == "paper":
        from .sequences import select_reference as eq1

        i, sums = eq1([e.codes for e in encs])
        return int(i), np.asarray(sums)
    s = similarity_matrix(encs, encs, variant=variant)
    np.fill_diagonal(s, 0.0)
    sums = s.sum(axis=1)
    return int(np.argmax(sums)), sums
