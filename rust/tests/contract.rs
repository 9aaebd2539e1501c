//! The core's contract, tested through its public API as a Rust user calls it (docs/rsst.md,
//! docs/api.md): shapes and ranges, invariances, streaming equal to offline, and errors —
//! never a panic — on bad input. The kernels' own unit tests sit next to them in `rust/src/`.

use pts::detect::{detect, DetectParams};
use pts::dtw::{dtw, dtw_matrix, Metric};
use pts::encode::{encode, ChannelSpec};
use pts::lcs::{lcs, lcs_len, lcs_len_str, select_reference, similarity_pts};
use pts::lcs_timed::lcs_len_timed;
use pts::peaks::PeakParams;
use pts::rsst::{rsst, Method, Normalize, RsstParams, RsstStream};

/// Uniform noise in [-0.5, 0.5) from a 64-bit LCG (reproducible without a dependency).
fn noise(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
        .collect()
}

/// Levels 0, 2, 1 (changes at 200 and 400) with noise of amplitude 0.1.
fn steps(n: usize, seed: u64) -> Vec<f64> {
    let e = noise(n, seed);
    (0..n)
        .map(|i| [0.0, 2.0, 1.0][(i / 200).min(2)] + 0.1 * e[i])
        .collect()
}

#[test]
fn rsst_is_a_score_in_0_1_for_every_sample_and_zero_outside_the_scored_range() {
    let x = steps(600, 1);
    for (n_r, n_c) in [(10, 10), (8, 4), (30, 30)] {
        let p = RsstParams::new(n_r, n_c);
        let y = rsst(&x, &p).expect("a finite series long enough");
        assert_eq!(y.len(), x.len());
        assert!(y.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)));
        assert_eq!(y.iter().cloned().fold(0.0, f64::max), 1.0, "global normalisation");
        let (lo, hi) = p.scored_range(x.len()).expect("scored");
        assert!(y[..lo].iter().chain(&y[hi + 1..]).all(|&v| v == 0.0));
        let peak = (0..y.len()).max_by(|&a, &b| y[a].total_cmp(&y[b])).expect("non-empty");
        assert!(peak.abs_diff(200) <= 3 * n_r || peak.abs_diff(400) <= 3 * n_r, "{n_r}×{n_c}: peak at {peak}");
    }
}

#[test]
fn rsst_is_invariant_to_scaling_but_not_to_an_offset() {
    let x = steps(500, 2);
    let p = RsstParams::new(10, 10);
    let y = rsst(&x, &p).expect("scores");
    let scaled: Vec<f64> = x.iter().map(|v| 3.7 * v).collect();
    let shifted: Vec<f64> = x.iter().map(|v| v + 5.0).collect();
    let ys = rsst(&scaled, &p).expect("scores");
    let yo = rsst(&shifted, &p).expect("scores");
    assert!(y.iter().zip(&ys).all(|(a, b)| (a - b).abs() <= 1e-9));
    assert!(y.iter().zip(&yo).any(|(a, b)| (a - b).abs() > 1e-3), "the DC level leads the Hankel matrix");
}

#[test]
fn fast_mode_is_within_one_hundredth_of_exact_mode() {
    let x = steps(2000, 3);
    for (n_r, n_c) in [(10, 10), (30, 30)] {
        let exact = rsst(&x, &RsstParams::new(n_r, n_c)).expect("exact");
        let mut p = RsstParams::new(n_r, n_c);
        p.method = Method::parse("fast", None).expect("a method name");
        let fast = rsst(&x, &p).expect("fast");
        let worst = exact.iter().zip(&fast).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(worst <= 0.01, "{n_r}×{n_c}: |fast − exact| up to {worst}");
    }
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let p = RsstParams::new(10, 10);
    let mut x = steps(300, 4);
    x[17] = f64::NAN;
    assert!(rsst(&x, &p).is_err());
    assert!(rsst(&steps(30, 4), &p).is_err(), "shorter than one scored step");
    assert!(rsst(&[], &p).is_err());
    assert!(rsst(&steps(300, 4), &RsstParams::new(1, 10)).is_err(), "n_r < 2");
    assert!(dtw(&[], &[1.0], None, Metric::Euclidean).is_err());
    assert!(dtw(&[1.0; 10], &[1.0; 20], Some(2), Metric::Euclidean).is_err(), "band narrower than the length gap");
    assert!(similarity_pts(&[], &[1, 2]).is_err());
    assert!(lcs_len_timed(&[1, 2], &[0.0], &[1], &[0.0], 0.1).is_err(), "times as long as the codes");
    assert!(detect(&[vec![1.0, f64::INFINITY, 0.0]], &DetectParams::default()).is_err());
}

#[test]
fn a_stream_gives_the_offline_scores_bit_for_bit_whatever_the_chunks() {
    let x = steps(700, 5);
    let mut p = RsstParams::new(10, 8);
    p.normalize = Normalize::Local;
    let offline = rsst(&x, &p).expect("scores");
    for chunk in [1, 7, 64, 700] {
        let mut s = RsstStream::new(p.clone()).expect("local normalisation streams");
        let mut out = Vec::new();
        for part in x.chunks(chunk) {
            out.extend(s.push(part).expect("finite samples"));
        }
        out.extend(s.finish().expect("finish"));
        assert_eq!(out, offline, "chunks of {chunk}");
    }
    let mut global = RsstParams::new(10, 8);
    global.normalize = Normalize::Global;
    assert!(RsstStream::new(global).is_err(), "a global maximum needs the whole series");
}

fn spec(n_r: usize, n_c: usize) -> ChannelSpec {
    ChannelSpec { rsst: RsstParams::new(n_r, n_c), peaks: PeakParams { window: n_r, threshold: 0.1 } }
}

#[test]
fn a_recordings_pts_is_sorted_by_time_and_matches_itself() {
    let a = steps(600, 6);
    let b: Vec<f64> = steps(600, 7).iter().rev().cloned().collect();
    let specs = [spec(10, 10), spec(8, 4)];
    let enc = encode(&[&a, &b], &specs).expect("two channels");
    assert_eq!(enc.codes.len(), enc.event_times.len());
    assert!(enc.event_times.windows(2).all(|w| w[0] <= w[1]));
    assert!(enc.codes.iter().all(|&c| (c as usize) < specs.len()));
    assert_eq!(enc.codes.len(), enc.times.iter().map(Vec::len).sum::<usize>());
    assert_eq!(similarity_pts(&enc.codes, &enc.codes).expect("non-empty"), 1.0);
    let other = encode(&[&b, &a], &specs).expect("two channels");
    let (i_r, sums) = select_reference(&[&enc.codes, &other.codes, &enc.codes]).expect("three");
    assert_eq!(sums.len(), 3);
    assert!(i_r == 0 || sums[i_r] > sums[0], "ties go to the lowest index");
}

#[test]
fn lcs_agrees_across_its_entry_points() {
    let a = [1u32, 2, 3, 2, 1, 4, 2];
    let b = [2u32, 1, 2, 3, 4, 1];
    let n = lcs_len(&a, &b);
    let common = lcs(&a, &b).expect("a subsequence");
    assert_eq!(common.len(), n);
    for s in [&a[..], &b[..]] {
        let mut it = s.iter();
        assert!(common.iter().all(|c| it.any(|x| x == c)), "a subsequence of both");
    }
    assert_eq!(lcs_len_str("ABCBADB", "BABCDA"), n);
    let (ta, tb) = (vec![0.0; a.len()], vec![0.0; b.len()]);
    assert_eq!(lcs_len_timed(&a, &ta, &b, &tb, f64::INFINITY).expect("times"), n);
    let long: Vec<u32> = (0..3000).map(|i| (i * 7 % 13) as u32).collect();
    assert_eq!(lcs_len(&long, &long), long.len(), "multi-word: a sequence with itself");
}

#[test]
fn dtw_is_a_symmetric_distance_and_the_matrix_is_its_pairs_bit_for_bit() {
    let series: Vec<Vec<f64>> = [(50, 8), (70, 9), (64, 10), (33, 11)].iter().map(|&(n, s)| steps(n, s)).collect();
    let refs: Vec<&[f64]> = series.iter().map(Vec::as_slice).collect();
    for metric in [Metric::Euclidean, Metric::Abs] {
        let m = dtw_matrix(&refs, None, None, metric, Some(1)).expect("all pairs");
        for (i, a) in refs.iter().enumerate() {
            assert_eq!(dtw(a, a, None, metric).expect("same"), 0.0);
            for (j, b) in refs.iter().enumerate() {
                let d = dtw(a, b, None, metric).expect("pair");
                assert_eq!(d.to_bits(), dtw(b, a, None, metric).expect("pair").to_bits());
                assert_eq!(m[i * refs.len() + j].to_bits(), d.to_bits(), "[{i}, {j}]");
            }
        }
    }
}

#[test]
fn the_detector_finds_steps_and_nothing_in_noise() {
    let params = DetectParams::default();
    for seed in 0..5 {
        let quiet = detect(&[noise(3000, 100 + seed)], &params).expect("noise");
        assert!(quiet.change_points.is_empty(), "seed {seed}: {:?}", quiet.change_points);
    }
    let found = detect(&[steps(600, 12)], &params).expect("steps");
    assert_eq!(found.change_points.len(), 2, "{:?}", found.change_points);
    assert!(found.change_points[0].abs_diff(200) <= 5 && found.change_points[1].abs_diff(400) <= 5);
    assert_eq!(found.per_channel.len(), 1);
    assert!(found.scores[0].iter().all(|v| (0.0..=1.0).contains(v)));
}
