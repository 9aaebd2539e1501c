"""The ``pts detect`` command."""

from __future__ import annotations

import json

import numpy as np

import pts
from pts.cli import main


def write(tmp_path):
    rng = np.random.default_rng(0)
    x = rng.normal(size=(900, 2))
    x[450:, 0] += 3.0
    rec = pts.Recording(x, rate_hz=100.0, channel_names=("hip", "knee"))
    path = tmp_path / "trial.csv"
    pts.io.save(rec, path)
    return path


def test_text_json_csv_and_plot(tmp_path, capsys):
    path = write(tmp_path)
    assert main(["detect", str(path)]) == 0
    out = capsys.readouterr().out
    assert "1 change points" in out and "hip" in out
    assert main(["detect", str(path), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    (cp,) = doc["change_points"]
    assert abs(cp["sample"] - 450) <= 3 and abs(cp["time_s"] - 4.5) <= 0.03 and cp["channels"] == ["hip"]
    assert doc["per_channel"]["knee"] == []
    assert main(["detect", str(path), "--csv", "--channels", "knee"]) == 0
    assert capsys.readouterr().out == "sample,time_s,channels\n"
    png = tmp_path / "fig.png"
    assert main(["detect", str(path), "--plot", str(png), "-o", str(tmp_path / "o.txt")]) == 0
    assert png.stat().st_size > 1000 and "change points" in (tmp_path / "o.txt").read_text()


def test_bad_file_is_a_one_line_error(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("a,b\n1,x\n")
    assert main(["detect", str(bad)]) == 1
    err = capsys.readouterr().err
    assert err.startswith("pts detect: error:") and "Traceback" not in err
    assert main(["detect", str(tmp_path / "missing.csv")]) == 1
