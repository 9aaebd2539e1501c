"""What a reader of the docs already has when a snippet begins (imported by
``test_docs_snippets``, not a pytest conftest): a signal ``x``, recordings of sit-ups, a few
series, and the files the snippets open.

:func:`write_files` writes the files once (it runs the simulator and rosbags' writer);
:func:`namespace` is run by the fresh interpreter that executes a page's snippets, and imports
nothing but numpy and ``pts`` itself, so that a snippet that uses a module it did not import
fails there as it would for a reader. The recordings are real: teacher-supported sit-ups of the
simulated iCub, so their channel names are the ones the snippets use (Table I:
``l_hip_pitch_enc``, ``head_imu_pitch``…).

Run as a script (``python docs_inputs.py PAGE FOLDER``), it executes PAGE's snippets in FOLDER.
"""

from __future__ import annotations

import re
import sys
import traceback
from pathlib import Path
from typing import Any

import numpy as np

TESTS = Path(__file__).resolve().parent
N_DEMOS = 3
BLOCK = re.compile(r"^```python( signature)?\n(.*?)^```$", re.S | re.M)


def blocks(page: Path, *, signature: bool) -> list[tuple[int, str]]:
    """(line number, code) of the page's python blocks of one kind: code (```python) or
    signature listings (```python signature)."""
    text = page.read_text()
    return [(text[:m.start()].count("\n") + 2, m.group(2)) for m in BLOCK.finditer(text)
            if bool(m.group(1)) == signature]


def write_files(folder: Path) -> None:
    """The files the snippets open, in ``folder``: ``trial.csv``, ``trial_03.csv`` and ``log.csv``
    (a sit-up), ``trials/trial_00.csv``… (three sit-ups, seed 0), ``sensors.toml`` (Table I) and
    ``run_03/`` (a ROS 2 bag of 1 s of a robot: /joint_states, /imu, /ft, in MCAP storage, its
    file named as ``ros2 bag record`` names it: ``run_03_0.mcap``)."""
    import pts
    import pts.sim

    demos = pts.sim.demonstrate("situp", n=N_DEMOS, seed=0)
    for name in ("trial.csv", "trial_03.csv", "log.csv"):
        pts.io.save(demos[0], folder / name)
    (folder / "trials").mkdir()
    for k, d in enumerate(demos):
        pts.io.save(d, folder / "trials" / f"trial_{k:02d}.csv")
    pts.save_specs(pts.presets.table_i("situp", "sim"), folder / "sensors.toml")
    sys.path.insert(0, str(TESTS))
    try:
        from test_io_ros import _robot
    finally:
        sys.path.remove(str(TESTS))
    bag = _robot(folder / "run_03", "mcap")
    (bag / "run_03.mcap").rename(bag / "run_03_0.mcap")
    meta = bag / "metadata.yaml"
    meta.write_text(meta.read_text().replace("run_03.mcap", "run_03_0.mcap"))


def _signal(rng: np.random.Generator) -> np.ndarray:
    """(600,) float64: three levels and a ramp, with noise."""
    t = np.arange(600)
    steps = np.select([t < 200, t < 350, t < 450], [0.0, 2.0, 2.0 + (t - 350) / 50], 4.0)
    return steps + 0.1 * rng.standard_normal(600)


def namespace(folder: Path) -> dict[str, Any]:
    """The names a snippet may use without defining them: ``np``, ``pts``, ``x`` (a signal,
    (600,)), ``a`` and ``b`` (two 1-D series of 240 and 320 samples), ``series`` (four 1-D
    series), ``data`` ((400, 2) samples) and ``stamps_s`` ((400,) s, increasing), ``rec`` and
    ``demos`` (sit-ups read from ``folder``), ``paths`` (their files), ``ft_1khz`` and
    ``enc_100hz`` (two recordings on different clocks)."""
    import pts

    rng = np.random.default_rng(0)
    paths = sorted(str(p) for p in (folder / "trials").glob("*.csv"))
    demos = [pts.io.load(p) for p in paths]
    t_s = np.arange(2000) / 1000.0
    ft = pts.Recording(np.c_[np.sin(2 * np.pi * 2 * t_s), np.cos(2 * np.pi * 3 * t_s)], rate_hz=1000.0,
                       channel_names=("ft_x", "ft_y"))
    enc = pts.Recording(np.c_[np.linspace(0.0, 1.0, 200)], rate_hz=100.0, channel_names=("knee",))
    return {
        "__name__": "__main__", "np": np, "pts": pts, "x": _signal(rng),
        "a": rng.standard_normal(240).cumsum(), "b": rng.standard_normal(320).cumsum(),
        "series": [rng.standard_normal(m).cumsum() for m in (100, 150, 200, 250)],
        "data": rng.standard_normal((400, 2)), "stamps_s": np.cumsum(rng.uniform(0.004, 0.006, 400)),
        "rec": demos[0], "demos": demos, "paths": paths, "ft_1khz": ft, "enc_100hz": enc,
    }


def run_page(page: Path, folder: Path) -> int:
    """Execute the page's snippets in order in one namespace; 1 (and the failing block on
    stderr) at the first that raises."""
    ns = namespace(folder)
    for line, code in blocks(page, signature=False):
        try:
            exec(compile(code, f"{page.name}:{line}", "exec"), ns)
        except Exception as e:
            traceback.print_exc()
            print(f"SNIPPET FAILED: {page.name}, the block at line {line}: {type(e).__name__}: {e}", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(run_page(Path(sys.argv[1]), Path(sys.argv[2])))
