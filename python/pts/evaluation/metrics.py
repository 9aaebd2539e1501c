"""The metrics of ``pts evaluate``, from a similarity matrix.

Every function reads ``S``: float64 ``(n, n)``, ``S[a, b]`` = similarity of recording ``b``
(current) to recording ``a`` (reference), NaN where not computed. Ties are counted fairly: an
accuracy gives ``1/k`` for a test item whose true class is one of ``k`` equally best answers
(the expected accuracy under random tie-breaking), the AUC counts tied pairs half.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from fractions import Fraction

import numpy as np

from .._validate import FloatArray
from .protocol import Fold

References = Mapping[str, int]  # class label -> index of its reference recording


def _tie_credit(scores: FloatArray, answers: Sequence[str], truth: str) -> Fraction:
    best = np.max(scores)
    tied = [a for a, s in zip(answers, scores) if s == best]
    return Fraction(tied.count(truth), len(tied))  # exact: sums of 1/k stay exact


def ref_accuracy(S: FloatArray, labels: Sequence[str], folds: Sequence[Fold], refs: Sequence[References]) -> float:
    """Fraction of test items whose most similar class reference (``refs[k]`` for fold ``k``)
    has their class; an item whose class has no reference counts as wrong."""
    credit, total = Fraction(0), 0
    for f, r in zip(folds, refs):
        classes = sorted(r)
        rows = [r[c] for c in classes]
        for x in f.test.tolist():
            total += 1
            if classes:
                credit += _tie_credit(S[rows, x], classes, labels[x])
    return float(credit / total) if total else float("nan")


def nn_accuracy(S: FloatArray, labels: Sequence[str], folds: Sequence[Fold]) -> float:
    """1-NN accuracy: fraction of test items whose most similar training item has their class."""
    credit, total = Fraction(0), 0
    for f in folds:
        tr = f.train.tolist()
        train_labels = [labels[a] for a in tr]
        for x in f.test.tolist():
            credit += _tie_credit(S[tr, x], train_labels, labels[x])
            total += 1
    return float(credit / total) if total else float("nan")


def mann_whitney_auc(positive: FloatArray, negative: FloatArray) -> float:
    """P(p > q) + ½ P(p = q) for p from ``positive``, q from ``negative`` (NaN if one is empty)."""
    p, q = np.asarray(positive, dtype=np.float64), np.asarray(negative, dtype=np.float64)
    if p.size == 0 or q.size == 0:
        return float("nan")
    both = np.concatenate([p, q])
    _, inverse, counts = np.unique(both, return_inverse=True, return_counts=True)
    # Mid-ranks (1-based) of each distinct value, then the rank sum of the positives.
    mid = np.cumsum(counts) - (counts - 1) / 2.0
    u = float(mid[inverse[: p.size]].sum()) - p.size * (p.size + 1) / 2.0
    return u / (p.size * q.size)


def auc(S: FloatArray, labels: Sequence[str], pairs: Collection[tuple[int, int]]) -> float:
    """Same-label vs different-label AUC over the (reference, current) ``pairs``."""
    same = [S[a, b] for a, b in pairs if labels[a] == labels[b]]
    diff = [S[a, b] for a, b in pairs if labels[a] != labels[b]]
    return mann_whitney_auc(np.array(same), np.array(diff))


def boundaries(S: FloatArray, labels: Sequence[str], train: Sequence[int], refs: References) -> dict[str, float]:
    """Each class's TS-style boundary: the least similarity of a training trial of the class to
    the class reference (the reference itself left out); classes with no other trial have none."""
    out: dict[str, float] = {}
    for c, r in refs.items():
        others = [a for a in train if labels[a] == c and a != r]
        if others:
            out[c] = float(np.min(S[r, others]))
    return out


def boundary_inside(
    S: FloatArray, labels: Sequence[str], folds: Sequence[Fold], refs: Sequence[References],
    conditions: Sequence[str],
) -> dict[str, float]:
    """Per condition: the fraction of its test trials whose similarity to their own class's
    reference is at least that class's boundary (:func:`boundaries`), over all folds (paper
    Fig. 12). Trials of a class without a boundary are not counted; a condition with no counted
    trial gets NaN."""
    inside: dict[str, float] = {c: 0.0 for c in sorted(set(map(str, conditions)))}
    counted: dict[str, int] = {c: 0 for c in inside}
    for f, r in zip(folds, refs):
        bounds = boundaries(S, labels, f.train.tolist(), r)
        for x in f.test.tolist():
            c = labels[x]
            if c not in bounds:
                continue
            k = str(conditions[x])
            counted[k] += 1
            inside[k] += float(S[r[c], x] >= bounds[c])
    return {k: inside[k] / counted[k] if counted[k] else float("nan") for k in inside}
