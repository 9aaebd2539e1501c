"""pts.io.ros: ROS 2 bags written here with rosbags' own Writer (sqlite3 and mcap storage), read
back as Recordings: values, channel names, header and receive stamps, one clock, the errors."""

from __future__ import annotations

import json
import shutil
import sqlite3
import subprocess
import sys
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

rosbags = pytest.importorskip("rosbags")

from rosbags.rosbag2 import StoragePlugin, Writer  # noqa: E402
from rosbags.typesys import Stores, get_typestore  # noqa: E402

import pts  # noqa: E402
from pts.cli import main  # noqa: E402
from pts.io import RecordingFileError, ros  # noqa: E402

TS = get_typestore(Stores.LATEST)
M = TS.types
T0 = 1_700_000_000 * 10**9  # ns: a POSIX time, as a live recording has
STORAGES = {"sqlite3": (StoragePlugin.SQLITE3, ".db3"), "mcap": (StoragePlugin.MCAP, ".mcap")}
LAG_NS = 1_500_000  # the recorder logs each message 1.5 ms after its header stamp

# One message: (header stamp ns, receive ns, the message's fields).
Message = tuple[int, int, dict[str, Any]]


def _header(ns: int) -> Any:
    return M["std_msgs/msg/Header"](stamp=M["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9),
                                    frame_id="base")


def _vec(x: float, y: float, z: float) -> Any:
    return M["geometry_msgs/msg/Vector3"](x=x, y=y, z=z)


def joint_state(names: list[str], position: Iterable[float] = (), velocity: Iterable[float] = (),
                effort: Iterable[float] = ()) -> dict[str, Any]:
    return {"name": names, "position": np.array(list(position), dtype=np.float64),
            "velocity": np.array(list(velocity), dtype=np.float64), "effort": np.array(list(effort), dtype=np.float64)}


def imu(q: tuple[float, ...], gyro: tuple[float, ...], acc: tuple[float, ...], *, no_orientation: bool = False
        ) -> dict[str, Any]:
    cov = np.zeros(9)
    return {"orientation": M["geometry_msgs/msg/Quaternion"](x=q[0], y=q[1], z=q[2], w=q[3]),
            "orientation_covariance": np.r_[-1.0, np.zeros(8)] if no_orientation else cov,
            "angular_velocity": _vec(*gyro), "angular_velocity_covariance": cov,
            "linear_acceleration": _vec(*acc), "linear_acceleration_covariance": cov}


def wrench(force: tuple[float, ...], torque: tuple[float, ...]) -> dict[str, Any]:
    return {"wrench": M["geometry_msgs/msg/Wrench"](force=_vec(*force), torque=_vec(*torque))}


def write_bag(path: Path, topics: dict[str, tuple[str, list[Message]]], storage: str = "sqlite3") -> Path:
    """A rosbag2 folder with ``topics``: {name: (type, messages)}, written in receive order."""
    with Writer(path, version=9, storage_plugin=STORAGES[storage][0]) as w:
        conns = {name: w.add_connection(name, msgtype, typestore=TS) for name, (msgtype, _) in topics.items()}
        stream = [(rx, name, msgtype, stamp, fields) for name, (msgtype, msgs) in topics.items()
                  for stamp, rx, fields in msgs]
        for rx, name, msgtype, stamp, fields in sorted(stream, key=lambda m: (m[0], m[1])):
            header = {} if msgtype == "std_msgs/msg/String" else {"header": _header(stamp)}
            msg = M[msgtype](**header, **fields)
            w.write(conns[name], rx, TS.serialize_cdr(msg, msgtype))
    return path


def _rel(t: np.ndarray) -> np.ndarray:
    return t - T0 / 10**9


def _times(rate_hz: float, n: int, start_ns: int = T0) -> list[int]:
    """The header stamps (ns) of n messages at rate_hz from start_ns."""
    step = round(1e9 / rate_hz)
    return [start_ns + k * step for k in range(n)]


def _messages(rate_hz: float, n: int, fields: Callable[[float], dict[str, Any]], *, start_ns: int = T0,
              lag_ns: int = LAG_NS) -> list[Message]:
    """n messages at rate_hz from start_ns; fields(t) with t = seconds since T0."""
    return [(ns, ns + lag_ns, fields((ns - T0) / 1e9)) for ns in _times(rate_hz, n, start_ns)]


def _expected(rate_hz: float, n: int, fields: Callable[[float], dict[str, Any]], value: Callable[[dict[str, Any]], float]
              ) -> np.ndarray:
    """One value of each message _messages(rate_hz, n, fields) wrote."""
    return np.array([value(fields((ns - T0) / 1e9)) for ns in _times(rate_hz, n)])


def _js(t: float) -> dict[str, Any]:
    return joint_state(["hip", "knee"], position=[0.5 + 0.2 * t, -1.0 - 0.3 * t], velocity=[0.2, -0.3])


def _imu(t: float) -> dict[str, Any]:
    return imu((0.0, 0.0, np.sin(0.1 * t), 1.0), (0.01 * t, 0.02, 0.03), (0.0, 0.1 * t, 9.81))


def _ft(t: float) -> dict[str, Any]:
    return wrench((1.0 + 2.0 * t, 2.0, 3.0), (0.1, 0.2 - t, 0.3))


def _robot(path: Path, storage: str = "sqlite3") -> Path:
    """1 s of a robot: joints at 100 Hz, an IMU at 400 Hz, an F/T sensor at 1 kHz, chatter, and
    an advertised topic that never published."""
    return write_bag(path, {
        "/joint_states": ("sensor_msgs/msg/JointState", _messages(100, 100, _js)),
        "/imu": ("sensor_msgs/msg/Imu", _messages(400, 400, _imu)),
        "/ft": ("geometry_msgs/msg/WrenchStamped", _messages(1000, 1000, _ft)),
        "/chatter": ("std_msgs/msg/String", [(T0, T0, {"data": "hello"})]),
        "/idle": ("sensor_msgs/msg/JointState", []),
    }, storage)


@pytest.fixture(scope="module", params=list(STORAGES))
def bag(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _robot(tmp_path_factory.mktemp("bags") / f"robot_{request.param}", request.param)


def test_each_message_type_reads_with_its_values_names_and_header_stamps(bag: Path) -> None:
    js = ros.read(bag, topics=["/joint_states"])
    assert js.channel_names == ("/joint_states/position/hip", "/joint_states/position/knee",
                                "/joint_states/velocity/hip", "/joint_states/velocity/knee")  # no effort: empty
    np.testing.assert_array_equal(js.times, [ns / 10**9 for ns in _times(100, 100)])  # header.stamp, to the float64 nearest the ns
    assert js.rate_hz is None and js.is_uniform
    np.testing.assert_array_equal(js.channel("/joint_states/position/hip"),
                                  _expected(100, 100, _js, lambda m: m["position"][0]))
    np.testing.assert_array_equal(js.channel("/joint_states/velocity/knee"), np.full(100, -0.3))

    im = ros.read(bag, topics="/imu")  # one name may be a str
    assert im.channel_names == tuple(f"/imu/{p}/{a}" for p, axes in (("orientation", "xyzw"), ("angular_velocity", "xyz"),
                                                                       ("linear_acceleration", "xyz")) for a in axes)
    assert im.unit("/imu/angular_velocity/x") == "rad/s" and im.unit("/imu/linear_acceleration/z") == "m/s^2"
    assert len(im) == 400
    np.testing.assert_array_equal(im.channel("/imu/orientation/z"), _expected(400, 400, _imu, lambda m: m["orientation"].z))
    np.testing.assert_array_equal(im.channel("/imu/linear_acceleration/z"), np.full(400, 9.81))

    ft = ros.read(bag, topics=["/ft"])
    assert ft.channel_names == ("/ft/force/x", "/ft/force/y", "/ft/force/z", "/ft/torque/x", "/ft/torque/y", "/ft/torque/z")
    assert ft.units == ("N",) * 3 + ("N m",) * 3
    np.testing.assert_array_equal(ft.channel("/ft/force/x"), _expected(1000, 1000, _ft, lambda m: m["wrench"].force.x))
    np.testing.assert_array_equal(ft.channel("/ft/torque/y"), _expected(1000, 1000, _ft, lambda m: m["wrench"].torque.y))


def test_every_readable_topic_goes_on_the_fastest_topics_clock(bag: Path) -> None:
    rec = pts.io.load(bag)  # JointState, Imu, WrenchStamped topics; not the chatter or the idle one
    assert rec.channel_names[:4] == ros.read(bag, topics=["/joint_states"]).channel_names
    assert rec.channel_names[4] == "/imu/orientation/x" and rec.channel_names[-1] == "/ft/torque/z"
    assert rec.rate_hz == 1000.0 and rec.is_uniform  # the F/T's median rate
    t = _rel(rec.times)
    assert t[0] == pytest.approx(0.0, abs=1e-9) and t[-1] == pytest.approx(0.99, abs=1e-6)  # the span all cover
    assert len(rec) == 991
    # Linear signals: interpolation onto the 1 kHz grid is exact.
    np.testing.assert_allclose(rec.channel("/joint_states/position/knee"), -1.0 - 0.3 * t, atol=1e-6)
    np.testing.assert_allclose(rec.channel("/imu/angular_velocity/x"), 0.01 * t, atol=1e-6)
    np.testing.assert_allclose(rec.channel("/ft/force/x"), 1.0 + 2.0 * t, atol=1e-6)
    # Same as pts.combine of the topics' own streams at that rate.
    parts = [ros.read(bag, topics=[name]) for name in ("/joint_states", "/imu", "/ft")]
    np.testing.assert_array_equal(rec.data, pts.combine(parts, 1000.0).data)


def test_a_rate_and_channels_choose_the_clock_and_the_columns(bag: Path) -> None:
    rec = ros.read(bag, rate_hz=200.0, channels=["/ft/force/x", "/joint_states/position/hip"])
    assert rec.channel_names == ("/ft/force/x", "/joint_states/position/hip") and rec.rate_hz == 200.0
    t = _rel(rec.times)
    np.testing.assert_allclose(np.diff(t), 0.005, atol=1e-6)
    # The 1 kHz F/T is low-passed before it is sampled at 200 Hz: a linear trend comes through.
    np.testing.assert_allclose(rec.channel("/ft/force/x"), 1.0 + 2.0 * t, atol=1e-6)
    np.testing.assert_allclose(rec.channel("/joint_states/position/hip"), 0.5 + 0.2 * t, atol=1e-6)
    one = ros.read(bag, topics=["/joint_states"], rate_hz=50.0)  # one topic: resampled too
    assert one.rate_hz == 50.0 and len(one) == 50


def test_the_receive_time_is_an_option(bag: Path) -> None:
    header = ros.read(bag, topics=["/ft"])
    rx = ros.read(bag, topics=["/ft"], clock="receive")
    np.testing.assert_array_equal(rx.times, [(ns + LAG_NS) / 10**9 for ns in _times(1000, 1000)])
    np.testing.assert_allclose(rx.times - header.times, 1.5e-3, atol=1e-6)
    np.testing.assert_array_equal(rx.data, header.data)
    with pytest.raises(ValueError, match="clock must be one of"):
        ros.read(bag, clock="tx")


def test_load_takes_the_folder_its_metadata_or_its_storage_file(bag: Path) -> None:
    ref = pts.io.load(bag, topics=["/imu"])
    storage = next(p for p in bag.iterdir() if p.suffix in ros.SUFFIXES)
    for path in (bag / "metadata.yaml", storage, str(bag)):
        assert ros.is_bag(path)
        assert pts.io.load(path, topics=["/imu"]) == ref
    assert not ros.is_bag(bag.parent) and not ros.is_bag(bag.parent / "x.csv")
    assert ros.list_topics(bag) == {"/chatter": ("std_msgs/msg/String", 1), "/ft": ("geometry_msgs/msg/WrenchStamped", 1000),
                                    "/idle": ("sensor_msgs/msg/JointState", 0), "/imu": ("sensor_msgs/msg/Imu", 400),
                                    "/joint_states": ("sensor_msgs/msg/JointState", 100)}


def test_joints_are_matched_by_name_and_empty_or_nan_fields_left_out(tmp_path: Path) -> None:
    msgs: list[Message] = []
    for k in range(6):
        ns = T0 + k * 10_000_000
        names = ["a", "b"] if k % 2 == 0 else ["b", "a"]  # two drivers' order
        pos = {"a": 1.0 + k, "b": -1.0 - k}
        msgs.append((ns, ns + LAG_NS, joint_state(names, position=[pos[n] for n in names],
                                                  effort=[np.nan, np.nan])))  # effort not measured
    rec = ros.read(write_bag(tmp_path / "b", {"/j": ("sensor_msgs/msg/JointState", msgs)}))
    assert rec.channel_names == ("/j/position/a", "/j/position/b")  # all-NaN effort: left out
    np.testing.assert_array_equal(rec.channel("/j/position/a"), 1.0 + np.arange(6))
    np.testing.assert_array_equal(rec.channel("/j/position/b"), -1.0 - np.arange(6))


def test_a_joint_some_messages_lack_is_a_gap(tmp_path: Path) -> None:
    msgs: list[Message] = [(T0 + k * 10**7, T0 + k * 10**7, joint_state(["a", "b"] if k != 2 else ["a"],
                                                                       position=[float(k), 10.0 * k][: 1 if k == 2 else 2]))
                           for k in range(5)]
    path = write_bag(tmp_path / "b", {"/j": ("sensor_msgs/msg/JointState", msgs)})
    with pytest.raises(RecordingFileError, match=r"/j message 2, channel '/j/position/b': missing or NaN.*nan='interpolate'"):
        ros.read(path)
    rec = pts.io.load(path, nan="interpolate")
    np.testing.assert_allclose(rec.channel("/j/position/b"), [0.0, 10.0, 20.0, 30.0, 40.0])


def test_an_imu_without_orientation_leaves_it_out(tmp_path: Path) -> None:
    msgs = _messages(100, 10, lambda t: imu((0, 0, 0, 1), (t, 0, 0), (0, 0, 9.8), no_orientation=True))
    rec = ros.read(write_bag(tmp_path / "b", {"/imu": ("sensor_msgs/msg/Imu", msgs)}))
    assert rec.channel_names[0] == "/imu/angular_velocity/x" and rec.n_channels == 6


def test_messages_are_put_in_stamp_order(tmp_path: Path) -> None:
    # Received out of the order they were stamped in (two sensors on one topic, say).
    msgs: list[Message] = [(T0 + s * 10**7, T0 + k * 10**7, wrench((float(s), 0, 0), (0, 0, 0)))
                           for k, s in enumerate([0, 2, 1, 3])]
    rec = ros.read(write_bag(tmp_path / "b", {"/ft": ("geometry_msgs/msg/WrenchStamped", msgs)}))
    np.testing.assert_array_equal(rec.channel("/ft/force/x"), [0, 1, 2, 3])
    np.testing.assert_allclose(_rel(rec.times), np.array([0, 1, 2, 3]) * 0.01, atol=1e-6)


def test_a_bag_without_message_definitions_reads_with_the_standard_types(tmp_path: Path) -> None:
    # Bags recorded before ROS 2 Iron (sqlite3, schema 3) hold no message definitions.
    path = write_bag(tmp_path / "humble", {"/ft": ("geometry_msgs/msg/WrenchStamped", _messages(100, 5, _ft))})
    with sqlite3.connect(next(path.glob("*.db3"))) as db:
        db.execute("DELETE FROM message_definitions")
    rec = ros.read(path)
    np.testing.assert_array_equal(rec.channel("/ft/force/x"), _expected(100, 5, _ft, lambda m: m["wrench"].force.x))


@pytest.mark.parametrize(("topics", "message"), [
    (["/chatter"], r"topics of a type pts cannot read: /chatter \(std_msgs/msg/String\); it reads sensor_msgs/msg/JointState"),
    (["/imu", "/nope", "/nada"], r"no topic '/nope', '/nada'; the bag's topics: /chatter \(std_msgs/msg/String, 1 message\), "
                                 r"/ft \(geometry_msgs/msg/WrenchStamped, 1000 messages\)"),
    (["/idle"], "topics with no messages: /idle"),
    ([], "topics= is empty"),
    (["/imu", "/imu"], r"topics= repeats \['/imu'\]"),
])
def test_topic_errors_name_the_bag_and_what_it_has(bag: Path, topics: list[str], message: str) -> None:
    with pytest.raises(RecordingFileError, match=message) as e:
        pts.io.load(bag, topics=topics)
    assert str(e.value).startswith(f"{bag}: ")


def test_a_bag_without_readable_topics_lists_what_it_has(tmp_path: Path) -> None:
    path = write_bag(tmp_path / "b", {"/chatter": ("std_msgs/msg/String", [(T0, T0, {"data": "x"})]),
                                      "/idle": ("sensor_msgs/msg/Imu", [])})
    with pytest.raises(RecordingFileError, match=r"no topic of type sensor_msgs/msg/JointState, sensor_msgs/msg/Imu, "
                       r"geometry_msgs/msg/WrenchStamped with messages; the bag's topics: /chatter \(std_msgs/msg/String"):
        ros.read(path)


def test_bad_contents_are_errors_naming_the_topic(tmp_path: Path) -> None:
    unset = [(0, T0 + k * 10**7, wrench((1, 2, 3), (4, 5, 6))) for k in range(3)]  # header.stamp never set
    path = write_bag(tmp_path / "unset", {"/ft": ("geometry_msgs/msg/WrenchStamped", unset)})
    with pytest.raises(RecordingFileError, match=r"/ft: 2 messages have the header stamp of the one before.*clock='receive'"):
        ros.read(path)
    assert len(ros.read(path, clock="receive")) == 3

    ragged = [(T0, T0, joint_state(["a", "b"], position=[1.0]))]
    with pytest.raises(RecordingFileError, match="/j message 0: 1 position values for 2 joint names"):
        ros.read(write_bag(tmp_path / "ragged", {"/j": ("sensor_msgs/msg/JointState", ragged)}))

    apart = write_bag(tmp_path / "apart", {
        "/a": ("geometry_msgs/msg/WrenchStamped", _messages(100, 10, _ft)),
        "/b": ("geometry_msgs/msg/WrenchStamped", _messages(100, 10, _ft, start_ns=T0 + 5 * 10**9)),
    })
    with pytest.raises(RecordingFileError, match=r"the topics share no time span \(/a 1700000000\.000000\.\.1700000000\.090000 s, /b 1700000005\.000000"):
        ros.read(apart)
    assert len(ros.read(apart, topics=["/b"])) == 10

    inf = [(T0 + k * 10**7, T0 + k * 10**7, wrench((np.inf if k == 1 else 0.0, 0, 0), (0, 0, 0))) for k in range(3)]
    with pytest.raises(RecordingFileError, match="/ft message 1, channel '/ft/force/x': infinite value"):
        ros.read(write_bag(tmp_path / "inf", {"/ft": ("geometry_msgs/msg/WrenchStamped", inf)}))

    with pytest.raises(RecordingFileError, match=r"missing channels \['/ft/force/w'\]"):
        ros.read(tmp_path / "unset", clock="receive", channels=["/ft/force/w"])
    with pytest.raises(RecordingFileError, match="no time column"):
        pts.io.load(tmp_path / "unset", time_column="t")


def test_damaged_and_missing_bags(tmp_path: Path, bag: Path) -> None:
    with pytest.raises(FileNotFoundError):
        pts.io.load(tmp_path / "absent.mcap")
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not a bag at all")
    with pytest.raises(RecordingFileError, match="junk.mcap: cannot be read as a ROS 2 bag"):
        pts.io.load(junk)
    cut = tmp_path / "cut"
    shutil.copytree(bag, cut)
    storage = next(p for p in cut.iterdir() if p.suffix in ros.SUFFIXES)
    storage.write_bytes(storage.read_bytes()[: storage.stat().st_size // 3])  # a recorder that died
    with pytest.raises(RecordingFileError, match=f"{cut}: cannot be read as a ROS 2 bag"):
        pts.io.load(cut)
    (cut / "metadata.yaml").write_text("rosbag2_bagfile_information: {version: 99}\n")
    with pytest.raises(RecordingFileError, match="cannot be read as a ROS 2 bag"):
        pts.io.load(cut)


def test_without_rosbags_the_error_says_how_to_install_it(bag: Path, monkeypatch: pytest.MonkeyPatch,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setitem(sys.modules, "rosbags.highlevel", None)  # import rosbags.highlevel fails
    with pytest.raises(ImportError, match=r'pip install "pts\[ros\]"'):
        pts.io.load(bag)
    assert main(["encode", str(bag), "-q"]) == 1
    assert capsys.readouterr().err == 'pts encode: error: reading ROS 2 bags needs rosbags: pip install "pts[ros]"\n'


def test_pts_encode_reads_a_bag_and_reports_its_errors_in_one_line(bag: Path, tmp_path: Path,
                                                                    capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["encode", str(bag), "-q", "--rate", "100"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["trials"][0]["n_samples"] == 100 and out["trials"][0]["rate_hz"] == 100.0
    assert out["specs"][0]["channel"] == "/joint_states/position/hip"
    junk = tmp_path / "junk.db3"
    junk.write_bytes(b"SQLite format 3\x00" + bytes(200))
    unset = write_bag(tmp_path / "unset", {"/ft": ("geometry_msgs/msg/WrenchStamped",
                                                   [(0, T0 + k, wrench((1, 2, 3), (4, 5, 6))) for k in range(3)])})
    for args, message in [([str(junk)], f"{junk}: cannot be read as a ROS 2 bag"),
                          ([str(tmp_path / "absent.mcap")], "absent.mcap: No such file or directory"),
                          ([str(unset)], "/ft: 2 messages have the header stamp"),
                          ([str(bag), "--time-column", "t"], "a ROS bag has no time column")]:
        assert main(["encode", *args, "-q"]) == 1
        err = capsys.readouterr().err
        assert err.startswith("pts encode: error: ") and message in err and len(err.splitlines()) == 1, err
    # And as a real command: no traceback.
    root = Path(__file__).resolve().parents[1]
    r = subprocess.run([sys.executable, "-m", "pts.cli", "encode", str(junk), "-q"], capture_output=True, text=True,
                       cwd=root, env={"PYTHONPATH": str(Path(pts.__file__).parents[1]), "PATH": "/usr/bin:/bin"})
    assert r.returncode == 1 and r.stdout == "" and "Traceback" not in r.stderr
    assert r.stderr.startswith(f"pts encode: error: {junk}: cannot be read as a ROS 2 bag")
