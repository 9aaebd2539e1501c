"""Offscreen rendering of the sit-up scene (official meshes) and PNG strips.

Needs an OpenGL backend: on a headless machine set ``MUJOCO_GL=egl`` before
MuJoCo is imported (:mod:`pts.sim` sets it when there is no ``DISPLAY``).
"""

from __future__ import annotations

import struct
import zlib
from collections.abc import Sequence

import mujoco
import numpy as np

from .recording import Recording
from .scene import Scene


class Camera:
    """Renders ``scene`` from its ``side`` camera into (height, width, 3) uint8 images."""

    def __init__(self, scene: Scene, width: int = 320, height: int = 240):
        self.scene = scene
        self._r = mujoco.Renderer(scene.model, height=height, width=width)
        self._opt = mujoco.MjvOption()
        self._opt.geomgroup[:] = 0
        # group 1: official meshes; without them (fast model), show the collision shapes (group 3)
        has_mesh = bool(np.any(scene.model.geom_type == mujoco.mjtGeom.mjGEOM_MESH))
        self._opt.geomgroup[0] = 1
        self._opt.geomgroup[1 if has_mesh else 3] = 1

    def frame(self) -> np.ndarray:
        self._r.update_scene(self.scene.data, camera="side", scene_option=self._opt)
        return self._r.render().copy()

    def close(self) -> None:
        self._r.close()


def write_png(path: str, image: np.ndarray) -> None:
    """Write an (H, W, 3) uint8 image as PNG (no imaging library needed)."""
    img = np.ascontiguousarray(image, dtype=np.uint8)
    if img.ndim != 3 or img.shape[2] != 3:
        raise ValueError(f"image must be (H, W, 3) uint8, got {img.shape}")
    h, w, _ = img.shape
    raw = b"".join(b"\x00" + img[y].tobytes() for y in range(h))

    def chunk(tag: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    with open(path, "wb") as fh:
        fh.write(b"\x89PNG\r\n\x1a\n")
        fh.write(chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)))
        fh.write(chunk(b"IDAT", zlib.compress(raw, 6)))
        fh.write(chunk(b"IEND", b""))


def strip(frames: Sequence[np.ndarray]) -> np.ndarray:
    """Frames side by side, (H, sum W, 3)."""
    return np.concatenate(list(frames), axis=1)


def render_situp(
    out_dir: str, *, seed: int = 0, width: int = 320, height: int = 240, n_frames: int = 5, every_s: float = 0.05
) -> list[str]:
    """Write ``situp_ss.png`` ({a1, a1}, frames 0-1.2 s), ``situp_ts.png`` (one TS
    demonstration) and ``situp_ts_vs_ss.png`` (their Table I channels side by side:
    rows = symbols 0..8, a, b; TS red, SS blue; grid every 0.5 s). Candidate frames are
    rendered every ``every_s`` seconds and ``n_frames`` of them, evenly spread, make a strip.

    Returns:
        The three paths.
    """
    import os

    from .tasks.situp.situp import SitUpTask
    from .tasks.situp.teacher import demonstrate_one

    os.makedirs(out_dir, exist_ok=True)
    scene = Scene(visual=True)
    cam = Camera(scene, width, height)
    frames: list[tuple[float, np.ndarray]] = []

    def grab(d: mujoco.MjData) -> None:
        if round(d.time * 1000) % max(int(round(every_s * 1000)), 5) == 0:  # candidate frames
            frames.append((d.time, cam.frame()))

    task = SitUpTask(scene)
    task.on_sample = grab
    task.begin(np.random.default_rng(seed))
    frames.append((0.0, cam.frame()))
    while not task.done:
        task.act(1)
    ss = task.recording()
    names = ("situp_ss.png", "situp_ts.png", "situp_ts_vs_ss.png")
    paths = [os.path.join(out_dir, n) for n in names]
    write_png(paths[0], strip(_pick(frames, n_frames)))
    frames.clear()
    scene.reset(None)
    frames.append((0.0, cam.frame()))
    ts = demonstrate_one(scene, seed, on_sample=grab)
    write_png(paths[1], strip(_pick(frames, n_frames)))
    cam.close()
    plot_recordings(paths[2], [ts, ss], [ts.symbols[k] for k in ts.symbols])
    return paths


def _pick(frames: list[tuple[float, np.ndarray]], n: int) -> list[np.ndarray]:
    idx = np.linspace(0, len(frames) - 1, n).round().astype(int)
    return [frames[i][1] for i in idx]


def plot_recordings(
    path: str,
    recordings: Sequence[Recording],
    channels: Sequence[str],
    *,
    seconds: float | None = None,
    row_px: int = 36,
    px_per_s: float = 160.0,
) -> None:
    """Side-by-side line plots (one panel per recording, one row per channel) as a PNG.

    No plotting library needed: each row is one channel scaled to its min-max over all
    panels (so amplitudes compare across panels), on a common time axis of ``seconds``
    (default: the longest recording); thin grey lines mark every 0.5 s.
    """
    seconds = seconds or max(float(r.times[-1]) for r in recordings)
    w = int(seconds * px_per_s) + 1
    gap = 6
    img = np.full((row_px * len(channels), (w + gap) * len(recordings), 3), 255, np.uint8)
    for ci, ch in enumerate(channels):
        y_all = np.concatenate([r.channel(ch) for r in recordings])
        lo, hi = float(y_all.min()), float(y_all.max())
        top = ci * row_px
        img[top + row_px - 1, :, :] = 200
        for pi, rec in enumerate(recordings):
            x0 = pi * (w + gap)
            for k in range(0, w, int(px_per_s / 2)):
                img[top : top + row_px, x0 + k, :] = 225
            t = np.linspace(0.0, min(seconds, float(rec.times[-1])), 4 * w)
            y = np.interp(t, rec.times, rec.channel(ch))
            xs = np.clip((t * px_per_s).astype(int), 0, w - 1) + x0
            ys = top + (row_px - 3) - ((y - lo) / max(hi - lo, 1e-9) * (row_px - 6)).astype(int)
            img[ys, xs] = (200, 30, 30) if rec.kind == "ts" else (30, 60, 200)
        img[:, [(pi + 1) * (w + gap) - gap for pi in range(len(recordings) - 1)], :] = 0
    write_png(path, img)
