//! Which candidates are change points: a penalised likelihood over the candidates.
//!
//! 1. Screening: a candidate stays only where splitting its own neighbourhood gains at least
//!    half the penalty (most peaks of noise gain far less; this keeps the exact search small).
//! 2. The segmentation of least total cost + penalty per change among the survivors (optimal
//!    partitioning by dynamic programming, segments of at least `min_size` samples).
//! 3. Each change point moved to the best split between its neighbours (O(n) in all).

use super::ar_cost::{ArCost, CHECK_EVERY};
use super::candidates::Candidate;
use crate::error::Result;
use crate::interrupt::Checker;

/// The total cost of `[a, b)` over channels.
pub(crate) fn cost(costs: &[&ArCost], a: usize, b: usize) -> f64 {
    costs.iter().map(|c| c.cost(a, b)).sum()
}

/// Candidates whose neighbourhood split (±2·scale·window) gains ≥ `keep`·`penalty`.
pub(crate) fn screen(
    costs: &[&ArCost],
    cands: &[Candidate],
    window: usize,
    n: usize,
    penalty: f64,
    keep: f64,
) -> Vec<usize> {
    let mut out: Vec<usize> = cands
        .iter()
        .filter(|c| {
            let r = 2 * c.scale * window;
            let a = c.at.saturating_sub(r);
            let b = (c.at + r).min(n);
            cost(costs, a, b) - cost(costs, a, c.at) - cost(costs, c.at, b) >= keep * penalty
        })
        .map(|c| c.at)
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// Optimal partitioning of `[0, n)` with boundaries among `positions` (sorted), each change
/// paying `penalty` under `cost`; then every change point refined between its neighbours
/// under `place` (the cost that localises; see [`refine`]).
pub(crate) fn segment(
    cost: &dyn Fn(usize, usize) -> f64,
    place: &dyn Fn(usize, usize) -> f64,
    positions: &[usize],
    n: usize,
    min_size: usize,
    penalty: f64,
    interrupt: &mut Checker,
) -> Result<Vec<usize>> {
    let mut pts = vec![0usize];
    pts.extend(
        positions
            .iter()
            .copied()
            .filter(|&p| p >= min_size && p + min_size <= n),
    );
    pts.push(n);
    let k = pts.len();
    let mut best = vec![f64::INFINITY; k];
    let mut back = vec![0usize; k];
    best[0] = -penalty;
    for j in 1..k {
        interrupt.check()?;
        for i in 0..j {
            if pts[j] - pts[i] < min_size || !best[i].is_finite() {
                continue;
            }
            let v = best[i] + cost(pts[i], pts[j]) + penalty;
            if v < best[j] {
                best[j] = v;
                back[j] = i;
            }
        }
    }
    let mut cps = Vec::new();
    let mut j = k - 1;
    while j > 0 {
        j = back[j];
        if j > 0 {
            cps.push(pts[j]);
        }
    }
    cps.reverse();
    refine(place, &cps, n, min_size, interrupt)
}

/// Each change point moved to the cheapest split between its (already refined) left
/// neighbour and its right neighbour.
///
/// The detector localises with each segment's innovation variance raised by a fraction of
/// the channel's own (a conjugate prior's shrinkage of small variances): under the plain
/// likelihood a quiet segment's tiny variance makes any trace of a fading motion very costly
/// in it, so the end of a gradual motion is put where the last trace has died out, late.
fn refine(
    cost: &dyn Fn(usize, usize) -> f64,
    cps: &[usize],
    n: usize,
    min_size: usize,
    interrupt: &mut Checker,
) -> Result<Vec<usize>> {
    let mut out: Vec<usize> = Vec::with_capacity(cps.len());
    for (i, &c) in cps.iter().enumerate() {
        interrupt.check()?;
        let a = out.last().copied().unwrap_or(0);
        let b = cps.get(i + 1).copied().unwrap_or(n);
        let lo = a + min_size;
        let hi = b.saturating_sub(min_size);
        let mut bestc = (f64::INFINITY, c);
        for t in lo..=hi {
            if (t - lo) % CHECK_EVERY == CHECK_EVERY - 1 {
                interrupt.check()?;
            }
            let v = cost(a, t) + cost(t, b);
            if v < bestc.0 {
                bestc = (v, t);
            }
        }
        out.push(bestc.1);
    }
    Ok(out)
}
