"""`pts sim -h`, `pts sim export --format yarp`, and no traceback when stdout's reader goes away."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import pts
from pts.cli import main

ENV = {**os.environ, "PYTHONPATH": str(Path(pts.__file__).parents[1])}


def test_sim_help_works(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as e:
        main(["sim", "-h"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    assert "export" in out and "bench" in out


def test_unknown_options_are_still_usage_errors(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as e:
        main(["demo", "--bogus"])
    assert e.value.code == 2 and "unrecognized arguments: --bogus" in capsys.readouterr().err


def test_sim_export_yarp_reads_back_to_the_same_pts(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sim", "export", "situp", "--format", "yarp", "--out", str(tmp_path / "dump")]) == 0
    assert capsys.readouterr().out.strip() == str(tmp_path / "dump")
    back = pts.io.yarp.load_icub(tmp_path / "dump", task="situp")
    rec = pts.sim.demonstrate("situp", n=1)[0]
    specs = pts.presets.table_i("situp", "sim")
    assert pts.encode(back, specs).string == pts.encode(rec, specs, channel_names=rec.channel_names).string


def test_a_closed_pipe_ends_quietly() -> None:
    with subprocess.Popen([sys.executable, "-m", "pts.cli", "demo"], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, env=ENV) as proc:
        assert proc.stdout is not None and proc.stderr is not None
        proc.stdout.close()  # the reader is gone before the command writes a byte
        err = proc.stderr.read().decode()
        assert proc.wait(timeout=120) == 1
    assert "Traceback" not in err and "BrokenPipeError" not in err, err
