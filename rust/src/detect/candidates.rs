//! Where a change may be: the peaks of RSST at several scales, each moved to the best split
//! of its neighbourhood.
//!
//! Scale ladder: the series and its block averages by 2, 4, 8, … (an anti-aliased pyramid), each
//! scored by RSST with n_r = `window`, n_c = `columns` while it holds 8 windows, so the effective windows
//! are `window`·2^k samples, from `window` up to about an eighth of the series. A level costs
//! half the one below it, so the ladder costs about twice the finest RSST. The score at a level
//! is RSST's preliminary score x̂ (the subspace angle) times the filter |Δμ| + |Δs| of the level's
//! standardised samples (a sum, not the paper's product: a pure level step or a pure change of
//! spread each keeps its peak).

use super::ar_cost::ArCost;
use crate::error::Result;
use crate::interrupt::Checker;
use crate::peaks::{transitions_unchecked, PeakParams};
use crate::rsst::{self, RsstParams};

/// One candidate: its sample index (the first sample of a new segment) and the scale
/// (samples per level step, 2^k) it came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct Candidate {
    pub(crate) at: usize,
    pub(crate) scale: usize,
}

/// The multi-scale score of one channel (each level normalised by its maximum, held over its
/// samples, the maximum over levels; length n, in [0, 1]) and its candidates.
pub(crate) fn propose(
    x: &[f64],
    cost: &ArCost,
    window: usize,
    columns: usize,
    min_size: usize,
    interrupt: &mut Checker,
) -> Result<(Vec<f64>, Vec<Candidate>)> {
    let n = x.len();
    let mut score = vec![0.0; n];
    let mut out = Vec::new();
    let params = RsstParams::new(window, columns);
    let peaks = PeakParams {
        window,
        threshold: 0.0,
    };
    let mut level = standardised(x);
    let mut scale = 1usize;
    while level.len() >= 8 * window && level.len() >= params.min_len() {
        interrupt.check()?;
        let s = level_score(&level, &params, window)?;
        let max = s.iter().copied().fold(0.0, f64::max);
        if max > 0.0 {
            for (i, v) in s.iter().enumerate() {
                let v = v / max;
                for slot in &mut score[(i * scale).min(n)..((i + 1) * scale).min(n)] {
                    if v > *slot {
                        *slot = v;
                    }
                }
            }
            for p in transitions_unchecked(&s, &peaks) {
                interrupt.check()?;
                if let Some(at) = best_split(cost, p * scale, scale * window, scale, min_size, n) {
                    out.push(Candidate { at, scale });
                }
            }
        }
        level = halved(&level);
        scale *= 2;
    }
    out.sort_unstable();
    out.dedup_by_key(|c| c.at);
    Ok((score, out))
}

/// x̂·(|Δμ| + |Δs|) of one level (windows of `w` samples either side of t; 0 where they do not fit).
fn level_score(x: &[f64], params: &RsstParams, w: usize) -> Result<Vec<f64>> {
    let mut s = rsst::preliminary_checked(x, params)?;
    let n = x.len();
    let mut c1 = vec![0.0; n + 1];
    let mut c2 = vec![0.0; n + 1];
    for i in 0..n {
        c1[i + 1] = c1[i] + x[i];
        c2[i + 1] = c2[i] + x[i] * x[i];
    }
    let wf = w as f64;
    for t in 0..n {
        if t < w || t + w > n {
            s[t] = 0.0;
            continue;
        }
        let mp = (c1[t] - c1[t - w]) / wf;
        let mf = (c1[t + w] - c1[t]) / wf;
        let vp = ((c2[t] - c2[t - w]) / wf - mp * mp).max(0.0);
        let vf = ((c2[t + w] - c2[t]) / wf - mf * mf).max(0.0);
        s[t] *= (mf - mp).abs() + (vf.sqrt() - vp.sqrt()).abs();
    }
    Ok(s)
}

/// The split of `[c − 2r, c + 2r)` (clipped) within `r` of `c` that costs least, keeping
/// `min_size` samples either side, tried every `stride` samples (the level's resolution; the
/// final refinement is to the sample); `None` if the neighbourhood is too small.
fn best_split(
    cost: &ArCost,
    c: usize,
    r: usize,
    stride: usize,
    min_size: usize,
    n: usize,
) -> Option<usize> {
    let a = c.saturating_sub(2 * r);
    let b = (c + 2 * r).min(n);
    let lo = (a + min_size).max(c.saturating_sub(r));
    let hi = b.saturating_sub(min_size).min(c + r);
    (lo <= hi).then(|| {
        let mut best = (f64::INFINITY, lo);
        for t in (lo..=hi).step_by(stride.max(1)) {
            let v = cost.cost(a, t) + cost.cost(t, b);
            if v < best.0 {
                best = (v, t);
            }
        }
        best.1
    })
}

/// `x` minus its median, divided by its standard deviation (unchanged if constant).
pub(crate) fn standardised(x: &[f64]) -> Vec<f64> {
    let mut scratch = x.to_vec();
    let med = if scratch.is_empty() {
        0.0
    } else {
        let mid = scratch.len() / 2;
        *scratch.select_nth_unstable_by(mid, f64::total_cmp).1
    };
    let n = x.len().max(1) as f64;
    let mean = x.iter().sum::<f64>() / n;
    let sd = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
    let sd = if sd > 0.0 && sd.is_finite() { sd } else { 1.0 };
    x.iter().map(|v| (v - med) / sd).collect()
}

/// Means of consecutive pairs (an odd last sample is dropped).
fn halved(x: &[f64]) -> Vec<f64> {
    x.chunks_exact(2).map(|p| 0.5 * (p[0] + p[1])).collect()
}
