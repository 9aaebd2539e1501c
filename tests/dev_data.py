"""Where the development data are (real recordings outside the project, ../shared/data): tests
that read them are skipped when they are absent."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def dev_data_dir() -> Path | None:
    """``$PTS_DEV_DATA`` if it is a folder, else ``../shared/data`` from the repository root."""
    for cand in (os.environ.get("PTS_DEV_DATA"), REPO.parent / "shared" / "data"):
        if cand and Path(cand).is_dir():
            return Path(cand)
    return None


def require(relative: str) -> Path:
    """The path ``relative`` inside the development data; skips the test when it is absent."""
    root = dev_data_dir()
    if root is None or not (root / relative).exists():
        pytest.skip(f"development data {relative} not found (set PTS_DEV_DATA or add ../shared/data)")
    return root / relative
