"""pts.io.yarp: yarpdatadumper folders read, written and read back; the iCub port map."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pts
from pts.io import RecordingFileError, yarp
from pts.recording import Recording


def _dump(folder: Path, lines: list[str], info: str | None = "Type: Bottle;\nStamp: rx;\n") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    if info is not None:
        (folder / "info.log").write_text(info)
    (folder / "data.log").write_text("\n".join(lines) + "\n")
    return folder


def test_reads_the_dumper_layout_from_the_folder_or_data_log(tmp_path: Path) -> None:
    d = _dump(tmp_path / "left_leg", [
        "0 1702890000.000013 1.5 -2.0 3.25",
        "1 1702890000.010021 1.6 -2.1 3.5",
        "2 1702890000.020007 1.7 -2.2 3.75",
    ], "Type: Bottle;\nStamp: rx;\n[1702889999.5] /icub/left_leg/state:o [connected]\n")
    for path in (d, d / "data.log"):
        rec = pts.io.load(path)
        assert rec.channel_names == ("/icub/left_leg/state:o/0", "/icub/left_leg/state:o/1", "/icub/left_leg/state:o/2")
        np.testing.assert_array_equal(rec.data[:, 2], [3.25, 3.5, 3.75])
        np.testing.assert_array_equal(rec.times, [1702890000.000013, 1702890000.010021, 1702890000.020007])


def test_tx_and_rx_stamps_and_nested_bottles(tmp_path: Path) -> None:
    d = _dump(tmp_path / "ft", [
        "0 10.000000 10.002000 (1 2 3) (4 5 6)",
        "1 10.010000 10.011000 (1.5 2 3) (4 5 6)",
    ], "Type: Bottle;\nStamp: tx+rx;\n")
    tx = yarp.read(d)
    rx = yarp.read(d, clock="rx")
    assert tx.n_channels == 6 and tx.channel_names[0] == "/ft/0"  # no source: the folder's name
    np.testing.assert_array_equal(tx.times, [10.0, 10.01])
    np.testing.assert_array_equal(rx.times, [10.002, 10.011])
    np.testing.assert_array_equal(tx.data[1], [1.5, 2, 3, 4, 5, 6])


def test_without_info_log_one_stamp_is_assumed(tmp_path: Path) -> None:
    d = _dump(tmp_path / "x", ["0 1.0 7 8", "1 2.0 9 10"], info=None)
    rec = yarp.read(d, names=["a", "b"])
    assert rec.channel_names == ("a", "b")
    np.testing.assert_array_equal(rec.times, [1.0, 2.0])


@pytest.mark.parametrize(("lines", "info", "message"), [
    (["0 1.0 00000000.ppm [rgb]"], "Type: Image;\nStamp: rx;\n", "type 'Image'"),
    (["0 1.0 1 2", "1 2.0 1 2 3"], "Type: Bottle;\nStamp: rx;\n", "line 2: 5 fields, line 1 has 4"),
    (["0 1.0 1 2", "1 2.0 1 x"], "Type: Bottle;\nStamp: rx;\n", "line 2: 'x' is not a number"),
    (["0 2.0 1 2", "1 1.0 1 2"], "Type: Bottle;\nStamp: rx;\n", "line 2: time is not increasing"),
    (["0 1.0", "1 2.0"], "Type: Bottle;\nStamp: rx;\n", "no values after the counter"),
])
def test_bad_dumps_name_the_file_and_line(tmp_path: Path, lines: list[str], info: str, message: str) -> None:
    d = _dump(tmp_path / "bad", lines, info)
    with pytest.raises(RecordingFileError, match=message) as e:
        pts.io.load(d)
    assert str(d / "data.log") in str(e.value)


@pytest.mark.parametrize("stamp", ["rx", "tx", "tx+rx"])
def test_write_then_read_gives_the_same_recording(tmp_path: Path, stamp: str) -> None:
    rng = np.random.default_rng(1)
    rec = Recording(rng.standard_normal((50, 4)) * [1e-9, 1, 1e3, 1e6], time=1702890000.0 + np.arange(50) / 100,
                    channel_names=("a", "b", "c", "d"))
    folder = yarp.save(rec, tmp_path / "dump", port="/icub/left_leg/state:o", stamp=stamp)
    assert (folder / "info.log").read_text().splitlines()[:2] == ["Type: Bottle;", f"Stamp: {stamp};"]
    back = yarp.read(folder, names=rec.channel_names)
    np.testing.assert_array_equal(back.data, rec.data)  # 17 digits: exact
    np.testing.assert_allclose(back.times, rec.times, rtol=0, atol=5e-7)  # stamps: 6 decimals
    assert yarp.read(folder).channel_names[0] == "/icub/left_leg/state:o/0"  # the port from info.log


def test_load_ports_puts_ports_on_one_clock(tmp_path: Path) -> None:
    t_fast, t_slow = np.arange(0, 2, 0.001), 0.0035 + np.arange(0, 1.9, 0.01)
    fast = Recording(np.sin(t_fast)[:, None], time=t_fast)
    slow = Recording(np.column_stack([t_slow, 2 * t_slow]), time=t_slow)
    a = yarp.save(fast, tmp_path / "ft", port="/icub/left_arm/analog:o")
    b = yarp.save(slow, tmp_path / "enc", port="/icub/torso/state:o")
    rec = yarp.load_ports([a, b], rate_hz=100)
    assert rec.channel_names == ("/icub/left_arm/analog:o/0", "/icub/torso/state:o/0", "/icub/torso/state:o/1")
    assert rec.rate_hz == 100 and rec.times[0] == pytest.approx(0.0035)
    np.testing.assert_allclose(rec.data[:, 1], rec.times, atol=1e-9)
    np.testing.assert_allclose(rec.data[:, 0], np.sin(rec.times), atol=1e-6)


def test_the_icub_port_map_follows_the_joint_order() -> None:
    assert yarp.PORTS["/icub/left_leg/state:o"][0] == ("l_hip_pitch_enc", "deg")
    assert yarp.PORTS["/icub/torso/state:o"][2][0] == "torso_pitch_enc"  # (yaw, roll, pitch)
    assert yarp.PORTS["/icub/right_arm/state:o"][0][0] == "r_shoulder_pitch_enc"
    assert yarp.PORTS["/icub/inertial"][1][0] == "head_imu_pitch" and yarp.PORTS["/icub/inertial"][7][0] == "head_gyro_y"
    for spec in pts.presets.table_i("situp", "real") + pts.presets.table_i("walk", "real"):
        assert yarp.port_of(str(spec.channel)) is not None, spec


def test_load_icub_names_channels_by_the_port_in_info_log(tmp_path: Path) -> None:
    # Folders named as the user's dumper ports (/dump/...), the iCub ports in info.log.
    t = np.arange(20) / 100
    rng = np.random.default_rng(2)
    for i, port in enumerate(yarp.PORTS):
        n = len(yarp.PORTS[port])
        yarp.save(Recording(rng.standard_normal((20, n)) + i, time=t), tmp_path / f"dump{i}", port=port)
    rec = yarp.load_icub(tmp_path, task="situp")
    specs = pts.presets.table_i("situp", "real")
    assert rec.channel_names == tuple(s.channel for s in specs)
    torso = yarp.read(tmp_path / f"dump{list(yarp.PORTS).index('/icub/torso/state:o')}")
    np.testing.assert_allclose(rec.channel("torso_pitch_enc"), torso.data[:, 2], atol=1e-9)
    assert rec.unit("l_arm_ft_force_x") == "N" and rec.unit("head_gyro_y") == "deg/s"
    assert len(pts.encode(rec, specs)) >= 0
    everything = yarp.load_icub(tmp_path, task=None)
    assert "l_pinky_enc" in everything.channel_names and "head_mag_z" in everything.channel_names


def test_load_icub_says_which_port_is_missing(tmp_path: Path) -> None:
    yarp.save(Recording(np.zeros((5, 3)), rate_hz=100), tmp_path / "torso", port="/icub/torso/state:o")
    with pytest.raises(RecordingFileError, match=r"no dump of /icub/left_arm/analog:o \(for l_arm_ft_force_x\)"):
        yarp.load_icub(tmp_path, task="situp")


def test_an_option_the_dump_reader_does_not_take_is_named(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from pts.cli import main
    from pts.io import UnknownOptionError

    yarp.save(Recording(np.zeros((50, 3)), rate_hz=100), tmp_path / "torso", port="/icub/torso/state:o")
    with pytest.raises(UnknownOptionError, match="takes no time_column= option"):
        pts.io.load(tmp_path / "torso", time_column="t")
    assert main(["encode", str(tmp_path / "torso"), "--time-column", "t"]) == 1
    err = capsys.readouterr().err
    assert "--time-column does not apply to this kind of file" in err and "Traceback" not in err


def test_a_simulated_situp_dumped_as_yarp_encodes_to_the_same_pts(tmp_path: Path) -> None:
    import pts.sim

    rec = pts.sim.demonstrate("situp", n=1)[0]
    folders = yarp.save_icub(rec, tmp_path)
    assert tmp_path / "icub" / "torso" / "state_o" in folders  # named as the dumper names them
    back = yarp.load_icub(tmp_path, task="situp")
    specs = pts.presets.table_i("situp", "sim")
    np.testing.assert_array_equal(back.data, rec.select(list(back.channel_names)).data)
    np.testing.assert_allclose(back.times, rec.times, atol=5e-7)
    a = pts.encode(rec, specs, channel_names=rec.channel_names)
    b = pts.encode(back, specs, channel_names=back.channel_names)
    assert a.string == b.string and len(a) > 0
    np.testing.assert_array_equal(a.event_times, b.event_times)


def test_a_folder_of_an_icubs_dumps_loads_as_one_recording(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``pts.io.load(root)`` (and so every command) reads a tree of port dumps as the iCub's logger
    writes it: every port, named by the port map, on one clock."""
    import json

    import pts.sim
    from pts.cli import main

    rec = pts.sim.demonstrate("situp", n=1)[0]
    yarp.save_icub(rec, tmp_path / "log")
    whole = pts.io.load(tmp_path / "log")
    assert whole == yarp.load_icub(tmp_path / "log", task=None) and whole.n_channels > 11
    real = pts.presets.table_i("situp", "real")
    some = pts.io.load(tmp_path / "log", channels=[str(s.channel) for s in real])
    assert some == yarp.load_icub(tmp_path / "log", task="situp")
    assert main(["encode", str(tmp_path / "log"), "--preset", "situp-real", "-q", "-o", str(tmp_path / "e.json")]) == 0
    encoded = json.loads((tmp_path / "e.json").read_text())["trials"][0]["pts"]
    assert encoded == pts.encode(some, real).string and len(encoded) > 0
    with pytest.raises(RecordingFileError, match=r"no channel \['nope'\]; the dumps hold"):
        pts.io.load(tmp_path / "log", channels=["nope"])
    (tmp_path / "empty").mkdir()
    with pytest.raises(RecordingFileError, match="neither YARP dumps .* nor a ROS 2 bag"):
        pts.io.load(tmp_path / "empty")
    other = tmp_path / "other" / "a"
    yarp.save(rec.select(["torso_pitch_enc"]), other, port="/my/port")
    with pytest.raises(RecordingFileError, match=r"no dump of an iCub port .* pts.io.yarp.load_ports"):
        pts.io.load(tmp_path / "other")
