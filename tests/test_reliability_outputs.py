"""Nothing lost (issue 23, items 2, 3, 10, 11): outputs never overwrite inputs, a results folder
refuses other parameters unless --force, run files are written under unique names and a damaged
one is run again, a torn units.jsonl line loses nothing, and bad options are one-line errors."""

from __future__ import annotations

import json
import shutil
import threading
from pathlib import Path

import numpy as np
import pytest

import pts
from pts import io
from pts.cli import main
from pts.demo import example_recordings
from pts.experiments import run_situp
from pts.experiments.folder import FolderBusy, ParamsMismatch, locked
from pts.experiments.situp.experiment import SitUpParams
from pts.experiments.store import RunStore
from pts.experiments.sweep.table import UnitLog
from pts.learn import RunConfig
from pts.recording import Recording

TINY = SitUpParams(runs=1, seed=0, n_demos=2, run=RunConfig(max_episodes=4, n_consecutive=1))


@pytest.fixture(scope="module")
def trials(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    d = tmp_path_factory.mktemp("trials")
    paths = []
    for i in range(2):
        rec = Recording(example_recordings(i)[0], rate_hz=200.0, channel_names=("fx", "q", "imu", "gyro"))
        paths.append(d / f"t{i}.csv")
        io.save(rec, paths[-1])
    return paths


@pytest.mark.parametrize("command", ["encode", "reference", "subgoals", "tune"])
def test_an_output_that_is_an_input_is_refused(command: str, trials: list[Path], tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    a = str(shutil.copy(trials[0], tmp_path / "a.csv"))
    before = Path(a).read_bytes()
    alias = str(tmp_path / "." / "a.csv")  # the same file under another name
    with pytest.raises(SystemExit) as info:
        main([command, a, str(trials[1]), "-q", "-o", alias])
    assert info.value.code == 2 and Path(a).read_bytes() == before
    err = capsys.readouterr().err
    assert err.startswith(f"pts {command}: error: the output {alias} is also an input")


def test_encode_refuses_to_write_over_its_specs(trials: list[Path], tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    specs = tmp_path / "s.toml"
    pts.save_specs([pts.SensorSpec("A", 10, 10, channel="fx")], specs)
    before = specs.read_bytes()
    with pytest.raises(SystemExit) as info:
        main(["encode", str(trials[0]), "--specs", str(specs), "-o", str(specs), "-q"])
    assert info.value.code == 2 and specs.read_bytes() == before
    assert "is also an input" in capsys.readouterr().err


def test_a_results_folder_refuses_other_parameters_unless_forced(tmp_path: Path) -> None:
    run_situp(tmp_path, TINY, workers=1, progress=lambda m: None)
    assert json.loads((tmp_path / "params.json").read_text())["learning runs"]["params"]["seed"] == 0
    report = (tmp_path / "report.md").read_text()
    other = SitUpParams(runs=1, seed=1, n_demos=2, run=TINY.run)
    with pytest.raises(ParamsMismatch, match=r"params\.seed 0 -> 1.*--force"):
        run_situp(tmp_path, other, workers=1, progress=lambda m: None)
    assert (tmp_path / "report.md").read_text() == report  # untouched
    msgs: list[str] = []
    run_situp(tmp_path, TINY, workers=1, progress=msgs.append)  # the same parameters still resume
    assert any("resuming: 4 of 4" in m for m in msgs)
    (tmp_path / "runs" / "none-07.json").write_text("{}")  # a stale run of a bigger experiment
    run_situp(tmp_path, other, workers=1, progress=lambda m: None, force=True)
    assert sorted(p.name for p in (tmp_path / "runs").glob("*.json")) == [
        "ED-00.json", "PTS-00.json", "TW-00.json", "none-00.json"]
    assert json.loads((tmp_path / "results.json").read_text())["params"]["seed"] == 1


def test_the_command_says_why_a_rerun_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "params.json").write_text(json.dumps({"learning runs": {"task": "situp", "format": 2,
                                                                       "params": {"seed": 5}}}))
    assert main(["experiment", "situp", "--quick", "--seed", "1", "--out", str(tmp_path), "--workers", "1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("pts experiment situp: error: ") and "--force" in err and "Traceback" not in err


def test_a_sweep_folder_refuses_other_demonstrations(tmp_path: Path) -> None:
    from pts.experiments.sweep.experiment import run_sweep
    from pts.experiments.sweep.params import make_grid

    grid = make_grid(["n_consecutive=1", "max_episodes=2", "seed=0"])
    run_sweep(tmp_path, grid, n_demos=2, progress=lambda m: None)
    with pytest.raises(ParamsMismatch, match="demo_seed 0 -> 1"):
        run_sweep(tmp_path, grid, n_demos=2, demo_seed=1, progress=lambda m: None)
    run_sweep(tmp_path, grid, n_demos=2, demo_seed=1, progress=lambda m: None, force=True)
    assert len((tmp_path / "units.jsonl").read_text().splitlines()) == 1


def test_a_damaged_run_file_is_reported_and_run_again(tmp_path: Path) -> None:
    run_situp(tmp_path, TINY, workers=1, progress=lambda m: None)
    (tmp_path / "runs" / "PTS-00.json").write_bytes(b"\xff\xfe[")  # binary garbage
    (tmp_path / "runs" / "ED-00.npz").write_bytes(b"PK\x03\x04torn")  # a torn archive
    warned: list[str] = []
    store = RunStore(tmp_path, warn=warned.append)
    assert store.load("PTS", 0, "any") is None
    msgs: list[str] = []
    res = run_situp(tmp_path, TINY, workers=1, progress=msgs.append)
    assert any("resuming: 2 of 4" in m for m in msgs)  # PTS and ED ran again
    assert all(len(v) == 1 for v in res["runs"].values())
    assert warned and "damaged" in warned[0] and "PTS-00.json" in warned[0]


def test_two_writers_of_one_run_store_never_fail(tmp_path: Path) -> None:
    store = RunStore(tmp_path)
    errors: list[BaseException] = []

    def save(k: int) -> None:
        for i in range(40):
            try:
                store.save("PTS", 0, {"key": "k", "writer": k, "i": i}, [np.full((3, 2), float(i))])
            except BaseException as e:  # noqa: BLE001 - every failure counts
                errors.append(e)

    threads = [threading.Thread(target=save, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert store.load("PTS", 0, "k") is not None
    assert [p.name for p in store.files()] == ["PTS-00.json", "PTS-00.npz"]  # no temporary file left


def test_a_folder_has_one_writer_at_a_time(tmp_path: Path) -> None:
    with locked(tmp_path):
        import subprocess
        import sys

        code = ("import sys; from pts.experiments.folder import locked\n"
                f"try:\n    with locked({str(tmp_path)!r}): pass\n"
                "except Exception as e:\n    print(type(e).__name__, e); sys.exit(3)")
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           env={**__import__("os").environ, "PYTHONPATH": str(Path(pts.__file__).parents[1])})
        assert r.returncode == 3 and r.stdout.startswith("FolderBusy") and "pid" in r.stdout
    with locked(tmp_path):  # released
        pass
    assert FolderBusy.__mro__[1] is RuntimeError


def test_a_torn_last_line_of_units_jsonl_does_not_swallow_the_next(tmp_path: Path) -> None:
    log = UnitLog(tmp_path)
    log.append({"key": "a", "v": 1})
    with open(log.path, "a") as fh:
        fh.write('{"key": "b", "v"')  # a crash in the middle of a line
    log.append({"key": "c", "v": 3})
    assert sorted(log.load()) == ["a", "c"]


@pytest.mark.parametrize("argv, msg", [
    (["experiment", "situp", "--seed", "-1"], "argument --seed: must be >= 0, got -1"),
    (["experiment", "rar", "--seed", "-1"], "argument --seed: must be >= 0, got -1"),
    (["sweep", "situp", "--demo-seed", "-1"], "argument --demo-seed: must be >= 0"),
    (["demo", "--seed", "-1"], "argument --seed: must be >= 0"),
])
def test_a_negative_seed_is_a_usage_error(argv: list[str], msg: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2 and msg in capsys.readouterr().err


@pytest.mark.parametrize("command", [["experiment", "situp"], ["experiment", "rar"], ["sweep", "situp"]])
def test_an_output_folder_that_cannot_be_made_is_a_usage_error(command: list[str], tmp_path: Path,
                                                               capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "file").write_text("")
    with pytest.raises(SystemExit) as info:
        main([*command, "--out", str(tmp_path / "file" / "out")])
    assert info.value.code == 2
    assert capsys.readouterr().err.startswith(f"pts {' '.join(command)}: error: --out ")


def test_an_output_file_in_a_missing_folder_is_named_in_the_error(trials: list[Path], tmp_path: Path,
                                                                  capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "no-such-folder" / "pts.json"
    assert main(["encode", str(trials[0]), "-q", "-o", str(out)]) == 1
    assert capsys.readouterr().err == f"pts encode: error: {out}: No such file or directory\n"


def test_a_rate_too_high_is_an_error_not_a_memory_error(trials: list[Path], capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["encode", str(trials[0]), "--rate", "1e9", "-q"]) == 1
    assert "choose a lower rate" in capsys.readouterr().err


def test_find_transitions_says_w_must_be_at_least_one() -> None:
    with pytest.raises(ValueError, match="w must be >= 1, got -3"):
        pts.find_transitions(np.ones(10), w=-3)
