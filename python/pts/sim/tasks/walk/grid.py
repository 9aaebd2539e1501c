"""The walking task's state: the grid cell of the head (paper Fig. 9).

The workspace x in [-0.1, 0.5], y in [-0.25, 0.25], z in [0.5, 1.0] m (x forward,
y to the robot's left, z up; ``walk.toml [grid]``) is cut into (4, 3, 2) partitions.
The paper's printed index formula is garbled (it is not a bijection); here

    i = g_x * (3 * 2) + g_y * 2 + g_z,   i = 0 ... 23,

so the start (0, 1, 1) (back, centre, top) keeps the paper's index 3 and the goal
(3, 1, 1) (front, centre, top) is 21 (the paper's 19 is (3, 0, 1) under this formula,
front-*right*-top, which a straight walk does not reach).

The grid frame is the world frame of the walking scene: the floor is z = 0 and the
robot stands facing +x with its head at ``head_start_xy`` (``walk.toml [scene]``).
This module does not import MuJoCo.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ... import presets


@dataclass(frozen=True)
class Grid:
    """An axis-aligned box cut into ``parts`` cells per axis.

    Attributes:
        lo, hi: corners (m), each (3,).
        parts: partitions per axis (g_x, g_y, g_z counts).
    """

    lo: tuple[float, float, float]
    hi: tuple[float, float, float]
    parts: tuple[int, int, int]

    @property
    def n_cells(self) -> int:
        return int(np.prod(self.parts))

    def index(self, gx: int, gy: int, gz: int) -> int:
        """Cell index of partition indices (g_x, g_y, g_z)."""
        nx, ny, nz = self.parts
        for g, n, axis in ((gx, nx, "x"), (gy, ny, "y"), (gz, nz, "z")):
            if isinstance(g, bool) or not isinstance(g, (int, np.integer)):
                raise TypeError(f"g_{axis} must be an int, got {type(g).__name__} {g!r}")
            if not 0 <= g < n:
                raise ValueError(f"g_{axis} must be in [0, {n}), got {g}")
        return int(gx) * ny * nz + int(gy) * nz + int(gz)

    def coords(self, i: int) -> tuple[int, int, int]:
        """Partition indices (g_x, g_y, g_z) of cell ``i`` (the inverse of :meth:`index`)."""
        if isinstance(i, bool) or not isinstance(i, (int, np.integer)):
            raise TypeError(f"cell index must be an int, got {type(i).__name__} {i!r}")
        if not 0 <= i < self.n_cells:
            raise ValueError(f"cell index must be in [0, {self.n_cells}), got {i}")
        _, ny, nz = self.parts
        return int(i) // (ny * nz), (int(i) // nz) % ny, int(i) % nz

    def inside(self, xyz: np.ndarray) -> bool:
        """Whether the point ``xyz`` (m, (3,)) lies in the workspace (borders included)."""
        p = _point(xyz)
        return bool(np.all(p >= self.lo) and np.all(p <= self.hi))

    def cell(self, xyz: np.ndarray) -> int:
        """Index of the cell holding ``xyz`` (m, (3,)); a point outside is clamped to the nearest cell.

        Use :meth:`inside` to tell whether the point has left the workspace.
        """
        p = _point(xyz)
        lo, hi, n = np.asarray(self.lo), np.asarray(self.hi), np.asarray(self.parts)
        g = np.floor((p - lo) / (hi - lo) * n).astype(int)
        g = np.clip(g, 0, n - 1)
        return self.index(int(g[0]), int(g[1]), int(g[2]))

    def locate(self, x: float, y: float, z: float) -> int:
        """Cell index of (x, y, z) (m), or -1 outside the workspace: the unchecked fast path
        that the 200 Hz trial check uses (:meth:`cell` and :meth:`inside` validate their input)."""
        (x0, y0, z0), (x1, y1, z1), (nx, ny, nz) = self.lo, self.hi, self.parts
        if not (x0 <= x <= x1 and y0 <= y <= y1 and z0 <= z <= z1):
            return -1
        gx = min(int((x - x0) / (x1 - x0) * nx), nx - 1)
        gy = min(int((y - y0) / (y1 - y0) * ny), ny - 1)
        gz = min(int((z - z0) / (z1 - z0) * nz), nz - 1)
        return (gx * ny + gy) * nz + gz

    def centre(self, i: int) -> np.ndarray:
        """Centre (m, (3,)) of cell ``i``."""
        g = np.asarray(self.coords(i)) + 0.5
        lo, hi = np.asarray(self.lo), np.asarray(self.hi)
        return lo + g * (hi - lo) / np.asarray(self.parts)


def _point(xyz: object) -> np.ndarray:
    p = np.asarray(xyz, dtype=float)
    if p.shape != (3,):
        raise ValueError(f"a point must have shape (3,) (x, y, z in m), got {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ValueError(f"a point must be finite, got {p}")
    return p


def _load_grid() -> tuple[Grid, int, int]:
    g = presets.load("walk.toml")["grid"]
    grid = Grid(tuple(g["lo"]), tuple(g["hi"]), tuple(int(n) for n in g["parts"]))  # type: ignore[arg-type]
    return grid, int(g["start"]), int(g["goal"])


#: The Fig. 9 workspace grid of the walking task.
WALK_GRID, START_STATE, GOAL_STATE = _load_grid()


def cell_index(xyz: np.ndarray) -> int:
    """Grid cell (0 ... 23) of a head position ``xyz`` (m, (3,)) in :data:`WALK_GRID`."""
    return WALK_GRID.cell(xyz)


def cell_coords(i: int) -> tuple[int, int, int]:
    """(g_x, g_y, g_z) of cell ``i`` in :data:`WALK_GRID`."""
    return WALK_GRID.coords(i)
