"""pts.io.ts: the UEA/sktime .ts format, on small written files and on BasicMotions."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pts.io import RecordingFileError, ts

try:
    from .dev_data import require
except ImportError:
    from dev_data import require

HEADER = """# a comment
@problemName Tiny
@timeStamps false
@missing true
@univariate false
@dimensions 2
@equalLength true
@classLabel true up down
@data
"""


def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "tiny.ts"
    p.write_text(text)
    return p


def test_cases_channels_labels_and_rate(tmp_path: Path) -> None:
    p = _write(tmp_path, HEADER + "1,2,3:4,5,6:up\n\n0.5,0.25,0:1e3,2,-1:down\n")
    cases = ts.read_cases(p, rate_hz=10)
    assert [label for _, label in cases] == ["up", "down"]
    rec = cases[0][0]
    assert rec.channel_names == ("dim_0", "dim_1") and rec.rate_hz == 10.0
    np.testing.assert_array_equal(rec.data, [[1, 4], [2, 5], [3, 6]])
    np.testing.assert_array_equal(cases[1][0].data[:, 1], [1000, 2, -1])
    assert cases[1][0].meta == {"problem": "Tiny", "case": 1}
    assert ts.read_cases(p)[0][0].rate_hz == ts.DEFAULT_RATE_HZ  # the format has no clock


def test_missing_values_and_unlabelled_files(tmp_path: Path) -> None:
    p = _write(tmp_path, HEADER + "1,?,3:4,5,6:up\n")
    with pytest.raises(RecordingFileError, match="line 10.*NaN"):
        ts.read_cases(p)
    np.testing.assert_array_equal(ts.read_cases(p, nan="interpolate")[0][0].data[:, 0], [1, 2, 3])
    q = _write(tmp_path, "@dimensions 1\n@classLabel false\n@data\n1,2,3\n")
    (rec, label), = ts.read_cases(q)
    assert label == "" and rec.data.shape == (3, 1)


def test_time_stamped_cases(tmp_path: Path) -> None:
    text = "@timeStamps true\n@dimensions 2\n@classLabel true a\n@data\n(0,1),(0.5,2):(0,3),(0.5,4):a\n"
    (rec, label), = ts.read_cases(_write(tmp_path, text))
    np.testing.assert_array_equal(rec.times, [0.0, 0.5])
    np.testing.assert_array_equal(rec.data, [[1, 3], [2, 4]])


@pytest.mark.parametrize("body, message", [
    ("1,2,3:4,5:up\n", "different lengths"),
    ("1,2,3:up\n", "1 channels, but the file has 2"),
    ("1,2,3:4,5,6:sideways\n", "label 'sideways' is not one of"),
    ("1,x,3:4,5,6:up\n", "'x' is not a number"),
])
def test_bad_cases_name_the_line(tmp_path: Path, body: str, message: str) -> None:
    with pytest.raises(RecordingFileError, match=f"line 10: .*{message}"):
        ts.read_cases(_write(tmp_path, HEADER + body))


def test_a_file_without_data_is_an_error(tmp_path: Path) -> None:
    with pytest.raises(RecordingFileError, match="no @data"):
        ts.read_cases(_write(tmp_path, "@problemName x\n"))
    with pytest.raises(RecordingFileError, match="expected a @keyword"):
        ts.read_cases(_write(tmp_path, "1,2,3\n"))


def test_basic_motions() -> None:
    folder = require("BasicMotions")
    for side in ("TRAIN", "TEST"):
        cases = ts.read_cases(folder / f"BasicMotions_{side}.ts", rate_hz=10)
        assert len(cases) == 40
        assert all(r.data.shape == (100, 6) for r, _ in cases)
        labels = [label for _, label in cases]
        assert {labels.count(c) for c in set(labels)} == {10}
        assert set(labels) == {"Standing", "Running", "Walking", "Badminton"}
