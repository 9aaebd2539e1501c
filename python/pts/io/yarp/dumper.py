"""One ``yarpdatadumper`` folder: ``info.log`` + ``data.log``, read and written.

What the dumper writes (YARP's ``src/yarpdatadumper/main.cpp``)::

    info.log:  Type: Bottle;                          <- Image/Depth dumps hold no numbers
               Stamp: tx+rx;                          <- "tx", "rx" or "tx+rx"
               [1702890000.000013] /icub/left_leg/state:o [connected]
    data.log:  0 1702890000.010000 1702890000.010412 -2.5 0.3 1.1 ...
               ^ counter  ^ tx stamp (s)  ^ rx stamp (s)  ^ the bottle's values

``--txTime`` and ``--rxTime`` together write both stamps (sender's, then receiver's), one of
them a single stamp; the stamps are POSIX seconds with six decimals. Nested bottles
(``(1 2) (3)``) are read flat, in order. The folder name is the dumper's port name with
``:*?|<>`` replaced by ``_`` (``/icub/left_leg/state:o`` -> ``icub/left_leg/state_o``).
"""

from __future__ import annotations

import io
import os
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ...recording import Recording
from .._common import RecordingFileError, build

STAMPS = ("tx", "rx", "tx+rx")
_SOURCE = re.compile(r"^\[[^\]]*\]\s+(?P<port>\S+)\s+\[(?P<state>connected|disconnected)\]")


def data_file(path: str | Path) -> Path:
    """The ``data.log`` of a dump: ``path`` itself or ``path/data.log``."""
    p = Path(path)
    return p / "data.log" if p.is_dir() else p


def is_dump(path: str | Path) -> bool:
    """Whether ``path`` is a dumper folder (holds ``data.log``) or a ``data.log`` file."""
    p = Path(path)
    return (p.is_dir() and (p / "data.log").is_file()) or p.name == "data.log"


def polish(port: str) -> str:
    """The folder the dumper makes for ``port``: ``/a/b:o`` -> ``a/b_o``."""
    return re.sub(r"[:*?|<>]", "_", port).strip("/")


def read_info(folder: str | Path) -> tuple[str, str, str | None]:
    """``(type, stamp, source port)`` from ``info.log``; ``("Bottle", "rx", None)`` without one.

    The source is the last port that connected (the one the dump is of)."""
    p = Path(folder) / "info.log"
    kind, stamp, source = "Bottle", "rx", None
    if not p.is_file():
        return kind, stamp, source
    for line in p.read_text(encoding="utf-8", errors="replace").splitlines():
        key, sep, value = line.partition(":")
        if sep and key.strip() == "Type":
            kind = value.strip().rstrip(";").split(";")[0].strip()
        elif sep and key.strip() == "Stamp":
            stamp = value.strip().rstrip(";").strip()
            if stamp not in STAMPS:
                raise RecordingFileError(p, f"unknown stamp kind {stamp!r}; known: {list(STAMPS)}")
        elif (m := _SOURCE.match(line.strip())) and m["state"] == "connected":
            source = m["port"]
    return kind, stamp, source


def _parse_slow(path: Path, lines: list[tuple[int, str]]) -> np.ndarray:
    """Line by line, naming the first ragged line or token that is not a number."""
    rows: list[list[float]] = []
    for lineno, line in lines:
        cells = line.replace("(", " ").replace(")", " ").split()
        try:
            row = [float(c) for c in cells]
        except ValueError:
            bad = next(c for c in cells if not _is_number(c))
            raise RecordingFileError(path, f"line {lineno}: {bad!r} is not a number (only numeric bottles "
                                     "can be read; image dumps cannot)") from None
        if rows and len(row) != len(rows[0]):
            raise RecordingFileError(path, f"line {lineno}: {len(row)} fields, line {lines[0][0]} has "
                                     f"{len(rows[0])} (the bottle changed size)")
        rows.append(row)
    return np.array(rows, dtype=np.float64)


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def read(
    path: str | Path,
    *,
    rate_hz: float | None = None,
    channels: Sequence[str] | None = None,
    nan: str = "reject",
    names: Sequence[str] | None = None,
    port: str | None = None,
    clock: str = "tx",
) -> Recording:
    """One port's dump as a Recording: the bottle's values (N, C) on the dump's stamps (s).

    Args:
        path: the dump folder or its ``data.log``.
        rate_hz: the nominal rate (Hz), kept as ``rate_hz``; the stamps are always used.
        channels: channels that must be present; only these are kept, in this order.
        names: one name per value of the bottle; default ``"<port>/<i>"`` (i from 0).
        port: the port's name for the default names; default the source port in ``info.log``,
            else the folder's name.
        clock: with two stamps (``Stamp: tx+rx``), ``"tx"`` (sender, default) or ``"rx"``.

    Raises:
        RecordingFileError: not a bottle dump, a ragged line, a token that is not a number,
            stamps that do not increase, or a wrong number of names.
    """
    if clock not in ("tx", "rx"):
        raise ValueError(f"clock must be 'tx' or 'rx', got {clock!r}")
    data_path = data_file(path)
    kind, stamp, source = read_info(data_path.parent)
    if kind != "Bottle":
        raise RecordingFileError(data_path, f"a dump of type {kind!r}; only 'Bottle' dumps hold numbers")
    with open(data_path, encoding="utf-8") as fh:
        lines = [(n, ln) for n, ln in enumerate(fh.read().splitlines(), start=1) if ln.strip()]
    n_stamps = 2 if stamp == "tx+rx" else 1
    try:  # numpy's C parser for clean files; the slow path names the line of any problem
        text = "\n".join(ln for _, ln in lines).replace("(", " ").replace(")", " ")
        table = np.loadtxt(io.StringIO(text), dtype=np.float64, ndmin=2)
    except ValueError:
        table = _parse_slow(data_path, lines)
    if table.size == 0:
        raise RecordingFileError(data_path, "no samples (empty data.log)")
    if table.shape[1] <= 1 + n_stamps:
        raise RecordingFileError(data_path, f"lines have {table.shape[1]} fields: no values after the counter "
                                 f"and {n_stamps} stamp(s)")
    time = table[:, 2 if (n_stamps == 2 and clock == "rx") else 1]
    data = table[:, 1 + n_stamps:]
    if names is None:
        prefix = port or source or "/" + data_path.parent.name
        names = [f"{prefix}/{i}" for i in range(data.shape[1])]
    elif len(names) != data.shape[1]:
        raise RecordingFileError(data_path, f"{len(names)} names for {data.shape[1]} values per line")
    return build(data_path, data=data, names=list(names), units=[""] * data.shape[1], time=time,
                 rate_hz=rate_hz, nan=nan, channels=channels, where=lambda i: f"line {lines[i][0]}")


def write(rec: Recording, folder: str | Path, *, port: str = "/pts", stamp: str = "rx") -> Path:
    """Write ``rec`` as the dumper would: ``folder/info.log`` and ``folder/data.log``.

    Values are written with 17 significant digits (float64 round-trips exactly), the stamps
    (``rec.times``, s) with six decimals as the dumper does; ``stamp="tx+rx"`` writes the time
    twice. Names and units are not part of the format (:func:`read` takes ``names=``).

    Returns:
        the folder.
    """
    if stamp not in STAMPS:
        raise ValueError(f"stamp must be one of {STAMPS}, got {stamp!r}")
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    t = rec.times
    t0 = float(t[0]) if len(t) else 0.0
    with open(out / "info.log", "w", encoding="utf-8", newline="\n") as fh:
        fh.write(f"Type: Bottle;\nStamp: {stamp};\n[{t0:.6f}] {port} [connected]\n")
    stamps = [t, t] if stamp == "tx+rx" else [t]
    with open(out / "data.log", "w", encoding="utf-8", newline="\n") as fh:
        for k in range(len(rec)):
            fields = [str(k), *(f"{s[k]:.6f}" for s in stamps), *(f"{v:.17g}" for v in rec.data[k])]
            fh.write(" ".join(fields) + "\n")
    return out


def find_dumps(root: str | Path) -> list[Path]:
    """Every dump folder under ``root`` (``root`` itself included), sorted."""
    out = []
    for dirpath, _dirs, files in os.walk(root):
        if "data.log" in files:
            out.append(Path(dirpath))
    return sorted(out)
