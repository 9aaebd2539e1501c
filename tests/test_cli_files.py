"""`pts encode`, `pts compare`, `pts reference` on trial files: output, exit codes, progress."""

from __future__ import annotations

import csv
import io as stdio
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import pts
from pts import io
from pts.cli import main
from pts.demo import example_recordings, example_specs
from pts.recording import Recording

NAMES = ("fx [N]", "q", "imu", "gyro")  # file headers; channel names are fx, q, imu, gyro


@pytest.fixture(scope="module")
def trials(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    """Four trials as CSV (three noisy copies of one motion, one warped/rescaled copy)."""
    d = tmp_path_factory.mktemp("trials")
    recs = [example_recordings(s)[0] for s in range(3)] + [example_recordings(0)[1]]
    paths = []
    for i, x in enumerate(recs):
        rec = Recording(x, rate_hz=200.0, channel_names=("fx", "q", "imu", "gyro"), units=("N", "deg", "deg", "deg/s"))
        p = d / f"trial{i}.csv"
        io.save(rec, p)
        paths.append(p)
    return paths


@pytest.fixture(scope="module")
def specs_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    p = tmp_path_factory.mktemp("specs") / "sensors.toml"
    specs = [pts.SensorSpec(s.symbol, 10, 10, channel=c) for s, c in zip(example_specs(), ("fx", "q", "imu", "gyro"))]
    pts.save_specs(specs, p)
    return p


def test_encode_json_matches_the_library(trials: list[Path], specs_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["encode", *map(str, trials), "--specs", str(specs_file), "-q"]) == 0
    out = json.loads(capsys.readouterr().out)
    specs = pts.load_specs(specs_file)
    assert [s["symbol"] for s in out["specs"]] == list("ABCD")
    for t, path in zip(out["trials"], trials):
        rec = io.load(path)
        enc = pts.encode(rec, specs)
        assert t["trial"] == str(path) and t["pts"] == enc.string and t["n_samples"] == len(rec)
        assert [e["sample"] for e in t["events"]] == enc.event_times.tolist()
        assert [e["symbol"] for e in t["events"]] == list(enc.string)
        assert t["events"][0]["time_s"] == pytest.approx(enc.event_times[0] / 200.0)
        assert t["rate_hz"] == pytest.approx(200.0)


def test_encode_csv_to_a_file_and_default_specs(trials: list[Path], tmp_path: Path) -> None:
    out = tmp_path / "pts.csv"
    assert main(["encode", str(trials[0]), "--format", "csv", "-o", str(out)]) == 0
    rows = list(csv.DictReader(stdio.StringIO(out.read_text())))
    default = pts.presets.per_channel(["fx", "q", "imu", "gyro"])  # no --specs: one per channel, 0 1 2 3
    enc = pts.encode(io.load(trials[0]), default)
    assert rows[0]["pts"] == enc.string and int(rows[0]["n_events"]) == len(enc)
    assert set(rows[0]["pts"]) <= set("0123")
    assert len(rows[0]["event_times_s"].split()) == len(enc)


def test_progress_goes_to_stderr_and_quiet_silences_it(trials: list[Path], capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["encode", *map(str, trials)]) == 0
    cap = capsys.readouterr()
    assert "[4/4] read" in cap.err and "[4/4] encode" in cap.err and "[" not in cap.out[:1]
    json.loads(cap.out)  # stdout stays pure JSON
    assert main(["encode", *map(str, trials), "--quiet"]) == 0
    assert capsys.readouterr().err == ""


def test_compare_reports_pts_ed_tw(trials: list[Path], specs_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["compare", str(trials[0]), str(trials[3]), "--specs", str(specs_file), "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    ref, cur = io.load(trials[0]), io.load(trials[3])
    c = pts.compare_recordings(ref, cur, pts.load_specs(specs_file))
    assert got["similarity"] == {"pts": c.pts, "tw": c.tw, "ed": c.ed}
    # the paper's Fig. 2 situation: PTS forgives the timing and amplitude gaps, ED does not
    assert c.pts > c.tw > c.ed
    x = ref.data
    assert c.c_e == pytest.approx(1.0 / np.linalg.norm(x, axis=0).sum())
    assert c.ed == pytest.approx(pts.similarity_ed(x, cur.data, c_e=c.c_e))
    assert main(["compare", str(trials[0]), str(trials[0]), "--c-e", "2", "--c-t", "3"]) == 0
    text = capsys.readouterr().out
    assert "PTS  |LCS|/|o_r|  = 1.0000" in text and "g^T (eq. 10) = 1.0000" in text and "c_e = 2" in text


def test_reference_is_eq_1(trials: list[Path], specs_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["reference", *map(str, trials), "--specs", str(specs_file), "--json", "-q"]) == 0
    got = json.loads(capsys.readouterr().out)
    specs = pts.load_specs(specs_file)
    codes = [pts.encode(io.load(p), specs).codes for p in trials]
    idx, scores = pts.select_reference(codes)
    assert got["index"] == idx and got["reference"] == str(trials[idx])
    assert [t["score"] for t in got["trials"]] == scores.tolist()
    assert got["trials"][idx]["similarity"] == 1.0
    assert main(["reference", *map(str, trials), "--specs", str(specs_file), "-q"]) == 0
    table = capsys.readouterr().out
    assert table.startswith(f"reference (eq. 1): {trials[idx]}") and f"* {trials[idx]}" in table


def test_rate_option_resamples(trials: list[Path], capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["encode", str(trials[0]), "--rate", "100", "-q"]) == 0
    t = json.loads(capsys.readouterr().out)["trials"][0]
    assert t["n_samples"] == 200 and t["rate_hz"] == 100.0


def test_data_errors_exit_1(tmp_path: Path, trials: list[Path], capsys: pytest.CaptureFixture[str]) -> None:
    ragged = tmp_path / "ragged.csv"
    ragged.write_text("time,a\n0,1\n0.1\n")
    assert main(["encode", str(ragged)]) == 1
    err = capsys.readouterr().err
    assert err.startswith("pts encode: error:") and "ragged.csv: line 3: 1 fields" in err
    assert main(["encode", str(tmp_path / "absent.csv")]) == 1
    assert "No such file" in capsys.readouterr().err
    assert main(["encode", str(trials[0]), "--preset", "situp-sim"]) == 1  # the file lacks Table I channels
    assert "l_arm_ft_force_x" in capsys.readouterr().err
    bad = tmp_path / "bad.toml"
    bad.write_text("[[sensor]]\nsymbol='a'\n")
    assert main(["compare", str(trials[0]), str(trials[1]), "--specs", str(bad)]) == 1
    assert "missing ['n_r', 'n_c']" in capsys.readouterr().err
    uneven = tmp_path / "uneven.csv"
    uneven.write_text("time,a\n" + "".join(f"{t},{np.sin(t)}\n" for t in np.sort(np.random.default_rng(0).uniform(0, 9, 60))))
    assert main(["encode", str(uneven)]) == 1
    assert "not evenly spaced" in capsys.readouterr().err
    assert main(["encode", str(uneven), "--rate", "20", "-q"]) == 0
    capsys.readouterr()
    nan = tmp_path / "nan.csv"
    nan.write_text("time,a\n" + "".join(f"{k / 10},{'' if k == 5 else k}\n" for k in range(60)))
    assert main(["encode", str(nan)]) == 1
    assert "--nan interpolate" in capsys.readouterr().err
    assert main(["encode", str(nan), "--nan", "interpolate", "-q"]) == 0
    capsys.readouterr()
    slow = tmp_path / "slow.csv"
    io.save(Recording(np.zeros((80, 4)), rate_hz=50.0, channel_names=("fx", "q", "imu", "gyro")), slow)
    assert main(["reference", str(trials[0]), str(slow)]) == 1
    assert "different rates" in capsys.readouterr().err


def test_usage_errors_exit_2(trials: list[Path], capsys: pytest.CaptureFixture[str]) -> None:
    for argv in (["encode"], ["encode", str(trials[0]), "--format", "xml"],
                 ["encode", str(trials[0]), "--preset", "nope"], ["compare", str(trials[0])],
                 ["encode", str(trials[0]), "--specs", "a.toml", "--preset", "situp-sim"],
                 ["reference", str(trials[0]), "--nan", "drop"]):
        with pytest.raises(SystemExit) as e:
            main(argv)
        assert e.value.code == 2, argv
    capsys.readouterr()


def test_help_explains_units_defaults_and_exit_codes(capsys: pytest.CaptureFixture[str]) -> None:
    for cmd in ("encode", "compare", "reference", "plot", "plot-matrix", "tune"):
        with pytest.raises(SystemExit) as e:
            main([cmd, "--help"])
        assert e.value.code == 0
        text = " ".join(capsys.readouterr().out.split())
        for fragment in ("time in seconds", "count samples", "n_r = n_c = 10", "exit status: 0 ok, 1 data error", "2 usage error"):
            assert fragment in text, (cmd, fragment)


def test_console_script_in_a_subprocess(trials: list[Path], specs_file: Path) -> None:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(Path(pts.__file__).parent.parent), os.environ.get("PYTHONPATH", "")])}
    ok = subprocess.run([sys.executable, "-m", "pts.cli", "encode", str(trials[0]), "--specs", str(specs_file), "--format", "csv"],
                        capture_output=True, text=True, env=env)
    assert ok.returncode == 0, ok.stderr
    assert next(csv.DictReader(stdio.StringIO(ok.stdout)))["pts"] == pts.encode(io.load(trials[0]), pts.load_specs(specs_file)).string
    bad = subprocess.run([sys.executable, "-m", "pts.cli", "compare", str(trials[0]), "missing.csv"],
                         capture_output=True, text=True, env=env)
    assert bad.returncode == 1 and "pts compare: error: missing.csv" in bad.stderr
    usage = subprocess.run([sys.executable, "-m", "pts.cli", "reference"], capture_output=True, text=True, env=env)
    assert usage.returncode == 2 and "required" in usage.stderr


def test_a_commands_file_errors_name_its_flags_not_the_readers_keywords(tmp_path: Path,
                                                                        capsys: pytest.CaptureFixture[str]) -> None:
    np.savetxt(tmp_path / "plain.csv", np.arange(30.0).reshape(10, 3), delimiter=",")  # no header, no time
    assert main(["encode", str(tmp_path / "plain.csv"), "--preset", "situp-sim", "-q"]) == 1
    err = capsys.readouterr().err
    assert "pass --time-column or --input-rate" in err and "time_column=" not in err and "rate_hz=" not in err
    with pytest.raises(io.RecordingFileError, match="pass time_column= or rate_hz="):  # the library's own words
        io.load(tmp_path / "plain.csv")
