"""ROS 2 bags: a rosbag2 folder (``metadata.yaml`` and its sqlite3 ``.db3`` or ``.mcap``
storage), or one ``.db3``/``.mcap`` file, read with rosbags (``pip install "pts[ros]"``).

::

    rec = pts.io.load("run_03/")                          # every readable topic, on one clock
    rec = pts.io.ros.read("run_03/", topics=["/joint_states", "/ft"], rate_hz=200)
    rec = pts.io.ros.read("run_03/", clock="receive")     # the bag's receive times
    pts.io.ros.list_topics("run_03/")                     # {topic: (type, messages)}

Messages read, and their channels (``TOPIC`` is the topic's name, e.g. ``/joint_states``):

- ``sensor_msgs/msg/JointState``: ``TOPIC/position/JOINT``, ``TOPIC/velocity/JOINT``,
  ``TOPIC/effort/JOINT`` for each field some message fills (an empty field is absent), joints
  by ``name`` in the order they first appear (a message without a joint leaves a gap, see
  ``nan``); units ``""`` (rad or m, rad/s or m/s, N m or N, by the joint's kind).
- ``sensor_msgs/msg/Imu``: ``TOPIC/orientation/x|y|z|w`` (quaternion), ``TOPIC/angular_velocity/
  x|y|z`` (rad/s), ``TOPIC/linear_acceleration/x|y|z`` (m/s^2); a part whose covariance starts
  with -1 in every message ("no estimate", as the message's definition says) is left out.
- ``geometry_msgs/msg/WrenchStamped``: ``TOPIC/force/x|y|z`` (N), ``TOPIC/torque/x|y|z`` (N m).

A channel that is NaN in every message of its topic (an effort a driver does not measure) is
left out too. Time is ``header.stamp`` (s, the sensor's time), or with ``clock="receive"`` the
time the recorder logged the message; messages are put in stamp order. Each topic is its own
stream on its own stamps; several are put on one clock by :func:`pts.combine` (as
:func:`pts.io.yarp.load_ports` does for YARP ports), over the span all of them cover.
"""

from __future__ import annotations

import errno
import math
import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..recording import Recording, combine
from ._common import NAN_POLICIES, RecordingFileError, build

SUFFIXES = (".mcap", ".db3")
CLOCKS = ("header", "receive")
JOINT_STATE, IMU, WRENCH = "sensor_msgs/msg/JointState", "sensor_msgs/msg/Imu", "geometry_msgs/msg/WrenchStamped"
#: The message types read, in the order their topics are combined (then by topic name).
TYPES = (JOINT_STATE, IMU, WRENCH)
_XYZ, _XYZW = ("x", "y", "z"), ("x", "y", "z", "w")
_IMU_PARTS = (("orientation", _XYZW, ""), ("angular_velocity", _XYZ, "rad/s"),
              ("linear_acceleration", _XYZ, "m/s^2"))
_JOINT_FIELDS = ("position", "velocity", "effort")


def _rosbags() -> tuple[Any, Any, Any]:
    try:
        from rosbags.highlevel import AnyReader
        from rosbags.typesys import Stores, get_typestore
    except ImportError:
        raise ImportError('reading ROS 2 bags needs rosbags: pip install "pts[ros]"') from None
    return AnyReader, Stores, get_typestore


def bag_path(path: str | Path) -> Path:
    """The bag ``path`` names: itself, or the folder of a ``metadata.yaml``."""
    p = Path(path)
    return p.parent if p.name == "metadata.yaml" else p


def is_bag(path: str | Path) -> bool:
    """Whether ``path`` is a rosbag2 folder (holds ``metadata.yaml``), its ``metadata.yaml``, or
    a path ending in ``.mcap``/``.db3`` (which need not exist yet: reading it says so)."""
    p = Path(path)
    if p.name == "metadata.yaml":
        return p.is_file()
    return (p.is_dir() and (p / "metadata.yaml").is_file()) or p.suffix.lower() in SUFFIXES


def _open(p: Path) -> Any:
    AnyReader, Stores, get_typestore = _rosbags()
    if not p.exists():
        raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), str(p))
    # Bags recorded before ROS 2 Iron hold no message definitions: these types have not changed.
    return AnyReader([p], default_typestore=get_typestore(Stores.LATEST))


def _file_error(p: Path, e: Exception) -> RecordingFileError:
    return RecordingFileError(p, f"cannot be read as a ROS 2 bag ({type(e).__name__}: {e})")


def list_topics(path: str | Path) -> dict[str, tuple[str, int]]:
    """Every topic of the bag: ``{name: (message type, number of messages)}``, by name."""
    p = bag_path(path)
    try:
        with _open(p) as reader:
            return {name: (str(info.msgtype), int(info.msgcount)) for name, info in sorted(reader.topics.items())}
    except (OSError, ImportError, MemoryError):
        raise
    except Exception as e:  # rosbags' own errors (and sqlite's, YAML's, ...) for a damaged bag
        raise _file_error(p, e) from None


def _topic_names(p: Path, topics: Sequence[str] | str | None) -> list[str] | None:
    """``topics=`` as a list (one name may be given as a str); an error if empty or repeated."""
    if topics is None:
        return None
    names = [topics] if isinstance(topics, str) else list(topics)
    if not names:
        raise RecordingFileError(p, "topics= is empty: name at least one topic, or pass topics=None for every "
                                 "readable one")
    if len(set(names)) != len(names):
        raise RecordingFileError(p, f"topics= repeats {sorted({t for t in names if names.count(t) > 1})}")
    return names


def _choose(p: Path, available: dict[str, tuple[str, int]], topics: list[str] | None) -> list[str]:
    """The topics to read, checked: named ones must exist, be of a type in TYPES and hold messages."""
    listing = ", ".join(f"{t} ({m}, {n} message{'' if n == 1 else 's'})" for t, (m, n) in available.items()) or "none"
    if topics is None:
        chosen = [t for t, (m, n) in available.items() if m in TYPES and n > 0]
        if not chosen:
            raise RecordingFileError(p, f"no topic of type {', '.join(TYPES)} with messages; the bag's topics: "
                                     f"{listing}")
        return sorted(chosen, key=lambda t: (TYPES.index(available[t][0]), t))
    unknown = [t for t in topics if t not in available]
    if unknown:
        raise RecordingFileError(p, f"no topic {', '.join(map(repr, unknown))}; the bag's topics: {listing}")
    other = [t for t in topics if available[t][0] not in TYPES]
    if other:
        raise RecordingFileError(p, "topics of a type pts cannot read: "
                                 + ", ".join(f"{t} ({available[t][0]})" for t in other)
                                 + f"; it reads {', '.join(TYPES)}")
    empty = [t for t in topics if available[t][1] == 0]
    if empty:
        raise RecordingFileError(p, f"topics with no messages: {', '.join(empty)}")
    return topics


class _Topic:
    """The messages of one topic as numbers: stamps (ns) and named columns of values."""

    def __init__(self, name: str, msgtype: str):
        self.name, self.msgtype = name, msgtype
        self.stamps: list[int] = []
        self.columns: dict[str, list[float]] = {}  # channel -> one value per message (NaN: none)
        self.units: dict[str, str] = {}
        self.unknown: dict[str, bool] = {}  # Imu part -> every message so far says "no estimate"

    def _put(self, channel: str, unit: str, value: float) -> None:
        col = self.columns.get(channel)
        if col is None:
            col = self.columns[channel] = [math.nan] * (len(self.stamps) - 1)
            self.units[channel] = unit
        col.append(float(value))

    def add(self, p: Path, stamp_ns: int, msg: Any) -> None:
        self.stamps.append(stamp_ns)
        k = len(self.stamps) - 1
        if self.msgtype == JOINT_STATE:
            names = list(msg.name)
            if len(set(names)) != len(names):
                raise RecordingFileError(p, f"{self.name} message {k}: joint names repeat ({names})")
            for field in _JOINT_FIELDS:
                values = getattr(msg, field)
                if len(values) == 0:
                    continue  # the field is not filled in this message
                if len(values) != len(names):
                    raise RecordingFileError(p, f"{self.name} message {k}: {len(values)} {field} values for "
                                             f"{len(names)} joint names")
                for joint, v in zip(names, values):
                    self._put(f"{self.name}/{field}/{joint}", "", v)
        elif self.msgtype == IMU:
            for part, axes, unit in _IMU_PARTS:
                vec = getattr(msg, part)
                no_estimate = float(getattr(msg, f"{part}_covariance")[0]) == -1.0
                self.unknown[part] = self.unknown.get(part, True) and no_estimate
                for a in axes:
                    self._put(f"{self.name}/{part}/{a}", unit, getattr(vec, a))
        else:
            for part, unit in (("force", "N"), ("torque", "N m")):
                vec = getattr(msg.wrench, part)
                for a in _XYZ:
                    self._put(f"{self.name}/{part}/{a}", unit, getattr(vec, a))
        for col in self.columns.values():  # a joint this message lacks: a gap
            if len(col) < len(self.stamps):
                col.append(math.nan)

    def recording(self, p: Path, nan: str, clock: str) -> Recording:
        order = sorted(range(len(self.stamps)), key=self.stamps.__getitem__)  # stable: ties keep bag order
        stamps = [self.stamps[i] for i in order]
        same = [i for i in range(1, len(stamps)) if stamps[i] == stamps[i - 1]]
        if same:
            hint = ("; is header.stamp set? pass clock='receive' for the bag's receive times"
                    if clock == "header" else "")
            raise RecordingFileError(p, f"{self.name}: {len(same)} messages have the {clock} stamp of the one before "
                                     f"(first: message {order[same[0]]} at {stamps[same[0]] / 10**9!r} s){hint}")
        dropped = {f"{self.name}/{part}/" for part, unknown in self.unknown.items() if unknown}
        names = [c for c, col in self.columns.items()
                 if not any(c.startswith(d) for d in dropped) and not all(math.isnan(v) for v in col)]
        if not names:
            raise RecordingFileError(p, f"{self.name}: no values in {len(stamps)} messages (every field empty or NaN)")
        data = np.array([self.columns[c] for c in names], dtype=np.float64).T[order]
        time = np.array([s / 10**9 for s in stamps])  # int / int: correctly rounded seconds
        where: Callable[[int], str] = lambda i: f"{self.name} message {order[i]}"  # noqa: E731
        return build(p, data=data, names=names, units=[self.units[c] for c in names], time=time, rate_hz=None,
                     nan=nan, where=where)


def read(
    path: str | Path,
    *,
    rate_hz: float | None = None,
    channels: Sequence[str] | None = None,
    nan: str = "reject",
    topics: Sequence[str] | None = None,
    clock: str = "header",
    time_column: str | None = None,
) -> Recording:
    """A ROS 2 bag's JointState, Imu and WrenchStamped topics as one Recording.

    Args:
        path: a rosbag2 folder, its ``metadata.yaml``, or one ``.db3``/``.mcap`` storage file.
        rate_hz: the clock (Hz) the topics are put on (:func:`pts.combine`, which low-passes a
            faster topic first). Default: with one topic its own stamps; with several, the
            fastest topic's rate from its median stamp interval, to 4 significant digits.
        channels: channels that must be present; only these are kept, in this order.
        nan: a NaN or missing value (a joint some messages lack): ``"reject"`` (default: an
            error naming the message) or ``"interpolate"`` (linearly in time).
        topics: topic names to read (a missing one, one of another type, or one without
            messages is an error); default every topic of a type in :data:`TYPES` that holds
            messages, JointState topics first, then Imu, then WrenchStamped, each by name.
        clock: ``"header"`` (default): each message's ``header.stamp``; ``"receive"``: the
            time the bag logged it (s, POSIX time for a live recording either way).
        time_column: not for bags (they carry stamps); an error if given.

    Raises:
        ImportError: rosbags is not installed (``pip install "pts[ros]"``).
        FileNotFoundError: no such bag.
        RecordingFileError: a bag rosbags cannot read, no readable topic, a named topic that is
            missing, of another type or empty, repeated stamps, messages whose fields do not
            match their joint names, NaN with ``nan="reject"``, missing ``channels``, topics that
            share no time span.
    """
    p = bag_path(path)
    if clock not in CLOCKS:
        raise ValueError(f"clock must be one of {CLOCKS}, got {clock!r}")
    if nan not in NAN_POLICIES:
        raise ValueError(f"nan must be one of {NAN_POLICIES}, got {nan!r}")
    if time_column is not None:
        raise RecordingFileError(p, f"a ROS bag has no time column (time_column={time_column!r}): its clock is the "
                                 "messages' stamps (clock='header' or 'receive')")
    names = _topic_names(p, topics)
    try:
        with _open(p) as reader:
            available = {name: (str(info.msgtype), int(info.msgcount)) for name, info in sorted(reader.topics.items())}
            chosen = _choose(p, available, names)
            streams = {t: _Topic(t, available[t][0]) for t in chosen}
            connections = [c for c in reader.connections if c.topic in streams]
            for conn, received_ns, raw in reader.messages(connections=connections):
                msg = reader.deserialize(raw, conn.msgtype)
                if clock == "header":
                    stamp_ns = int(msg.header.stamp.sec) * 10**9 + int(msg.header.stamp.nanosec)
                else:
                    stamp_ns = int(received_ns)
                streams[conn.topic].add(p, stamp_ns, msg)
    except (RecordingFileError, OSError, ImportError, MemoryError):
        raise
    except Exception as e:  # rosbags' own errors (and sqlite's, YAML's, CDR's) for a damaged bag
        raise _file_error(p, e) from None
    recs = {t: s.recording(p, nan, clock) for t, s in streams.items()}
    return _one_clock(p, recs, rate_hz, channels)


def _one_clock(p: Path, recs: dict[str, Recording], rate_hz: float | None,
               channels: Sequence[str] | None) -> Recording:
    """The topics' streams as one Recording: one as it is, several (or ``rate_hz``) combined."""
    if channels is not None:
        have = [n for r in recs.values() for n in r.channel_names]
        missing = [c for c in channels if c not in have]
        if missing:
            raise RecordingFileError(p, f"missing channels {missing}; the bag has {have}")
        recs = {t: r.select([n for n in r.channel_names if n in channels]) for t, r in recs.items()}
        recs = {t: r for t, r in recs.items() if r.n_channels}
    streams = list(recs.values())
    if len(streams) == 1 and rate_hz is None:
        rec = streams[0]
    else:
        if rate_hz is None:
            rates = [1.0 / float(np.median(np.diff(r.times))) for r in streams if len(r) > 1]
            if not rates:
                raise RecordingFileError(p, "every topic has one message: no rate to combine them at; pass rate_hz=")
            rate_hz = float(f"{max(rates):.4g}")
        start, stop = max(float(r.times[0]) for r in streams), min(float(r.times[-1]) for r in streams)
        if stop < start:
            spans = ", ".join(f"{t} {r.times[0]:.6f}..{r.times[-1]:.6f} s" for t, r in recs.items())
            raise RecordingFileError(p, f"the topics share no time span ({spans})")
        rec = combine(streams, rate_hz)
    return rec.select(list(channels)) if channels is not None else rec


__all__ = ["CLOCKS", "SUFFIXES", "TYPES", "bag_path", "is_bag", "list_topics", "read"]
