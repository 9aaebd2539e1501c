"""The hand-written stub python/pts/_core.pyi matches the compiled extension (mypy.stubtest)."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys

import pytest


def test_core_stub_matches_extension(tmp_path):
    if importlib.util.find_spec("mypy") is None:
        pytest.skip("mypy is not installed (pip install '.[test]')")
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)
    proc = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "pts._core"],
        cwd=tmp_path,  # import the installed package, not a source checkout; cache lands here
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, f"stubtest failed:\n{proc.stdout}\n{proc.stderr}"
