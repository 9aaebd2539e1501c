"""pts.io.hugadb: HuGaDB text files and their activity segments, small written files and the
development recording."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pts.io import RecordingFileError, hugadb

try:
    from .dev_data import require
except ImportError:
    from dev_data import require

TEXT = """#Activity\tsitting standing_up sitting
#ActivityID\t5 7 5
#Date 10-26-17-47
acc_x\tgyro_x\tact
1\t10\t5
2\t20\t5
3\t30\t7
4\t40\t7
5\t50\t7
6\t60\t5
"""


def _write(tmp_path: Path, text: str = TEXT) -> Path:
    p = tmp_path / "HuGaDB_v2_various_99_00.txt"
    p.write_text(text)
    return p


def test_whole_recording_and_labels(tmp_path: Path) -> None:
    rec, act = hugadb.read_labelled(_write(tmp_path))
    assert rec.channel_names == ("acc_x", "gyro_x") and rec.rate_hz == pytest.approx(58.77, abs=0.01)
    np.testing.assert_array_equal(rec.data[:, 1], [10, 20, 30, 40, 50, 60])
    np.testing.assert_array_equal(act, [5, 5, 7, 7, 7, 5])
    assert act.dtype == np.int64
    assert hugadb.read_labelled(_write(tmp_path), rate_hz=50.0)[0].rate_hz == 50.0


def test_segments_are_runs_of_one_activity(tmp_path: Path) -> None:
    segs = hugadb.read_segments(_write(tmp_path))
    assert [(a, s, e) for _, a, s, e in segs] == [(5, 0, 2), (7, 2, 5), (5, 5, 6)]
    up = segs[1][0]
    np.testing.assert_array_equal(up.data[:, 0], [3, 4, 5])
    assert up.meta["activity"] == "standing_up"
    assert hugadb.segments(np.array([], dtype=np.int64)) == []


@pytest.mark.parametrize("text, message", [
    ("", "no header"),
    ("a\tb\n1\t2\n", "no 'act' column"),
    ("a\tact\n1\t5\n2\t5\t9\n", "line 3: 3 fields"),
    ("a\tact\n1\t5\nx\t5\n", "line 3: 'x' is not a number"),
    ("a\tact\n1\t5.5\n", "whole activity ids"),
])
def test_bad_files(tmp_path: Path, text: str, message: str) -> None:
    with pytest.raises(RecordingFileError, match=message):
        hugadb.read_labelled(_write(tmp_path, text))


def test_development_recording_has_four_cycles() -> None:
    path = require("HuGaDB/HuGaDB_v2_various_01_00.txt")
    rec, act = hugadb.read_labelled(path)
    assert rec.n_channels == 38 and len(rec) == act.size > 3000
    acts = [a for _, a, _, _ in hugadb.read_segments(path)]
    assert acts == [5, 7, 8, 6] * 4 + [5]
