//! Blocks with fewer columns than rows, solved through the smaller BᵀB ([`Lifted`]).

use super::super::dot::dot;
use super::super::eigen::SmallEigen;
use super::super::params::RsstParams;
use super::features::{set_spectrum, small_features, BlockFeatures, Solved};
use super::gram::update_gram;
use crate::error::Result;

/// Below this σ_{l-1}/σ_0 a lifted vector u = B·v/σ loses digits (its error grows like
/// ε·σ_0/σ): such a block is solved through B·Bᵀ instead.
const LIFT_MIN_RATIO: f64 = 1e-3;

/// Blocks with fewer columns than rows (n_c < n_r): B·Bᵀ has rank n_c, so its nonzero
/// eigenvalues are those of the smaller BᵀB (n_c × n_c, also Hankel-shift structured: entry
/// (c, d) is W_c·W_d), and each leading left vector is u = B·v/σ for the right vector v.
/// The lifted vectors are re-orthogonalised (twice) against the earlier ones.
pub(super) struct Lifted {
    n_r: usize,
    n_c: usize,
    pub(super) gram: Vec<f64>,
    /// Right vectors of the block being finished (n_c each).
    v: Vec<f64>,
    /// B·Bᵀ solver for the rare block whose kept σ fall below [`LIFT_MIN_RATIO`].
    direct: SmallEigen,
    direct_sigma: Vec<f64>,
}

impl Lifted {
    pub(super) fn new(n_r: usize, n_c: usize) -> Self {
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
    pub(super) fn features(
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
