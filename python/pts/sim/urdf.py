"""Load the official iCub URDF (``icub-models``) into a MuJoCo ``MjSpec``.

The URDF needs four edits before MuJoCo accepts it as a free-floating robot
(see ``shared/docs/stack.md``):

* the ``<gazebo>`` blocks are removed (Gazebo plugins, unknown to MuJoCo);
* ``package://iCub/...`` mesh paths are resolved to the installed share folder;
* a ``<mujoco><compiler .../></mujoco>`` element sets MuJoCo's URDF options;
* a ``world`` link with a floating joint to ``root_link`` is added, otherwise
  MuJoCo fuses the 5 kg root link into the world and the robot is bolted down.

Static (jointless) links are *not* fused at parse time: sensor sites must be
placed in the F/T child links first; the compiler fuses the rest afterwards.
The URDF ``<collision>`` meshes are always dropped (the robot collides with
fitted primitives, see :mod:`pts.sim.collision`); ``<visual>`` meshes are kept
only when ``visual=True`` (rendering).
"""

from __future__ import annotations

import functools
import os
import xml.etree.ElementTree as ET

import mujoco

#: The iCub model used everywhere in :mod:`pts.sim`.
ICUB_MODEL = "iCubGazeboV2_5"

#: Name of the floating-base joint added to the URDF.
FLOATING_JOINT = "floating_base"


def model_file(model: str = ICUB_MODEL) -> str:
    """Path of the official URDF shipped by ``icub-models``.

    Raises:
        RuntimeError: if ``icub-models`` is missing or does not ship ``model``.
    """
    try:
        import icub_models
    except ImportError as exc:  # pragma: no cover - dependency of the package
        raise RuntimeError("pts.sim needs the 'icub-models' package: pip install icub-models") from exc
    path = icub_models.get_model_file(model)
    if path is None or not os.path.isfile(str(path)):
        raise RuntimeError(f"icub-models does not provide the model {model!r} (got {path!r})")
    return str(path)


def share_dir(urdf_path: str) -> str:
    """The ``share/iCub`` folder that ``package://iCub/`` refers to."""
    # .../share/iCub/robots/<model>/model.urdf -> .../share/iCub
    return os.path.abspath(os.path.join(os.path.dirname(urdf_path), "..", ".."))


@functools.lru_cache(maxsize=4)
def urdf_text(visual: bool, model: str = ICUB_MODEL) -> str:
    """The edited URDF as a string (cached: parsing the 167 kB file costs ~20 ms).

    Args:
        visual: keep the ``<visual>`` meshes (for rendering) or drop them.
        model: the ``icub-models`` model name.
    """
    path = model_file(model)
    pkg = share_dir(path)
    root = ET.parse(path).getroot()
    for gz in root.findall("gazebo"):
        root.remove(gz)
    for link in root.findall("link"):
        for col in link.findall("collision"):
            link.remove(col)
        if not visual:
            for vis in link.findall("visual"):
                link.remove(vis)
    for mesh in root.iter("mesh"):
        fn = mesh.get("filename", "")
        if fn.startswith("package://iCub/"):
            mesh.set("filename", os.path.join(pkg, fn[len("package://iCub/"):]))
    mj = ET.SubElement(root, "mujoco")
    # fusestatic is applied at compile time (after the sensor sites are added);
    # discardvisual=false because visual meshes are only present when asked for.
    ET.SubElement(
        mj,
        "compiler",
        dict(strippath="false", discardvisual="false", fusestatic="false", balanceinertia="true"),
    )
    root.insert(0, ET.Element("link", name="world"))
    joint = ET.SubElement(root, "joint", name=FLOATING_JOINT, type="floating")
    ET.SubElement(joint, "parent", link="world")
    ET.SubElement(joint, "child", link="root_link")
    return ET.tostring(root, encoding="unicode")


def load_spec(visual: bool = False, model: str = ICUB_MODEL) -> mujoco.MjSpec:
    """A fresh ``MjSpec`` of the iCub with a floating base and no collision geoms.

    Visual mesh geoms (if any) are set to ``contype = conaffinity = 0`` and group 1.
    """
    spec = mujoco.MjSpec.from_string(urdf_text(visual, model))
    for geom in spec.geoms:
        geom.contype = 0
        geom.conaffinity = 0
        geom.group = 1
        geom.mass = 0.0
    return spec
