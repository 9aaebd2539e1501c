"""Evaluation protocols: which recordings train (give references / neighbours) and which are tested.

``logo`` (leave one group out): one fold per group, that group tested against all the others.
``split``: one fold, the recordings marked ``train`` against those marked ``test``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .._validate import IntArray

PROTOCOLS = ("logo", "split")
SPLITS = ("train", "test")


@dataclass(frozen=True)
class Fold:
    """Indices into the recordings: ``train`` and ``test`` (int64, disjoint, sorted)."""

    train: IntArray
    test: IntArray
    name: str = ""


def folds(protocol: str, groups: Sequence[str], splits: Sequence[str] | None = None) -> list[Fold]:
    """The folds of ``protocol`` over ``len(groups)`` recordings.

    Args:
        groups: one group (e.g. subject) per recording.
        splits: one of ``"train"``/``"test"`` per recording; required for ``split``.

    Raises:
        ValueError: an unknown protocol, fewer than two groups for ``logo``, splits missing
            or not train/test for ``split``, or a side with no recordings.
    """
    n = len(groups)
    if protocol == "logo":
        names = sorted(set(map(str, groups)))
        if len(names) < 2:
            raise ValueError(f"protocol logo needs at least two groups, got {names}")
        g = np.array([str(x) for x in groups])
        return [Fold(np.flatnonzero(g != k), np.flatnonzero(g == k), k) for k in names]
    if protocol == "split":
        if splits is None:
            raise ValueError("protocol split needs a split (train/test) for every recording")
        if len(splits) != n:
            raise ValueError(f"{len(splits)} splits for {n} recordings")
        s = np.array([str(x).strip().lower() for x in splits])
        bad = sorted(set(s) - set(SPLITS))
        if bad:
            raise ValueError(f"split must be train or test, got {bad}")
        train, test = np.flatnonzero(s == "train"), np.flatnonzero(s == "test")
        if not train.size or not test.size:
            raise ValueError(f"protocol split needs train and test recordings ({train.size} train, {test.size} test)")
        return [Fold(train, test, "split")]
    raise ValueError(f"unknown protocol {protocol!r}; known: {', '.join(PROTOCOLS)}")


def needed_pairs(fs: Sequence[Fold]) -> tuple[set[tuple[int, int]], set[tuple[int, int]]]:
    """``(compared, scored)``: every ordered pair (reference, current) the metrics read —
    train × train and train × test within each fold — and the train × test ones (the pairs
    the AUC counts). The diagonal is left out."""
    compared: set[tuple[int, int]] = set()
    scored: set[tuple[int, int]] = set()
    for f in fs:
        tr, te = f.train.tolist(), f.test.tolist()
        scored.update((a, b) for a in tr for b in te)
        compared.update((a, b) for a in tr for b in tr if a != b)
    compared |= scored
    return compared, scored
