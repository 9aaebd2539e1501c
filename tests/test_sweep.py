"""Sweeps: parameter specs, the grid, one table per sweep, resume, interruption, the command."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from pts.cli import main
from pts.execution import LocalBackend
from pts.experiments import figures
from pts.experiments.sweep.experiment import run_sweep, units_of
from pts.experiments.sweep.params import ParamError, make_grid, parse_spec
from pts.experiments.sweep.units import SweepUnit, resolve

# 2 points x 2 rewards x 2 seeds, runs of at most 4 episodes converging on the first success.
TINY_SPECS = ["epsilon=0.3,0.6", "n_consecutive=1", "max_episodes=4", "seed=0..1"]
TINY_REWARDS = ["PTS", "none"]


def table(out: Path) -> list[dict[str, str]]:
    """sweep.csv without the wall time (the one column that depends on the machine)."""
    with open(out / "sweep.csv", newline="") as fh:
        return [{k: v for k, v in row.items() if k != "wall_s"} for row in csv.DictReader(fh)]


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict, list[str]]:
    out = tmp_path_factory.mktemp("sweep")
    msgs: list[str] = []
    meta = run_sweep(out, make_grid(TINY_SPECS, rewards=TINY_REWARDS), n_demos=2, backend=LocalBackend(1),
                     progress=msgs.append)
    return out, meta, msgs


def test_specs_parse_lists_ranges_and_aliases() -> None:
    assert parse_spec("seed=0..3") == ("seed", (0, 1, 2, 3))
    assert parse_spec("seed=0..6:3,10") == ("seed", (0, 3, 6, 10))
    assert parse_spec("gamma=0.8,0.9") == ("discount", (0.8, 0.9))
    assert parse_spec("reward=pts,None") == ("reward", ("PTS", "none"))
    assert parse_spec("n_r.4=5,10") == ("n_r.4", (5, 10))
    assert parse_spec("c_e=0.01") == ("c_e", (0.01,))


@pytest.mark.parametrize("spec, msg", [
    ("epsilon", "write NAME=VALUES"),
    ("=0.3", "write NAME=VALUES"),
    ("epsilon=", "empty value"),
    ("epsilon=0.3,,0.5", "empty value"),
    ("epsilon=0.1..0.5", "ranges A..B are for integer parameters"),
    ("seed=5..1", "is empty"),
    ("seed=1...4", "not a range"),
    ("seed=a", "'a' is not an integer"),
    ("epsilon=1.5", "out of range"),
    ("epsilon=nan", "not a finite number"),
    ("seed=-1", "out of range"),
    ("c_e=0", "out of range"),
    ("temperature=1", "unknown parameter 'temperature'"),
    ("reward=PTS,XYZ", "'XYZ' is not one of none, PTS, ED, TW"),
    ("seed=1,2,1", "values repeated: 1"),
])
def test_bad_specs_are_clear_errors(spec: str, msg: str) -> None:
    with pytest.raises(ParamError, match=msg):
        parse_spec(spec)


def test_grid_checks_across_specs() -> None:
    with pytest.raises(ParamError, match="given twice"):
        make_grid(["epsilon=0.3", "eps=0.5"])
    with pytest.raises(ParamError, match="not both"):
        make_grid(["reward=PTS"], rewards=["none"])
    with pytest.raises(ParamError, match="max_episodes=2 < n_consecutive=3"):
        make_grid(["max_episodes=2,10"])
    g = make_grid(["epsilon=0.3,0.5", "seed=0..2"], rewards=["PTS", "none"])
    assert g.names == ("epsilon",) and g.rewards == ("PTS", "none") and g.seeds == (0, 1, 2)
    assert len(g) == 12 and len(units_of(g)) == 12
    d = make_grid([])
    assert d.rewards == ("PTS",) and d.seeds == tuple(range(10)) and len(d) == 10


def test_a_unit_resolves_to_the_learning_constants() -> None:
    r = resolve(SweepUnit((("epsilon", 0.3), ("max_episodes", 7), ("n_r.4", 12), ("reward", "none")), 5))
    assert (r.q.epsilon, r.q.alpha, r.run.max_episodes, r.run.n_consecutive) == (0.3, 0.25, 7, 3)
    assert r.reward == "none" and r.seed == 5 and r.rsst == (("4", "n_r", 12),)


def test_tiny_sweep_writes_one_row_per_unit(tiny: tuple[Path, dict, list[str]]) -> None:
    out, meta, msgs = tiny
    rows = table(out)
    assert list(rows[0]) == ["epsilon", "n_consecutive", "max_episodes", "reward", "seed", "converged",
                             "speed", "episodes"]
    assert [(r["epsilon"], r["reward"], r["seed"]) for r in rows] == [
        (e, w, s) for e in ("0.3", "0.6") for w in TINY_REWARDS for s in ("0", "1")]
    assert all(1 <= int(r["episodes"]) <= 4 for r in rows)
    assert all((r["speed"] == r["episodes"]) == (r["converged"] == "True") for r in rows)
    assert meta["units"] == meta["finished"] == 8 and meta["failed"] == []
    assert any(m.startswith("[   8/8]") for m in msgs)
    with open(out / "summary.csv", newline="") as fh:
        summary = list(csv.DictReader(fh))
    assert len(summary) == 4 and all(s["seeds"] == "2" for s in summary)
    assert len((out / "units.jsonl").read_text().splitlines()) == 8
    if figures.available():
        assert (out / "sweep.png").stat().st_size > 1000
    try:
        import pyarrow.parquet as pq
    except ImportError:
        return
    t = pq.read_table(out / "sweep.parquet").to_pylist()
    assert [(r["epsilon"], r["reward"], r["seed"], r["episodes"]) for r in t] == [
        (float(r["epsilon"]), r["reward"], int(r["seed"]), int(r["episodes"])) for r in rows]


def test_a_unit_is_the_experiments_learning_run(tiny: tuple[Path, dict, list[str]]) -> None:
    # The same run through runs.execute (the sit-up experiment's path) gives the same row.
    import dataclasses

    from pts.experiments.demonstration import demonstration_phase
    from pts.experiments.runs import Job, execute

    r = resolve(SweepUnit((("epsilon", 0.6), ("n_consecutive", 1), ("max_episodes", 4), ("reward", "PTS")), 1))
    demo = demonstration_phase(2, 0)
    ((_, summary, _),) = list(execute([Job("PTS", 0, 1)], demo, r.q, r.run, 1))
    row = next(x for x in table(tiny[0]) if (x["epsilon"], x["reward"], x["seed"]) == ("0.6", "PTS", "1"))
    assert (row["episodes"], row["converged"]) == (str(summary["episodes"]), str(summary["converged"]))
    assert dataclasses.asdict(r.q)["epsilon"] == 0.6


def test_two_workers_give_the_same_table(tiny: tuple[Path, dict, list[str]], tmp_path: Path) -> None:
    run_sweep(tmp_path, make_grid(TINY_SPECS, rewards=TINY_REWARDS), n_demos=2, backend=LocalBackend(2),
              progress=lambda m: None)
    assert table(tmp_path) == table(tiny[0])


def test_rerun_resumes_and_a_grown_grid_runs_only_the_new_units(tiny: tuple[Path, dict, list[str]],
                                                                 tmp_path: Path) -> None:
    import shutil

    out = shutil.copytree(tiny[0], tmp_path / "copy")
    msgs: list[str] = []
    run_sweep(out, make_grid(TINY_SPECS, rewards=TINY_REWARDS), n_demos=2, progress=msgs.append)
    assert any("resuming: 8 already finished" in m for m in msgs)
    assert not any(m.startswith("[") for m in msgs)  # nothing ran
    assert table(out) == table(tiny[0])
    msgs.clear()
    grown = [s if not s.startswith("seed") else "seed=0..2" for s in TINY_SPECS]
    run_sweep(out, make_grid(grown, rewards=TINY_REWARDS), n_demos=2, progress=msgs.append)
    assert sum(m.startswith("[") for m in msgs) == 4  # seed 2 of the 4 points
    assert len(table(out)) == 12


def test_an_interrupted_sweep_keeps_finished_units(tmp_path: Path) -> None:
    grid = make_grid(["n_consecutive=1", "max_episodes=3", "seed=0..3"])

    def stop_after_two(msg: str) -> None:
        if msg.startswith("[   2/4]"):
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(tmp_path, grid, n_demos=2, backend=LocalBackend(1), progress=stop_after_two)
    lines = [json.loads(x) for x in (tmp_path / "units.jsonl").read_text().splitlines()]
    assert [x["seed"] for x in lines] == [0, 1]
    msgs: list[str] = []
    run_sweep(tmp_path, grid, n_demos=2, progress=msgs.append)
    assert any("resuming: 2 already finished" in m for m in msgs) and len(table(tmp_path)) == 4


def test_an_unknown_sensor_symbol_is_rejected_before_any_run(tmp_path: Path) -> None:
    with pytest.raises(ParamError, match="no sensor has symbol 'Z'"):
        run_sweep(tmp_path, make_grid(["n_r.Z=5", "seed=0"]), n_demos=2, progress=lambda m: None)
    assert not (tmp_path / "units.jsonl").exists()


@pytest.mark.parametrize("argv, msg", [
    (["--param", "seed=0..x"], "seed: '0..x' is not a range"),
    (["--param", "epsilon=0.1..0.9"], "ranges A..B are for integer parameters"),
    (["--param", "frobnicate=1"], "unknown parameter 'frobnicate'"),
    (["--param", "epsilon=0.3", "--param", "epsilon=0.5"], "given twice"),
    (["--reward", "PTS,bogus"], "'bogus' is not one of"),
    (["--n-demos", "0"], "--n-demos must be >= 1"),
    (["--address", "auto"], "--address needs --backend ray"),
    (["--decisions", "30"], "--decisions must be in 2"),
])
def test_the_command_rejects_bad_usage_with_exit_2(argv: list[str], msg: str, tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(["sweep", "situp", "--out", str(tmp_path / "o"), *argv])
    assert info.value.code == 2
    assert msg in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_the_command_runs_a_sweep(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["sweep", "situp", "--out", str(tmp_path), "--n-demos", "2", "--workers", "1",
            "--param", "n_consecutive=1", "--param", "max_episodes=3", "--param", "seed=0..1", "--reward", "none"]
    assert main(argv) == 0
    err = capsys.readouterr().err
    assert "[   2/2] n_consecutive=1 max_episodes=3 reward=none seed=1" in err and "table:" in err
    assert len(table(tmp_path)) == 2


def test_the_command_sweeps_the_fine_sit_up_with_potential_shaping(tmp_path: Path) -> None:
    argv = ["sweep", "situp", "--out", str(tmp_path), "--n-demos", "2", "--workers", "1", "--decisions", "3",
            "--shaping", "potential", "--param", "n_consecutive=1", "--param", "epsilon=0.2,0.4",
            "--param", "seed=0", "--reward", "MLCS"]
    assert main(argv) == 0
    meta = json.loads((tmp_path / "sweep.json").read_text())
    assert meta["decisions"] == 3 and meta["shaping"] == "potential" and "variant" not in meta
    rows = table(tmp_path)
    assert len(rows) == 2 and {r["epsilon"] for r in rows} == {"0.2", "0.4"}
    # The fine sit-up's run limit (200) applies where the grid does not set max_episodes.
    assert all(int(r["episodes"]) <= 200 for r in rows)


def test_rsst_windows_of_one_sensor_reencode_the_demonstrations() -> None:
    from pts.experiments.demonstration import demonstration_phase
    from pts.experiments.sweep.units import with_rsst

    demo = demonstration_phase(2, 0)
    sym = demo.specs[0].symbol
    other = with_rsst(demo, ((sym, "n_r", demo.specs[0].n_r + 7), (sym, "n_c", 3)))
    assert (other.specs[0].n_r, other.specs[0].n_c) == (demo.specs[0].n_r + 7, 3)
    assert other.specs[1:] == demo.specs[1:]
    assert [e.string for e in other.encodings] != [e.string for e in demo.encodings]
    assert with_rsst(demo, ()) is demo
    with pytest.raises(ValueError, match="no sensor has symbol"):
        with_rsst(demo, (("?", "n_r", 5),))
