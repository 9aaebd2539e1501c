"""Primitive collision shapes fitted to the official iCub meshes.

Mesh-mesh contacts made the official model step at 0.8-3.8k steps/s; a dozen
boxes and capsules fitted to the link meshes step > 10x faster and are enough
for a robot that only touches a bed. The fit is a principal-axis box of the
link's mesh vertices: boxes are aligned with the link frame (the iCub's link
frames are anatomical), capsules lie on the principal axis; extents are the
1st-99th percentiles of the vertices, so stray bolts do not inflate them.
Fitting needs the meshes once per process (~0.4 s), then it is cached.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import mujoco
import numpy as np

from . import urdf

#: Links that get a collision shape, and which shape. Small links (hip/shoulder
#: gimbals, neck, wrist) lie inside their neighbours' shapes and get none.
COLLISION_LINKS: dict[str, str] = {
    # The pelvis rolls on the bed while sitting up: a box's edge would dig in and
    # act as a lever, so it is a capsule across the hips (the real buttocks are round).
    "root_link": "lateral_capsule",
    "chest": "box",
    "head": "sphere",
    "l_shoulder_3": "capsule",  # upper arm
    "r_shoulder_3": "capsule",
    "l_upper_arm": "capsule",  # elbow end of the upper arm (below the F/T sensor)
    "r_upper_arm": "capsule",
    "l_forearm": "capsule",
    "r_forearm": "capsule",
    "l_hand": "capsule",
    "r_hand": "capsule",
    "l_upper_leg": "capsule",  # thigh
    "r_upper_leg": "capsule",
    "l_lower_leg": "capsule",  # shank
    "r_lower_leg": "capsule",
    "l_foot": "box",  # sole
    "r_foot": "box",
}


@dataclass(frozen=True)
class Primitive:
    """One fitted collision shape, in its link's frame (metres)."""

    link: str
    kind: str  # "box", "ellipsoid", "sphere" or "capsule" ("lateral_capsule" fits give capsules)
    pos: tuple[float, float, float]  # box / sphere centre
    quat: tuple[float, float, float, float]  # box orientation (w, x, y, z)
    size: tuple[float, float, float]  # box / ellipsoid half-extents; sphere / capsule (radius, 0, 0)
    fromto: tuple[float, float, float, float, float, float]  # capsule segment end points


def _link_vertices(model: mujoco.MjModel, body: int) -> np.ndarray:
    """All mesh vertices of ``body``'s geoms in the body frame, shape (N, 3)."""
    pts = []
    for g in np.flatnonzero(model.geom_bodyid == body):
        if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_MESH:
            continue
        mid = model.geom_dataid[g]
        adr, num = model.mesh_vertadr[mid], model.mesh_vertnum[mid]
        v = model.mesh_vert[adr : adr + num].astype(np.float64)
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, model.geom_quat[g])
        pts.append(v @ rot.reshape(3, 3).T + model.geom_pos[g])
    if not pts:
        raise RuntimeError(f"link {model.body(body).name!r} has no mesh to fit a collision shape to")
    return np.concatenate(pts)


KINDS = ("box", "ellipsoid", "sphere", "capsule", "lateral_capsule")


def fit(points: np.ndarray, kind: str, link: str = "") -> Primitive:
    """Fit a primitive of ``kind`` (see :data:`KINDS`) to ``points`` (N, 3), link frame, metres.

    Raises:
        ValueError: for an unknown ``kind`` or fewer than 4 points.
    """
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    if points.ndim != 2 or points.shape[1] != 3 or len(points) < 4:
        raise ValueError(f"points must be (N>=4, 3), got {points.shape}")
    if kind in ("box", "ellipsoid", "sphere"):  # aligned with the link frame
        lo, hi = np.percentile(points, 1.0, axis=0), np.percentile(points, 99.0, axis=0)
        centre, half = (lo + hi) / 2.0, np.maximum((hi - lo) / 2.0, 1e-3)
        size = (float(np.mean(half)), 0.0, 0.0) if kind == "sphere" else _t(half)
        return Primitive(link, kind, _t(centre), (1.0, 0.0, 0.0, 0.0), size, (0.0,) * 6)
    c = points.mean(axis=0)
    _, _, vt = np.linalg.svd(points - c, full_matrices=False)
    axes = vt.T  # columns: principal axes, longest first
    if np.linalg.det(axes) < 0:
        axes[:, 2] *= -1.0
    proj = (points - c) @ axes
    lo, hi = np.percentile(proj, 1.0, axis=0), np.percentile(proj, 99.0, axis=0)
    centre = c + axes @ ((lo + hi) / 2.0)
    half = np.maximum((hi - lo) / 2.0, 1e-3)
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, axes.flatten())
    # capsule: along the longest axis, or (lateral_capsule) the axis nearest the link's y
    k = 0 if kind == "capsule" else int(np.argmax(np.abs(axes[1, :])))
    others = [i for i in range(3) if i != k]
    radius = float(np.mean(half[others]))
    hl = max(float(half[k]) - radius, 1e-3)
    a, b = centre - hl * axes[:, k], centre + hl * axes[:, k]
    return Primitive(link, "capsule", _t(centre), _t(quat), (radius, 0.0, 0.0), _t(np.concatenate([a, b])))


def _t(x: np.ndarray) -> tuple:
    return tuple(float(v) for v in x)


@functools.lru_cache(maxsize=1)
def fitted_primitives() -> tuple[Primitive, ...]:
    """The collision shapes of :data:`COLLISION_LINKS`, fitted to the official meshes (cached)."""
    model = urdf.load_spec(visual=True).compile()
    return tuple(
        fit(_link_vertices(model, model.body(link).id), kind, link) for link, kind in COLLISION_LINKS.items()
    )


_TYPES = {"box": mujoco.mjtGeom.mjGEOM_BOX, "ellipsoid": mujoco.mjtGeom.mjGEOM_ELLIPSOID, "sphere": mujoco.mjtGeom.mjGEOM_SPHERE}


def add_collision_geoms(spec: mujoco.MjSpec, contype: int, conaffinity: int) -> list[str]:
    """Add the fitted primitives to ``spec``'s links; returns the geom names.

    The geoms are massless (the URDF inertias stay authoritative) and in group 3.
    """
    names = []
    for p in fitted_primitives():
        body = spec.body(p.link)
        name = f"{p.link}_col"
        if p.kind in _TYPES:
            body.add_geom(
                name=name, type=_TYPES[p.kind],
                pos=p.pos, quat=p.quat, size=p.size,
                contype=contype, conaffinity=conaffinity, group=3, mass=0.0, rgba=[0.8, 0.5, 0.2, 1.0],
            )
        else:
            body.add_geom(
                name=name, type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=p.fromto, size=[p.size[0], 0, 0],
                contype=contype, conaffinity=conaffinity, group=3, mass=0.0, rgba=[0.8, 0.5, 0.2, 1.0],
            )
        names.append(name)
    return names
