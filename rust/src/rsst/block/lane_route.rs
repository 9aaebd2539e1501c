//! The exact lane route: [`BATCH`](super::solver::BATCH) blocks' Gram matrices solved together,
//! [`LANES`] at a time, in stages (the top of the spectrum first where the l rule can be
//! decided from it, then more values, then the full route), and the one-at-a-time fallback
//! for a block whose lane fails.

use super::super::l_rule::choose_l;
use super::super::lanes::{hankel_grams, LaneEigen, LaneView, TopRule, Want, LANES};
use super::super::params::{LRule, RsstParams};
use super::features::{solved_features, BlockFeatures, Solved};
use super::gram::update_gram;
use super::solver::{BlockSolver, SMALL_LIMIT};
use super::waiting::Waiting;
use crate::error::{Error, Result};

/// Up to this Gram size the lane solver accumulates every eigenvector ([`Want::All`]);
/// beyond, it finds the leading l by twisted factorisations ([`Want::Leading`]). Measured
/// (criterion, 100k samples): 10×10 126.5 ms accumulating vs 104.8 ms leading; 30×30
/// accumulating was slower than the scalar solver in a stream (15k vs 42k samples/s). At
/// 4 … 8 the two are within noise, and accumulation needs no fallback for clusters.
const ALL_VECTORS_LIMIT: usize = 8;

/// Gram sizes that the exact lane route solves from the top of the spectrum first
/// ([`Want::Top`]). Measured (20k samples of the benchmark signal, top route vs full route):
/// n = 3 4.9 vs 4.1 ms, 4 4.7 vs 6.6, 8 8.1 vs 12.4, 10 51 vs 84 (100k), 30 0.60 vs 0.75 s
/// (100k), 48 479 vs 543 ms, 64 1.70 vs 1.24 s (the characteristic polynomial nears underflow
/// at the tail's eigenvalues and more lanes fall back).
const TOP_SIZES: std::ops::RangeInclusive<usize> = 4..=48;

/// Eigenvalues the top route finds before deciding the tangent rule from them, at its first
/// stage and (for the blocks left undecided) its second. First two up to n = 12, three beyond
/// (n = 16: 32 vs 26 ms, 30: 0.78 vs 0.60 s; four is slower at 30 and 40). Then six: at 10×10
/// on the benchmark signal the first stage leaves 17 % of the blocks undecided, the second
/// 4 % (for the full route), 65.2 → 60.4 ms; at 16 and 30 within noise.
fn top_values(n: usize) -> (usize, usize) {
    let few = if n <= 12 { 2 } else { 3 };
    (few, 6.min(n))
}

impl BlockSolver {
    /// Blocks `k … k+outs.len()-1` (at most [`BATCH`]) through the lane solver, [`LANES`] at
    /// a time (only those marked in `only`, if given). Where the l rule can be decided from
    /// the top of the spectrum ([`Want::Top`]) that is tried first with a few values, then,
    /// for the blocks it leaves, with more, then by the full route: the blocks left at each
    /// stage wait in lanes of their own (their tridiagonal forms carried over, so each gets
    /// the bits it would get alone). A block whose lane fails goes through
    /// [`BlockSolver::decompose_scalar`].
    ///
    /// [`BATCH`]: super::solver::BATCH
    pub(super) fn decompose_lanes(
        &mut self,
        x: &[f64],
        k: usize,
        scale: f64,
        params: &RsstParams,
        outs: &mut [BlockFeatures],
        only: Option<&[bool]>,
    ) -> Result<()> {
        let Some(mut batch) = self.lanes.take() else {
            return Err(Error::Numerical("lane solver missing".into()));
        };
        let mut queues = self.queues.take();
        let result =
            self.decompose_lanes_with(&mut batch, &mut queues, x, k, scale, params, outs, only);
        self.lanes = Some(batch);
        self.queues = queues;
        result
    }

    /// [`BlockSolver::decompose_lanes`] with the lane workspaces taken out of `self` (so that
    /// `self`'s scalar fallbacks can run while they are borrowed).
    #[allow(clippy::too_many_arguments)]
    fn decompose_lanes_with(
        &mut self,
        batch: &mut LaneEigen<LANES>,
        queues: &mut Option<Box<[Waiting; 2]>>,
        x: &[f64],
        k: usize,
        scale: f64,
        params: &RsstParams,
        outs: &mut [BlockFeatures],
        only: Option<&[bool]>,
    ) -> Result<()> {
        let n = batch.n();
        // B·Bᵀ (n_r rows, dots over n_c) or, lifted, BᵀB (n_c rows, dots over n_r).
        let len = if self.lifted.is_some() {
            self.n_r
        } else {
            self.n_c
        };
        let rank = self.sigma_all.len();
        let leading = |values: &[f64]| leading_count(values, rank, scale, params);
        let full = if n <= ALL_VECTORS_LIMIT {
            Want::All
        } else {
            Want::Leading(&leading)
        };
        let (few, more) = top_values(n);
        // The routes of the stages (where the top route applies; else the full route alone):
        // the first from the Gram matrices, the later ones from the tridiagonal forms it left.
        let stages = top_rule(n, params).map(|t| [Want::Top(few, t), Want::Top(more, t), full]);
        let staged = stages.is_some();
        let [first, second, last] = stages.unwrap_or([full; 3]);
        let wanted = |j: usize| only.is_none_or(|o| o[j]);
        if outs.len() == 1 {
            if !wanted(0) {
                return Ok(());
            }
            let mut lone = self
                .lone
                .take()
                .unwrap_or_else(|| Box::new(LaneEigen::new(n)));
            hankel_grams(&mut lone.a, n, len, x, k, 1, &mut self.lag);
            lone.solve(first);
            if staged && !lone.ok(0) {
                // As in a batch: more values if these did not decide, then the full route.
                if lone.undecided(0) {
                    lone.keep_reduction(few);
                    lone.solve(second);
                }
                if !lone.ok(0) {
                    lone.keep_reduction(0);
                    lone.solve(last);
                }
            }
            let r = self.lane_feature(&*lone, 0, x, k, scale, params, &mut outs[0]);
            self.lone = Some(lone);
            if !r? {
                self.decompose_scalar(x, k, scale, params, &mut outs[0])?;
            }
            return Ok(());
        }
        let queues = queues.get_or_insert_with(|| Box::new([Waiting::new(n), Waiting::new(n)]));
        for c in 0..outs.len().div_ceil(LANES) {
            let (lo, hi) = (c * LANES, ((c + 1) * LANES).min(outs.len()));
            if !(lo..hi).any(wanted) {
                continue;
            }
            hankel_grams(&mut batch.a, n, len, x, k + lo, hi - lo, &mut self.lag);
            batch.solve(first);
            for j in lo..hi {
                if !wanted(j)
                    || self.lane_feature(batch, j - lo, x, k + j, scale, params, &mut outs[j])?
                {
                    continue;
                }
                if !staged {
                    self.decompose_scalar(x, k + j, scale, params, &mut outs[j])?;
                    continue;
                }
                let (q0, q1) = queues.split_at_mut(1);
                // Undecided: more values, from those found; failed: the full route.
                if !batch.undecided(j - lo) {
                    if q1[0].push(batch, j - lo, j, 0) {
                        self.solve_queue(&mut q1[0], last, 0, None, x, k, scale, params, outs)?;
                    }
                } else if q0[0].push(batch, j - lo, j, few) {
                    let next = Some((&mut q1[0], last));
                    self.solve_queue(&mut q0[0], second, few, next, x, k, scale, params, outs)?;
                }
            }
        }
        let (q0, q1) = queues.split_at_mut(1);
        if q0[0].len > 0 {
            let next = Some((&mut q1[0], last));
            self.solve_queue(&mut q0[0], second, few, next, x, k, scale, params, outs)?;
        }
        if q1[0].len > 0 {
            self.solve_queue(&mut q1[0], last, 0, None, x, k, scale, params, outs)?;
        }
        Ok(())
    }

    /// Solves the blocks waiting in `queue` by `want` from their tridiagonal forms (and
    /// `known` top values each); those it leaves wait in `next` for its route (solved
    /// whenever it fills), or, at the last stage, go through [`BlockSolver::decompose_scalar`].
    #[allow(clippy::too_many_arguments)]
    fn solve_queue(
        &mut self,
        queue: &mut Waiting,
        want: Want<'_>,
        known: usize,
        mut next: Option<(&mut Waiting, Want<'_>)>,
        x: &[f64],
        k: usize,
        scale: f64,
        params: &RsstParams,
        outs: &mut [BlockFeatures],
    ) -> Result<()> {
        for slot in queue.len..LANES {
            queue.ws.load_reduced_lane::<LANES>(slot, None, known);
        }
        queue.ws.keep_reduction(known);
        queue.ws.solve(want);
        let len = std::mem::take(&mut queue.len);
        for r in 0..len {
            let j = queue.blocks[r];
            if self.lane_feature(&*queue.ws, r, x, k + j, scale, params, &mut outs[j])? {
                continue;
            }
            match next.as_mut() {
                Some((later, route)) => {
                    if later.push(&queue.ws, r, j, 0) {
                        self.solve_queue(later, *route, 0, None, x, k, scale, params, outs)?;
                    }
                }
                None => self.decompose_scalar(x, k + j, scale, params, &mut outs[j])?,
            }
        }
        Ok(())
    }

    /// The features of block `k` from lane `j` of solved `lanes`; false (and `out` untouched)
    /// if that lane did not solve.
    #[allow(clippy::too_many_arguments)]
    fn lane_feature(
        &mut self,
        lanes: &dyn LaneView,
        j: usize,
        x: &[f64],
        k: usize,
        scale: f64,
        params: &RsstParams,
        out: &mut BlockFeatures,
    ) -> Result<bool> {
        if !lanes.ok(j) {
            return Ok(false);
        }
        let solved = Solved::Lane(lanes, j);
        match self.lifted.as_mut() {
            Some(lifted) => {
                lifted.features(solved, &mut self.sigma_all, x, k, scale, params, out)?
            }
            None => solved_features(solved, &mut self.sigma_all, self.n_r, scale, params, out)?,
        }
        Ok(true)
    }

    /// Block `k` through the one-at-a-time exact solver, its Gram matrix built afresh (so the
    /// result does not depend on the blocks decomposed before): a lane's fallback.
    fn decompose_scalar(
        &mut self,
        x: &[f64],
        k: usize,
        scale: f64,
        params: &RsstParams,
        out: &mut BlockFeatures,
    ) -> Result<()> {
        let (n_r, n_c) = (self.n_r, self.n_c);
        let Some(eig) = self.small.as_mut() else {
            return Err(Error::Numerical("small solver missing".into()));
        };
        if let Some(lifted) = self.lifted.as_mut() {
            update_gram(&mut lifted.gram, &mut None, n_c, n_r, x, k, k);
            eig.a.copy_from_slice(&lifted.gram);
            let ok = eig.solve();
            let solved = Solved::Small(eig, ok);
            return lifted.features(solved, &mut self.sigma_all, x, k, scale, params, out);
        }
        self.last_k = None;
        self.update_gram(x, k, k);
        self.decompose_small(scale, params, out)
    }
}

/// [`Want::Top`]'s rule at Gram size n (rank n) where the exact lane route tries the top of the
/// spectrum first: sizes in [`TOP_SIZES`], under the tangent rule or a fixed l (as
/// [`set_spectrum`] would choose it) within the first stage's values; None elsewhere.
///
/// [`set_spectrum`]: super::features::set_spectrum
fn top_rule(n: usize, params: &RsstParams) -> Option<TopRule> {
    if !TOP_SIZES.contains(&n) {
        return None;
    }
    match params.l_rule {
        LRule::Tangent => Some(TopRule::Tangent {
            l_max: params.l_max,
        }),
        LRule::Fixed(l) => {
            let l = choose_l(&[0.0; SMALL_LIMIT][..n], LRule::Fixed(l), params.l_max);
            (l <= top_values(n).0).then_some(TopRule::Fixed(l))
        }
        LRule::Energy | LRule::Gap => None,
    }
}

/// The l that [`set_spectrum`] will choose for Gram eigenvalues `values` (descending).
///
/// [`set_spectrum`]: super::features::set_spectrum
fn leading_count(values: &[f64], rank: usize, scale: f64, params: &RsstParams) -> usize {
    let mut sigma = [0.0; SMALL_LIMIT];
    let sigma = &mut sigma[..rank.min(SMALL_LIMIT)];
    for (s, &v) in sigma.iter_mut().zip(values) {
        *s = v.max(0.0).sqrt() * scale;
    }
    choose_l(sigma, params.l_rule, params.l_max).min(sigma.len())
}
