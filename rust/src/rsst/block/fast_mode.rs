//! Fast mode per block: warm-started subspace iteration (`rsst/fast.rs`) where it can vouch
//! for l and the vectors; the blocks it cannot are solved exactly.

use super::super::dot::dot;
use super::super::fast::{FastSubspace, Verdict};
use super::super::params::RsstParams;
use super::features::{BlockFeatures, DEGENERATE_SIGMA};
use super::solver::{exact_params, BlockSolver, BATCH};
use crate::error::Result;

/// Most subspace-iteration steps per block in fast mode before the block is solved exactly.
const FAST_MAX_STEPS: usize = 2;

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
    pub(super) fn decompose_fast_batch(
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
}
