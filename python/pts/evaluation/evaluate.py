"""``evaluate``: which representation separates labelled recordings — every method measured on
the same folds, side by side."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .._validate import FloatArray
from ..recording import Recording
from . import metrics
from .compute import compare_all, prepare_all
from .methods import Method, get_method
from .protocol import Fold, folds, needed_pairs

DEFAULT_METHODS = ("pts", "pts_paper", "ed", "dtw")

Progress = Callable[[int, int, str], None]


def _method(m: str | Method) -> Method:
    return get_method(m) if isinstance(m, str) else m


def class_references(
    method: Method, reps: Sequence[Any], S: FloatArray, labels: Sequence[str], train: Sequence[int],
) -> dict[str, int]:
    """One reference per class of the training side, by the method's own rule: class label →
    recording index."""
    out: dict[str, int] = {}
    for c in sorted({labels[a] for a in train}):
        members = [a for a in train if labels[a] == c]
        sub = S[np.ix_(members, members)]
        out[c] = members[method.select_reference([reps[a] for a in members], sub)]
    return out


def _clean(x: float) -> float | None:
    return None if isinstance(x, float) and math.isnan(x) else x


def evaluate_method(
    method: Method, recordings: Sequence[Recording], labels: Sequence[str], fs: Sequence[Fold], *,
    conditions: Sequence[str] | None = None, jobs: int = 1, progress: Progress | None = None,
) -> dict[str, Any]:
    """The metrics of one method on the folds ``fs`` (see :func:`evaluate`)."""
    compared, scored = needed_pairs(fs)
    reps, t_enc = prepare_all(method, recordings, jobs=jobs, progress=progress)
    S, t_cmp = compare_all(method, reps, sorted(compared), jobs=jobs, progress=progress)
    refs = [class_references(method, reps, S, labels, f.train.tolist()) for f in fs]
    out: dict[str, Any] = {
        "ref_accuracy": metrics.ref_accuracy(S, labels, fs, refs),
        "nn_accuracy": metrics.nn_accuracy(S, labels, fs),
        "auc": metrics.auc(S, labels, scored),
    }
    if conditions is not None:
        out["boundary_inside"] = {k: _clean(v) for k, v in
                                  metrics.boundary_inside(S, labels, fs, refs, conditions).items()}
    out["seconds_per_comparison"] = t_cmp / len(compared) if compared else float("nan")
    out["seconds_per_encoding"] = t_enc / len(recordings)
    return {k: _clean(v) if isinstance(v, float) else v for k, v in out.items()}


def evaluate(
    recordings: Sequence[Recording],
    labels: Sequence[str],
    groups: Sequence[str],
    *,
    methods: Sequence[str | Method] = DEFAULT_METHODS,
    protocol: str = "logo",
    splits: Sequence[str] | None = None,
    conditions: Sequence[str] | None = None,
    jobs: int = 1,
    progress: Progress | None = None,
) -> dict[str, Any]:
    """Measure how well each method separates the labelled recordings.

    Args:
        recordings: the collection, all with the same channels (in the same order).
        labels: class of each recording (e.g. the motion).
        groups: group of each recording (e.g. the subject); ``logo`` holds out one at a time.
        methods: method names (:func:`pts.evaluation.get_method`) or :class:`Method` objects.
        protocol: ``"logo"`` (leave one group out) or ``"split"`` (``splits`` train/test).
        conditions: optional condition of each recording (e.g. TS/SS): adds ``boundary_inside``.
        jobs: processes for encoding and comparing (1 = this process).
        progress: ``progress(done, total, what)`` after each step of each method.

    Returns:
        ``{"protocol": str, "n_recordings": int, "methods": {name: metrics}}``, metrics being
        ``ref_accuracy``, ``nn_accuracy``, ``auc`` (in [0, 1]), ``boundary_inside``
        (``{condition: fraction}``, only with ``conditions``), ``seconds_per_comparison`` and
        ``seconds_per_encoding`` (s of work per call); ``None`` where undefined.

    Raises:
        ValueError: lengths that differ, recordings with different channels, a bad protocol or
            split, an unknown method. MethodUnavailable: a method that cannot run here.
    """
    n = len(recordings)
    labels, groups = [str(x) for x in labels], [str(x) for x in groups]
    for name, seq in (("labels", labels), ("groups", groups), ("splits", splits), ("conditions", conditions)):
        if seq is not None and len(seq) != n:
            raise ValueError(f"{len(seq)} {name} for {n} recordings")
    if n and len({r.n_channels for r in recordings}) > 1:
        raise ValueError(f"recordings have different channel counts {sorted({r.n_channels for r in recordings})}")
    if jobs < 1:
        raise ValueError(f"jobs must be >= 1, got {jobs}")
    fs = folds(protocol, groups, splits)
    ms = [_method(m) for m in methods]  # every method resolved (and checked) before any work
    names = [m.name for m in ms]
    if len(set(names)) != len(names):
        raise ValueError(f"methods named twice: {names}")
    conds = None if conditions is None else [str(c) for c in conditions]
    return {
        "protocol": protocol,
        "n_recordings": n,
        "methods": {m.name: evaluate_method(m, recordings, labels, fs, conditions=conds, jobs=jobs,
                                            progress=progress) for m in ms},
    }
