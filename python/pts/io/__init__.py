"""Recordings from and to files: CSV, NPZ and Parquet, chosen by the file's suffix, YARP
``yarpdatadumper`` folders (:mod:`pts.io.yarp`) and ROS 2 bags (:mod:`pts.io.ros`, read only).

::

    rec = pts.io.load("trial_03.csv")                 # a pts.Recording
    rec = pts.io.load("log.csv", nan="interpolate", channels=["l_hip_pitch_enc"])
    pts.io.save(rec, "trial_03.parquet")
    rec = pts.io.load("run_03/")                      # a rosbag2 folder (or a .mcap/.db3 file)

Collections of labelled cases have their own readers (not :func:`load`, which reads one
recording): :func:`pts.io.ts.read_cases` (UEA/sktime ``.ts``) and
:func:`pts.io.hugadb.read_segments` (HuGaDB text files, one segment per activity).

Every format stores samples × channels, channel names, units, and the clock (time stamps in s
and/or a rate in Hz). Problems in a file raise :class:`RecordingFileError` (a ``ValueError``)
naming the file and, where it has one, the line.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from types import ModuleType
from typing import Any

from ..recording import Recording
from . import csv, hugadb, npz, parquet, ros, ts, yarp
from ._common import NAN_POLICIES, RecordingFileError

_FORMATS: tuple[ModuleType, ...] = (csv, npz, parquet)


def _format(path: str | Path) -> ModuleType:
    if Path(path).is_dir():
        _refuse_folder(Path(path))
    suffix = Path(path).suffix.lower()
    for mod in _FORMATS:
        if suffix in mod.SUFFIXES:
            return mod
    known = [s for m in _FORMATS for s in m.SUFFIXES]
    raise RecordingFileError(path, f"unknown file type {suffix or '(no suffix)'!r}; known: {known}")


def _refuse_folder(folder: Path) -> None:
    """A folder that is neither a YARP dump, a tree of them nor a ROS 2 bag."""
    raise RecordingFileError(folder, "a folder with neither YARP dumps (data.log + info.log) nor a ROS 2 bag "
                             "(metadata.yaml) in it; give a file or such a folder")


def _load_icub_tree(root: Path, rate_hz: float | None, channels: Sequence[str] | None, **options: Any) -> Recording:
    """A folder of several ports' dumps, as an iCub's logger writes them: every iCub port under
    it, named by the port map, on one clock (:func:`pts.io.yarp.load_icub`, ``task=None``)."""
    try:
        rec = yarp.load_icub(root, task=None, rate_hz=rate_hz, **options)
    except RecordingFileError as e:
        raise RecordingFileError(root, f"{str(e).removeprefix(f'{root}: ')}; other ports' dumps: "
                                 "pts.io.yarp.load_ports(folders, rate_hz=...)") from None
    if channels is None:
        return rec
    missing = [c for c in channels if c not in rec.channel_names]
    if missing:
        raise RecordingFileError(root, f"no channel {missing}; the dumps hold {list(rec.channel_names)}")
    return rec.select(list(channels))


def suffixes() -> tuple[str, ...]:
    """The file suffixes :func:`load` and :func:`save` understand."""
    return tuple(s for m in _FORMATS for s in m.SUFFIXES)


def load(
    path: str | Path,
    *,
    rate_hz: float | None = None,
    channels: Sequence[str] | None = None,
    nan: str = "reject",
    **options: Any,
) -> Recording:
    """Read a recording; the format follows the suffix (.csv/.tsv, .npz, .parquet/.pq); a
    ``yarpdatadumper`` folder (or its ``data.log``) is read by :func:`pts.io.yarp.read`, a folder
    of several ports' dumps (an iCub's log) by :func:`pts.io.yarp.load_icub` (every iCub port,
    named by the port map, on one clock: ``rate_hz`` or the fastest port's), a ROS 2 bag (a
    folder holding ``metadata.yaml``, or a ``.mcap``/``.db3`` file) by :func:`pts.io.ros.read`.

    Args:
        rate_hz: sampling rate (Hz) for files without time stamps; for a ROS 2 bag, the clock its
            topics are combined on.
        channels: channels that must be present (missing ones are an error); only these are kept.
        nan: ``"reject"`` missing/NaN values (default) or ``"interpolate"`` them linearly in time.
        options: format-specific, e.g. ``time_column=`` (CSV, Parquet), ``delimiter=`` (CSV),
            ``topics=``, ``clock=`` (ROS 2 bags).
    """
    if Path(path).is_dir() and not yarp.is_dump(path) and not ros.is_bag(path) and yarp.find_dumps(path):
        return _load_icub_tree(Path(path), rate_hz, channels, **options)
    reader: Any = yarp if yarp.is_dump(path) else ros if ros.is_bag(path) else _format(path)
    try:
        return reader.read(path, rate_hz=rate_hz, channels=channels, nan=nan, **options)
    except (RecordingFileError, ImportError):
        raise
    except TypeError as e:
        if not _from_reader(e):
            bad = _unknown_option(e, options)
            if bad is not None:
                raise UnknownOptionError(path, bad) from None
            raise  # a bad call, not a bad file
        raise RecordingFileError(path, f"cannot be read ({e})") from None
    except OSError as e:
        if e.filename is not None or isinstance(e, (FileNotFoundError, PermissionError, IsADirectoryError)):
            raise
        raise RecordingFileError(path, f"cannot be read ({e})") from None
    except MemoryError:
        raise RecordingFileError(path, "too large to read into memory") from None
    except (ValueError, KeyError, IndexError, AttributeError, EOFError) as e:
        # Whatever a damaged file makes a reader stumble on, named after the file.
        raise RecordingFileError(path, f"cannot be read ({type(e).__name__}: {e})") from None


class UnknownOptionError(ValueError):
    """A format-specific option (``time_column=``, ``topics=`` …) the file's reader does not take."""

    def __init__(self, path: str | Path, option: str):
        self.path, self.option = str(path), option
        super().__init__(f"{path}: this kind of file takes no {option}= option")


def _unknown_option(e: TypeError, options: dict[str, Any]) -> str | None:
    """The option of ``options`` that ``e`` (a reader's call) says is unexpected, if any."""
    text = str(e)
    return next((k for k in options if f"'{k}'" in text and "unexpected keyword" in text), None)


def _from_reader(e: TypeError) -> bool:
    """Whether a TypeError came from inside a reader (bad content), not from the call itself."""
    tb = e.__traceback__
    return tb is not None and tb.tb_next is not None


def save(rec: Any, path: str | Path) -> None:
    """Write a recording (a :class:`~pts.Recording` or a pts.sim recording); format by suffix."""
    _format(path).write(Recording.from_any(rec), path)


def load_many(
    paths: Iterable[str | Path],
    *,
    progress: Callable[[int, int, str], None] | None = None,
    **options: Any,
) -> list[Recording]:
    """:func:`load` for each path, in order; ``progress(i, n, path)`` is called after each file."""
    paths = list(paths)
    out = []
    for i, p in enumerate(paths, start=1):
        out.append(load(p, **options))
        if progress is not None:
            progress(i, len(paths), str(p))
    return out


__all__ = ["NAN_POLICIES", "RecordingFileError", "UnknownOptionError", "hugadb", "load", "load_many", "ros", "save", "suffixes", "ts",
           "yarp"]
