"""pts.io round trips: every format gives back the recording it was given, and the same PTS."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pts
from pts import io
from pts.recording import Recording

SUFFIXES = (".csv", ".tsv", ".npz", ".parquet", ".pq")


@pytest.fixture(scope="module")
def sim_recording():  # type: ignore[no-untyped-def]
    """One teacher-supported sit-up demonstration from the simulator (about a second)."""
    from pts.sim.scene import Scene
    from pts.sim.tasks.situp.teacher import demonstrate_one

    return demonstrate_one(Scene(), seed=3)


def _varied() -> list[Recording]:
    rng = np.random.default_rng(7)
    x = rng.standard_normal((40, 3)) * [1e-9, 1.0, 1e6]  # magnitudes that stress the text format
    names = ("l_hip_pitch_enc", "force z", "ü-sensor")
    return [
        Recording(x, rate_hz=200.0, channel_names=names, units=("deg", "N", "")),
        Recording(x, time=np.cumsum(rng.uniform(0.001, 0.01, 40)) + 3.0, channel_names=names),
        Recording(x, rate_hz=333.3, time=1.5 + np.arange(40) / 333.3, channel_names=names, units=("a", "b", "c")),
        Recording(np.empty((0, 2)), rate_hz=10.0, channel_names=("p", "q")),
        Recording(x[:1], rate_hz=1.0, channel_names=names),
    ]


@pytest.mark.parametrize("suffix", SUFFIXES)
@pytest.mark.parametrize("case", range(5))
def test_round_trip_is_exact(tmp_path: Path, suffix: str, case: int) -> None:
    rec = _varied()[case]
    path = tmp_path / f"trial{suffix}"
    io.save(rec, path)
    back = io.load(path)
    assert back == rec  # samples, stamps, rate, names and units, all exact
    assert back.data.dtype == np.float64


@pytest.mark.parametrize("suffix", SUFFIXES)
def test_simulator_recording_reloads_to_the_same_pts(sim_recording, tmp_path: Path, suffix: str) -> None:  # type: ignore[no-untyped-def]
    specs = pts.presets.table_i("situp", "sim")
    original = pts.encode(sim_recording, specs)  # the pts.sim object itself (values + channel_names)
    assert len(original) > 0
    path = tmp_path / f"demo{suffix}"
    io.save(sim_recording, path)
    back = io.load(path)
    assert back.channel_names == tuple(sim_recording.channel_names)
    np.testing.assert_array_equal(back.data, sim_recording.values)
    np.testing.assert_array_equal(back.times, sim_recording.times)
    enc = pts.encode(back, specs)
    assert enc.string == original.string
    np.testing.assert_array_equal(enc.event_times, original.event_times)
    np.testing.assert_array_equal(enc.scores, original.scores)


def test_the_simulators_own_npz_files_load(sim_recording, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "sim.npz"
    sim_recording.save(str(path))  # pts.sim's writer (values / times / rate keys)
    rec = io.load(path)
    assert rec.rate_hz == sim_recording.rate
    np.testing.assert_array_equal(rec.data, sim_recording.values)
    assert rec.select(["head_gyro_y"]).n_channels == 1


def test_load_many_reports_progress(tmp_path: Path) -> None:
    rec = _varied()[0]
    paths = [tmp_path / f"t{i}.npz" for i in range(3)]
    for p in paths:
        io.save(rec, p)
    seen: list[tuple[int, int, str]] = []
    out = io.load_many(paths, progress=lambda i, n, p: seen.append((i, n, p)))
    assert [r == rec for r in out] == [True] * 3
    assert seen == [(i + 1, 3, str(p)) for i, p in enumerate(paths)]


def test_suffix_is_case_insensitive_and_listed(tmp_path: Path) -> None:
    rec = _varied()[0]
    io.save(rec, tmp_path / "UPPER.CSV")
    assert io.load(tmp_path / "UPPER.CSV") == rec
    assert set(SUFFIXES) <= set(io.suffixes())
