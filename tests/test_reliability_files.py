"""Fuzzing every file reader (issue 23, item 10): CSV, NPZ, Parquet, ROS 2 bags and TOML specs either give a
valid result or a ValueError that names the file, never another exception; `pts encode` over a
fuzzed file prints one `pts encode: error:` line (exit 1, the data-error status)."""

from __future__ import annotations

import io as stdio
import itertools
import subprocess
import sys
from pathlib import Path

import numpy as np

import pts
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pts import io
from pts.recording import Recording
from pts.specs_toml import load_specs

FUZZ = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
_n = itertools.count()


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("fuzz")


def _check_load(path: Path) -> None:
    """A Recording, or a ValueError naming the file: nothing else."""
    try:
        rec = io.load(path, rate_hz=None)
    except ValueError as e:
        assert str(path) in str(e), e
        return
    assert isinstance(rec, Recording) and np.isfinite(rec.data).all()


CSV_TOKENS = st.sampled_from(["time", "t", "a", "b [N]", "1", "0.5", "-2e3", "nan", "inf", "", "x", "#", "# rate_hz: 100",
                              "\ufeff", "é", ",", ";", "\t", "\n", "\r\n", " ", '"', "time [ms]", "1e400"])


@FUZZ
@given(st.lists(CSV_TOKENS, max_size=40), st.binary(max_size=8))
def test_csv_reader_never_raises_anything_else(folder: Path, tokens: list[str], tail: bytes) -> None:
    p = folder / f"f{next(_n)}.csv"
    p.write_bytes("".join(tokens).encode() + tail)
    _check_load(p)


ARRAYS = st.one_of(
    st.builds(lambda n, c: np.ones((n, c)), st.integers(0, 4), st.integers(0, 3)),
    st.builds(lambda n: np.arange(n, dtype=float), st.integers(0, 4)),
    st.just(np.array(["a", "b"])), st.just(np.array([["a", "b"]])), st.just(np.array("x")),
    st.just(np.float64(50.0)), st.just(np.array([1.0, 2.0])), st.just(np.ones((3, 2)) * 1j),
    st.just(np.array([True, False])), st.just(np.array([1, "x"], dtype=object)), st.just(np.array(-5.0)),
    st.just(np.array([0.0, 0.0, 1.0])),
)
KEYS = st.sampled_from(["data", "channel_names", "units", "time", "rate_hz", "values", "times", "rate", "other"])


@FUZZ
@given(st.dictionaries(KEYS, ARRAYS, max_size=6), st.sampled_from(["npz", "npy", "garbage"]))
def test_npz_reader_never_raises_anything_else(folder: Path, arrays: dict[str, np.ndarray], kind: str) -> None:
    p = folder / f"f{next(_n)}.npz"
    with open(p, "wb") as fh:
        if kind == "npz":
            np.savez(fh, **arrays)  # object arrays are pickled here; the reader must refuse them
        elif kind == "npy":
            np.save(fh, next(iter(arrays.values()), np.ones(2)))
        else:
            fh.write(b"PK\x03\x04" + bytes(len(arrays)))
    _check_load(p)


@pytest.fixture(scope="module", params=["sqlite3", "mcap"])
def small_bag(request: pytest.FixtureRequest, folder: Path) -> Path:
    pytest.importorskip("rosbags")
    try:
        from .test_io_ros import _ft, _js, _messages, write_bag
    except ImportError:
        from test_io_ros import _ft, _js, _messages, write_bag

    return write_bag(folder / f"bag_{request.param}", {
        "/j": ("sensor_msgs/msg/JointState", _messages(100, 20, _js)),
        "/ft": ("geometry_msgs/msg/WrenchStamped", _messages(200, 40, _ft)),
    }, request.param)


@FUZZ
@given(st.lists(st.tuples(st.floats(0.0, 1.0), st.integers(0, 255)), min_size=1, max_size=8),
       st.sampled_from([None, 0.5, 0.9]))
def test_ros_reader_never_raises_anything_else(folder: Path, small_bag: Path, edits: list[tuple[float, int]],
                                               cut: float | None) -> None:
    import shutil

    p = folder / f"bag{next(_n)}"
    shutil.copytree(small_bag, p)
    storage = next(f for f in p.iterdir() if f.suffix in io.ros.SUFFIXES)
    raw = bytearray(storage.read_bytes())
    for where, byte in edits:
        raw[min(int(where * len(raw)), len(raw) - 1)] = byte
    storage.write_bytes(bytes(raw[: int(len(raw) * cut)] if cut else raw))
    _check_load(p)


pa = pytest.importorskip("pyarrow")
pq = pytest.importorskip("pyarrow.parquet")
COLUMNS = st.sampled_from([("time", [0.0, 0.1, 0.2]), ("time", [0.0, 0.0, 0.1]), ("a", [1.0, 2.0, 3.0]),
                           ("b [N]", [1, 2, 3]), ("s", ["x", "y", "z"]), ("n", [None, 1.0, 2.0]),
                           ("f", [True, False, True]), ("time [h]", [0.0, 1.0, 2.0])])
META = st.sampled_from([None, b"[1,2]", b'{"units": [1]}', b"{bad", b'{"rate_hz": "x"}', b'{"rate_hz": 10}',
                        b'{"units": {"a": 5}}', b'{"units": {"a": "V"}, "rate_hz": 20.0}', b"\xff", b"null"])


@FUZZ
@given(st.lists(COLUMNS, max_size=4, unique_by=lambda c: c[0]), META)
def test_parquet_reader_never_raises_anything_else(folder: Path, cols: list[tuple[str, list]], meta: bytes | None) -> None:
    p = folder / f"f{next(_n)}.parquet"
    table = pa.table({name: values for name, values in cols}) if cols else pa.table({"x": pa.array([], pa.float64())})
    if meta is not None:
        table = table.replace_schema_metadata({b"pts": meta})
    pq.write_table(table, p)
    _check_load(p)


TOML_TOKENS = st.sampled_from(["[[sensor]]\n", "[defaults]\n", "sensor = [1, 2]\n", "symbol = 'A'\n", "symbol = 1\n",
                               "n_r = 10\n", "n_c = 10\n", "n_r = -1\n", "channel = 'a'\n", "channel = 0\n",
                               "threshold = 2.0\n", "x = 1\n", "[sensor]\n", "= =\n", "\xff", "name = [1]\n",
                               "defaults = 3\n", "n_c = 1e9\n", "symbol = 'AB'\n"])


@FUZZ
@given(st.lists(TOML_TOKENS, max_size=12))
def test_specs_reader_never_raises_anything_else(folder: Path, tokens: list[str]) -> None:
    p = folder / f"f{next(_n)}.toml"
    p.write_bytes("".join(tokens).encode("utf-8", "surrogateescape").replace("\xff".encode(), b"\xff"))
    try:
        specs = load_specs(p)
    except ValueError as e:
        assert str(p) in str(e), e
        return
    assert specs and all(s.n_r >= 1 for s in specs)


@settings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.binary(min_size=1, max_size=64))
def test_pts_encode_over_a_fuzzed_file_prints_one_error_line(folder: Path, junk: bytes) -> None:
    p = folder / f"f{next(_n)}.npz"
    buf = stdio.BytesIO()
    np.savez(buf, data=np.frombuffer(junk + bytes(-len(junk) % 16), dtype=np.complex128).reshape(-1, 1),
             channel_names=np.array(["a"]), rate_hz=np.float64(100.0))
    p.write_bytes(buf.getvalue())
    root = Path(__file__).resolve().parents[1]
    r = subprocess.run([sys.executable, "-m", "pts.cli", "encode", str(p), "-q"], capture_output=True, text=True,
                       cwd=root, env={"PYTHONPATH": str(Path(pts.__file__).parents[1]), "PATH": "/usr/bin:/bin"})
    assert r.returncode == 1 and r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"pts encode: error: {p}: ") and "complex" in lines[0]
