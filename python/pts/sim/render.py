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
