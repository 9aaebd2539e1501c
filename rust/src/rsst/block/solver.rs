//! The workspace that decomposes blocks of one size ([`BlockSolver`]): its entry points (one
//! block, a batch), the retry of a batch that does not converge at the series' scale, each
//! block at its own ([`decompose_rescaled`]), and the one-at-a-time exact solvers (faer,
//! [`SmallEigen`]) on a Gram matrix built by the shift update.

use std::borrow::Cow;

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self_adjoint_evd, self_adjoint_evd_scratch, ComputeEigenvectors};
use faer::{Mat, Par};

use super::super::eigen::SmallEigen;
use super::super::fast::FastSubspace;
use super::super::l_rule::choose_l;
use super::super::lanes::{LaneEigen, LANES};
use super::super::params::{Method, RsstParams};
use super::features::{small_features, BlockFeatures, DEGENERATE_SIGMA};
use super::gram::update_gram;
use super::lifted::Lifted;
use super::waiting::Waiting;
use crate::error::{Error, Result};

/// Largest n_r decomposed by [`SmallEigen`] and the lane solver; beyond it faer's dense solver.
/// Measured on 1,500 samples: 65 × 65 takes 0.049 s here against 0.669 s through faer; at
/// 128 × 128 0.42 s, and 129 × 129 (faer) 1.5 s.
pub(super) const SMALL_LIMIT: usize = 128;

/// Blocks decomposed together by [`BlockSolver::decompose_batch`]: sixteen lane batches, so
/// that the blocks the top route leaves fill lanes of their own (10×10, benchmark signal:
/// 4 lane batches per call 60 ms, 16 54 ms, 32 53.9 ms, 64 53.6 ms).
pub(crate) const BATCH: usize = 16 * LANES;

/// Reusable workspace that decomposes blocks of one size.
pub(crate) struct BlockSolver {
    pub(super) n_r: usize,
    pub(super) n_c: usize,
    gram: Mat<f64>,
    vecs: Mat<f64>,
    vals: Diag<f64>,
    pub(super) sigma_all: Vec<f64>,
    buf: MemBuffer,
    pub(super) small: Option<SmallEigen>,
    /// The n_c × n_c route for blocks with fewer columns than rows (see [`Lifted`]).
    pub(super) lifted: Option<Box<Lifted>>,
    /// Exact mode: the Gram matrices of [`BATCH`] blocks solved together (see lanes/);
    /// `small` then solves the rare block a lane fails on.
    pub(super) lanes: Option<Box<LaneEigen<LANES>>>,
    /// A lone block (the stream, the last block of a series): the same solver at width 1,
    /// so it gets the bits it would get in a batch (allocated on first use).
    pub(super) lone: Option<Box<LaneEigen<1>>>,
    /// The blocks of a batch waiting for the later stages of the lane route.
    pub(super) queues: Option<Box<[Waiting; 2]>>,
    /// Lag-product scratch of [`hankel_grams`](super::super::lanes::hankel_grams).
    pub(super) lag: Vec<f64>,
    /// Gram matrix of the last decomposed block (full, row-major) and that block's index.
    pub(super) hankel_gram: Vec<f64>,
    pub(super) last_k: Option<usize>,
    pub(super) fast: Option<FastSubspace>,
}

impl BlockSolver {
    /// Allocates the workspace for n_r × n_c blocks.
    pub(super) fn new(n_r: usize, n_c: usize) -> Self {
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
    pub(super) fn with_solver(n_r: usize, n_c: usize, small: bool) -> Self {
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
    fn decompose_at(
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
    pub(super) fn decompose_gram(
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
    /// Brings `self.hankel_gram` to block `k` of `x` (see [`update_gram`]).
    pub(super) fn update_gram(&mut self, x: &[f64], k: usize, id: usize) {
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

    pub(super) fn decompose_small(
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
}

/// Largest Gram size min(n_r, n_c) at which fast mode decomposes its blocks exactly: up to
/// here the lane route (Householder, top eigenvalues, l decided from them) is faster than a
/// subspace-iteration step and its checks. Measured on compare.py's signal, 10,000 samples,
/// exact / subspace iteration: 40×40 165 / 190 ms, 48×48 313 / 251 ms, 64×64 738 / 669 ms.
const FAST_EXACT_UP_TO: usize = 40;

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
pub(super) fn exact_params(params: &RsstParams) -> RsstParams {
    RsstParams {
        method: Method::Exact,
        ..params.clone()
    }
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
        super::super::pow2_at_or_below(max)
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
