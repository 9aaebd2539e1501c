"""``pts experiment rar``: registered next to ``situp``; the quick run writes its files."""

from __future__ import annotations

import json

import pytest

from pts.cli import build_parser, main


def test_rar_is_a_sub_command_of_experiment() -> None:
    args = build_parser().parse_args(["experiment", "rar", "--quick", "--out", "x", "--trials", "3"])
    assert args.experiment == "rar" and args.quick and args.trials == 3 and args.out == "x"
    assert build_parser().parse_args(["experiment", "situp"]).experiment == "situp"  # still there


def test_rar_rejects_bad_counts(tmp_path) -> None:
    with pytest.raises(SystemExit, match="--trials must be >= 1"):
        main(["experiment", "rar", "--out", str(tmp_path), "--trials", "0"])


@pytest.mark.slow
def test_rar_quick_writes_report(tmp_path) -> None:
    (tmp_path / "report.md").write_text("# Sit-up experiment\n")
    assert main(["experiment", "rar", "--quick", "--out", str(tmp_path)]) == 0
    res = json.loads((tmp_path / "rar_results.json").read_text())
    assert res["trials"]["n"] == 2 and res["trials"]["successful"] == 2
    assert set(res["fig12c"]["groups"]) == {"TS", "SS", "RAR"}
    for name in ("rar.md", "rar_fig12c.csv", "rar_fig12c.md", "rar_table_iv.csv", "rar_table_iv.md",
                 "rar_random.csv", "rar_random.md"):
        assert (tmp_path / name).exists(), name
    assert "## Roll-and-rise" in (tmp_path / "report.md").read_text()
