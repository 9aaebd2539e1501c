"""The result of :func:`pts.evaluation.evaluate` as one plain-text table, methods side by side."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

ROWS = (("ref_accuracy", "reference accuracy"), ("nn_accuracy", "1-NN accuracy"),
        ("auc", "same/different AUC"))
TIMES = (("seconds_per_comparison", "time per comparison"), ("seconds_per_encoding", "time per encoding"))


def _seconds(x: float | None) -> str:
    if x is None:
        return "-"
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6)):
        if x >= scale:
            return f"{x / scale:.3g} {unit}"
    return f"{x * 1e9:.3g} ns"


def _fraction(x: float | None) -> str:
    return "-" if x is None else f"{x:.3f}"


def format_table(result: Mapping[str, Any]) -> str:
    """Rows: the metrics (``boundary_inside`` one row per condition, then the times); columns:
    the methods, in the result's order. Ends with a newline."""
    methods: Mapping[str, Mapping[str, Any]] = result["methods"]
    names = list(methods)
    rows: list[list[str]] = []
    for key, title in ROWS:
        rows.append([title] + [_fraction(methods[m].get(key)) for m in names])
    conds = sorted({c for m in names for c in (methods[m].get("boundary_inside") or {})})
    for c in conds:
        rows.append([f"inside boundary: {c}"] + [_fraction((methods[m].get("boundary_inside") or {}).get(c))
                                                 for m in names])
    for key, title in TIMES:
        rows.append([title] + [_seconds(methods[m].get(key)) for m in names])
    head = [f"{result['protocol']}, {result['n_recordings']} recordings"] + names
    widths = [max(len(r[k]) for r in [head, *rows]) for k in range(len(head))]

    def line(cells: list[str]) -> str:
        return "  ".join([cells[0].ljust(widths[0])] + [c.rjust(w) for c, w in zip(cells[1:], widths[1:])]).rstrip()

    return "\n".join([line(head), line(["-" * w for w in widths])] + [line(r) for r in rows]) + "\n"
