"""Sensor specs as TOML (pts.load_specs / pts.save_specs) and the Table I presets."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest

import pts
from pts import presets
from pts.specs_toml import SpecFileError, specs_from_toml, specs_to_toml

# Paper Table I, simulation and real columns: (symbol, n_r sim, n_c sim, n_r real, n_c real).
SITUP = [("0", 8, 8, 8, 8), ("1", 6, 6, 6, 6), ("2", 8, 8, 8, 8), ("3", 8, 6, 8, 8), ("4", 10, 10, 10, 4),
         ("5", 10, 10, 10, 10), ("6", 10, 10, 10, 4), ("7", 10, 10, 10, 10), ("8", 10, 10, 10, 10),
         ("a", 8, 4, 8, 4), ("b", 16, 4, 16, 4)]
WALK = [("0", 8, 6, 10, 10), ("1", 8, 6, 20, 10), ("2", 8, 6, 16, 16), ("3", 8, 6, 16, 16), ("4", 8, 6, 14, 14),
        ("5", 8, 8, 8, 8), ("6", 8, 8, 8, 8)]


@pytest.mark.parametrize(("task", "rows"), [("situp", SITUP), ("walk", WALK)])
def test_table_i_presets_match_the_paper(task: str, rows: list) -> None:
    sim, real = presets.table_i(task, "sim"), presets.table_i(task, robot="real")
    assert [(s.symbol, s.n_r, s.n_c) for s in sim] == [(r[0], r[1], r[2]) for r in rows]
    assert [(s.symbol, s.n_r, s.n_c) for s in real] == [(r[0], r[3], r[4]) for r in rows]
    assert [s.channel for s in sim] == [s.channel for s in real]
    assert all(isinstance(s.channel, str) and s.name for s in sim)
    assert presets.get(f"{task}-real") == real


def test_preset_channels_are_simulator_channels() -> None:
    from pts.sim.sensors import table_i_channels

    for task in presets.TASKS:
        assert {s.symbol: s.channel for s in presets.table_i(task)} == table_i_channels(task)
    assert presets.table_i()[10].channel == "head_gyro_y" and presets.table_i()[0].name == "left arm force x"


def test_preset_errors() -> None:
    with pytest.raises(ValueError, match="task must be one of"):
        presets.table_i("dance")
    with pytest.raises(ValueError, match="robot must be one of"):
        presets.table_i("situp", "hardware")
    with pytest.raises(ValueError, match="unknown preset 'walk'"):
        presets.get("walk")
    assert set(presets.names()) == {"situp-sim", "situp-real", "walk-sim", "walk-real"}


def test_per_channel_defaults() -> None:
    specs = presets.per_channel([f"c{i}" for i in range(40)], n_r=6, n_c=4)
    assert [s.symbol for s in specs[:11]] == list("0123456789a") and specs[36].symbol == "c36"
    assert all((s.n_r, s.n_c) == (6, 4) for s in specs) and specs[5].channel == "c5"


def test_round_trip_of_presets_and_unusual_values(tmp_path: Path) -> None:
    for name in presets.names():
        specs = presets.get(name)
        path = tmp_path / f"{name}.toml"
        pts.save_specs(specs, path, header=f"preset {name}\nsecond line")
        assert pts.load_specs(path) == specs
        assert path.read_text().startswith(f"# preset {name}\n# second line\n")
    odd = [
        pts.SensorSpec('q"\\ü', 5, 3, channel=2, g=-2, l_rule="fixed", l_fixed=3, e_mu=0.5, threshold=0.25,
                       normalize="local", peak_window=7, name="tab\there"),
        pts.SensorSpec("long symbol", 4, 4),
    ]
    assert specs_from_toml(specs_to_toml(odd)) == odd
    text = specs_to_toml(odd)
    assert "threshold = 0.25" in text and "l_rule = \"fixed\"" in text and "spread" not in text
    tomllib.loads(text)  # valid TOML for any other reader


def test_defaults_table_and_file_encoding(tmp_path: Path) -> None:
    text = """
[defaults]
threshold = 0.3
n_c = 4

[[sensor]]
symbol = "A"
channel = "x"
n_r = 6

[[sensor]]
symbol = "B"
channel = 1
n_r = 8
n_c = 8
threshold = 0.1
"""
    a, b = specs_from_toml(text)
    assert (a.n_c, a.threshold, a.channel) == (4, 0.3, "x")
    assert (b.n_c, b.threshold, b.channel) == (8, 0.1, 1)
    rec = pts.Recording(np.random.default_rng(1).standard_normal((200, 2)), rate_hz=100, channel_names=("x", "y"))
    assert len(pts.encode(rec, [a, b]).symbols) == 2


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("[[sensor]\n", "not valid TOML"),
        ("x = 1\n[[sensor]]\nsymbol='a'\nn_r=4\nn_c=4\n", r"unknown top-level keys \['x'\]"),
        ("", r"no \[\[sensor\]\] tables"),
        ("[[sensor]]\nsymbol = 'a'\nn_r = 4\n", r"sensor #1 \('a'\): missing \['n_c'\]"),
        ("[[sensor]]\nsymbol = 'a'\nn_r = 4\nn_c = 4\nwidth = 3\n", r"sensor #1 \('a'\): unknown sensor spec keys \['width'\]"),
        ("[[sensor]]\nsymbol = 'a'\nn_r = 4.5\nn_c = 4\n", "n_r must be an integer"),
        ("[[sensor]]\nsymbol='a'\nn_r=4\nn_c=4\n[[sensor]]\nsymbol='a'\nn_r=4\nn_c=4\n", "symbols must be unique"),
        ("sensor = 3\n", "array of tables"),
    ],
)
def test_bad_spec_files(tmp_path: Path, text: str, match: str) -> None:
    p = tmp_path / "specs.toml"
    p.write_text(text)
    with pytest.raises(SpecFileError, match=match):
        pts.load_specs(p)
    assert issubclass(SpecFileError, ValueError)


def test_not_utf8(tmp_path: Path) -> None:
    p = tmp_path / "specs.toml"
    p.write_bytes(b"\xff\xfe[[sensor]]")
    with pytest.raises(SpecFileError, match="not UTF-8"):
        pts.load_specs(p)


def test_table_text_in_table_i_form() -> None:
    text = presets.format_table(presets.table_i("walk", "real"), {"note": ["x"] * 7})
    lines = text.splitlines()
    assert lines[0].split() == ["symbol", "name", "channel", "n_r", "n_c", "note"]
    assert lines[3].split()[:2] == ["1", "right"] and lines[3].split()[-3:] == ["20", "10", "x"]
