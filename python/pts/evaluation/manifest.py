"""The manifest of a labelled collection: a CSV naming each recording, its class and its group.

::

    path,label,group,split,condition
    s01/sit_01.csv,sit,s01,train,TS
    s02/sit_01.csv,sit,s02,test,SS

``path``, ``label`` and ``group`` are required; ``split`` (``train``/``test``, for the ``split``
protocol) and ``condition`` (for ``boundary_inside``) are optional. Paths are relative to the
manifest's folder (absolute ones stay). Columns may come in any order; other columns are ignored.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

REQUIRED = ("path", "label", "group")
OPTIONAL = ("split", "condition")


class ManifestError(ValueError):
    """A manifest that cannot be read: names the file and the line."""

    def __init__(self, path: str | Path, message: str) -> None:
        super().__init__(f"{path}: {message}")


@dataclass(frozen=True)
class Manifest:
    """The rows of a manifest, one entry per recording, in file order.

    Attributes:
        paths: the recordings' files, resolved against the manifest's folder.
        labels, groups: class and group of each recording.
        splits, conditions: the optional columns (``None`` when the manifest has no such column).
    """

    paths: tuple[Path, ...]
    labels: tuple[str, ...]
    groups: tuple[str, ...]
    splits: tuple[str, ...] | None = None
    conditions: tuple[str, ...] | None = None

    def __len__(self) -> int:
        return len(self.paths)

    def load(self, *, rate_hz: float | None = None, channels: Sequence[str] | None = None,
             progress: Any = None, **options: Any) -> list[Any]:
        """The recordings (:func:`pts.batch.load_trials`) on one clock: ``rate_hz`` (Hz) is the
        rate of files without time stamps and the rate every recording is resampled to;
        ``channels`` keeps only those (default: all numeric columns of the files)."""
        from ..batch import common_clock
        from ..io import load_many

        recs = load_many(self.paths, rate_hz=rate_hz, channels=channels, progress=progress, **options)
        names = {r.channel_names for r in recs}
        if len(names) > 1:
            first = recs[0].channel_names
            i = next(i for i, r in enumerate(recs) if r.channel_names != first)
            raise ValueError(f"{self.paths[i]}: channels {list(recs[i].channel_names)} differ from "
                             f"{self.paths[0]}'s {list(first)}; name the common ones with --channels")
        try:
            return common_clock(recs, rate_hz)
        except ValueError as e:
            raise ValueError(f"{e} (recordings of {len(recs)} files)") from None


def read_manifest(path: str | Path) -> Manifest:
    """Read a manifest (see the module doc).

    Raises:
        ManifestError: (a ValueError) no header, a missing required column, an empty cell in a
            required column, a split other than train/test, no rows.
        OSError: the file cannot be opened.
    """
    base = Path(path).parent
    with open(path, encoding="utf-8-sig", newline="") as fh:
        rows = [(n, r) for n, r in enumerate(csv.reader(fh), start=1) if any(c.strip() for c in r)]
    rows = [(n, r) for n, r in rows if not r[0].lstrip().startswith("#")]
    if not rows:
        raise ManifestError(path, "empty manifest (expected a header path,label,group)")
    header = [c.strip().lower() for c in rows[0][1]]
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise ManifestError(path, f"line {rows[0][0]}: the header lacks {missing} (needs path,label,group; "
                            f"optional split, condition), got {header}")
    col = {c: header.index(c) for c in (*REQUIRED, *OPTIONAL) if c in header}
    out: dict[str, list[str]] = {c: [] for c in col}
    for lineno, r in rows[1:]:
        if len(r) != len(header):
            raise ManifestError(path, f"line {lineno}: {len(r)} fields, the header has {len(header)}")
        for c, i in col.items():
            v = r[i].strip()
            if not v and c in REQUIRED:
                raise ManifestError(path, f"line {lineno}: empty {c}")
            if c == "split" and v.lower() not in ("train", "test"):
                raise ManifestError(path, f"line {lineno}: split must be train or test, got {v!r}")
            out[c].append(v.lower() if c == "split" else v)
    if not out["path"]:
        raise ManifestError(path, "no recordings (only a header)")
    return Manifest(
        paths=tuple(base / p for p in out["path"]), labels=tuple(out["label"]), groups=tuple(out["group"]),
        splits=tuple(out["split"]) if "split" in out else None,
        conditions=tuple(out["condition"]) if "condition" in out else None,
    )
