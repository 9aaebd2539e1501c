"""The output folder: finished runs saved as they finish, so that a job can resume.

``runs/<reward>-<run>.json`` holds a run's summary and the parameters key it was run with;
``runs/<reward>-<run>.npz`` the Table I channels of the SS sit-ups it ended with. Files are
written to a temporary file of a unique name in the same folder and renamed, so an interrupted
write leaves no half file and two writers never share a temporary file. A run file that does not
parse (or whose recordings do not) is reported and run again.
"""

from __future__ import annotations

import hashlib
import json
import sys
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from .._atomic import atomic


def params_key(params: dict[str, Any]) -> str:
    """A short hash of the JSON of ``params`` (which runs a finished file belongs to)."""
    blob = json.dumps(params, sort_keys=True, default=str).encode()
    return hashlib.sha256(blob).hexdigest()[:16]


def write_json(path: Path, obj: Any) -> None:
    """Write ``obj`` as indented JSON, atomically."""
    with atomic(Path(path)) as fh:
        fh.write((json.dumps(obj, indent=1, default=_default) + "\n").encode())


def _default(o: Any) -> Any:
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"not JSON-serialisable: {type(o).__name__}")


def _warn(msg: str) -> None:
    print(f"warning: {msg}", file=sys.stderr, flush=True)


class RunStore:
    """Finished runs under ``out/runs``; ``warn`` is told about damaged run files."""

    def __init__(self, out: Path | str, warn: Callable[[str], None] = _warn) -> None:
        self.dir = Path(out) / "runs"
        self.dir.mkdir(parents=True, exist_ok=True)
        self.warn = warn

    def files(self) -> list[Path]:
        """Every run file (and left-over temporary file) in the store."""
        return sorted(p for p in self.dir.iterdir() if p.is_file())

    def _stem(self, reward: str, run: int) -> Path:
        return self.dir / f"{reward}-{run:02d}"

    def load(self, reward: str, run: int, key: str) -> dict[str, Any] | None:
        """The finished run's summary if it was run with parameters ``key``, else None."""
        p = self._stem(reward, run).with_suffix(".json")
        if not p.exists():
            return None
        try:
            d = json.loads(p.read_text(encoding="utf-8"))
            if not isinstance(d, dict):
                raise ValueError(f"a JSON {type(d).__name__}, not an object")
        except (ValueError, UnicodeDecodeError) as e:
            self.warn(f"{p} is damaged ({e}); running {reward} run {run} again")
            return None
        if d.get("key") != key:
            return None
        npz = p.with_suffix(".npz")
        try:
            with open(npz, "rb") as fh, np.load(fh) as z:
                for name in z.files:
                    z[name]
        except (OSError, ValueError, EOFError, zipfile.BadZipFile) as e:
            self.warn(f"{npz} is damaged or missing ({type(e).__name__}: {e}); running {reward} run {run} again")
            return None
        return d

    def save(self, reward: str, run: int, summary: dict[str, Any], recordings: list[np.ndarray]) -> None:
        """Save a finished run: recordings first, the JSON (the "finished" mark) last."""
        stem = self._stem(reward, run)
        with atomic(stem.with_suffix(".npz")) as fh:
            np.savez_compressed(fh, *recordings)
        write_json(stem.with_suffix(".json"), summary)

    def recordings(self, reward: str, run: int) -> list[np.ndarray]:
        """The SS recordings saved with a run (samples × Table I channels each)."""
        p = self._stem(reward, run).with_suffix(".npz")
        if not p.exists():
            return []
        with np.load(p) as z:
            return [z[f"arr_{i}"] for i in range(len(z.files))]
