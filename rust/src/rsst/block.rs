//! One Hankel block: its leading left singular vectors and singular values.
//!
//! The block `B_k` (n_r × n_c, `B_k[i][c] = x[k + c + i]`) is decomposed once, through the
//! eigendecomposition of its Gram matrix `B·Bᵀ` (λ = σ², same vectors as the thin SVD to ~1e-12;
//! signs never matter). Workspaces are allocated once per scan and reused for every block.
//!
//! Exact mode, small blocks (n_r ≤ [`SMALL_LIMIT`], every size RSST is used at): [`BATCH`]
//! Gram matrices at once through the SIMD-lane solver (lanes/; every vector up to
//! [`ALL_VECTORS_LIMIT`], the l leading ones beyond), with [`SmallEigen`] for the rare block a
//! lane fails on; blocks with n_c < n_r through the smaller BᵀB ([`Lifted`]). Larger blocks, and
//! fast mode's exact start, through faer or [`SmallEigen`] one at a time. Fast mode takes the
//! exact route up to [`FAST_EXACT_UP_TO`], the subspace iteration (fast.rs) above.
//! docs/speed.md has the measurements behind each choice.

use std::borrow::Cow;

use super::dot::dot;
use super::l_rule::choose_l;

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self_adjoint_evd, self_adjoint_evd_scratch, ComputeEigenvectors};
use faer::{Mat, Par};

use super::eigen::SmallEigen;
use super::fast::{FastSubspace, Verdict};
use super::lanes::{hankel_grams, LaneEigen, LaneView, TopRule, Want, LANES};
use super::params::{LRule, Method, RsstParams};
use crate::error::{Error, Result};

/// Largest n_r decomposed by [`SmallEigen`] and the lane solver; beyond it faer's dense solver.
/// Measured on 1,500 samples: 65 × 65 takes 0.049 s here against 0.669 s through faer; at
/// 128 × 128 0.42 s, and 129 × 129 (faer) 1.5 s.
pub(crate) const SMALL_LIMIT: usize = 128;

/// Up to this Gram size the lane solver accumulates every eigenvector ([`Want::All`]);
/// beyond, it finds the leading l by twisted factorisations ([`Want::Leading`]). Measured
/// (criterion, 100k samples): 10×10 126.5 ms accumulating vs 104.8 ms leading; 30×30
/// accumulating was slower than the scalar solver in a stream (15k vs 42k samples/s). At
/// 4 … 8 the two are within noise, and accumulation needs no fallback for clusters.
const ALL_VECTORS_LIMIT: usize = 8;

/// Most subspace-iteration steps per block in fast mode before the block is solved exactly.
const FAST_MAX_STEPS: usize = 2;

/// Blocks decomposed together by [`BlockSolver::decompose_batch`]: sixteen lane batches, so
/// that the blocks the top route leaves fill lanes of their own (10×10, benchmark signal:
/// 4 lane batches per call 60 ms, 16 54 ms, 32 53.9 ms, 64 53.6 ms).
pub(crate) const BATCH: usize = 16 * LANES;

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

/// Blocks waiting in the lanes of a workspace for a later stage of the lane route.
struct Waiting {
    ws: Box<LaneEigen<LANES>>,
    /// Lane r holds block `blocks[r]` (an offset into the batch's outputs).
    blocks: [usize; LANES],
    len: usize,
}

impl Waiting {
    fn new(n: usize) -> Self {
        Waiting {
            ws: Box::new(LaneEigen::new(n)),
            blocks: [0; LANES],
            len: 0,
        }
    }

    /// Queues lane `i` of `from` (block `j`) with its tridiagonal form and its first `known`
    /// top values; true when full.
    fn push<const V: usize>(
        &mut self,
        from: &LaneEigen<V>,
        i: usize,
        j: usize,
        known: usize,
    ) -> bool {
        self.ws.load_reduced_lane(self.len, Some((from, i)), known);
        self.blocks[self.len] = j;
        self.len += 1;
        self.len == LANES
    }
}

/// A block below this leading singular value counts as degenerate (its score is 0).
pub(crate) const DEGENERATE_SIGMA: f64 = 1e-9;

/// The part of a block's decomposition that the scan needs.
#[derive(Debug, Clone, Default)]
pub(crate) struct BlockFeatures {
    /// Number of vectors kept, 1 ≤ l ≤ rank.
    pub(crate) l: usize,
    /// Leading singular values σ_0 ≥ … ≥ σ_{l-1}.
    pub(crate) sigma: Vec<f64>,
    /// Leading left singular vectors, column-major: vector i is `u[i*n_r .. (i+1)*n_r]`.
    pub(crate) u: Vec<f64>,
    /// σ_0 < [`DEGENERATE_SIGMA`].
    pub(crate) degenerate: bool,
}

impl BlockFeatures {
    /// Whether the kept singular values are finite (an overflowed Gram matrix makes them inf
    /// or NaN; checking σ alone keeps the check off the vectors, l·n_r values per block).
    fn is_finite(&self) -> bool {
        self.sigma.iter().all(|v| v.is_finite())
    }
}

/// Reusable workspace that decomposes blocks of one size.
pub(crate) struct BlockSolver {
    n_r: usize,
    n_c: usize,
    gram: Mat<f64>,
    vecs: Mat<f64>,
    vals: Diag<f64>,
    sigma_all: Vec<f64>,
    buf: MemBuffer,
    small: Option<SmallEigen>,
    /// The n_c × n_c route for blocks with fewer columns than rows (see [`Lifted`]).
    lifted: Option<Box<Lifted>>,
    /// Exact mode: the Gram matrices of [`BATCH`] blocks solved together (see lanes/);
    /// `small` then solves the rare block a lane fails on.
    lanes: Option<Box<LaneEigen<LANES>>>,
    /// A lone block (the stream, the last block of a series): the same solver at width 1,
    /// so it gets the bits it would get in a batch (allocated on first use).
    lone: Option<Box<LaneEigen<1>>>,
    /// The blocks of a batch waiting for the later stages of the lane route.
    queues: Option<Box<[Waiting; 2]>>,
    /// Lag-product scratch of [`hankel_grams`].
    lag: Vec<f64>,
    /// Gram matrix of the last decomposed block (full, row-major) and that block's index.
    hankel_gram: Vec<f64>,
    last_k: Option<usize>,
    fast: Option<FastSubspace>,
}

impl BlockSolver {
    /// Allocates the workspace for n_r × n_c blocks.
    pub(crate) fn new(n_r: usize, n_c: usize) -> Self {
        Self::with_solver(n_r, n_c, n_r <= SMALL_LIMIT)
    }

    /// The workspace for a scan with `p`: blocks with fewer columns than rows are solved
    /// through their n_c × n_c Gram matrix BᵀB in exact mode ([`Lifted`]).
    pub(crate) fn for_params(p: &RsstParams) -> Self {
        let mut s = Self::new(p.n_r, p.n_c);
        // Fast mode solves the blocks it cannot vouch for exactly, by the same route. The
        // route depends on the smaller side: a tall block (n_r > 64, few columns) is solved
        // through BᵀB, not a dense n_r × n_r eigenproblem (≈ 1000× the work at 65 × 1).
        if p.n_r.min(p.n_c) <= SMALL_LIMIT && (p.n_r <= SMALL_LIMIT || p.n_c < p.n_r) {
            if p.n_c < p.n_r {
                s.lifted = Some(Box::new(Lifted::new(p.n_r, p.n_c)));
                s.small = Some(SmallEigen::new(p.n_c));
            }
            s.lanes = Some(Box::new(LaneEigen::new(p.n_r.min(p.n_c))));
        }
        s
    }

    /// Back to the state of a fresh solver (a kept one, reused for another series: see
    /// `workspace.rs`): no Gram matrix or fast-mode basis carried over, no block waiting.
    pub(crate) fn reset(&mut self) {
        self.last_k = None;
        self.fast = None;
        if let Some(queues) = self.queues.as_mut() {
            for q in queues.iter_mut() {
                q.len = 0;
            }
        }
    }

    /// A workspace that uses [`SmallEigen`] if `small`, else faer.
    pub(crate) fn with_solver(n_r: usize, n_c: usize, small: bool) -> Self {
        let small = small.then(|| SmallEigen::new(n_r));
        let n_faer = if small.is_some() { 1 } else { n_r };
        let req = self_adjoint_evd_scratch::<f64>(
            n_faer,
            ComputeEigenvectors::Yes,
            Par::Seq,
            Default::default(),
        );
        BlockSolver {
            n_r,
            n_c,
            gram: Mat::zeros(n_faer, n_faer),
            vecs: Mat::zeros(n_faer, n_faer),
            vals: Diag::zeros(n_faer),
            sigma_all: vec![0.0; n_r.min(n_c)],
            buf: MemBuffer::new(req),
            small,
            lanes: None,
            lone: None,
            queues: None,
            lag: Vec::new(),
            lifted: None,
            hankel_gram: vec![0.0; n_r * n_r],
            last_k: None,
            fast: None,
        }
    }

    /// Decomposes the block starting at `x[k]` into `out` (reusing its allocations). `x` is
    /// the series divided by `scale` (its largest magnitude, so that no Gram entry overflows or
    /// underflows); the singular values are scaled back.
    pub(crate) fn decompose(
        &mut self,
        x: &[f64],
        k: usize,
        scale: f64,
        params: &RsstParams,
        out: &mut BlockFeatures,
    ) -> Result<()> {
        self.decompose_at(x, k, k, scale, params, out)
    }

    /// [`BlockSolver::decompose`] of the block at `x[k..]` whose position in its series is
    /// `id` (the stream passes each block as its own buffer: k = 0, id = block number).
    ///
    /// A block whose eigenproblem does not converge at the series' scale (a signal decaying
    /// towards zero leaves Gram entries near the subnormal range, where QL's convergence test
    /// underflows) is solved again at its own scale ([`decompose_rescaled`]).
    pub(crate) fn decompose_at(
        &mut self,
        x: &[f64],
        k: usize,
        id: usize,
        scale: f64,
        params: &RsstParams,
        out: &mut BlockFeatures,
    ) -> Result<()> {
        // A batch of one takes the same route as a single block, retry included.
        self.decompose_batch_at(x, k, id, scale, params, std::slice::from_mut(out))
    }

    /// [`BlockSolver::decompose_at`] without the rescaled retry.
    fn decompose_at_raw(
        &mut self,
        x: &[f64],
        k: usize,
        id: usize,
        scale: f64,
        params: &RsstParams,
        out: &mut BlockFeatures,
    ) -> Result<()> {
        let params = &*block_params(params);
        // `for_params` gives every exact small solver lanes (and a lifted one always has them).
        if params.method == Method::Exact && self.lanes.is_some() {
            return self.decompose_lanes(x, k, scale, params, std::slice::from_mut(out), None);
        }
        if let Method::Fast { rank } = params.method {
            let one = std::slice::from_mut(out);
            return self.decompose_fast_batch(x, k, id, rank, scale, params, one);
        }
        self.update_gram(x, k, id);
        self.decompose_gram(scale, params, out)
    }

    /// The exact decomposition of the block whose Gram matrix is `self.hankel_gram`.
    fn decompose_gram(
        &mut self,
        scale: f64,
        params: &RsstParams,
        out: &mut BlockFeatures,
    ) -> Result<()> {
        if self.small.is_some() && self.lifted.is_none() {
            return self.decompose_small(scale, params, out);
        }
        let n_r = self.n_r;
        // Gram matrix of the Hankel block: G[i][j] = Σ_c x[k+i+c]·x[k+j+c].
        for j in 0..n_r {
            for i in j..n_r {
                self.gram[(i, j)] = self.hankel_gram[i * n_r + j];
            }
        }
        let stack = MemStack::new(&mut self.buf);
        self_adjoint_evd(
            self.gram.as_ref(),
            self.vals.as_mut(),
            Some(self.vecs.as_mut()),
            Par::Seq,
            stack,
            Default::default(),
        )
        .map_err(|e| Error::Numerical(format!("eigendecomposition of a Hankel block: {e:?}")))?;

        // faer returns ascending eigenvalues; the rank is at most min(n_r, n_c).
        let vals = self.vals.column_vector();
        let rank = self.sigma_all.len();
        for (i, s) in self.sigma_all.iter_mut().enumerate() {
            *s = vals[n_r - 1 - i].max(0.0).sqrt() * scale;
        }
        out.degenerate = self.sigma_all[0] < DEGENERATE_SIGMA;
        let l = choose_l(&self.sigma_all, params.l_rule, params.l_max).min(rank);
        out.l = l;
        out.sigma.clear();
        out.sigma.extend_from_slice(&self.sigma_all[..l]);
        out.u.clear();
        for i in 0..l {
            let col = self.vecs.col(n_r - 1 - i);
            out.u.extend(col.iter().copied());
        }
        Ok(())
    }
}

impl BlockSolver {
    /// Fast mode on the block whose Gram matrix is `self.hankel_gram`: a power and a
    /// Rayleigh–Ritz step in the basis carried over from the previous block (the first block
    /// seeds it exactly), another where the first cannot vouch for l or the vectors (see
    /// fast.rs). False: still unsure, `out` untouched — the caller solves the block exactly.
    fn decompose_fast(
        &mut self,
        rank: usize,
        scale: f64,
        params: &RsstParams,
        out: &mut BlockFeatures,
    ) -> bool {
        let (n_r, r) = (self.n_r, self.sigma_all.len());
        let fast = self
            .fast
            .get_or_insert_with(|| FastSubspace::new(n_r, rank.min(r)));
        let g = &self.hankel_gram;
        let trace: f64 = (0..n_r).map(|i| g[i * n_r + i]).sum();
        let frob2 = dot(g, g); // four partial sums: a serial one is latency-bound
        let mut certified = None;
        if r >= 2 {
            for _ in 0..FAST_MAX_STEPS {
                if !fast.started() && !fast.seed(g) {
                    break;
                }
                if !fast.step(g) {
                    continue; // reseeded on the next pass
                }
                match fast.certify(
                    params.l_rule,
                    params.l_max,
                    trace,
                    frob2,
                    r,
                    &mut self.sigma_all,
                ) {
                    Verdict::Certified(l) => {
                        certified = Some(l);
                        break;
                    }
                    Verdict::Unsure => {}
                    Verdict::Exact => break,
                }
            }
        }
        let Some(l) = certified else {
            return false;
        };
        out.degenerate = self.sigma_all[0] * scale < DEGENERATE_SIGMA;
        out.l = l;
        out.sigma.clear();
        out.sigma
            .extend(self.sigma_all[..l].iter().map(|s| s * scale));
        out.u.clear();
        for i in 0..l {
            out.u.extend_from_slice(fast.vector(i));
        }
        true
    }

    /// Fast mode on blocks `k …` in order; the blocks it cannot vouch for are solved exactly
    /// (small blocks afterwards, together in the lanes — each gets the bits it would get
    /// alone; larger ones at once, from the Gram matrix already in hand).
    #[allow(clippy::too_many_arguments)]
    fn decompose_fast_batch(
        &mut self,
        x: &[f64],
        k: usize,
        id: usize,
        rank: usize,
        scale: f64,
        params: &RsstParams,
        outs: &mut [BlockFeatures],
    ) -> Result<()> {
        let exact = exact_params(params);
        let mut unsure = [false; BATCH];
        for (j, out) in outs.iter_mut().enumerate() {
            self.update_gram(x, k + j, id + j);
            if self.decompose_fast(rank, scale, params, out) {
                continue;
            }
            if self.lanes.is_some() {
                unsure[j] = true;
            } else {
                self.decompose_gram(scale, &exact, out)?;
            }
        }
        if unsure.contains(&true) {
            return self.decompose_lanes(x, k, scale, &exact, outs, Some(&unsure[..outs.len()]));
        }
        Ok(())
    }

    /// Brings `self.hankel_gram` to block `k` of `x` (see [`update_gram`]).
    fn update_gram(&mut self, x: &[f64], k: usize, id: usize) {
        update_gram(
            &mut self.hankel_gram,
            &mut self.last_k,
            self.n_r,
            self.n_c,
            x,
            k,
            id,
        );
    }

    fn decompose_small(
        &mut self,
        scale: f64,
        params: &RsstParams,
        out: &mut BlockFeatures,
    ) -> Result<()> {
        let Some(eig) = self.small.as_mut() else {
            return Err(Error::Numerical("small solver missing".into()));
        };
        eig.a.copy_from_slice(&self.hankel_gram);
        let ok = eig.solve();
        small_features(eig, ok, &mut self.sigma_all, self.n_r, scale, params, out)
    }

    /// Decomposes blocks `k … k+outs.len()-1` of `x` (at most [`BATCH`]) into `outs`: the
    /// same values as that many [`BlockSolver::decompose`] calls, but (exact mode) with the
    /// eigenproblems solved together, one per SIMD lane.
    pub(crate) fn decompose_batch(
        &mut self,
        x: &[f64],
        k: usize,
        scale: f64,
        params: &RsstParams,
        outs: &mut [BlockFeatures],
    ) -> Result<()> {
        self.decompose_batch_at(x, k, k, scale, params, outs)
    }

    /// [`BlockSolver::decompose_batch`] of the blocks at `x[k..]` whose positions in their
    /// series are `id`, `id + 1`, … (the stream passes them as their own buffer: k = 0).
    /// A batch that does not converge is solved block by block at each block's own scale.
    pub(crate) fn decompose_batch_at(
        &mut self,
        x: &[f64],
        k: usize,
        id: usize,
        scale: f64,
        params: &RsstParams,
        outs: &mut [BlockFeatures],
    ) -> Result<()> {
        // Not converged: every block again; overflowed (a stream of samples near 1e300 is not
        // scaled): the blocks whose σ is not finite.
        let failed = match self.decompose_batch_at_raw(x, k, id, scale, params, outs) {
            Err(Error::Numerical(_)) => true,
            Err(e) => return Err(e),
            Ok(()) => false,
        };
        if !failed && outs.iter().all(BlockFeatures::is_finite) {
            return Ok(());
        }
        self.reset();
        for (j, out) in outs.iter_mut().enumerate() {
            if failed || !out.is_finite() {
                decompose_rescaled(x, k + j, scale, params, out)?;
            }
        }
        Ok(())
    }

    /// [`BlockSolver::decompose_batch_at`] without the rescaled retry.
    fn decompose_batch_at_raw(
        &mut self,
        x: &[f64],
        k: usize,
        id: usize,
        scale: f64,
        params: &RsstParams,
        outs: &mut [BlockFeatures],
    ) -> Result<()> {
        debug_assert!(outs.len() <= BATCH);
        let params = &*block_params(params);
        if params.method == Method::Exact && self.lanes.is_some() {
            return self.decompose_lanes(x, k, scale, params, outs, None);
        }
        if let Method::Fast { rank } = params.method {
            return self.decompose_fast_batch(x, k, id, rank, scale, params, outs);
        }
        for (j, out) in outs.iter_mut().enumerate() {
            self.decompose_at_raw(x, k + j, id + j, scale, params, out)?;
        }
        Ok(())
    }

    /// Blocks `k … k+outs.len()-1` (at most [`BATCH`]) through the lane solver, [`LANES`] at
    /// a time (only those marked in `only`, if given). Where the l rule can be decided from
    /// the top of the spectrum ([`Want::Top`]) that is tried first with a few values, then,
    /// for the blocks it leaves, with more, then by the full route: the blocks left at each
    /// stage wait in lanes of their own (their tridiagonal forms carried over, so each gets
    /// the bits it would get alone). A block whose lane fails goes through
    /// [`BlockSolver::decompose_scalar`].
    fn decompose_lanes(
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

/// Largest Gram size min(n_r, n_c) at which fast mode decomposes its blocks exactly: up to
/// here the lane route (Householder, top eigenvalues, l decided from them) is faster than a
/// subspace-iteration step and its checks. Measured on compare.py's signal, 10,000 samples,
/// exact / subspace iteration: 40×40 165 / 190 ms, 48×48 313 / 251 ms, 64×64 738 / 669 ms.
pub(crate) const FAST_EXACT_UP_TO: usize = 40;

/// The parameters a block is decomposed with: fast mode's become exact where blocks are small
/// enough for the exact route to be the faster one.
fn block_params(params: &RsstParams) -> Cow<'_, RsstParams> {
    let small = params.n_r <= SMALL_LIMIT && params.n_r.min(params.n_c) <= FAST_EXACT_UP_TO;
    if matches!(params.method, Method::Fast { .. }) && small {
        Cow::Owned(exact_params(params))
    } else {
        Cow::Borrowed(params)
    }
}

/// `params` with the exact method (fast mode's route for the blocks it cannot vouch for).
fn exact_params(params: &RsstParams) -> RsstParams {
    RsstParams {
        method: Method::Exact,
        ..params.clone()
    }
}

/// A solved eigenproblem of one block: a scalar solver (and whether QL converged) or a lane.
enum Solved<'a> {
    Small(&'a mut SmallEigen, bool),
    Lane(&'a dyn LaneView, usize),
}

impl Solved<'_> {
    /// Eigenvalues, descending.
    fn values(&self) -> &[f64] {
        match self {
            Solved::Small(eig, _) => &eig.values,
            Solved::Lane(lanes, j) => lanes.values(*j),
        }
    }

    fn ok(&self) -> bool {
        match self {
            Solved::Small(_, ok) => *ok,
            Solved::Lane(lanes, j) => lanes.ok(*j),
        }
    }

    /// Only the leading values are eigenvalues (see [`LaneView::partial`]).
    fn partial(&self) -> bool {
        match self {
            Solved::Small(..) => false,
            Solved::Lane(lanes, _) => lanes.partial(),
        }
    }

    /// The l rule's answer where the solver already ran it (lanes computing leading vectors).
    fn known_l(&self) -> Option<usize> {
        match self {
            Solved::Small(..) => None,
            Solved::Lane(lanes, j) => lanes.count(*j),
        }
    }

    /// The unit vector of the i-th largest eigenvalue into `out`; `previous` holds vectors
    /// 0 … i-1 (the scalar solver orthogonalises against them).
    fn vector(&mut self, i: usize, previous: &[f64], out: &mut [f64]) {
        match self {
            Solved::Small(eig, _) => eig.vector(i, previous, out),
            Solved::Lane(lanes, j) => lanes.vector(*j, i, out),
        }
    }
}

/// Below this σ_{l-1}/σ_0 a lifted vector u = B·v/σ loses digits (its error grows like
/// ε·σ_0/σ): such a block is solved through B·Bᵀ instead.
const LIFT_MIN_RATIO: f64 = 1e-3;

/// Blocks with fewer columns than rows (n_c < n_r): B·Bᵀ has rank n_c, so its nonzero
/// eigenvalues are those of the smaller BᵀB (n_c × n_c, also Hankel-shift structured: entry
/// (c, d) is W_c·W_d), and each leading left vector is u = B·v/σ for the right vector v.
/// The lifted vectors are re-orthogonalised (twice) against the earlier ones.
struct Lifted {
    n_r: usize,
    n_c: usize,
    gram: Vec<f64>,
    /// Right vectors of the block being finished (n_c each).
    v: Vec<f64>,
    /// B·Bᵀ solver for the rare block whose kept σ fall below [`LIFT_MIN_RATIO`].
    direct: SmallEigen,
    direct_sigma: Vec<f64>,
}

impl Lifted {
    fn new(n_r: usize, n_c: usize) -> Self {
        Lifted {
            n_r,
            n_c,
            gram: vec![0.0; n_c * n_c],
            v: Vec::with_capacity(n_c * n_c),
            direct: SmallEigen::new(n_r),
            direct_sigma: vec![0.0; n_c],
        }
    }

    /// The features of block `k` of `x` from its solved n_c × n_c problem.
    #[allow(clippy::too_many_arguments)]
    fn features(
        &mut self,
        mut solved: Solved<'_>,
        sigma_all: &mut [f64],
        x: &[f64],
        k: usize,
        scale: f64,
        params: &RsstParams,
        out: &mut BlockFeatures,
    ) -> Result<()> {
        let (n_r, n_c) = (self.n_r, self.n_c);
        if set_spectrum(
            solved.values(),
            solved.ok(),
            solved.known_l(),
            solved.partial(),
            sigma_all,
            n_r,
            scale,
            params,
            out,
        )? {
            return Ok(()); // never read: a degenerate block scores 0
        }
        let l = out.l;
        // Written so that a NaN ratio also takes the direct route.
        let liftable = sigma_all[l - 1] >= LIFT_MIN_RATIO * sigma_all[0];
        if !liftable {
            return self.direct_features(x, k, scale, params, out);
        }
        self.v.resize(l * n_c, 0.0);
        for i in 0..l {
            let (done, rest) = self.v.split_at_mut(i * n_c);
            solved.vector(i, done, &mut rest[..n_c]);
        }
        for i in 0..l {
            let v = &self.v[i * n_c..(i + 1) * n_c];
            let (done, rest) = out.u.split_at_mut(i * n_r);
            let u = &mut rest[..n_r];
            for (r, ur) in u.iter_mut().enumerate() {
                *ur = dot(&x[k + r..k + r + n_c], v);
            }
            for _ in 0..2 {
                for p in done.chunks_exact(n_r) {
                    let d = dot(p, u);
                    for (ui, pi) in u.iter_mut().zip(p) {
                        *ui -= d * pi;
                    }
                }
            }
            let nrm = dot(u, u).sqrt();
            u.iter_mut().for_each(|v| *v /= nrm);
        }
        Ok(())
    }

    /// Block `k` through its n_r × n_r Gram matrix B·Bᵀ, built directly (no shift update).
    fn direct_features(
        &mut self,
        x: &[f64],
        k: usize,
        scale: f64,
        params: &RsstParams,
        out: &mut BlockFeatures,
    ) -> Result<()> {
        let (n, n_c) = (self.n_r, self.n_c);
        let mut last = None;
        update_gram(&mut self.direct.a, &mut last, n, n_c, x, k, k);
        let ok = self.direct.solve();
        small_features(
            &mut self.direct,
            ok,
            &mut self.direct_sigma,
            n,
            scale,
            params,
            out,
        )
    }
}

/// Brings the Gram matrix `g` (n × n, row-major) to block `k` of `x`, whose position in its
/// series is `id`: when `id` follows the previous block (`last`), the Hankel structure gives
/// G_k[i][j] = G_{k-1}[i+1][j+1], so only the last row is new (n dots instead of n²/2); the
/// entries are the same dot products either way.
fn update_gram(
    g: &mut [f64],
    last: &mut Option<usize>,
    n: usize,
    n_c: usize,
    x: &[f64],
    k: usize,
    id: usize,
) {
    if last.is_some_and(|l| l + 1 == id) {
        for i in 0..n - 1 {
            for j in 0..n - 1 {
                g[i * n + j] = g[(i + 1) * n + j + 1];
            }
        }
        let row = &x[k + n - 1..k + n - 1 + n_c];
        for j in 0..n {
            let v = dot(row, &x[k + j..k + j + n_c]);
            g[(n - 1) * n + j] = v;
            g[j * n + n - 1] = v;
        }
    } else {
        for i in 0..n {
            for j in 0..=i {
                let v = dot(&x[k + i..k + i + n_c], &x[k + j..k + j + n_c]);
                g[i * n + j] = v;
                g[j * n + i] = v;
            }
        }
    }
    *last = Some(id);
}

/// The features of a block from its solved small eigenproblem (`ok`: QL converged).
/// The singular values of a block from its Gram eigenvalues (`values`, descending, scaled back by
/// `scale`; with `partial` only the leading ones, the solver's `known_l` then decided from
/// them), the l rule (unless `known_l` already holds its answer for these values), and
/// `out`'s σ, l, degenerate flag and (sized) vector buffer of `n_rows` rows. Ok(true): the
/// block is degenerate (it scores 0, no vectors are needed).
#[allow(clippy::too_many_arguments)]
fn set_spectrum(
    values: &[f64],
    ok: bool,
    known_l: Option<usize>,
    partial: bool,
    sigma_all: &mut [f64],
    n_rows: usize,
    scale: f64,
    params: &RsstParams,
    out: &mut BlockFeatures,
) -> Result<bool> {
    if !ok {
        return Err(Error::Numerical(
            "tridiagonal QL did not converge on a Hankel block".into(),
        ));
    }
    debug_assert!(values.len() >= sigma_all.len());
    for (s, &v) in sigma_all.iter_mut().zip(values) {
        *s = v.max(0.0).sqrt() * scale;
    }
    out.degenerate = sigma_all[0] < DEGENERATE_SIGMA;
    let l = known_l
        .unwrap_or_else(|| choose_l(sigma_all, params.l_rule, params.l_max).min(sigma_all.len()));
    debug_assert!(
        partial || l == choose_l(sigma_all, params.l_rule, params.l_max).min(sigma_all.len())
    );
    out.l = l;
    out.sigma.clear();
    out.sigma.extend_from_slice(&sigma_all[..l]);
    out.u.resize(l * n_rows, 0.0);
    Ok(out.degenerate)
}

fn small_features(
    eig: &mut SmallEigen,
    ok: bool,
    sigma_all: &mut [f64],
    n_r: usize,
    scale: f64,
    params: &RsstParams,
    out: &mut BlockFeatures,
) -> Result<()> {
    solved_features(Solved::Small(eig, ok), sigma_all, n_r, scale, params, out)
}

/// σ, l and the l leading vectors (n_r each) of a block from its solved n_r × n_r problem.
fn solved_features(
    mut solved: Solved<'_>,
    sigma_all: &mut [f64],
    n_r: usize,
    scale: f64,
    params: &RsstParams,
    out: &mut BlockFeatures,
) -> Result<()> {
    if set_spectrum(
        solved.values(),
        solved.ok(),
        solved.known_l(),
        solved.partial(),
        sigma_all,
        n_r,
        scale,
        params,
        out,
    )? {
        return Ok(()); // never read: a degenerate block scores 0
    }
    let l = out.l;
    for i in 0..l {
        let (done, rest) = out.u.split_at_mut(i * n_r);
        solved.vector(i, done, &mut rest[..n_r]);
    }
    Ok(())
}

/// [`Want::Top`]'s rule at Gram size n (rank n) where the exact lane route tries the top of the
/// spectrum first: sizes in [`TOP_SIZES`], under the tangent rule or a fixed l (as
/// [`set_spectrum`] would choose it) within the first stage's values; None elsewhere.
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
fn leading_count(values: &[f64], rank: usize, scale: f64, params: &RsstParams) -> usize {
    let mut sigma = [0.0; SMALL_LIMIT];
    let sigma = &mut sigma[..rank.min(SMALL_LIMIT)];
    for (s, &v) in sigma.iter_mut().zip(values) {
        *s = v.max(0.0).sqrt() * scale;
    }
    choose_l(sigma, params.l_rule, params.l_max).min(sigma.len())
}

/// The block at `x[k..]` (x already divided by `scale`) divided again by the power of two at
/// or below its own largest magnitude, solved by a fresh faer solver, its singular values scaled
/// back by both factors. The vectors do not depend on the scale; only σ (the degenerate test,
/// the weights) does, and it is scaled back exactly.
fn decompose_rescaled(
    x: &[f64],
    k: usize,
    scale: f64,
    params: &RsstParams,
    out: &mut BlockFeatures,
) -> Result<()> {
    let span = params.n_r + params.n_c - 1;
    let block = &x[k..(k + span).min(x.len())];
    let max = block.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let own = if max >= f64::MIN_POSITIVE {
        super::pow2_at_or_below(max)
    } else if max > 0.0 {
        2f64.powi(-600) // subnormal samples: × 2^600 is exact and normal
    } else {
        1.0
    };
    let local: Vec<f64> = block.iter().map(|v| v / own).collect();
    // faer's dense solver (LAPACK's safeguards against underflow), not the small QL ones.
    let mut solver = BlockSolver::with_solver(params.n_r, params.n_c, false);
    solver.decompose_at_raw(&local, 0, 0, scale * own, params, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tangent_keeps_values_at_or_above_the_mean() {
        assert_eq!(choose_l(&[4.0, 3.0, 1.0, 0.0], LRule::Tangent, None), 2);
        assert_eq!(choose_l(&[1.0, 1.0, 1.0], LRule::Tangent, None), 3);
        assert_eq!(choose_l(&[4.0, 3.0, 1.0, 0.0], LRule::Tangent, Some(1)), 1);
    }

    #[test]
    fn energy_and_gap_rules() {
        assert_eq!(choose_l(&[10.0, 0.4, 0.3, 0.3], LRule::Energy, None), 3);
        assert_eq!(choose_l(&[10.0, 0.2, 0.1, 0.1], LRule::Energy, None), 1);
        assert_eq!(choose_l(&[5.0, 4.9, 1.0, 0.9], LRule::Gap, None), 2);
        assert_eq!(choose_l(&[5.0], LRule::Gap, None), 1);
        assert_eq!(choose_l(&[5.0, 1.0], LRule::Fixed(9), None), 2);
    }

    #[test]
    fn small_solver_agrees_with_faer() {
        let x: Vec<f64> = (0..80)
            .map(|i| ((i * 13 % 7) as f64).cos() + 0.03 * i as f64)
            .collect();
        for (n_r, n_c) in [(2, 1), (3, 5), (8, 4), (10, 10), (16, 4), (30, 30)] {
            let mut p = RsstParams::new(n_r, n_c);
            p.l_rule = LRule::Fixed(n_r.min(n_c).min(4));
            let mut a = BlockSolver::with_solver(n_r, n_c, true);
            let mut b = BlockSolver::with_solver(n_r, n_c, false);
            let (mut fa, mut fb) = (BlockFeatures::default(), BlockFeatures::default());
            for k in [0, 5, 17] {
                a.decompose(&x, k, 1.0, &p, &mut fa).expect("small");
                b.decompose(&x, k, 1.0, &p, &mut fb).expect("faer");
                assert_eq!(fa.l, fb.l);
                for i in 0..fa.l {
                    assert!((fa.sigma[i] - fb.sigma[i]).abs() < 1e-9 * fb.sigma[0]);
                    let dot: f64 = (0..n_r)
                        .map(|r| fa.u[i * n_r + r] * fb.u[i * n_r + r])
                        .sum();
                    assert!(
                        (dot.abs() - 1.0).abs() < 1e-8,
                        "{n_r}x{n_c} k={k} i={i}: {dot}"
                    );
                }
            }
        }
    }

    #[test]
    fn lifted_route_agrees_with_the_row_gram_matrix() {
        // Generic signal (lifted vectors) and a near-sinusoid (σ beyond the first two tiny:
        // the fixed-l blocks take the direct fallback), through single and batched calls.
        let generic: Vec<f64> = (0..90)
            .map(|i| ((i * 13 % 7) as f64).cos() + 0.03 * i as f64)
            .collect();
        let sine: Vec<f64> = (0..90)
            .map(|i| (0.3 * i as f64).sin() + 1e-9 * ((i * 7 % 5) as f64))
            .collect();
        for x in [&generic, &sine] {
            for (n_r, n_c) in [(6, 5), (8, 4), (16, 4), (10, 3)] {
                for rule in [LRule::Tangent, LRule::Fixed(n_c)] {
                    let mut p = RsstParams::new(n_r, n_c);
                    p.l_rule = rule;
                    let mut lifted = BlockSolver::for_params(&p);
                    assert!(lifted.lifted.is_some());
                    let mut plain = BlockSolver::new(n_r, n_c);
                    let mut batch: [BlockFeatures; LANES] =
                        std::array::from_fn(|_| BlockFeatures::default());
                    lifted
                        .decompose_batch(x, 20, 1.0, &p, &mut batch)
                        .expect("batch");
                    for k in [20, 21, 22, 23, 40] {
                        let (mut fa, mut fb) = (BlockFeatures::default(), BlockFeatures::default());
                        lifted.decompose(x, k, 1.0, &p, &mut fa).expect("lifted");
                        plain.decompose(x, k, 1.0, &p, &mut fb).expect("plain");
                        if k < 24 {
                            assert_eq!(batch[k - 20].u, fa.u, "batch = single");
                        }
                        assert_eq!(fa.l, fb.l);
                        for i in 0..fa.l {
                            assert!((fa.sigma[i] - fb.sigma[i]).abs() < 1e-9 * fb.sigma[0]);
                        }
                        // Same kept subspace: the projectors agree where σ is well above 0.
                        let well = (0..fa.l).all(|i| fb.sigma[i] > 1e-4 * fb.sigma[0]);
                        if well {
                            for r in 0..n_r {
                                for c in 0..n_r {
                                    let pa: f64 = (0..fa.l)
                                        .map(|i| fa.u[i * n_r + r] * fa.u[i * n_r + c])
                                        .sum();
                                    let pb: f64 = (0..fb.l)
                                        .map(|i| fb.u[i * n_r + r] * fb.u[i * n_r + c])
                                        .sum();
                                    assert!((pa - pb).abs() < 1e-8, "{n_r}x{n_c} k={k}");
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    /// The staged lane route (top values, more values, the full route, each stage in lanes
    /// of its own) gives what the scalar solver gives, block by block, on a signal whose
    /// blocks reach every stage: clean sinusoids (decided from two values), noise (more
    /// values or the whole spectrum) and a constant stretch (a zero Gram matrix).
    #[test]
    fn staged_lane_route_agrees_with_the_scalar_solver() {
        let mut seed = 99u64;
        let x: Vec<f64> = (0..400)
            .map(|i| {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let noise = ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
                match (i / 100) % 4 {
                    0 => (0.3 * i as f64).sin() + 0.01 * noise,
                    1 => noise,
                    2 => 0.0,
                    _ => 0.5 * (0.05 * i as f64).cos() + 0.2 * noise,
                }
            })
            .collect();
        for n in [4usize, 6, 10, 16] {
            let p = RsstParams::new(n, n);
            let mut lanes = BlockSolver::for_params(&p);
            let mut scalar = BlockSolver::new(n, n);
            let blocks = x.len() - 2 * n + 2;
            let mut k = 0;
            while k < blocks {
                let count = BATCH.min(blocks - k);
                let mut batch: [BlockFeatures; BATCH] =
                    std::array::from_fn(|_| BlockFeatures::default());
                lanes
                    .decompose_batch(&x, k, 1.0, &p, &mut batch[..count])
                    .expect("batch");
                for (j, got) in batch[..count].iter().enumerate() {
                    let mut want = BlockFeatures::default();
                    scalar
                        .decompose(&x, k + j, 1.0, &p, &mut want)
                        .expect("scalar");
                    assert_eq!(got.degenerate, want.degenerate, "n={n} block {}", k + j);
                    if want.degenerate {
                        continue;
                    }
                    assert_eq!(got.l, want.l, "n={n} block {}", k + j);
                    for i in 0..got.l {
                        assert!((got.sigma[i] - want.sigma[i]).abs() < 1e-10 * want.sigma[0]);
                    }
                    // The same kept subspace where σ_l is well clear of σ_{l+1} (always, here,
                    // or the lane route would have declined): projectors agree.
                    for r in 0..n {
                        for c in 0..n {
                            let proj = |f: &BlockFeatures| -> f64 {
                                (0..f.l).map(|i| f.u[i * n + r] * f.u[i * n + c]).sum()
                            };
                            assert!(
                                (proj(got) - proj(&want)).abs() < 1e-8,
                                "n={n} block {}",
                                k + j
                            );
                        }
                    }
                }
                k += count;
            }
        }
    }

    #[test]
    fn decomposition_reproduces_the_gram_matrix() {
        let x: Vec<f64> = (0..40)
            .map(|i| ((i * 7 % 11) as f64).sin() + 0.1 * i as f64)
            .collect();
        let mut p = RsstParams::new(5, 4);
        p.l_rule = LRule::Fixed(4);
        let mut solver = BlockSolver::new(5, 4);
        let mut f = BlockFeatures::default();
        solver
            .decompose(&x, 3, 1.0, &p, &mut f)
            .expect("decomposes");
        assert_eq!(f.l, 4);
        // B·Bᵀ = Σ σ_i² u_i u_iᵀ (rank 4 ≤ n_r = 5).
        for i in 0..5 {
            for j in 0..5 {
                let direct: f64 = (0..4).map(|c| x[3 + c + i] * x[3 + c + j]).sum();
                let recon: f64 = (0..4)
                    .map(|q| f.sigma[q].powi(2) * f.u[q * 5 + i] * f.u[q * 5 + j])
                    .sum();
                assert!((direct - recon).abs() < 1e-9, "{direct} vs {recon}");
            }
        }
    }
}
