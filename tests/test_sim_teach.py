"""Interactive teaching starts and records under Xvfb (skipped without xvfb-run)."""

import os
import pathlib
import shutil
import subprocess
import sys

import conftest_sim  # noqa: F401
import pytest

from pts.sim.recording import Recording

ROOT = pathlib.Path(__file__).resolve().parents[1]


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="needs xvfb-run")
def test_teach_starts_under_xvfb(tmp_path):
    out = tmp_path / "demo.npz"
    env = dict(os.environ, MUJOCO_GL="glfw", PYTHONPATH=str(ROOT / "python"))
    cmd = ["xvfb-run", "-a", "-s", "-screen 0 1024x768x24", sys.executable, "-c",
           "import sys; sys.path.insert(0, sys.argv[1]); import conftest_sim; from pts.sim.cli import main; "
           "raise SystemExit(main(['teach', 'situp', '--out', sys.argv[2], '--max-s', '0.3']))",
           str(ROOT / "tests"), str(out)]
    res = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]
    rec = Recording.load(str(out))
    assert len(rec) >= 50 and rec.kind == "ts" and not rec.success  # nobody pulled
