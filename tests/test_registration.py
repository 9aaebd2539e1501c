"""`import pts` registers the simulator's environments (gymnasium.make works without
importing pts.sim first) and stays light: MuJoCo loads only when the simulator is used."""

from __future__ import annotations

import subprocess
import sys


def test_make_after_import_pts_only() -> None:
    code = (
        "import sys, gymnasium as gym, pts\n"
        "assert 'mujoco' not in sys.modules, 'import pts must not load MuJoCo'\n"
        "env = gym.make('pts/SitUp-v0')\n"
        "obs, info = env.reset(seed=0)\n"
        "print(env.action_space, obs)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "Discrete(3) 0" in done.stdout


def test_teach_and_sim_commands_are_wired() -> None:
    from pts.cli import build_parser

    p = build_parser()
    args = p.parse_args(["teach", "situp", "--out", "x.npz"])
    assert args.task == "situp" and args.out == "x.npz"
    args = p.parse_args(["sim", "render", "--out", "d"])
    assert args.rest == ["render", "--out", "d"]
