"""Which representation separates labelled motions: PTS variants, ED and DTW measured side by side
(``pts evaluate``; docs/evaluation.md)::

    from pts.evaluation import evaluate, format_table
    result = evaluate(recordings, labels, groups, methods=["pts_paper", "ed", "dtw"], protocol="logo")
    print(format_table(result))

Methods are looked up by name (:func:`get_method`); add one with :func:`register_method`.
Registered: ``pts`` (the recommended PTS variant, once ``pts.variants`` exists), ``pts_paper``,
``ed``, ``dtw``.
"""

from __future__ import annotations

from . import datasets
from .baseline_methods import Dtw, Euclidean, zscore
from .evaluate import DEFAULT_METHODS, class_references, evaluate, evaluate_method
from .manifest import Manifest, read_manifest
from .methods import Method, MethodUnavailable, get_method, medoid, method_names, register_method
from .protocol import PROTOCOLS, Fold, folds
from .pts_methods import PtsPaper, PtsVariant, paper_window, pts_variant
from .table import format_table

register_method("pts", pts_variant)
register_method("pts_paper", PtsPaper)
register_method("ed", Euclidean)
register_method("dtw", Dtw)

__all__ = [
    "DEFAULT_METHODS", "PROTOCOLS", "datasets", "Dtw", "Euclidean", "Fold", "Manifest", "Method", "MethodUnavailable",
    "PtsPaper", "PtsVariant", "class_references", "evaluate", "evaluate_method", "folds", "format_table",
    "get_method", "medoid", "method_names", "paper_window", "pts_variant", "read_manifest", "register_method",
    "zscore",
]
