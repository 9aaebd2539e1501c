"""The `pts` command: the README's main job runs and reports what it promises."""

from __future__ import annotations

import subprocess
import sys

import pytest

import pts
from pts.cli import main
from pts.demo import example_recordings, run_demo


def test_demo_prints_change_points_pts_and_three_similarities(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["demo"]) == 0
    out = capsys.readouterr().out
    for fragment in ("change points", "PTS reference:", "PTS copy:", "PTS  |LCS|/|o_r|", "TW   g^T", "ED   g^E"):
        assert fragment in out


def test_demo_result_is_consistent_with_the_library() -> None:
    r = run_demo(seed=3)
    assert r.sim_pts == pytest.approx(pts.similarity_pts(r.enc_reference.codes, r.enc_copy.codes))
    assert r.sim_ed_self == pytest.approx(1.0) and r.sim_tw_self == pytest.approx(1.0)
    # The warped, rescaled copy keeps most phase transitions in order; ED and TW do not forgive
    # the amplitude gap (the paper's Fig. 2 situation).
    assert len(r.enc_reference) >= 4
    assert r.sim_pts > r.sim_tw > r.sim_ed


def test_demo_is_reproducible_per_seed() -> None:
    a, _ = example_recordings(1)
    b, _ = example_recordings(1)
    c, _ = example_recordings(2)
    assert (a == b).all() and not (a == c).all()


def test_console_script_and_usage_errors() -> None:
    done = subprocess.run([sys.executable, "-m", "pts.cli", "--version"], capture_output=True, text=True)
    assert done.returncode == 0 and pts.__version__ in done.stdout
    bad = subprocess.run([sys.executable, "-m", "pts.cli", "demo", "--seed", "x"], capture_output=True, text=True)
    assert bad.returncode == 2 and "invalid int" in bad.stderr
    assert main([]) == 2


def test_every_output_option_is_spelled_o_and_out() -> None:
    import argparse

    from pts.cli import build_parser

    def parsers(p: argparse.ArgumentParser, path: str = "pts"):
        yield path, p
        for a in p._actions:
            if isinstance(a, argparse._SubParsersAction):
                for name, sub in a.choices.items():
                    yield from parsers(sub, f"{path} {name}")

    seen = 0
    for path, p in parsers(build_parser()):
        for a in p._actions:
            names = set(a.option_strings)
            if names & {"--out", "--output", "-o"}:
                seen += 1
                assert {"-o", "--out"} <= names, (path, sorted(names))
    assert seen >= 12


def test_the_command_ignores_ctrl_c_once_main_has_returned(monkeypatch: pytest.MonkeyPatch) -> None:
    """After main() has chosen the exit status, a Ctrl-C in the interpreter's teardown (where
    Python restores SIGINT's default action) must not kill the process by SIGINT instead."""
    import signal

    import pts.cli

    monkeypatch.setattr(pts.cli, "main", lambda: 130)
    before = signal.getsignal(signal.SIGINT)
    try:
        with pytest.raises(SystemExit) as e:
            pts.cli.run()
        assert e.value.code == 130 and signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, before)


def test_quiet_silences_the_progress_of_every_command(tmp_path, capsys: pytest.CaptureFixture[str]) -> None:
    """``pts -q COMMAND`` and ``COMMAND -q``: no progress lines on stderr; the results still come."""
    from pts.cli import build_parser

    parser = build_parser()
    for argv in (["experiment", "situp"], ["experiment", "walk"], ["experiment", "rar"], ["sweep", "situp"],
                 ["encode", "x.csv"], ["compare", "a.csv", "b.csv"], ["evaluate", "m.csv"]):
        assert parser.parse_args([*argv, "-q"]).quiet and parser.parse_args(["-q", *argv]).global_quiet, argv
    sweep = ["sweep", "situp", "--param", "seed=0..1", "--param", "max_episodes=5", "--n-demos", "2",
             "--workers", "1"]
    assert main([*sweep, "-o", str(tmp_path / "loud")]) == 0
    assert "demonstration phase" in capsys.readouterr().err
    for k, argv in enumerate((["-q", *sweep], [*sweep, "-q"])):
        assert main([*argv, "-o", str(tmp_path / f"quiet{k}")]) == 0
        assert capsys.readouterr().err == "" and (tmp_path / f"quiet{k}" / "sweep.csv").is_file()
