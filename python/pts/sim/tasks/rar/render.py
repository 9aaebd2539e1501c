"""A rendered strip of one roll-and-rise trial (official meshes, offscreen)."""

from __future__ import annotations

import os

import mujoco
import numpy as np

from ...render import Camera, strip, write_png
from .rar import RarRun, rar_scene


def render_rar(out_dir: str, *, seed: int = 0, width: int = 240, height: int = 200, n_frames: int = 8) -> str:
    """Write ``rar.png``: ``n_frames`` frames of the seeded default trial, evenly spread over it.

    Returns:
        The path written.
    """
    os.makedirs(out_dir, exist_ok=True)
    scene = rar_scene(visual=True)
    run = RarRun(scene)
    cam = Camera(scene, width, height)
    end = run.schedule.end_s
    want = list(np.linspace(0.0, end, n_frames))
    frames: list[np.ndarray] = []

    def grab(d: mujoco.MjData) -> None:
        if want and d.time >= want[0] - 1e-9:
            want.pop(0)
            frames.append(cam.frame())

    run.on_sample = grab
    run.begin(seed)
    for name in run.schedule.actions:
        run.act(name)
    while want:  # the last frame, at the very end
        want.pop(0)
        frames.append(cam.frame())
    cam.close()
    path = os.path.join(out_dir, "rar.png")
    write_png(path, strip(frames))
    return path
