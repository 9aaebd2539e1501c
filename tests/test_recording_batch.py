"""pts.batch: one clock for many trials, encoding them (also on threads), and their summaries."""

from __future__ import annotations

import numpy as np
import pytest

import pts
from pts.batch import common_clock, encode_many, summary
from pts.demo import example_recordings, example_specs
from pts.recording import Recording


def _trials(n: int = 5) -> list[Recording]:
    return [Recording(example_recordings(s)[s % 2], rate_hz=200.0, channel_names=tuple("ABCD")) for s in range(n)]


def _specs() -> list[pts.SensorSpec]:
    return [pts.SensorSpec(s.symbol, 10, 10, channel=s.symbol) for s in example_specs()]


def test_threads_give_the_same_encodings_in_order() -> None:
    recs, specs = _trials(), _specs()
    seen: list[tuple[int, int]] = []
    one = encode_many(recs, specs)
    many = encode_many(recs, specs, workers=3, progress=lambda i, n: seen.append((i, n)))
    assert [e.string for e in one] == [e.string for e in many] == [pts.encode(r, specs).string for r in recs]
    for a, b in zip(one, many):
        np.testing.assert_array_equal(a.scores, b.scores)
    assert seen == [(i, 5) for i in range(1, 6)]
    with pytest.raises(ValueError, match="workers must be >= 1"):
        encode_many(recs, specs, workers=0)


def test_the_core_batch_equals_one_call_per_recording() -> None:
    # pts.encoding.encode_each: every recording in one core call on 2 threads, short ones
    # (an empty PTS) and chunks of the list included.
    recs = _trials(7) + [Recording(example_recordings(0)[0][:15], rate_hz=200.0, channel_names=tuple("ABCD"))]
    specs = _specs()
    got = pts.encoding.encode_each(recs, specs, threads=2)
    want = [pts.encode(r, specs) for r in recs]
    assert [e.string for e in got] == [e.string for e in want]
    assert got[-1].string == ""
    for a, b in zip(got, want):
        np.testing.assert_array_equal(a.event_times, b.event_times)
        np.testing.assert_array_equal(a.scores, b.scores)
        assert a.symbols == b.symbols
    assert pts.encoding.encode_each([], specs, threads=2) == []
    many = encode_many(recs * 20, specs, workers=2)  # 160 recordings: three chunks
    assert [e.string for e in many] == [e.string for e in want] * 20


def test_a_bad_recording_is_named_by_its_position() -> None:
    # The Python layer rejects non-finite data first; the core names the recording too.
    recs = [r.data for r in _trials(4)]
    bad = np.array(recs[2], copy=True)
    bad[30, 1] = np.nan
    with pytest.raises(ValueError, match="finite"):
        pts.encoding.encode_each([recs[0], bad], [pts.SensorSpec(c, 10, 10) for c in "ABCD"], threads=2)
    unnamed = [pts.SensorSpec(c, 10, 10) for c in "ABCD"]
    with pytest.raises(ValueError, match="finite"):
        encode_many(recs[:2] + [bad] + recs[3:], unnamed, workers=2)
    opts = [s.core_options() for s in unnamed]
    with pytest.raises(ValueError, match=r"recording 2: .*finite"):
        pts._core.encode_many([recs[0], recs[1], bad, recs[3]], opts, threads=2)
    for bad_threads in (0, -1):
        with pytest.raises(ValueError, match="threads must be >= "):
            pts._core.encode_many(recs, opts, threads=bad_threads)


def test_common_clock() -> None:
    recs = _trials(2)
    assert common_clock(recs) == recs
    slow = Recording(np.zeros((50, 4)), rate_hz=100.0, channel_names=tuple("ABCD"))
    with pytest.raises(ValueError, match=r"different rates \(100 to 200 Hz\)"):
        common_clock([recs[0], slow])
    both = common_clock([recs[0], slow], rate_hz=100.0)
    assert [r.rate_hz for r in both] == [100.0, 100.0] and len(both[0]) == 200
    uneven = Recording(np.zeros((4, 1)), time=[0.0, 0.1, 0.3, 0.4])
    with pytest.raises(ValueError, match="trial 1: time stamps are not evenly spaced"):
        common_clock([recs[0], uneven])
    stamped = Recording(np.zeros((4, 1)), time=[1.0, 1.005, 1.01, 1.015])  # 200 Hz by its stamps
    assert common_clock([recs[0], stamped])[1] is stamped


def test_summary_lists_every_event_with_its_time() -> None:
    rec = Recording(example_recordings(0)[0], time=2.0 + np.arange(400) / 200.0, channel_names=tuple("ABCD"))
    enc = pts.encode(rec, _specs())
    s = summary(enc, rec, "t.csv")
    assert s["trial"] == "t.csv" and s["pts"] == enc.string and s["n_events"] == len(enc) > 0
    assert s["rate_hz"] == pytest.approx(200.0) and s["duration_s"] == pytest.approx(399 / 200)
    assert [e["symbol"] for e in s["events"]] == list(enc.string)
    np.testing.assert_allclose([e["time_s"] for e in s["events"]], 2.0 + enc.event_times / 200.0)


def test_load_trials_puts_files_on_one_clock(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from pts import io
    from pts.batch import load_trials

    a, b = tmp_path / "a.npz", tmp_path / "b.csv"
    io.save(Recording(np.zeros((40, 1)), rate_hz=200.0, channel_names=("q",)), a)
    io.save(Recording(np.ones((20, 1)), rate_hz=100.0, channel_names=("q",)), b)
    with pytest.raises(ValueError, match=r"different rates \(100 to 200 Hz\)"):
        load_trials([a, b])
    same = load_trials([a, b], rate_hz=100.0)
    assert [len(r) for r in same] == [20, 20] and [r.rate_hz for r in same] == [100.0, 100.0]
    raw = tmp_path / "raw.csv"
    raw.write_text("q\n1\n2\n3\n")
    (r,) = load_trials([raw], input_rate_hz=50.0)
    np.testing.assert_allclose(r.times, [0.0, 0.02, 0.04])
    uneven = tmp_path / "uneven.csv"
    uneven.write_text("time,q\n0,1\n0.1,2\n0.3,3\n")
    with pytest.raises(ValueError, match=r"uneven\.csv: time stamps are not evenly spaced"):
        load_trials([a, uneven])


def test_every_core_entry_point_refuses_fewer_than_one_thread() -> None:
    # The core's own rule (the Python layer checks too): None is every core, 0 and -1 are refused.
    x = np.column_stack([np.sin(0.1 * np.arange(120.0)) + 0.01 * np.arange(120.0)] * 2)
    opts = [pts.SensorSpec(c, 10, 10).core_options() for c in "AB"]
    seqs = [np.array([0, 1, 2, 1], dtype=np.int64)] * 3
    calls = {
        "encode": lambda t: pts._core.encode(x, opts, threads=t),
        "encode_many": lambda t: pts._core.encode_many([x, x], opts, threads=t),
        "encode_prefixes": lambda t: pts._core.encode_prefixes(x, opts, [60, 120], threads=t),
        "lcs_matrix": lambda t: pts._core.lcs_matrix(seqs, seqs, threads=t),
    }
    for name, call in calls.items():
        call(None)
        call(1)
        for bad in (0, -1):
            with pytest.raises(ValueError, match="threads must be >= 1"):
                call(bad)
