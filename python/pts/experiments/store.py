"""The output folder: finished runs saved as they finish, so that a job can resume.

``runs/<reward>-<run>.json`` holds a run's summary and the parameters key it was run with;
``runs/<reward>-<run>.npz`` the Table I channels of the SS sit-ups it ended with. Files are
written to a temporary name and renamed, so an interrupted write leaves no half file.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Any

import numpy as np


def params_key(params: dict[str, Any]) -> str:
    """A short hash of the JSON of ``params`` (which runs a finished file belongs to)."""
    blob = json.dumps(params, sort_keys=True, default=str).encode()
    return hashlib.sha256(blob).hexdigest()[:16]


def write_json(path: Path, obj: Any) -> None:
    """Write ``obj`` as indented JSON, atomically."""
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(obj, indent=1, default=_default) + "\n")
    os.replace(tmp, path)


def _default(o: Any) -> Any:
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"not JSON-serialisable: {type(o).__name__}")


class RunStore:
    """Finished runs under ``out/runs``."""

    def __init__(self, out: Path | str) -> None:
        self.dir = Path(out) / "runs"
        self.dir.mkdir(parents=True, exist_ok=True)

    def _stem(self, reward: str, run: int) -> Path:
        return self.dir / f"{reward}-{run:02d}"

    def load(self, reward: str, run: int, key: str) -> dict[str, Any] | None:
        """The finished run's summary if it was run with parameters ``key``, else None."""
        p = self._stem(reward, run).with_suffix(".json")
        if not p.exists():
            return None
        try:
            d = json.loads(p.read_text())
        except json.JSONDecodeError:
            return None
        return d if d.get("key") == key else None

    def save(self, reward: str, run: int, summary: dict[str, Any], recordings: list[np.ndarray]) -> None:
        """Save a finished run: recordings first, the JSON (the "finished" mark) last."""
        stem = self._stem(reward, run)
        tmp = stem.with_name(stem.name + ".tmp.npz")
        np.savez_compressed(tmp, *recordings)
        os.replace(tmp, stem.with_suffix(".npz"))
        write_json(stem.with_suffix(".json"), summary)

    def recordings(self, reward: str, run: int) -> list[np.ndarray]:
        """The SS recordings saved with a run (samples × Table I channels each)."""
        p = self._stem(reward, run).with_suffix(".npz")
        if not p.exists():
            return []
        with np.load(p) as z:
            return [z[f"arr_{i}"] for i in range(len(z.files))]
