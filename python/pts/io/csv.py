"""CSV recordings: one header row of channel names, one row per sample.

Layout read and written::

    # rate_hz = 200            <- optional comment lines; "rate_hz = X" sets the nominal rate
    time [s],l_hip_pitch_enc [deg],r_arm_ft_force_x [N]
    0.000,12.5,0.31
    0.005,12.6,0.29

Units may instead stand in a second row (``s,deg,N``: a row with no number in it). The time column
is the one named ``time``, ``t``, ``timestamp`` (or ``time_s``/``time_ms``/…), in s unless its unit
says ms/us/ns; without one, pass ``rate_hz``. An empty cell is a missing value (NaN). Fields follow
the stdlib :mod:`csv` dialect: a quoted field may hold the delimiter or ``""``. A first column
with no name is pandas' ``to_csv`` index: used as the time if it increases and is not simply
0, 1, 2, … and no other column is the time, else dropped. A first line that is all numbers is
data, not a header: the columns are then named ``0``, ``1``, … (e.g. ``time_column="1"``).
With ``delimiter=" "`` runs of spaces count as one.
"""

from __future__ import annotations

import csv as _csv
import io
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .._validate import FloatArray
from ..recording import Recording
from ._common import (TIME_NAMES, RecordingFileError, build, check_writable_names, find_time_column, join_header,
                      split_header)

SUFFIXES = (".csv", ".tsv")


def _delimiter(path: str | Path) -> str:
    return "\t" if Path(path).suffix.lower() == ".tsv" else ","


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _comment_rate(path: str | Path, comments: list[str]) -> float | None:
    for c in comments:
        key, eq, value = c.lstrip("#").partition("=")
        if eq and key.strip() == "rate_hz":
            try:
                return float(value)
            except ValueError:
                raise RecordingFileError(path, f"comment {c!r}: rate_hz must be a number") from None
    return None


def _cells(line: str, delim: str) -> list[str]:
    """One line's fields by the :mod:`csv` rules (quotes; runs of spaces for ``" "``), stripped."""
    spaces = delim == " "
    cells = next(_csv.reader([line.strip() if spaces else line], delimiter=delim, skipinitialspace=spaces), [])
    return [c.strip() for c in cells]


def _index_time(col: FloatArray) -> bool:
    """Whether pandas' unnamed index column holds time stamps (increasing, not 0, 1, 2, …)."""
    if np.isnan(col).any() or (np.diff(col) <= 0).any():
        return False
    return not np.array_equal(col, np.arange(col.size, dtype=np.float64))


def _parse_slow(path: str | Path, body: list[tuple[int, str]], n_cols: int, delim: str, names: list[str]) -> FloatArray:
    """Cell-by-cell parse: empty cells are NaN, and any problem is named by line and column."""
    out = np.empty((len(body), n_cols))
    for r, (lineno, line) in enumerate(body):
        cells = _cells(line, delim)
        if len(cells) != n_cols:
            raise RecordingFileError(
                path, f"line {lineno}: {len(cells)} fields, but the header has {n_cols} (ragged row)"
            )
        for c, cell in enumerate(cells):
            if not cell:
                out[r, c] = np.nan
                continue
            try:
                out[r, c] = float(cell)
            except ValueError:
                raise RecordingFileError(
                    path, f"line {lineno}, column {names[c]!r}: {cell!r} is not a number"
                ) from None
    return out


def read(
    path: str | Path,
    *,
    rate_hz: float | None = None,
    time_column: str | None = None,
    channels: Sequence[str] | None = None,
    nan: str = "reject",
    delimiter: str | None = None,
) -> Recording:
    """Read a CSV recording (see the module doc for the layout).

    Args:
        rate_hz: sampling rate (Hz) for a file without a time column (or its nominal rate).
        time_column: name of the time column if it is not called time/t/timestamp.
        channels: channels that must be present; only these are kept, in this order.
        nan: ``"reject"`` (default) or ``"interpolate"`` missing/NaN values.
        delimiter: field separator; default ``","`` (tab for ``.tsv``).

    Raises:
        RecordingFileError: (a ValueError) naming the file and line of the problem.
        OSError: the file cannot be opened.
    """
    delim = delimiter or _delimiter(path)
    with open(path, "rb") as fh:
        raw = fh.read()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = raw[:e.start].count(b"\n") + 1
        raise RecordingFileError(path, f"line {line}: not UTF-8 text (byte 0x{raw[e.start]:02x}); "
                                 "save the file as UTF-8") from None
    comments: list[str] = []
    rows: list[tuple[int, str]] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        s = line.strip()
        if not s:
            continue
        if s.startswith("#"):
            if not rows:  # metadata comments precede the header
                comments.append(s)
            continue
        rows.append((lineno, line))
    if not rows:
        raise RecordingFileError(path, "no header row (empty file)")
    header = _cells(rows[0][1], delim)
    body = rows[1:]
    if header and all(_is_number(c) for c in header):  # no header: the first line is data
        names, units, body = [str(i) for i in range(len(header))], [""] * len(header), rows
    else:
        names, units = (list(t) for t in zip(*(split_header(c) for c in header)))
    index_col = len(names) > 1 and names[0] in ("", "Unnamed: 0") and all(names[1:])
    if index_col:
        names[0] = "\0index"  # pandas' to_csv index, decided on below
    if body and body is not rows:
        cells = _cells(body[0][1], delim)
        if any(cells) and not any(_is_number(c) for c in cells):  # a units row
            if len(cells) != len(names):
                raise RecordingFileError(path, f"line {body[0][0]}: units row has {len(cells)} fields, header {len(names)}")
            units = [u or h for u, h in zip(cells, units)]
            body = body[1:]
    n_cols = len(names)
    data = np.empty((0, n_cols))
    text = "\n".join(line for _, line in body)
    if body and '"' not in text:
        try:  # numpy's C parser for clean files; the slow path names the line of any problem
            data = np.loadtxt(io.StringIO(text), delimiter=None if delim == " " else delim,
                              dtype=np.float64, ndmin=2, comments="#")
            if data.shape[1] != n_cols:
                raise ValueError("row width differs from the header")
        except ValueError:
            data = _parse_slow(path, body, n_cols, delim, names)
    elif body:
        data = _parse_slow(path, body, n_cols, delim, names)
    if index_col:
        named = [n for n in names[1:] if n.lower() in TIME_NAMES] or time_column is not None
        if not named and _index_time(data[:, 0]):
            names[0], units[0], time_column = "time", "s", "time"
        else:
            data, names, units = data[:, 1:], names[1:], units[1:]
        n_cols = len(names)
    ti, scale = find_time_column(path, names, units, time_column)
    rate = rate_hz if rate_hz is not None else _comment_rate(path, comments)
    time = None
    if ti is not None:
        time = data[:, ti] * scale
        keep = [c for c in range(n_cols) if c != ti]
        data, names, units = data[:, keep], [names[c] for c in keep], [units[c] for c in keep]
    return build(path, data=data, names=names, units=units, time=time, rate_hz=rate, nan=nan,
                 channels=channels, where=lambda i: f"line {body[i][0]}")


def write(rec: Recording, path: str | Path, *, delimiter: str | None = None) -> None:
    """Write ``rec`` as CSV: ``time [s]`` then each channel (``name [unit]``), 17 significant
    digits (float64 round-trips exactly), and a ``# rate_hz = X`` line when the rate is known.
    The delimiter defaults to ``","`` (tab for ``.tsv``)."""
    delim = delimiter or _delimiter(path)
    for n in rec.channel_names:
        if "\n" in n or "\r" in n or "[" in n or n.startswith("#") or n != n.strip():
            raise ValueError(f"channel name {n!r} cannot be written to CSV ('[', newline, leading '#' or spaces)")
    check_writable_names(rec.channel_names)
    cells = [join_header("time", "s")] + [join_header(n, u) for n, u in zip(rec.channel_names, rec.units)]
    buf = io.StringIO()
    _csv.writer(buf, delimiter=delim, lineterminator="").writerow(cells)  # quotes what needs it
    header = buf.getvalue()
    table = np.column_stack([rec.times, rec.data]) if len(rec) else np.empty((0, rec.n_channels + 1))
    with open(path, "w", encoding="utf-8", newline="\n") as fh:
        if rec.rate_hz is not None:
            fh.write(f"# rate_hz = {rec.rate_hz!r}\n")
        fh.write(header + "\n")
        np.savetxt(fh, table, fmt="%.17g", delimiter=delim)
