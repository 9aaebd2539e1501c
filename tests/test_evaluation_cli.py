"""``pts evaluate MANIFEST``: the table, the JSON, the options and one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import pts
from pts.cli import main

METHODS = "pts_paper,ed,dtw"


def _collection(tmp_path: Path, *, split: bool = False, condition: bool = False, rate: bool = True) -> Path:
    """Rises and falls (channel a) with noise (channel b), 3 subjects × 2 × 2, under data/."""
    rng = np.random.default_rng(1)
    (tmp_path / "data").mkdir()
    head = "path,label,group" + (",split" if split else "") + (",condition" if condition else "")
    rows = [head]
    t = np.arange(80) / 20.0
    for g in range(3):
        for label, sign in (("rise", 1), ("fall", -1)):
            for k in range(2):
                x = np.column_stack([np.tanh(sign * 3 * (t - 2 - 0.1 * g)), 0.1 * rng.normal(size=80)])
                rec = pts.Recording(x + 0.02 * rng.normal(size=x.shape), rate_hz=20.0 if rate else None,
                                    time=None if rate else t, channel_names=("a", "b"))
                name = f"data/s{g}_{label}_{k}.csv"
                pts.io.save(rec, tmp_path / name)
                row = f"{name},{label},s{g}"
                row += f",{'train' if g < 2 else 'test'}" if split else ""
                row += f",{'TS' if k == 0 else 'SS'}" if condition else ""
                rows.append(row)
    p = tmp_path / "manifest.csv"
    p.write_text("\n".join(rows) + "\n")
    return p


def test_table_and_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    m = _collection(tmp_path, condition=True)
    out = tmp_path / "result.json"
    assert main(["evaluate", str(m), "--methods", METHODS, "--json", str(out)]) == 0
    cap = capsys.readouterr()
    lines = cap.out.splitlines()
    assert lines[0].split()[:3] == ["logo,", "12", "recordings"] and lines[0].split()[-3:] == METHODS.split(",")
    assert any(line.startswith("inside boundary: SS") for line in lines)
    assert "ed: compare" in cap.err  # progress on stderr, not in the table
    res = json.loads(out.read_text())
    assert list(res) == ["protocol", "n_recordings", "methods"]
    assert res["protocol"] == "logo" and res["n_recordings"] == 12 and list(res["methods"]) == METHODS.split(",")
    for metrics in res["methods"].values():
        assert set(metrics) == {"ref_accuracy", "nn_accuracy", "auc", "boundary_inside",
                                "seconds_per_comparison", "seconds_per_encoding"}
        assert set(metrics["boundary_inside"]) == {"SS", "TS"}
    assert res["methods"]["dtw"]["nn_accuracy"] == 1.0 and res["methods"]["dtw"]["auc"] > 0.9


def test_split_protocol_channels_jobs_and_quiet(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    m = _collection(tmp_path, split=True)
    assert main(["evaluate", str(m), "--methods", "ed", "--json", "-", "--channels", "a", "-q", "--jobs", "2"]) == 0
    cap = capsys.readouterr()
    assert cap.err == ""
    res = json.loads(cap.out[cap.out.index("{"):])
    assert res["protocol"] == "split"  # the default with a split column
    assert res["methods"]["ed"]["ref_accuracy"] == 1.0
    assert main(["evaluate", str(m), "--methods", "ed", "--protocol", "logo", "-q"]) == 0
    assert capsys.readouterr().out.startswith("logo,")


def test_rate_for_files_without_a_clock(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    m = _collection(tmp_path)
    for f in (tmp_path / "data").iterdir():  # drop the time column and the rate comment
        lines = f.read_text().splitlines()
        f.write_text("\n".join(",".join(line.split(",")[1:]) for line in lines if not line.startswith("#")) + "\n")
    assert main(["evaluate", str(m), "--methods", "ed", "-q"]) == 1
    assert "no time column" in capsys.readouterr().err
    assert main(["evaluate", str(m), "--methods", "ed", "-q", "--rate", "20"]) == 0


def _error(capsys: pytest.CaptureFixture[str], argv: list[str], code: int) -> str:
    assert main(argv) == code
    err = capsys.readouterr().err.strip()
    assert err.startswith("pts evaluate: error: ") and "\n" not in err and "Traceback" not in err
    return err


def test_usage_errors_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    m = str(_collection(tmp_path))
    assert "unknown method 'nope'" in _error(capsys, ["evaluate", m, "--methods", "ed,nope"], 2)
    assert "No such file" in _error(capsys, ["evaluate", str(tmp_path / "none.csv"), "--methods", "ed"], 2)
    assert "needs a split column" in _error(capsys, ["evaluate", m, "--methods", "ed", "--protocol", "split"], 2)
    assert "--jobs must be >= 1" in _error(capsys, ["evaluate", m, "--methods", "ed", "--jobs", "0"], 2)
    bad = tmp_path / "bad.csv"
    bad.write_text("file,label\nx.csv,a\n")
    assert "lacks ['path', 'group']" in _error(capsys, ["evaluate", str(bad), "--methods", "ed"], 2)
    bad.write_text("path,label,group\nx.csv,,g\n")
    assert "line 2: empty label" in _error(capsys, ["evaluate", str(bad), "--methods", "ed"], 2)
    bad.write_text("path,label,group,split\nx.csv,a,g,dev\n")
    assert "split must be train or test" in _error(capsys, ["evaluate", str(bad), "--methods", "ed"], 2)
    one = tmp_path / "one.csv"
    one.write_text("path,label,group\ndata/s0_rise_0.csv,rise,s0\ndata/s0_fall_0.csv,fall,s0\n")
    assert "at least two groups" in _error(capsys, ["evaluate", str(one), "--methods", "ed", "-q"], 2)


def test_data_errors_exit_1(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    m = _collection(tmp_path)
    (tmp_path / "data" / "s0_rise_0.csv").unlink()
    assert "s0_rise_0.csv" in _error(capsys, ["evaluate", str(m), "--methods", "ed", "-q"], 1)
    m2 = tmp_path / "m2.csv"
    m2.write_text("path,label,group\ndata/s0_rise_1.csv,rise,s0\ndata/s1_fall_0.csv,fall,s1\n")
    assert "missing channels ['zz']" in _error(capsys, ["evaluate", str(m2), "--methods", "ed", "--channels", "zz"], 1)


def test_help_lists_the_command(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["evaluate", "--help"])
    out = capsys.readouterr().out
    assert "MANIFEST" in out and "--methods" in out and "path,label,group" in out
