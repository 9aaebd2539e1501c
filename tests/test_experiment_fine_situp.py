"""The fine sit-up experiment, potential shaping and g^M through ``run_situp`` and the CLI."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest

from pts.cli import main
from pts.experiments import run_situp
from pts.experiments.situp.experiment import SitUpParams
from pts.learn import RunConfig

TINY_FINE = SitUpParams.fine(4, runs=1, seed=0, n_demos=2, rewards=("none", "PTS", "MLCS"),
                             run=RunConfig(max_episodes=4, n_consecutive=1))


def test_the_paper_setting_keeps_its_parameters_and_keys() -> None:
    d = SitUpParams().to_dict()
    assert "shaping" not in d and "decisions" not in d and "variant" not in d
    assert SitUpParams().env_kwargs() == {}
    fine = SitUpParams.fine()
    assert fine.decisions == 4 and fine.run.max_episodes == 200 and fine.env_kwargs() == {"decisions": 4}
    assert fine.to_dict()["decisions"] == 4


@pytest.mark.parametrize("kw", [{"rewards": ("none", "PTS", "PTS")}, {"rewards": ("nope",)}, {"rewards": ()},
                                {"shaping": "ng"}, {"decisions": 1}, {"runs": 0}])
def test_bad_parameters_are_rejected(kw: dict) -> None:
    with pytest.raises(ValueError):
        SitUpParams(**kw)


def test_tiny_fine_experiment_with_potential_shaping(tmp_path: Path) -> None:
    msgs: list[str] = []
    p = dataclasses.replace(TINY_FINE, shaping="potential")
    res = run_situp(tmp_path, p, workers=1, progress=msgs.append)
    assert res["params"]["decisions"] == 4 and res["params"]["shaping"] == "potential"
    assert [r["reward"] for r in res["table_iii"]] == ["none", "PTS", "MLCS"]
    assert all(r["paper_avg_speed"] is None for r in res["table_iii"])  # not the paper's task
    for r in res["runs"]["none"] + res["runs"]["MLCS"]:
        assert all(len(s) == len(a) + 1 and max(s) <= 4 for s, a in zip(r["states"], r["actions"]))
        assert all(0 <= x <= 3 for a in r["actions"] for x in a)
    # Potential shaping puts a shaping term on the first transition of a shaped episode
    # (γ·g(s_1)), which eq. (7) never does; the runs without a sub-goal have none.
    assert any(abs(ep[0]) > 0 for ep in res["runs"]["PTS"][0]["rewards"])
    assert all(ep[0] == 0 for ep in res["runs"]["none"][0]["rewards"])
    assert "MLCS" in res["statistics"] and "wilcoxon_p_vs_none" in res["statistics"]["MLCS"]


def test_cli_flags(tmp_path: Path) -> None:
    with pytest.raises(SystemExit, match="--decisions must be in 2"):
        main(["experiment", "situp", "--decisions", "1", "--out", str(tmp_path)])
    with pytest.raises(SystemExit, match="--rewards takes a comma list"):
        main(["experiment", "situp", "--rewards", "PTS,XX", "--out", str(tmp_path)])
    with pytest.raises(SystemExit, match="--epsilon must be in"):
        main(["experiment", "situp", "--epsilon", "1.5", "--out", str(tmp_path)])
    with pytest.raises(SystemExit, match="--max-episodes must be"):
        main(["experiment", "walk", "--max-episodes", "1", "--out", str(tmp_path)])
    with pytest.raises(SystemExit):
        main(["experiment", "situp", "--shaping", "ng", "--out", str(tmp_path)])


def test_cli_runs_the_fine_sit_up(tmp_path: Path) -> None:
    out = tmp_path / "fine"
    assert main(["experiment", "situp", "--decisions", "3", "--runs", "1", "--rewards", "none,MLCS",
                 "--max-episodes", "3", "--epsilon", "0.3", "--alpha", "0.5", "--out", str(out), "--workers", "1"]) == 0
    res = json.loads((out / "results.json").read_text())
    p = res["params"]
    assert p["decisions"] == 3 and p["run"]["max_episodes"] == 3 and p["rewards"] == ["none", "MLCS"]
    assert p["q"]["epsilon"] == 0.3 and p["q"]["alpha"] == 0.5
