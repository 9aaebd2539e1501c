"""`import pts` stays light (no simulator, Gymnasium or matplotlib; no environment variable
changed); `import pts.sim` registers the environments, and so does Gymnasium's "module:id" form."""

from __future__ import annotations

import subprocess
import sys

import pytest


def run(code: str) -> str:
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_import_pts_loads_no_simulator_and_changes_no_environment() -> None:
    out = run(
        "import os, sys\n"
        "before = dict(os.environ)\n"
        "import pts\n"
        "heavy = {'mujoco', 'gymnasium', 'matplotlib', 'icub_models'} & set(sys.modules)\n"
        "changed = {k for k in set(os.environ) | set(before) if os.environ.get(k) != before.get(k)}\n"
        "print(sorted(heavy), sorted(changed))\n"
    )
    assert out.split() == ["[]", "[]"]


def test_the_tool_modules_load_on_first_use_after_import_pts() -> None:
    out = run(
        "import sys, pts\n"
        "tools = ('batch', 'evaluation', 'plot', 'ranking', 'tune')\n"
        "print([t for t in tools if f'pts.{t}' in sys.modules])\n"
        "print(pts.batch.encode_many.__module__, pts.ranking.choose_reference.__module__, pts.tune.tune.__module__,\n"
        "      pts.plot.plot_recording.__module__, pts.evaluation.evaluate.__module__, 'tune' in dir(pts))\n"
        "try:\n    pts.no_such_module\nexcept AttributeError as e:\n    print(e)\n"
    )
    assert out.splitlines() == ["[]", "pts.batch pts.ranking pts.tune pts.plot pts.evaluation.evaluate True",
                                "module 'pts' has no attribute 'no_such_module'"]


@pytest.mark.parametrize("code", [
    "import gymnasium as gym, pts.sim\nenv = gym.make('pts/SitUp-v0')\n",
    "import gymnasium as gym\nenv = gym.make('pts.sim:pts/SitUp-v0')\n",
])
def test_make_after_import_pts_sim(code: str) -> None:
    out = run(code + "obs, info = env.reset(seed=0)\nprint(env.action_space, obs)\n")
    assert "Discrete(3) 0" in out


def test_teach_and_sim_commands_are_wired() -> None:
    from pts.cli import build_parser

    p = build_parser()
    args = p.parse_args(["teach", "situp", "--out", "x.npz"])
    assert args.task == "situp" and args.out == "x.npz"
    args = p.parse_args(["sim", "render", "--out", "d"])
    assert args.rest == ["render", "--out", "d"]


@pytest.mark.parametrize("argv, extra", [
    (["experiment", "situp", "--runs", "1"], "sim"),
    (["sim", "bench"], "sim"),
])
def test_a_command_without_its_extra_names_it(argv: list[str], extra: str, tmp_path) -> None:
    """With the simulator's packages absent (None in sys.modules makes their import fail as a
    missing module does), the command exits 1 with the pip line, not a traceback."""
    code = (
        "import sys\n"
        "for m in ('gymnasium', 'mujoco', 'icub_models'):\n"
        "    sys.modules[m] = None\n"
        "from pts.cli import main\n"
        f"sys.exit(main({argv + ['--out', str(tmp_path / 'o')] if argv[0] == 'experiment' else argv!r}))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 1, done.stderr
    assert f"pip install 'pts[{extra}]'" in done.stderr
    assert "Traceback" not in done.stderr
