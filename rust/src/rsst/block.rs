//! One Hankel block: its leading left singular vectors and singular values.
//!
//! The block `B_k` (n_r × n_c, `B_k[i][c] = x[k + c + i]`) is decomposed once, through the
//! eigendecomposition of its Gram matrix `B·Bᵀ` (λ = σ², same vectors as the thin SVD to ~1e-12;
//! signs never matter). Workspaces are allocated once per scan and reused for every block.

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self_adjoint_evd, self_adjoint_evd_scratch, ComputeEigenvectors};
use faer::{Mat, Par};

use super::params::{LRule, RsstParams};
use crate::error::{Error, Result};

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

/// Reusable workspace that decomposes blocks of one size.
pub(crate) struct BlockSolver {
    n_r: usize,
    n_c: usize,
    gram: Mat<f64>,
    vecs: Mat<f64>,
    vals: Diag<f64>,
    sigma_all: Vec<f64>,
    buf: MemBuffer,
}

impl BlockSolver {
    /// Allocates the workspace for n_r × n_c blocks.
    pub(crate) fn new(n_r: usize, n_c: usize) -> Self {
        let req = self_adjoint_evd_scratch::<f64>(
            n_r,
            ComputeEigenvectors::Yes,
            Par::Seq,
            Default::default(),
        );
        BlockSolver {
            n_r,
            n_c,
            gram: Mat::zeros(n_r, n_r),
            vecs: Mat::zeros(n_r, n_r),
            vals: Diag::zeros(n_r),
            sigma_all: vec![0.0; n_r.min(n_c)],
            buf: MemBuffer::new(req),
        }
    }

    /// Decomposes the block starting at `x[k]` into `out` (reusing its allocations).
    pub(crate) fn decompose(
        &mut self,
        x: &[f64],
        k: usize,
        params: &RsstParams,
        out: &mut BlockFeatures,
    ) -> Result<()> {
        let (n_r, n_c) = (self.n_r, self.n_c);
        let seg = &x[k..k + n_r + n_c - 1];
        // Gram matrix of the Hankel block, lower triangle: G[i][j] = Σ_c x[k+i+c]·x[k+j+c].
        for j in 0..n_r {
            for i in j..n_r {
                let a = &seg[i..i + n_c];
                let b = &seg[j..j + n_c];
                let dot: f64 = a.iter().zip(b).map(|(p, q)| p * q).sum();
                self.gram[(i, j)] = dot;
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
            *s = vals[n_r - 1 - i].max(0.0).sqrt();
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

/// Number of leading vectors to keep for descending singular values `sigma` (len = rank ≥ 1).
pub(crate) fn choose_l(sigma: &[f64], rule: LRule, l_max: Option<usize>) -> usize {
    let r = sigma.len();
    let l = match rule {
        LRule::Tangent => {
            // Slope of the normalised cumulative curve falls below 1 exactly where σ_k < mean(σ).
            let mean = sigma.iter().sum::<f64>() / r as f64;
            let cut = mean * (1.0 - 1e-12);
            sigma.iter().filter(|&&s| s >= cut).count()
        }
        LRule::Energy => {
            let total: f64 = sigma.iter().sum();
            let mut acc = 0.0;
            let mut l = r;
            for (k, s) in sigma.iter().enumerate() {
                acc += s;
                if acc / total > 0.95 {
                    l = k + 1;
                    break;
                }
            }
            l
        }
        LRule::Gap => {
            let mut best = 0usize;
            let mut best_drop = f64::NEG_INFINITY;
            for k in 0..r.saturating_sub(1) {
                let drop = sigma[k] - sigma[k + 1];
                if drop > best_drop {
                    best_drop = drop;
                    best = k;
                }
            }
            best + 1
        }
        LRule::Fixed(l) => l,
    };
    let l = l.clamp(1, r);
    match l_max {
        Some(m) => l.min(m).max(1),
        None => l,
    }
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
    fn decomposition_reproduces_the_gram_matrix() {
        let x: Vec<f64> = (0..40)
            .map(|i| ((i * 7 % 11) as f64).sin() + 0.1 * i as f64)
            .collect();
        let mut p = RsstParams::new(5, 4);
        p.l_rule = LRule::Fixed(4);
        let mut solver = BlockSolver::new(5, 4);
        let mut f = BlockFeatures::default();
        solver.decompose(&x, 3, &p, &mut f).expect("decomposes");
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
