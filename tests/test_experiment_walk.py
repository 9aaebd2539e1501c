"""The walk experiment end to end on the simulator: a tiny run, outputs, resume, workers, the CLI."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pts.cli import main
from pts.experiments import WalkParams, figures, run_walk
from pts.learn import RunConfig

# One run per reward (none, PTS), 2 + 1 demonstrations, runs capped at 4 episodes, 2 noisy walks.
TINY = WalkParams(runs=1, seed=0, n_demos=2, n_bad=1, rewards=("none", "PTS"),
                  run=RunConfig(max_episodes=4, n_consecutive=1), noise_successes=1, noise_failures=1,
                  noise_max_tries=4)


def _runs(results: dict) -> dict:
    return {k: [(r["returns"], r["actions"], r["speed"]) for r in v] for k, v in results["runs"].items()}


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict, list[str]]:
    out = tmp_path_factory.mktemp("walk")
    msgs: list[str] = []
    res = run_walk(out, TINY, workers=1, progress=msgs.append)
    return out, res, msgs


def test_tiny_walk_experiment_writes_every_output(tiny: tuple[Path, dict, list[str]]) -> None:
    out, res, msgs = tiny
    for f in ("results.json", "report.md", "table_iii_walk.csv", "table_iii_walk.md", "table_iv_walk.csv",
              "table_iv_walk.md", "fig12b.csv", "fig12b.md"):
        assert (out / f).is_file(), f
    assert sorted(p.name for p in (out / "runs").glob("*.json")) == ["PTS-00.json", "none-00.json"]
    on_disk = json.loads((out / "results.json").read_text())
    assert on_disk["task"] == "walk" and on_disk["demonstrations"]["n_demos"] == 2
    assert on_disk["demonstrations"]["n_bad"] == 1
    assert [r["reward"] for r in on_disk["table_iii_walk"]] == ["none", "PTS"]
    assert set(on_disk["fig12b"]["measures"]) == {"ED", "TW", "PTS"}
    assert on_disk["fig12b"]["n"]["good"] == 1 and on_disk["fig12b"]["n"]["bad"] == 1
    nw = on_disk["noisy_walks"]
    assert nw["tries"] <= 4 and nw["n_success"] + nw["n_failure"] >= 1
    assert on_disk["timing"]["physics_s per episode"] > 0
    # every episode ended within the three decisions, in the 24-cell grid
    for r in on_disk["runs"]["none"]:
        assert all(1 <= len(a) <= 3 for a in r["actions"])
        assert all(0 <= s < 24 for st in r["states"] for s in st)
    assert any(m.startswith("[  2/2]") for m in msgs)
    report = (out / "report.md").read_text()
    assert "Table III(b)" in report and "Fig. 12(b)" in report and "disagree" in report
    if figures.available():
        assert all((out / f).is_file() for f in ("fig8b.png", "fig12b.png", "fig3_walk.png"))


def test_walk_rerun_resumes_with_the_same_numbers(tiny: tuple[Path, dict, list[str]]) -> None:
    out, res, _ = tiny
    msgs: list[str] = []
    again = run_walk(out, TINY, workers=1, progress=msgs.append)
    assert any("resuming: 2 of 2" in m for m in msgs)
    assert _runs(again) == _runs(res)
    assert again["fig12b"] == res["fig12b"]


def test_walk_two_workers_give_the_same_runs(tiny: tuple[Path, dict, list[str]], tmp_path: Path) -> None:
    par = run_walk(tmp_path, TINY, workers=2, progress=lambda m: None)
    assert _runs(par) == _runs(tiny[1])


def test_walk_cli_rejects_bad_arguments(tmp_path: Path) -> None:
    with pytest.raises(SystemExit, match="--runs must be >= 1"):
        main(["experiment", "walk", "--runs", "0", "--out", str(tmp_path)])
    with pytest.raises(SystemExit, match="--rewards"):
        main(["experiment", "walk", "--rewards", "PTS,DTW", "--out", str(tmp_path)])
    with pytest.raises(SystemExit, match="--max-episodes"):
        main(["experiment", "walk", "--max-episodes", "2", "--out", str(tmp_path)])
