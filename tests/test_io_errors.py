"""pts.io on bad and unusual files: each problem is an error that names the file and the place."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from pts import io
from pts.io import RecordingFileError
from pts.recording import Recording


def _write(tmp_path: Path, text: str, name: str = "t.csv") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


GOOD = "time,a,b\n0.0,1,2\n0.1,3,4\n0.2,5,6\n"


def test_plain_csv_and_header_conventions(tmp_path: Path) -> None:
    r = io.load(_write(tmp_path, GOOD))
    assert r.channel_names == ("a", "b") and r.rate_hz is None
    np.testing.assert_array_equal(r.data, [[1, 2], [3, 4], [5, 6]])
    np.testing.assert_allclose(r.times, [0.0, 0.1, 0.2])
    # units in brackets, time in ms, BOM, blank lines, comments, spaces
    r = io.load(_write(tmp_path, "\ufeff# from my robot\n# rate_hz = 10\nTime [ms], q [deg] ,f [N]\n\n0, 1,2\n100,3,4\n"))
    assert r.channel_names == ("q", "f") and r.units == ("deg", "N") and r.rate_hz == 10.0
    np.testing.assert_allclose(r.times, [0.0, 0.1])
    # a units row instead
    r = io.load(_write(tmp_path, "t,q,f\ns,deg,\n0,1,2\n1,3,4\n"))
    assert r.units == ("deg", "")
    # time_us by name, a named time column, and tab-separated
    r = io.load(_write(tmp_path, "time_us,q\n0,1\n500,2\n"))
    np.testing.assert_allclose(r.times, [0.0, 0.0005])
    r = io.load(_write(tmp_path, "stamp,q\n0,1\n2,2\n"), time_column="stamp")
    np.testing.assert_allclose(r.times, [0.0, 2.0])
    r = io.load(_write(tmp_path, "time\tq\n0\t1\n1\t2\n", "t.tsv"))
    assert r.channel_names == ("q",)


def test_rate_instead_of_a_time_column(tmp_path: Path) -> None:
    p = _write(tmp_path, "a,b\n1,2\n3,4\n")
    with pytest.raises(RecordingFileError, match="no time column.*rate_hz="):
        io.load(p)
    r = io.load(p, rate_hz=50.0)
    np.testing.assert_allclose(r.times, [0.0, 0.02])


def test_ragged_rows_name_the_line(tmp_path: Path) -> None:
    p = _write(tmp_path, "time,a,b\n0,1,2\n0.1,3\n0.2,5,6\n")
    with pytest.raises(RecordingFileError, match=r"t\.csv: line 3: 2 fields, but the header has 3 \(ragged row\)"):
        io.load(p)
    with pytest.raises(RecordingFileError, match="line 2: 4 fields"):
        io.load(_write(tmp_path, "time,a,b\n0,1,2,9\n"))


def test_non_numeric_cell(tmp_path: Path) -> None:
    with pytest.raises(RecordingFileError, match=r"line 3, column 'b': 'abc' is not a number"):
        io.load(_write(tmp_path, "time,a,b\n0,1,2\n0.1,3,abc\n"))


@pytest.mark.parametrize(
    ("body", "match"),
    [
        ("0,1\n0.2,2\n0.1,3\n", r"line 4: time is not increasing \(0.1 s after 0.2 s\)"),
        ("0,1\n0,2\n", "line 3: time is not increasing"),
        ("0,1\n,2\n", "line 3: the time stamp is missing"),
    ],
)
def test_bad_time(tmp_path: Path, body: str, match: str) -> None:
    with pytest.raises(RecordingFileError, match=match):
        io.load(_write(tmp_path, "time,a\n" + body))


def test_missing_channels(tmp_path: Path) -> None:
    p = _write(tmp_path, GOOD)
    with pytest.raises(RecordingFileError, match=r"missing channels \['c', 'd'\]; the file has \['a', 'b'\]"):
        io.load(p, channels=["a", "c", "d"])
    r = io.load(p, channels=["b"])
    assert r.channel_names == ("b",)


def test_nan_policy(tmp_path: Path) -> None:
    p = _write(tmp_path, "time,a,b\n0,1,2\n1,,4\n2,nan,6\n3,7,NaN\n")
    with pytest.raises(RecordingFileError, match=r"line 3, channel 'a': missing or NaN value \(3 in all\).*interpolate"):
        io.load(p)
    r = io.load(p, nan="interpolate")
    np.testing.assert_allclose(r.data, [[1, 2], [3, 4], [5, 6], [7, 6]])  # linear in time; ends hold
    with pytest.raises(RecordingFileError, match="channel 'a' has no values"):
        io.load(_write(tmp_path, "time,a\n0,\n1,nan\n"), nan="interpolate")
    with pytest.raises(ValueError, match="nan must be one of"):
        io.load(p, nan="drop")
    with pytest.raises(RecordingFileError, match="infinite value"):
        io.load(_write(tmp_path, "time,a\n0,inf\n"), nan="interpolate")


def test_interpolation_follows_uneven_time(tmp_path: Path) -> None:
    r = io.load(_write(tmp_path, "time,a\n0,0\n0.1,\n1.0,10\n"), nan="interpolate")
    np.testing.assert_allclose(r.data[:, 0], [0.0, 1.0, 10.0])


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("", "no header row"),
        ("# only a comment\n", "no header row"),
        ("time,a,a\n0,1,2\n", r"repeated column names \['a'\]"),
        ("time,,b\n0,1,2\n", "a column has no name"),
        ("time,t,a\n0,1,2\n", "several time columns"),
        ("time [h],a\n0,1\n", "time column 'time' has unit 'h'"),
        ("# rate_hz = fast\na\n1\n", "rate_hz must be a number"),
        ("time,a\ns,N,x\n0,1\n", "units row has 3 fields"),
    ],
)
def test_malformed_csv(tmp_path: Path, text: str, match: str) -> None:
    with pytest.raises(RecordingFileError, match=match):
        io.load(_write(tmp_path, text))


def test_unknown_suffix_and_missing_file(tmp_path: Path) -> None:
    with pytest.raises(RecordingFileError, match=r"unknown file type '\.xlsx'; known: \['\.csv'"):
        io.load(tmp_path / "a.xlsx")
    with pytest.raises(RecordingFileError, match="no suffix"):
        io.save(Recording(np.zeros((2, 1)), rate_hz=1), tmp_path / "noext")
    with pytest.raises(FileNotFoundError):
        io.load(tmp_path / "absent.csv")
    with pytest.raises(FileNotFoundError):
        io.load(tmp_path / "absent.npz")
    with pytest.raises(FileNotFoundError):
        io.load(tmp_path / "absent.parquet")


def test_unwritable_names(tmp_path: Path) -> None:
    bad = Recording(np.zeros((2, 1)), rate_hz=1, channel_names=("a [b] c",))
    with pytest.raises(ValueError, match="cannot be written to CSV"):
        io.save(bad, tmp_path / "x.csv")
    quotable = Recording(np.zeros((2, 1)), rate_hz=1, channel_names=('a, "b"',))  # quoted, csv-style
    io.save(quotable, tmp_path / "q.csv")
    assert io.load(tmp_path / "q.csv") == quotable
    for name in ("time", "T", "timestamp"):
        clash = Recording(np.zeros((2, 1)), rate_hz=1, channel_names=(name,))
        for suffix in (".csv", ".parquet"):
            with pytest.raises(ValueError, match="clash with the time column"):
                io.save(clash, tmp_path / f"x{suffix}")
    quoted = io.load(_write(tmp_path, '"time","a"\n"0","1"\n"1",2\n'))
    np.testing.assert_array_equal(quoted.data[:, 0], [1.0, 2.0])


def test_bad_npz(tmp_path: Path) -> None:
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"not a zip file")
    with pytest.raises(RecordingFileError, match="not a readable .npz"):
        io.load(junk)
    p = tmp_path / "keys.npz"
    np.savez(p, x=np.zeros((3, 2)))
    with pytest.raises(RecordingFileError, match=r"expected arrays 'data' and 'channel_names'.*found \['x'\]"):
        io.load(p)
    np.savez(p, data=np.zeros((3, 2)), channel_names=np.array(["a"]))
    with pytest.raises(RecordingFileError, match="1 channel names and 1 units for 2 channels"):
        io.load(p)
    np.savez(p, data=np.zeros(3), channel_names=np.array(["a"]))
    with pytest.raises(RecordingFileError, match="must be 2-D"):
        io.load(p)
    np.savez(p, data=np.array([[1.0], [np.nan]]), channel_names=np.array(["a"]), time=np.array([0.0, 1.0]))
    with pytest.raises(RecordingFileError, match="row 1, channel 'a': missing or NaN"):
        io.load(p)
    assert io.load(p, nan="interpolate").data[1, 0] == 1.0
    assert io.load(p, nan="interpolate", time_column="stamp").rate_hz is None  # NPZ keeps 'time'
    np.savez(p, data=np.zeros((2, 1)), channel_names=np.array(["a"]), time=np.array([1.0, 0.0]))
    with pytest.raises(RecordingFileError, match="row 1: time is not increasing"):
        io.load(p)
    np.savez(p, data=np.zeros((2, 1)), channel_names=np.array(["a"]), time=np.zeros(3))
    with pytest.raises(RecordingFileError, match=r"'time' has shape \(3,\)"):
        io.load(p)


def test_parquet_from_another_tool(tmp_path: Path) -> None:
    pa = pytest.importorskip("pyarrow")
    import pyarrow.parquet as pq

    p = tmp_path / "other.parquet"
    table = pa.table({"timestamp [ms]": [0, 10, 20], "q [deg]": pa.array([1.0, None, 3.0]), "n": [1, 2, 3]})
    pq.write_table(table, p)
    with pytest.raises(RecordingFileError, match="channel 'q': missing or NaN"):
        io.load(p)
    r = io.load(p, nan="interpolate")
    assert r.channel_names == ("q", "n") and r.units == ("deg", "")
    np.testing.assert_allclose(r.times, [0.0, 0.01, 0.02])
    np.testing.assert_allclose(r.data, [[1, 1], [2, 2], [3, 3]])
    pq.write_table(pa.table({"time": [0.0, 1.0], "label": ["x", "y"]}), p)
    with pytest.raises(RecordingFileError, match="column 'label' is not numeric"):
        io.load(p)
    p.write_bytes(b"PAR1 nonsense")
    with pytest.raises(RecordingFileError, match="not a readable Parquet file"):
        io.load(p)


def test_parquet_without_pyarrow_says_how_to_install(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "pyarrow", None)  # import pyarrow → ImportError
    monkeypatch.setitem(sys.modules, "pyarrow.parquet", None)
    with pytest.raises(ImportError, match=r"pip install 'pts\[io\]'"):
        io.save(Recording(np.zeros((2, 1)), rate_hz=1), tmp_path / "x.parquet")
