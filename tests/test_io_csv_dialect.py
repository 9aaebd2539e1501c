"""CSV by the stdlib csv rules: quoted headers, pandas' to_csv index, header-less numeric files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pts import io
from pts.recording import Recording


def _write(tmp_path: Path, text: str, name: str = "t.csv") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_quoted_headers_hold_the_delimiter_and_quotes(tmp_path: Path) -> None:
    rec = io.load(_write(tmp_path, 'time [s],"force, left [N]","say ""hi"""\n0,1,2\n0.5,3,"4"\n'))
    assert rec.channel_names == ("force, left", 'say "hi"') and rec.units == ("N", "")
    np.testing.assert_array_equal(rec.data, [[1, 2], [3, 4]])


def test_an_all_numeric_first_line_is_data(tmp_path: Path) -> None:
    # A yarpdatadumper data.log read as text: counter, stamp, values; no header.
    p = _write(tmp_path, "0 1702890000.000013 1.5 2\n1 1702890000.010000 1.6  2.5\n2 1702890000.020000 1.7 3\n",
               "data.txt")
    rec = io.csv.read(p, delimiter=" ", time_column="1")
    assert len(rec) == 3 and rec.channel_names == ("0", "2", "3")
    np.testing.assert_array_equal(rec.times, [1702890000.000013, 1702890000.01, 1702890000.02])
    with pytest.raises(io.RecordingFileError, match="no time column"):
        io.csv.read(p, delimiter=" ")  # every line is data; the clock is asked for, not guessed


@pytest.mark.parametrize("index", ["range", "time", "datetime-free float"])
def test_pandas_to_csv_index_column(tmp_path: Path, index: str) -> None:
    pd = pytest.importorskip("pandas")
    df = pd.DataFrame({"a": [1.0, 2.0, 3.0], "b": [4.0, 5.0, 6.0]})
    if index == "time":
        df = df.assign(time=[0.0, 0.01, 0.02])  # a time column as well: the index is dropped
    elif index != "range":
        df.index = [0.5, 0.51, 0.52]  # a float index: the time stamps
    p = tmp_path / "df.csv"
    df.to_csv(p)
    assert p.read_text().startswith(",a,b")
    rec = io.load(p, rate_hz=100 if index == "range" else None)
    assert rec.channel_names == ("a", "b")
    np.testing.assert_array_equal(rec.data, [[1, 4], [2, 5], [3, 6]])
    expected = {"range": [0, 0.01, 0.02], "time": [0, 0.01, 0.02], "datetime-free float": [0.5, 0.51, 0.52]}[index]
    np.testing.assert_allclose(rec.times, expected)


def test_pandas_reads_what_pts_writes(tmp_path: Path) -> None:
    pd = pytest.importorskip("pandas")
    rec = Recording(np.arange(6.0).reshape(3, 2), rate_hz=10, channel_names=("x, y", "z"), units=("N", ""))
    io.save(rec, tmp_path / "r.csv")
    df = pd.read_csv(tmp_path / "r.csv", comment="#")
    assert list(df.columns) == ["time [s]", "x, y [N]", "z"]
    assert io.load(tmp_path / "r.csv") == rec
