"""pts.encode / pts.encode_prefixes / pts.SensorSpec against the reference (api.md)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import pts
from pts import SensorSpec

try:
    from . import reference as R
except ImportError:
    import reference as R


def recording(seed: int, n: int, channels: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([R.piecewise_signal(rng, n, n_segments=5) for _ in range(channels)])


def assert_encoding_matches(got, want) -> None:
    assert isinstance(got, pts.Encoding)
    assert got.codes.dtype == np.int64 and got.event_times.dtype == np.int64
    np.testing.assert_array_equal(got.event_times, want.event_times)
    np.testing.assert_array_equal(got.codes, want.codes)
    assert isinstance(got.times, tuple) and len(got.times) == len(want.times)
    for a, b in zip(got.times, want.times):
        assert a.dtype == np.int64
        np.testing.assert_array_equal(a, b)
    assert got.scores.dtype == np.float64
    assert got.scores.shape == want.scores.shape
    np.testing.assert_allclose(got.scores, want.scores, rtol=0, atol=1e-9)
    assert got.symbols == want.symbols
    assert isinstance(got.symbols, tuple)
    assert got.string == want.string
    assert len(got) == len(want.codes)


SPEC_SETS = {
    "table-like": [
        SensorSpec("0", 10, 10), SensorSpec("1", 8, 6), SensorSpec("2", 12, 4, threshold=0.3),
        SensorSpec("a", 6, 6, peak_window=3), SensorSpec("b", 5, 9, g=-2),
    ],
    "options": [
        SensorSpec("x", 7, 5, l_rule="energy", score="angle", weights="sv"),
        SensorSpec("y", 6, 4, l_rule="fixed", l_fixed=2, noise_filter="score", spread="var"),
        SensorSpec("z", 9, 3, l_rule="gap", score="cos2", weights="uniform", normalize="local",
                   threshold=0.0, peak_window=20),
        SensorSpec("w", 5, 5, noise_filter="none", normalize="none", threshold=0.5, l_max=1,
                   e_mu=None),
        SensorSpec("v", 8, 8, e_mu=2.0, e_sigma=0.5, g=3, threshold=1.0),
    ],
    "long symbols": [
        SensorSpec("head", 8, 8, name="head gyro"), SensorSpec("l_arm", 6, 6),
        SensorSpec("r_arm", 10, 5), SensorSpec("hip", 4, 4, peak_window=1),
    ],
}


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("set_name", list(SPEC_SETS))
def test_encode_matches_reference(seed, set_name):
    specs = SPEC_SETS[set_name]
    rec = recording(seed, 400, len(specs))
    got = pts.encode(rec, specs)
    want = R.encode(rec, specs)
    assert len(want) > 0
    assert_encoding_matches(got, want)


def test_string_rendering():
    rec = recording(7, 300, 4)
    single = [SensorSpec(s, 6, 6) for s in "ABCD"]
    enc = pts.encode(rec, single)
    assert len(enc) > 3
    assert enc.string == "".join("ABCD"[c] for c in enc.codes)
    multi = [SensorSpec(s, 6, 6) for s in ["A", "B", "C", "DD"]]
    enc2 = pts.encode(rec, multi)
    np.testing.assert_array_equal(enc2.codes, enc.codes)
    assert enc2.string == " ".join(["A", "B", "C", "DD"][c] for c in enc.codes)


def test_ties_broken_by_spec_order():
    rec = recording(8, 300, 1)
    # three specs reading the same channel with the same parameters: identical event times
    specs = [SensorSpec("c", 7, 7, channel=0), SensorSpec("a", 7, 7, channel=0),
             SensorSpec("b", 7, 7, channel=0)]
    enc = pts.encode(rec, specs)
    k = len(enc.times[0])
    assert k > 0
    np.testing.assert_array_equal(enc.codes, np.tile([0, 1, 2], k))
    np.testing.assert_array_equal(enc.event_times, np.repeat(enc.times[0], 3))
    assert enc.string == "cab" * k
    assert_encoding_matches(enc, R.encode(rec, specs))


def test_events_sorted_and_consistent_with_times():
    specs = SPEC_SETS["table-like"]
    rec = recording(9, 500, len(specs))
    enc = pts.encode(rec, specs)
    assert np.all(np.diff(enc.event_times) >= 0)
    for i, ts in enumerate(enc.times):
        np.testing.assert_array_equal(enc.event_times[enc.codes == i], ts)
        np.testing.assert_array_equal(
            ts, pts.find_transitions(enc.scores[:, i], w=specs[i].peak_window or specs[i].n_r,
                                     threshold=specs[i].threshold))
        opts = {f: getattr(specs[i], f) for f in R._RSST_FIELDS}
        np.testing.assert_array_equal(enc.scores[:, i],
                                      pts.rsst(rec[:, i], specs[i].n_r, specs[i].n_c, **opts))


def test_channel_selection():
    rec = recording(10, 300, 3)
    names = ["fx", "fy", "fz"]
    by_pos = [SensorSpec("p", 6, 6), SensorSpec("q", 5, 5), SensorSpec("r", 7, 4)]
    by_index = [SensorSpec("p", 6, 6, channel=0), SensorSpec("q", 5, 5, channel=1),
                SensorSpec("r", 7, 4, channel=2)]
    by_name = [SensorSpec("p", 6, 6, channel="fx"), SensorSpec("q", 5, 5, channel="fy"),
               SensorSpec("r", 7, 4, channel="fz")]
    a = pts.encode(rec, by_pos)
    assert_encoding_matches(pts.encode(rec, by_index), R.encode(rec, by_pos))
    assert_encoding_matches(pts.encode(rec, by_name, channel_names=names), R.encode(rec, by_pos))
    assert_encoding_matches(a, R.encode(rec, by_pos))
    # permuted: spec order differs from column order
    perm = [SensorSpec("r", 7, 4, channel="fz"), SensorSpec("p", 6, 6, channel=0)]
    assert_encoding_matches(pts.encode(rec, perm, channel_names=names),
                            R.encode(rec, perm, channel_names=names))
    # a subset of the columns, and one column used twice
    twice = [SensorSpec("u", 6, 6, channel=2), SensorSpec("v", 9, 3, channel=2)]
    assert_encoding_matches(pts.encode(rec, twice), R.encode(rec, twice))


def test_sequence_of_channels_equals_2d():
    rec = recording(11, 320, 3)
    specs = SPEC_SETS["long symbols"][:3]
    a = pts.encode(rec, specs)
    want = R.encode(rec, specs)
    assert_encoding_matches(a, want)
    for cols in ([rec[:, i] for i in range(3)], [rec[:, i].tolist() for i in range(3)],
                 tuple(rec[:, i].copy() for i in range(3)), [rec[::1, i] for i in range(3)]):
        assert_encoding_matches(pts.encode(cols, specs), want)
    f32 = [rec[:, i].astype(np.float32) for i in range(3)]
    assert_encoding_matches(pts.encode(f32, specs), R.encode(np.column_stack(f32), specs))


@pytest.mark.parametrize("kind", ["float32", "fortran", "strided", "int"])
def test_accepted_recording_types(kind):
    rec = recording(12, 300, 2)
    if kind == "int":
        rec = np.round(rec * 100)
    given = {
        "float32": rec.astype(np.float32),
        "fortran": np.asfortranarray(rec),
        "strided": np.repeat(rec, 2, axis=1)[:, ::2],
        "int": rec.astype(np.int64),
    }[kind]
    as_f64 = rec.astype(np.float32).astype(np.float64) if kind == "float32" else rec
    specs = [SensorSpec("a", 6, 6), SensorSpec("b", 8, 4)]
    assert_encoding_matches(pts.encode(given, specs), R.encode(as_f64, specs))


def test_short_recording_gives_empty_pts():
    specs = [SensorSpec("a", 10, 10), SensorSpec("b", 5, 5), SensorSpec("c", 3, 2, g=4)]
    rec = recording(13, 200, 3)
    for n in [1, 2, 5, 17, 18, 19, 25, 37]:
        got = pts.encode(rec[:n], specs)
        want = R.encode(rec[:n], specs)
        assert_encoding_matches(got, want)
        assert got.scores.shape == (n, 3)
        for i, s in enumerate(specs):
            if n < R.min_length(s.n_r, s.n_c, s.g):
                assert len(got.times[i]) == 0
                assert np.all(got.scores[:, i] == 0.0)
    tiny = pts.encode(rec[:5], specs)
    assert len(tiny) == 0 and tiny.string == "" and tiny.codes.dtype == np.int64


def test_one_short_channel_does_not_affect_others():
    rec = recording(14, 60, 2)
    specs = [SensorSpec("big", 20, 20), SensorSpec("small", 4, 4)]  # big needs 78 samples
    enc = pts.encode(rec, specs)
    assert len(enc.times[0]) == 0 and np.all(enc.scores[:, 0] == 0)
    assert len(enc.times[1]) > 0
    assert_encoding_matches(enc, R.encode(rec, specs))


@pytest.mark.parametrize("seed", range(3))
def test_encode_prefixes_equals_encode_on_prefixes(seed):
    specs = SPEC_SETS["table-like"] if seed != 1 else SPEC_SETS["options"]
    rec = recording(20 + seed, 360, len(specs))
    rng = np.random.default_rng(seed)
    ends = [1, 10, 37, 38, 39, 40, 41, 60, 359, 360, *rng.integers(1, 361, 25).tolist(), 150, 150]
    got = pts.encode_prefixes(rec, specs, ends)
    assert isinstance(got, list) and len(got) == len(ends)
    for e, codes in zip(ends, got):
        assert isinstance(codes, np.ndarray) and codes.dtype == np.int64
        np.testing.assert_array_equal(codes, pts.encode(rec[:e], specs).codes, f"end={e}")
    for e, codes in list(zip(ends, got))[::5]:
        np.testing.assert_array_equal(codes, R.encode(rec[:e], specs).codes, f"end={e}")


def test_encode_prefixes_every_end():
    specs = [SensorSpec("a", 4, 4), SensorSpec("b", 5, 3, noise_filter="score")]
    rec = recording(30, 90, 2)
    ends = list(range(1, 91))
    got = pts.encode_prefixes(rec, specs, ends)
    for e, codes in zip(ends, got):
        np.testing.assert_array_equal(codes, pts.encode(rec[:e], specs).codes, f"end={e}")
    assert any(len(c) > 0 for c in got)
    assert pts.encode_prefixes(rec, specs, []) == []
    # a numpy array of ends works as well
    got2 = pts.encode_prefixes(rec, specs, np.array([20, 90]))
    np.testing.assert_array_equal(got2[1], got[89])


def test_encoding_and_spec_are_frozen():
    rec = recording(31, 200, 1)
    enc = pts.encode(rec, [SensorSpec("a", 5, 5)])
    with pytest.raises(dataclasses.FrozenInstanceError):
        enc.string = "x"  # type: ignore[misc]
    spec = SensorSpec("a", 5, 5)
    with pytest.raises(dataclasses.FrozenInstanceError):
        spec.n_r = 3  # type: ignore[misc]


def test_sensor_spec_defaults():
    s = SensorSpec("a", 5, 6)
    assert (s.symbol, s.n_r, s.n_c) == ("a", 5, 6)
    assert s.channel is None and s.name == ""
    assert s.g == 0 and s.l_rule == "tangent" and s.l_fixed is None and s.l_max is None
    assert s.score == "cos" and s.weights == "eig" and s.noise_filter == "signal"
    assert s.e_mu is None and s.e_sigma is None and s.spread == "std"
    assert s.normalize == "global" and s.threshold == 0.1 and s.peak_window is None
    assert SensorSpec("a", 5, 6) == SensorSpec("a", 5, 6)
    assert hash(SensorSpec("a", 5, 6)) == hash(SensorSpec("a", 5, 6))


def test_peak_window_default_is_n_r():
    rec = recording(32, 400, 1)
    a = pts.encode(rec, [SensorSpec("a", 9, 4)])
    b = pts.encode(rec, [SensorSpec("a", 9, 4, peak_window=9)])
    c = pts.encode(rec, [SensorSpec("a", 9, 4, peak_window=1)])
    np.testing.assert_array_equal(a.event_times, b.event_times)
    assert len(c) > len(a)  # a narrower neighbourhood finds more peaks


def test_numpy_integer_parameters_are_accepted():
    # numpy integers (e.g. from np.argmax or an int array of settings) are ints (numbers.Integral)
    rec = recording(33, 300, 2)
    i = np.int64
    plain = pts.encode(rec, [SensorSpec("a", 6, 5, channel=1, g=1, peak_window=4)])
    numpy = pts.encode(rec, [SensorSpec("a", i(6), i(5), channel=i(1), g=i(1), peak_window=i(4))])
    assert_encoding_matches(numpy, R.encode(rec, [SensorSpec("a", 6, 5, channel=1, g=1,
                                                             peak_window=4)]))
    np.testing.assert_array_equal(numpy.codes, plain.codes)
    x = rec[:, 0]
    np.testing.assert_array_equal(
        pts.rsst(x, np.int32(6), np.int64(5), g=np.int16(-2), l_rule="fixed", l_fixed=np.int64(2),
                 l_max=np.uint8(2), e_mu=np.float32(0.5)),
        pts.rsst(x, 6, 5, g=-2, l_rule="fixed", l_fixed=2, l_max=2, e_mu=0.5))
    np.testing.assert_array_equal(pts.find_transitions(x, w=np.int64(3)),
                                  pts.find_transitions(x, w=3))


def test_zero_sample_prefix_is_an_empty_pts():
    # api.md: a too-short recording gives no events and zero scores, "never an error"; and
    # encode_prefixes(rec, specs, [0]) must equal [encode(rec[:0], specs).codes]
    rec = recording(34, 100, 2)
    specs = [SensorSpec("a", 3, 3), SensorSpec("b", 2, 2)]
    (codes,) = pts.encode_prefixes(rec, specs, [0])
    assert codes.dtype == np.int64 and len(codes) == 0
    enc = pts.encode(rec[:0], specs)
    assert len(enc) == 0 and enc.string == ""
    assert enc.scores.shape == (0, 2)
    assert all(len(t) == 0 for t in enc.times)


def test_core_spec_is_built_once_and_left_out_of_pickles():
    import pickle

    from pts import _core

    spec = SensorSpec("a", 6, 6, l_rule="fixed", l_fixed=2)
    native = spec.core_spec()
    assert isinstance(native, _core.ChannelSpec) and spec.core_spec() is native
    back = pickle.loads(pickle.dumps(spec))
    assert back == spec and "_core_spec" not in back.__dict__
    rec = recording(5, 200, 2)
    # The core takes the native spec and the mapping alike, mixed in one list.
    mixed = _core.encode(rec, [native, SensorSpec("b", 8, 8).core_options()], threads=1)
    both = pts.encode(rec, [spec, SensorSpec("b", 8, 8)])
    np.testing.assert_array_equal(mixed[0], both.codes)
    np.testing.assert_array_equal(mixed[3], both.scores)


def test_a_spec_the_core_rejects_is_named_by_position():
    # The dataclass leaves some range checks to the core; the error still names the spec.
    bad = SensorSpec("b", 6, 6, l_max=0)
    with pytest.raises(ValueError, match=r"spec 1: .*l_max"):
        pts.encode(recording(6, 200, 2), [SensorSpec("a", 6, 6), bad])


@pytest.mark.parametrize("threshold", [0.1, 0.005])
def test_fast_mode_encodes_the_exact_pts(threshold):
    # Fast mode's skipped scores stay below min(0.01, threshold / 2): the same transitions.
    rec = recording(7, 1500, 3)
    shapes = [(10, 10), (30, 30), (12, 6)]
    exact = pts.encode(rec, [SensorSpec(str(i), a, b, threshold=threshold) for i, (a, b) in enumerate(shapes)])
    fast = pts.encode(
        rec, [SensorSpec(str(i), a, b, threshold=threshold, method="fast") for i, (a, b) in enumerate(shapes)]
    )
    np.testing.assert_array_equal(fast.codes, exact.codes)
    np.testing.assert_array_equal(fast.event_times, exact.event_times)
    assert np.abs(fast.scores - exact.scores).max() <= min(0.01, threshold / 2)
