"""The iCub's ports as channels: which value of which port is which sensor.

Column i of a port is ``PORTS[port][i]``; the names are the simulator's (``pts.sim``), which
are also the channel names of paper Table I (:func:`pts.presets.table_i`), so a real iCub's
dump encodes with the same specs::

    rec = pts.io.yarp.load_icub("dumps/", task="situp")      # the 11 Table I channels
    pts.encode(rec, pts.presets.table_i("situp", "real"))

Joint order is the iCub's control-board order: legs (hip pitch, hip roll, hip yaw, knee,
ankle pitch, ankle roll), torso (yaw, roll, pitch), head (neck pitch, roll, yaw, eyes tilt,
version, vergence), arms (shoulder pitch, roll, yaw, elbow, wrist prosup, pitch, yaw, then
the 9 hand joints); encoders in deg. The F/T ports (``analog:o``) give force x, y, z (N) and
torque x, y, z (N m); the head's inertial port (``/icub/inertial``) gives Euler angles
roll, pitch, yaw (deg), linear acceleration (m/s²), angular velocity (deg/s) and the
magnetic field, three each.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ...recording import Recording, combine
from .._common import RecordingFileError
from . import dumper

_LEG = ("hip_pitch", "hip_roll", "hip_yaw", "knee", "ankle_pitch", "ankle_roll")
_ARM = ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow", "wrist_prosup", "wrist_pitch",
        "wrist_yaw", "hand_finger", "thumb_oppose", "thumb_proximal", "thumb_distal", "index_proximal",
        "index_distal", "middle_proximal", "middle_distal", "pinky")
_FT = ("force_x", "force_y", "force_z", "torque_x", "torque_y", "torque_z")


def _enc(prefix: str, joints: Sequence[str]) -> tuple[tuple[str, str], ...]:
    return tuple((f"{prefix}{j}_enc", "deg") for j in joints)


def _ft(prefix: str) -> tuple[tuple[str, str], ...]:
    return tuple((f"{prefix}_ft_{q}", "N" if q.startswith("force") else "N m") for q in _FT)


#: port -> ((channel name, unit), ...) in the port's column order.
PORTS: dict[str, tuple[tuple[str, str], ...]] = {
    "/icub/left_leg/state:o": _enc("l_", _LEG),
    "/icub/right_leg/state:o": _enc("r_", _LEG),
    "/icub/torso/state:o": _enc("torso_", ("yaw", "roll", "pitch")),
    "/icub/head/state:o": _enc("", ("neck_pitch", "neck_roll", "neck_yaw", "eyes_tilt", "eyes_version",
                                    "eyes_vergence")),
    "/icub/left_arm/state:o": _enc("l_", _ARM),
    "/icub/right_arm/state:o": _enc("r_", _ARM),
    "/icub/left_arm/analog:o": _ft("l_arm"),
    "/icub/right_arm/analog:o": _ft("r_arm"),
    "/icub/left_leg/analog:o": _ft("l_leg"),
    "/icub/right_leg/analog:o": _ft("r_leg"),
    "/icub/inertial": (
        ("head_imu_roll", "deg"), ("head_imu_pitch", "deg"), ("head_imu_yaw", "deg"),
        ("head_acc_x", "m/s^2"), ("head_acc_y", "m/s^2"), ("head_acc_z", "m/s^2"),
        ("head_gyro_x", "deg/s"), ("head_gyro_y", "deg/s"), ("head_gyro_z", "deg/s"),
        ("head_mag_x", ""), ("head_mag_y", ""), ("head_mag_z", ""),
    ),
}


def port_of(channel: str) -> str | None:
    """The port that carries ``channel`` (None if no port does)."""
    return next((p for p, cols in PORTS.items() if channel in (c for c, _ in cols)), None)


def _identify(folder: Path, root: Path) -> str | None:
    """The iCub port a dump folder holds: info.log's source, else the folder's path."""
    _kind, _stamp, source = dumper.read_info(folder)
    if source in PORTS:
        return source
    rel = folder.relative_to(root).as_posix() if folder != root else folder.name
    return next((p for p in PORTS if rel == dumper.polish(p) or rel.endswith("/" + dumper.polish(p))), None)


def read_port(folder: str | Path, port: str, *, rate_hz: float | None = None, clock: str = "tx") -> Recording:
    """A dump of iCub ``port`` with its channels named and in units (a port with fewer
    values than :data:`PORTS` lists gets the first names)."""
    cols = PORTS[port]
    rec = dumper.read(folder, rate_hz=rate_hz, clock=clock, port=port)
    n = rec.n_channels
    if n > len(cols):
        raise RecordingFileError(dumper.data_file(folder), f"{n} values per line, but {port} has {len(cols)}")
    return Recording(rec.data, rate_hz=rec.rate_hz, time=rec.time, channel_names=tuple(c for c, _ in cols[:n]),
                     units=tuple(u for _, u in cols[:n]))


def load_icub(root: str | Path, *, task: str | None = "situp", rate_hz: float | None = None,
              clock: str = "tx") -> Recording:
    """A real (or exported) iCub's dumps under ``root`` as one Recording on one clock.

    Every dump folder under ``root`` whose port is in :data:`PORTS` is read (by the source port
    in its ``info.log``, else by its folder path, e.g. ``icub/torso/state_o``); the ports are put
    on one clock with :func:`pts.combine` over the span they all cover.

    Args:
        task: ``"situp"``/``"walk"``: only paper Table I's channels for that task, in table
            order (their ports must be there); ``None``: every channel of every port found.
        rate_hz: the common rate (Hz); default the fastest port's mean rate (4 digits).
        clock: ``"tx"`` or ``"rx"`` for dumps with both stamps.

    Raises:
        RecordingFileError: no iCub port under ``root``, or a port the task needs is missing.
    """
    root = Path(root)
    found: dict[str, Path] = {}
    for folder in dumper.find_dumps(root):
        port = _identify(folder, root)
        if port is not None and port not in found:
            found[port] = folder
    wanted: list[str] | None = None
    if task is not None:
        from ...presets import table_i

        wanted = [str(s.channel) for s in table_i(task, "real")]
        missing = {port_of(c) or "?": c for c in wanted if port_of(c) not in found}
        if missing:
            raise RecordingFileError(root, "no dump of " + ", ".join(f"{p} (for {c})" for p, c in missing.items())
                                     + f"; ports found: {sorted(found) or 'none'}")
        found = {p: f for p, f in found.items() if any(port_of(c) == p for c in wanted)}
    if not found:
        raise RecordingFileError(root, f"no dump of an iCub port under it; known ports: {list(PORTS)}")
    recs = [read_port(f, p, clock=clock) for p, f in sorted(found.items())]
    rate = rate_hz if rate_hz is not None else float(f"{max(r.sample_rate_hz for r in recs):.4g}")
    rec = combine(recs, rate)
    return rec.select(wanted) if wanted is not None else rec


def save_icub(rec: Recording, root: str | Path, *, stamp: str = "rx") -> list[Path]:
    """Write the channels of ``rec`` that an iCub port carries as that port's dump, one folder
    per port (``root/icub/left_leg/state_o``, …) as the dumper names them.

    A port's columns up to the last one ``rec`` has are written; columns ``rec`` lacks in
    between (a simulator without hands, accelerometer or torques) are written as 0.

    Returns:
        the folders written, in :data:`PORTS` order.
    """
    root = Path(root)
    rec = Recording.from_any(rec)
    out = []
    for port, cols in PORTS.items():
        have = [i for i, (c, _) in enumerate(cols) if c in rec.channel_names]
        if not have:
            continue
        data = np.zeros((len(rec), have[-1] + 1))
        for i in have:
            data[:, i] = rec.channel(cols[i][0])
        part = Recording(data, rate_hz=rec.rate_hz, time=rec.times)
        out.append(dumper.write(part, root / dumper.polish(port), port=port, stamp=stamp))
    return out
