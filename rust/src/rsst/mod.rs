//! Robust singular spectrum transformation (RSST): a change score per sample.
//!
//! Exactly the definition of `shared/docs/rsst.md` (0-based): block `B_k` covers
//! `x[k ..= k+n_r+n_c-2]`; at boundary t (between `x[t-1]` and `x[t]`) the past is
//! `B_{t-n_r-n_c+1}` and the future `B_{t+g}`; scores exist for
//! `n_r+n_c-1 ≤ t ≤ N-n_r-n_c+1-g` and are 0 elsewhere.
//! Each block is decomposed once, kept in a ring buffer while it is still needed as a past.

mod block;
mod bounds;
mod contrast;
mod dot;
mod eigen;
mod fast;
mod filter;
mod l_rule;
mod lanes;
mod params;
mod simd;
mod skip;
mod stream;
mod workspace;

pub(crate) use skip::FAST_TOL;
pub use stream::RsstStream;

pub use params::{
    default_exponents, LRule, Method, NoiseFilter, Normalize, RsstParams, ScoreKind, Spread,
    Weights,
};

use crate::error::{ensure_finite, Error, Result};
use block::{BlockFeatures, BlockSolver};

/// The change score of `x` (length N): values in [0, 1] with the default global normalisation.
///
/// Errors if a parameter is invalid, `x` is empty, not finite, or shorter than
/// [`RsstParams::min_len`].
pub fn rsst(x: &[f64], params: &RsstParams) -> Result<Vec<f64>> {
    check_input(x, params)?;
    scores(x, params, skip::FAST_TOL)
}

/// The change score of valid, long-enough, finite `x`; in fast mode within `tol` of the exact
/// score where [`skip`] applies (see there).
pub(crate) fn scores(x: &[f64], params: &RsstParams, tol: f64) -> Result<Vec<f64>> {
    let xhat = if skip::applies(params, tol) {
        skip::preliminary_bounded(x, params, tol)?
    } else {
        preliminary(x, params)?
    };
    Ok(finish(&xhat, x, params))
}

/// The preliminary score x̂ (before the noise filter), length N, after validating the input.
pub fn preliminary_checked(x: &[f64], params: &RsstParams) -> Result<Vec<f64>> {
    check_input(x, params)?;
    preliminary(x, params)
}

/// Errors if a parameter is invalid, `x` is empty, not finite, or too short for one score.
fn check_input(x: &[f64], params: &RsstParams) -> Result<()> {
    params.validate()?;
    if x.is_empty() {
        return Err(Error::invalid("the series is empty"));
    }
    ensure_finite(x, "the series")?;
    if params.scored_range(x.len()).is_none() {
        return Err(Error::invalid(format!(
            "the series has {} samples; n_r={}, n_c={}, g={} need at least {} (2·(n_r+n_c-1)+g)",
            x.len(),
            params.n_r,
            params.n_c,
            params.g,
            params.min_len()
        )));
    }
    Ok(())
}

/// Noise filter and normalisation of a preliminary score `xhat` of input `x` (same length).
pub fn finish(xhat: &[f64], x: &[f64], params: &RsstParams) -> Vec<f64> {
    let logs = filter::log_filtered(xhat, x, params);
    filter::normalize_log(&logs, params)
}

/// x̂ for valid, long-enough, finite input (unchecked).
pub(crate) fn preliminary(x: &[f64], p: &RsstParams) -> Result<Vec<f64>> {
    preliminary_where(x, p, None)
}

/// [`preliminary`] at the t where `needed[t]` (`None`: every t; len N), 0 elsewhere; only the
/// blocks those t read are decomposed.
pub(crate) fn preliminary_where(
    x: &[f64],
    p: &RsstParams,
    needed: Option<&[bool]>,
) -> Result<Vec<f64>> {
    let n = x.len();
    let mut out = vec![0.0; n];
    let Some((t_min, t_max)) = p.scored_range(n) else {
        return Ok(out);
    };
    let span = p.block_span();
    // Past block of t is t - span, future block t + g: `dist` blocks apart.
    let dist = (span as isize + p.g) as usize;
    // BATCH - 1 slots more than a (past, future) pair spans: blocks are decomposed BATCH at a
    // time, up to BATCH - 1 ahead of need.
    let ring_len = dist + block::BATCH;
    // One scale for the whole series keeps Gram entries in range (|x| up to ~1e300 or down to
    // subnormals) without breaking the shift structure that block/gram.rs exploits. A power of two:
    // IEEE arithmetic scales exactly, so the result equals the unscaled one bit for bit
    // (which the stream, that cannot know max|x|, relies on).
    let max = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if max == 0.0 {
        return Ok(out);
    }
    let scale = pow2_at_or_below(max);
    let xs: Vec<f64> = x.iter().map(|v| v / scale).collect();
    let x = xs.as_slice();

    // The ring keeps every block between a t's past and future: dist + 1 of them. For a huge
    // gap that would not fit in memory, so two solvers walk the pasts and the futures
    // separately instead (each block is then decomposed twice; the values are the same).
    let ring_bytes = ring_len
        .saturating_mul(p.n_r)
        .saturating_mul(p.n_r.min(p.n_c))
        .saturating_mul(8);
    if ring_bytes > RING_BYTES_LIMIT {
        let mut solver = BlockSolver::for_params(p);
        let mut past_solver = BlockSolver::for_params(p);
        let (mut past, mut fut) = (BlockFeatures::default(), BlockFeatures::default());
        let mut interrupt = crate::interrupt::Checker::default();
        for t in t_min..=t_max {
            if needed.is_some_and(|m| !m[t]) {
                continue;
            }
            interrupt.check()?;
            let kf = (t as isize + p.g) as usize;
            past_solver.decompose(x, t - span, scale, p, &mut past)?;
            solver.decompose(x, kf, scale, p, &mut fut)?;
            out[t] = score_pair(&past, &fut, p);
        }
        return Ok(out);
    }
    let mut solver = workspace::take_solver(p);
    let mut ring = workspace::take_ring(ring_len);
    let result = scan_with_ring(x, p, scale, &mut solver, &mut ring, needed, &mut out);
    workspace::keep_solver(p, solver);
    workspace::keep_ring(ring);
    result.map(|()| out)
}

/// The ring walk of [`preliminary_where`]: x̂ into `out` (x scaled by `scale`) at the t where
/// `needed` (None: all).
fn scan_with_ring(
    x: &[f64],
    p: &RsstParams,
    scale: f64,
    solver: &mut BlockSolver,
    ring: &mut [BlockFeatures],
    needed: Option<&[bool]>,
    out: &mut [f64],
) -> Result<()> {
    let n = x.len();
    let Some((t_min, t_max)) = p.scored_range(n) else {
        return Ok(());
    };
    let span = p.block_span();
    let dist = (span as isize + p.g) as usize;
    let ring_len = ring.len();
    debug_assert_eq!(ring_len, dist + block::BATCH);
    // Blocks needed: pasts k = t - span for t in range, futures k = t + g.
    let k_last = (t_max as isize + p.g) as usize;
    // Block k is read by t = k + span (as a past) and t = k − g (as a future).
    let block_needed = |k: usize| {
        needed.is_none_or(|m| {
            let as_future = k as isize - p.g;
            m.get(k + span).is_some_and(|&b| b)
                || (as_future >= 0 && m.get(as_future as usize).is_some_and(|&b| b))
        })
    };
    let mut decomposed_upto = 0; // next block index to decompose
    let mut interrupt = crate::interrupt::Checker::default();
    for t in t_min..=t_max {
        if needed.is_some_and(|m| !m[t]) {
            continue;
        }
        let kf = (t as isize + p.g) as usize;
        while decomposed_upto <= kf.min(k_last) {
            // The next run of needed blocks, up to BATCH at once (so that no block is
            // decomposed more than BATCH − 1 ahead of need: the ring's length).
            while !block_needed(decomposed_upto) {
                decomposed_upto += 1;
            }
            let k = decomposed_upto;
            let mut count = 1;
            while count < block::BATCH.min(k_last + 1 - k) && block_needed(k + count) {
                count += 1;
            }
            let mut batch: [BlockFeatures; block::BATCH] =
                std::array::from_fn(|_| BlockFeatures::default());
            for (j, f) in batch.iter_mut().take(count).enumerate() {
                *f = std::mem::take(&mut ring[(k + j) % ring_len]);
            }
            interrupt.check()?;
            solver.decompose_batch(x, k, scale, p, &mut batch[..count])?;
            for (j, f) in batch.into_iter().take(count).enumerate() {
                ring[(k + j) % ring_len] = f;
            }
            decomposed_upto += count;
        }
        let kp = t - span;
        out[t] = score_pair(&ring[kp % ring_len], &ring[kf % ring_len], p);
    }
    Ok(())
}

/// Largest ring of decomposed blocks (bytes of vectors) before the scan switches to two solvers.
pub(crate) const RING_BYTES_LIMIT: usize = 256 << 20;

/// The largest power of two ≤ `v` for normal `v` (1 for subnormal `v`).
fn pow2_at_or_below(v: f64) -> f64 {
    if v < f64::MIN_POSITIVE {
        return 1.0;
    }
    f64::from_bits(v.to_bits() & 0x7ff0_0000_0000_0000)
}

/// The preliminary score of one (past, future) pair of decomposed blocks.
pub(crate) fn score_pair(past: &BlockFeatures, fut: &BlockFeatures, p: &RsstParams) -> f64 {
    if past.degenerate || fut.degenerate {
        return 0.0;
    }
    let n_r = p.n_r;
    let mut num = 0.0;
    let mut den = 0.0;
    for i in 0..fut.l {
        let chi = &fut.u[i * n_r..(i + 1) * n_r];
        let mut norm2 = 0.0;
        for j in 0..past.l {
            let uj = &past.u[j * n_r..(j + 1) * n_r];
            let d: f64 = uj.iter().zip(chi).map(|(a, b)| a * b).sum();
            norm2 += d * d;
        }
        let cosine = norm2.sqrt().min(1.0);
        let cs = match p.score {
            ScoreKind::Cos => 1.0 - cosine,
            ScoreKind::Cos2 => 1.0 - cosine * cosine,
            ScoreKind::Angle => cosine.acos() * std::f64::consts::FRAC_2_PI,
        };
        // Relative to σ_0: the weighted mean is unchanged and σ² cannot overflow.
        let s = fut.sigma[i] / fut.sigma[0];
        let w = match p.weights {
            Weights::Eig => s * s,
            Weights::Sv => s,
            Weights::Uniform => 1.0,
        };
        num += w * cs;
        den += w;
    }
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn step_signal() -> Vec<f64> {
        (0..200)
            .map(|i| {
                let t = i as f64;
                if i < 100 {
                    (t * 0.3).sin()
                } else {
                    3.0 * (t * 1.1).sin() + 2.0
                }
            })
            .collect()
    }

    #[test]
    fn peak_sits_at_the_change() {
        let x = step_signal();
        let y = rsst(&x, &RsstParams::new(10, 10)).expect("valid");
        let argmax = y
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(i, _)| i)
            .expect("non-empty");
        assert!((90..=110).contains(&argmax), "argmax {argmax}");
        assert!((y[argmax] - 1.0).abs() < 1e-12);
        assert!(y.iter().all(|v| (0.0..=1.0).contains(v)));
    }

    #[test]
    fn zero_outside_the_scored_range() {
        let x = step_signal();
        let p = RsstParams::new(8, 6);
        let xhat = preliminary_checked(&x, &p).expect("valid");
        let (lo, hi) = p.scored_range(x.len()).expect("long enough");
        assert!(xhat[..lo].iter().all(|&v| v == 0.0));
        assert!(xhat[hi + 1..].iter().all(|&v| v == 0.0));
        assert!(xhat[lo..=hi].iter().any(|&v| v > 0.0));
    }

    #[test]
    fn constant_input_gives_zero_and_bad_input_errors() {
        let p = RsstParams::new(4, 4);
        assert!(rsst(&[0.0; 50], &p)
            .expect("valid")
            .iter()
            .all(|&v| v == 0.0));
        assert!(rsst(&[2.5; 50], &p)
            .expect("valid")
            .iter()
            .all(|&v| v == 0.0));
        assert!(rsst(&[], &p).is_err());
        assert!(rsst(&[1.0; 13], &p).is_err());
        assert!(rsst(&[1.0; 14], &p).is_ok());
        let mut x = vec![1.0; 50];
        x[7] = f64::NAN;
        assert!(rsst(&x, &p).unwrap_err().to_string().contains("finite"));
    }

    #[test]
    fn a_huge_gap_gives_the_same_scores_without_the_ring() {
        let x = step_signal();
        let mut p = RsstParams::new(6, 5);
        p.g = 40;
        let ring = preliminary(&x, &p).expect("valid");
        // Same computation, forced through the two-solver path.
        let span = p.block_span();
        let (t_min, t_max) = p.scored_range(x.len()).expect("long enough");
        let mut a = BlockSolver::for_params(&p);
        let mut b = BlockSolver::for_params(&p);
        let (mut fp, mut ff) = (BlockFeatures::default(), BlockFeatures::default());
        let max = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let scale = pow2_at_or_below(max);
        let xs: Vec<f64> = x.iter().map(|v| v / scale).collect();
        for t in t_min..=t_max {
            a.decompose(&xs, t - span, scale, &p, &mut fp).expect("ok");
            b.decompose(&xs, t + 40, scale, &p, &mut ff).expect("ok");
            assert_eq!(score_pair(&fp, &ff, &p), ring[t]);
        }
    }

    #[test]
    fn scale_invariant() {
        let x = step_signal();
        let p = RsstParams::new(6, 5);
        let a = rsst(&x, &p).expect("valid");
        let xs: Vec<f64> = x.iter().map(|v| v * 7.5).collect();
        let b = rsst(&xs, &p).expect("valid");
        for (u, v) in a.iter().zip(&b) {
            assert!((u - v).abs() < 1e-9);
        }
    }
}
