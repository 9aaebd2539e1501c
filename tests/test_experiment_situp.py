"""The sit-up experiment end to end on the simulator: a tiny smoke run, resume, determinism, the CLI."""

from __future__ import annotations

import dataclasses
import json
import shutil
from pathlib import Path

import pytest

from pts.cli import main
from pts.experiments import figures, run_situp
from pts.experiments.situp.experiment import SitUpParams
from pts.learn import RunConfig

# One run per reward, 2 demonstrations, runs capped at 4 episodes: seconds, not minutes.
TINY = SitUpParams(runs=1, seed=0, n_demos=2, run=RunConfig(max_episodes=4, n_consecutive=1))


def _runs(results: dict) -> dict:
    return {k: [(r["returns"], r["actions"], r["speed"]) for r in v] for k, v in results["runs"].items()}


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict, list[str]]:
    out = tmp_path_factory.mktemp("tiny")
    msgs: list[str] = []
    res = run_situp(out, TINY, workers=1, progress=msgs.append)
    return out, res, msgs


def test_tiny_experiment_writes_every_output(tiny: tuple[Path, dict, list[str]]) -> None:
    out, res, msgs = tiny
    for f in ("results.json", "report.md", "table_iii.csv", "table_iii.md", "table_iv.csv", "table_iv.md",
              "fig12a.csv", "fig12a.md"):
        assert (out / f).is_file(), f
    assert sorted(p.name for p in (out / "runs").glob("*.json")) == ["ED-00.json", "PTS-00.json", "TW-00.json", "none-00.json"]
    on_disk = json.loads((out / "results.json").read_text())
    assert on_disk["params"]["runs"] == 1 and on_disk["demonstrations"]["n_demos"] == 2
    assert [r["reward"] for r in on_disk["table_iii"]] == ["none", "PTS", "ED", "TW"]
    assert set(on_disk["fig12a"]["measures"]) == {"ED", "TW", "PTS"}
    assert on_disk["timing"]["physics_s (summed over runs)"] > 0
    assert any(m.startswith("[  4/4]") for m in msgs)  # progress per finished run
    report = (out / "report.md").read_text()
    assert "Table III" in report and "disagree" in report and "can score at most" in report
    physics = on_disk["timing"]["physics_s (summed over runs)"]
    shown = f"{physics:.3g}" if physics < 10 else f"{physics:.1f}"
    assert f"| physics_s (summed over runs) | {shown} |" in report  # small times keep 3 digits
    if figures.available():
        assert all((out / f).is_file() for f in ("fig8a.png", "fig12a.png", "fig3.png"))


def test_rerun_resumes_and_gives_the_same_numbers(tiny: tuple[Path, dict, list[str]]) -> None:
    out, res, _ = tiny
    msgs: list[str] = []
    again = run_situp(out, TINY, workers=1, progress=msgs.append)
    assert any("resuming: 4 of 4" in m for m in msgs)
    assert _runs(again) == _runs(res)


def test_changed_parameters_do_not_reuse_finished_runs(tiny: tuple[Path, dict, list[str]], tmp_path: Path) -> None:
    out = shutil.copytree(tiny[0], tmp_path / "copy")  # leave the shared folder as it was
    other = SitUpParams(runs=1, seed=1, n_demos=2, run=TINY.run)
    msgs: list[str] = []
    run_situp(out, other, workers=1, progress=msgs.append, force=True)  # without force: refused
    assert not any("resuming" in m for m in msgs)


def test_two_workers_give_the_same_results_bit_for_bit(tiny: tuple[Path, dict, list[str]], tmp_path: Path) -> None:
    _, res, _ = tiny
    par = run_situp(tmp_path, TINY, workers=2, progress=lambda m: None)
    assert _runs(par) == _runs(res)
    assert par["fig12a"] == res["fig12a"] and par["table_iii"] == res["table_iii"]


def test_figures_are_skipped_without_matplotlib(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setattr(figures, "available", lambda: False)
    msgs: list[str] = []
    run_situp(tmp_path, TINY, workers=1, progress=msgs.append)
    assert any("matplotlib is not installed" in m for m in msgs)
    assert not list(tmp_path.glob("*.png"))
    assert "Figures skipped" in (tmp_path / "report.md").read_text()


def test_cli_quick_runs_the_reduced_experiment(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # --quick: 2 runs per reward, 3 demonstrations (about 30 s on one core).
    assert main(["experiment", "situp", "--quick", "--out", str(tmp_path), "--workers", "1"]) == 0
    res = json.loads((tmp_path / "results.json").read_text())
    assert res["params"]["runs"] == 2 and res["params"]["n_demos"] == 3
    assert all(r["runs"] == 2 for r in res["table_iii"])
    err = capsys.readouterr().err
    assert "report:" in err and "| PTS |" in err


def test_cli_rejects_bad_arguments(tmp_path: Path) -> None:
    with pytest.raises(SystemExit, match="--runs must be >= 1"):
        main(["experiment", "situp", "--runs", "0", "--out", str(tmp_path)])
    with pytest.raises(SystemExit):
        main(["experiment"])  # the experiment name is required


def test_an_interrupted_experiment_keeps_finished_runs_and_resumes(tmp_path: Path) -> None:
    seen: list[str] = []

    def stop_after_two(msg: str) -> None:
        seen.append(msg)
        if msg.startswith("[  2/4]"):
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_situp(tmp_path, TINY, workers=1, progress=stop_after_two)
    assert len(list((tmp_path / "runs").glob("*.json"))) == 2
    assert not (tmp_path / "results.json").exists()
    msgs: list[str] = []
    res = run_situp(tmp_path, TINY, workers=1, progress=msgs.append)
    assert any("resuming: 2 of 4" in m for m in msgs)
    assert all(len(v) == 1 for v in res["runs"].values())


def test_online_variant_runs_and_is_a_different_experiment(tiny: tuple[Path, dict, list[str]], tmp_path: Path) -> None:
    res = tiny[1]
    out = shutil.copytree(tiny[0], tmp_path / "copy")
    msgs: list[str] = []
    on = run_situp(out, dataclasses.replace(TINY, online=True), workers=1, progress=msgs.append, force=True)
    assert not any("resuming" in m for m in msgs)  # online runs are not the offline ones
    assert on["params"]["online"] is True and res["params"]["online"] is False


def test_results_carry_statistics_per_reward(tiny: tuple[Path, dict, list[str]]) -> None:
    from pts.experiments.statistics import reward_statistics

    _, res, _ = tiny
    st = res["statistics"]
    assert set(st) == set(res["runs"])
    for reward, s in st.items():
        assert {"mean", "median", "ci95_median", "success_rate"} <= set(s)
        lo, hi = s["ci95_median"]
        assert lo <= s["median"] <= hi
        if reward != "none":
            assert {"wilcoxon_p_vs_none", "median_paired_diff_vs_none"} <= set(s)
            assert 0.0 <= s["wilcoxon_p_vs_none"] <= 1.0
    assert st == reward_statistics(res["runs"], res["params"]["run"]["max_episodes"], 14)
