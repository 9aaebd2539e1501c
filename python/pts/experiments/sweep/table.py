"""A sweep's output folder: finished units as they finish (``units.jsonl``), then the table.

``units.jsonl`` gets one JSON line per finished unit, flushed and synced at once, with the
unit's resume key; a rerun keeps every line whose key a unit of the new grid has (a torn last
line from a crash is ignored). The table (``sweep.csv``, and ``sweep.parquet`` with pyarrow)
has one row per unit of the grid, in grid order, so the same sweep gives the same table
whatever ran it (``wall_s`` aside). The table files are replaced atomically: a write cut short
leaves the previous table whole.
"""

from __future__ import annotations

import csv
import importlib.util
import io
import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..._atomic import atomic
from ..store import write_json

#: Result columns after the parameters (reward, seed first).
RESULT_COLUMNS = ("converged", "speed", "episodes", "wall_s")


class UnitLog:
    """``out/units.jsonl``: the finished units of a sweep, by resume key."""

    def __init__(self, out: Path) -> None:
        self.path = Path(out) / "units.jsonl"

    def load(self) -> dict[str, dict[str, Any]]:
        """Finished rows by key (the first of repeated keys)."""
        rows: dict[str, dict[str, Any]] = {}
        if not self.path.exists():
            return rows
        for line in self.path.read_text(encoding="utf-8", errors="replace").splitlines():
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue  # a line torn by a crash
            if isinstance(row, dict) and "key" in row:
                rows.setdefault(row["key"], row)
        return rows

    def append(self, row: dict[str, Any]) -> None:
        """Add one finished unit; on disk when this returns."""
        with open(self.path, "a+b") as fh:
            fh.seek(0, os.SEEK_END)
            torn = False
            if fh.tell() > 0:  # a last line torn by a crash must not swallow this one
                fh.seek(-1, os.SEEK_END)
                torn = fh.read(1) != b"\n"
            fh.write((("\n" if torn else "") + json.dumps(row, default=_plain) + "\n").encode())
            fh.flush()
            os.fsync(fh.fileno())


def _plain(o: Any) -> Any:
    if isinstance(o, np.generic):
        return o.item()
    raise TypeError(f"not JSON-serialisable: {type(o).__name__}")


def columns(names: Sequence[str]) -> list[str]:
    """The table's columns: swept parameters, reward, seed, results."""
    return [*names, "reward", "seed", *RESULT_COLUMNS]


def write_table(out: Path, names: Sequence[str], rows: Sequence[dict[str, Any]]) -> list[str]:
    """``sweep.csv`` (and ``sweep.parquet`` if pyarrow is installed); returns the file names."""
    cols = columns(names)
    _write_csv(out / "sweep.csv", cols, [["" if r.get(c) is None else _cell(r.get(c)) for c in cols] for r in rows])
    files = ["sweep.csv"]
    if importlib.util.find_spec("pyarrow") is not None:
        import pyarrow as pa
        import pyarrow.parquet as pq

        table = pa.table({c: [r.get(c) for r in rows] for c in cols})
        with atomic(out / "sweep.parquet") as fh:
            pq.write_table(table, fh)
        files.append("sweep.parquet")
    return files


def _write_csv(path: Path, header: Sequence[str] | None, rows: Sequence[Sequence[Any]]) -> None:
    """A CSV file, written atomically (an interrupted write leaves the previous table whole)."""
    buf = io.StringIO(newline="")
    w = csv.writer(buf, lineterminator="\n")
    if header is not None:
        w.writerow(header)
    w.writerows(rows)
    with atomic(path) as fh:
        fh.write(buf.getvalue().encode("utf-8"))


def _cell(v: Any) -> str:
    if isinstance(v, float):
        return repr(v)  # round-trips exactly
    return str(v)


def episodes_used(row: dict[str, Any]) -> int:
    """The learning speed of a run: episodes until convergence; a failed run counts all it used
    (its max_episodes, a censored value)."""
    return int(row["speed"]) if row["converged"] else int(row["episodes"])


def summarise(names: Sequence[str], rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per point (swept parameters and reward): seeds, converged, episodes-used quartiles."""
    groups: dict[tuple[Any, ...], list[dict[str, Any]]] = {}
    for r in rows:
        groups.setdefault(tuple(r[c] for c in (*names, "reward")), []).append(r)
    out = []
    for key, rs in groups.items():
        used = np.array([episodes_used(r) for r in rs], dtype=float)
        conv = [r["speed"] for r in rs if r["converged"]]
        q25, med, q75 = np.percentile(used, [25, 50, 75])
        out.append({**dict(zip((*names, "reward"), key)), "seeds": len(rs), "converged": len(conv),
                    "median_episodes": float(med), "q25_episodes": float(q25), "q75_episodes": float(q75),
                    "min_episodes": float(used.min()), "max_episodes_used": float(used.max()),
                    "mean_speed_converged": float(np.mean(conv)) if conv else None})
    return out


def write_summary(out: Path, rows: Sequence[dict[str, Any]]) -> None:
    """``summary.csv``: the rows of :func:`summarise`."""
    if not rows:
        _write_csv(out / "summary.csv", None, [])
        return
    cols = list(rows[0])
    cells = [["" if r[c] is None else (f"{r[c]:.6g}" if isinstance(r[c], float) else r[c]) for c in cols] for r in rows]
    _write_csv(out / "summary.csv", cols, cells)


def write_meta(out: Path, meta: dict[str, Any]) -> None:
    """``sweep.json``: grid, demonstrations, counts, timing, backend."""
    write_json(out / "sweep.json", meta)
