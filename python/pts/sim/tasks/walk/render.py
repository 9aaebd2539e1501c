"""Rendered strips of the walking task: ``python -m pts.sim.tasks.walk.render --out DIR``.

Writes ``walk_ss.png`` (the self-sustained {a2, a1, a1} walk), ``walk_ts.png`` (a TS
walk with good support), ``walk_ts_bad.png`` (bad support: the third step's foot
sticks) and ``walk_ts_vs_ss.png`` (their Table I walk channels side by side; TS red,
SS blue). Needs an OpenGL backend (``MUJOCO_GL=egl`` on a headless machine).
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable

import mujoco
import numpy as np

from ...render import Camera, _pick, plot_recordings, strip, write_png
from .scene import WalkScene
from .teacher import demonstrate_walk
from .walk import WalkTask

#: The self-sustained sequence that walks to the goal (docs/sim.md).
WALKING_SEQUENCE = (2, 1, 1)


def render_walk(out_dir: str, *, seed: int = 0, width: int = 320, height: int = 240, n_frames: int = 6) -> list[str]:
    """Render the four images into ``out_dir``; returns their paths."""
    os.makedirs(out_dir, exist_ok=True)
    paths = [os.path.join(out_dir, n) for n in ("walk_ss.png", "walk_ts.png", "walk_ts_bad.png", "walk_ts_vs_ss.png")]
    frames: list[tuple[float, np.ndarray]] = []

    def grabber(cam: Camera) -> Callable[[mujoco.MjData], None]:
        def grab(d: mujoco.MjData) -> None:
            if round(d.time * 1000) % 50 == 0:  # candidate frames every 50 ms
                frames.append((d.time, cam.frame()))
        return grab

    ss_scene = WalkScene(visual=True)
    cam = Camera(ss_scene, width, height)
    task = WalkTask(ss_scene)
    task.on_sample = grabber(cam)
    task.begin(np.random.default_rng(seed))
    frames.append((0.0, cam.frame()))
    for a in WALKING_SEQUENCE:
        if task.done:
            break
        task.act(a)
    ss = task.recording()
    write_png(paths[0], strip(_pick(frames, n_frames)))
    cam.close()
    ts_scene = WalkScene(visual=True, start="home")
    cam = Camera(ts_scene, width, height)
    ts = None
    child = np.random.SeedSequence(seed).spawn(1)[0]
    for path, support in ((paths[1], "good"), (paths[2], "bad")):
        frames.clear()
        rec = demonstrate_walk(ts_scene, child, support=support, on_sample=grabber(cam))
        ts = ts or rec
        write_png(path, strip(_pick(frames, n_frames)))
    cam.close()
    assert ts is not None
    plot_recordings(paths[3], [ts, ss], [ts.symbols[k] for k in ts.symbols])
    return paths


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(prog="python -m pts.sim.tasks.walk.render", description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    for path in render_walk(args.out, seed=args.seed):
        print(path)


if __name__ == "__main__":
    main()
