//! What the scan keeps of a block ([`BlockFeatures`]: σ, l and the leading left vectors), and
//! how it is read from a solved eigenproblem, scalar or lane ([`Solved`]): the singular
//! values, the l rule and the vectors.

use super::super::eigen::SmallEigen;
use super::super::l_rule::choose_l;
use super::super::lanes::LaneView;
use super::super::params::RsstParams;
use crate::error::{Error, Result};

/// A block below this leading singular value counts as degenerate (its score is 0).
pub(super) const DEGENERATE_SIGMA: f64 = 1e-9;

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
    pub(super) fn is_finite(&self) -> bool {
        self.sigma.iter().all(|v| v.is_finite())
    }
}

/// A solved eigenproblem of one block: a scalar solver (and whether QL converged) or a lane.
pub(super) enum Solved<'a> {
    Small(&'a mut SmallEigen, bool),
    Lane(&'a dyn LaneView, usize),
}

impl Solved<'_> {
    /// Eigenvalues, descending.
    pub(super) fn values(&self) -> &[f64] {
        match self {
            Solved::Small(eig, _) => &eig.values,
            Solved::Lane(lanes, j) => lanes.values(*j),
        }
    }

    pub(super) fn ok(&self) -> bool {
        match self {
            Solved::Small(_, ok) => *ok,
            Solved::Lane(lanes, j) => lanes.ok(*j),
        }
    }

    /// Only the leading values are eigenvalues (see [`LaneView::partial`]).
    pub(super) fn partial(&self) -> bool {
        match self {
            Solved::Small(..) => false,
            Solved::Lane(lanes, _) => lanes.partial(),
        }
    }

    /// The l rule's answer where the solver already ran it (lanes computing leading vectors).
    pub(super) fn known_l(&self) -> Option<usize> {
        match self {
            Solved::Small(..) => None,
            Solved::Lane(lanes, j) => lanes.count(*j),
        }
    }

    /// The unit vector of the i-th largest eigenvalue into `out`; `previous` holds vectors
    /// 0 … i-1 (the scalar solver orthogonalises against them).
    pub(super) fn vector(&mut self, i: usize, previous: &[f64], out: &mut [f64]) {
        match self {
            Solved::Small(eig, _) => eig.vector(i, previous, out),
            Solved::Lane(lanes, j) => lanes.vector(*j, i, out),
        }
    }
}

/// The singular values of a block from its Gram eigenvalues (`values`, descending, scaled back by
/// `scale`; with `partial` only the leading ones, the solver's `known_l` then decided from
/// them), the l rule (unless `known_l` already holds its answer for these values), and
/// `out`'s σ, l, degenerate flag and (sized) vector buffer of `n_rows` rows. Ok(true): the
/// block is degenerate (it scores 0, no vectors are needed).
#[allow(clippy::too_many_arguments)]
pub(super) fn set_spectrum(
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

/// The features of a block from its solved small eigenproblem (`ok`: QL converged).
pub(super) fn small_features(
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
pub(super) fn solved_features(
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
